"""Every app and lesson notebook runs top to bottom, is committed without outputs, and the
lessons are complete: objectives, checked exercises, and links that work."""

import json
import pathlib
import re
import time

import nbformat
import pytest
from nbclient import NotebookClient

from gearlab.lessons import EXERCISES, check, solution
from helpers import OUTPUT

ROOT = pathlib.Path(__file__).resolve().parents[2]
APPS = sorted((ROOT / "apps").glob("*.ipynb"))
LESSONS = sorted((ROOT / "lessons").glob("*.ipynb"))
TIME_LIMIT = 180  # s per notebook


def _text(path, kind=None):
    cells = json.loads(path.read_text())["cells"]
    return "\n".join("".join(c["source"]) for c in cells if kind is None or c["cell_type"] == kind)


@pytest.mark.parametrize("path", APPS + LESSONS, ids=lambda p: f"{p.parent.name}/{p.name}")
def test_notebook_executes(path):
    nb = nbformat.read(path, as_version=4)
    t0 = time.perf_counter()
    NotebookClient(nb, timeout=TIME_LIMIT, kernel_name="python3",
                   resources={"metadata": {"path": str(path.parent)}}).execute()
    elapsed = time.perf_counter() - t0
    OUTPUT.mkdir(exist_ok=True)
    with open(OUTPUT / "notebook_times.txt", "a") as fh:
        fh.write(f"{path.parent.name}/{path.name}: {elapsed:.1f} s\n")
    errors = [o for c in nb.cells for o in c.get("outputs", []) if o.get("output_type") == "error"]
    assert not errors, errors[0].get("evalue") if errors else ""
    assert elapsed < TIME_LIMIT


@pytest.mark.parametrize("path", APPS + LESSONS, ids=lambda p: f"{p.parent.name}/{p.name}")
def test_notebook_is_committed_without_outputs(path):
    for cell in json.loads(path.read_text())["cells"]:
        assert not cell.get("outputs") and not cell.get("execution_count")


@pytest.mark.parametrize("path", [p for p in LESSONS if p.name != "00_index.ipynb"], ids=lambda p: p.name)
def test_lesson_has_objectives_exercises_and_navigation(path):
    text = _text(path)
    assert "## Learning objectives" in text and "## Exercises" in text
    names = re.findall(r"check\('([^']+)'", text)
    assert len(names) >= 2 and all(n in EXERCISES for n in names)
    links = re.findall(r"\]\(([^)]+\.ipynb)\)", _text(path, "markdown"))
    assert "00_index.ipynb" in links
    number = int(path.name[:2])
    neighbours = {p.name for p in LESSONS if abs(int(p.name[:2]) - number) == 1 and p.name != "00_index.ipynb"}
    assert neighbours <= set(links)


@pytest.mark.parametrize("path", LESSONS, ids=lambda p: p.name)
def test_no_link_leads_to_a_missing_file(path):
    for link in re.findall(r"\]\(([^)#]+\.ipynb)\)", _text(path, "markdown")):
        assert (path.parent / link).exists(), link


def test_index_links_every_lesson_in_order():
    links = re.findall(r"\]\(([^)]+\.ipynb)\)", _text(ROOT / "lessons" / "00_index.ipynb", "markdown"))
    assert links == [p.name for p in LESSONS if p.name != "00_index.ipynb"]


@pytest.mark.parametrize("name", sorted(EXERCISES))
def test_check_accepts_the_answer_and_rejects_a_typical_wrong_one(name):
    right = solution(name)
    assert check(name, right).ok
    if isinstance(right, str):
        wrong = {"pinion": "gear", "step": "band-limited"}.get(right, "no")
    else:
        wrong = right * 1.3 + 1          # a plain slip
    feedback = check(name, wrong)
    assert not feedback.ok and ("Hint" in feedback.message or "not it" in feedback.message)
    assert not check(name, None).ok


def test_check_points_at_a_unit_slip():
    right = solution("pitch-point-arm")
    assert "power of 1000" in check("pitch-point-arm", right * 1000).message   # mm for m
