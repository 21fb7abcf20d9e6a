"""Every app and lesson notebook runs top to bottom, is committed without outputs, and the
lessons are complete: objectives, checked exercises, and links that work."""

import json
import math
import pathlib
import re
import time

import nbformat
import pytest

from gearlab.lessons import EXERCISES, PREDICTIONS, check, solution
from helpers import OUTPUT, execute_notebook

ROOT = pathlib.Path(__file__).resolve().parents[2]
APPS = sorted((ROOT / "apps").glob("*.ipynb"))
LESSONS = sorted((ROOT / "lessons").glob("*.ipynb"))
# s per cell, a hang's limit (not a speed test: each notebook's time is written to
# test-output/notebook_times.txt)
TIME_LIMIT = 120


def _text(path, kind=None):
    cells = json.loads(path.read_text())["cells"]
    return "\n".join("".join(c["source"]) for c in cells if kind is None or c["cell_type"] == kind)


@pytest.mark.parametrize("path", APPS + LESSONS, ids=lambda p: f"{p.parent.name}/{p.name}")
def test_notebook_executes(path):
    nb = nbformat.read(path, as_version=4)
    t0 = time.perf_counter()
    execute_notebook(nb, TIME_LIMIT, path.parent)
    elapsed = time.perf_counter() - t0
    OUTPUT.mkdir(exist_ok=True)
    with open(OUTPUT / "notebook_times.txt", "a") as fh:
        fh.write(f"{path.parent.name}/{path.name}: {elapsed:.1f} s\n")
    errors = [o for c in nb.cells for o in c.get("outputs", []) if o.get("output_type") == "error"]
    assert not errors, errors[0].get("evalue") if errors else ""


@pytest.mark.parametrize("path", APPS + LESSONS, ids=lambda p: f"{p.parent.name}/{p.name}")
def test_notebook_is_committed_without_outputs(path):
    for cell in json.loads(path.read_text())["cells"]:
        assert not cell.get("outputs") and not cell.get("execution_count")


NUMBERED = [p for p in LESSONS if p.name[:2].isdigit() and 1 <= int(p.name[:2]) <= 98]


@pytest.mark.parametrize("path", NUMBERED, ids=lambda p: p.name)
def test_lesson_has_objectives_exercises_and_navigation(path):
    text = _text(path)
    assert "## Learning objectives" in text and "## Exercises" in text
    names = re.findall(r"exercise\('([^']+)'", text)
    assert len(names) >= 2 and all(n in EXERCISES for n in names)
    links = re.findall(r"\]\(([^)]+\.ipynb)\)", _text(path, "markdown"))
    assert "00_index.ipynb" in links
    number = int(path.name[:2])
    neighbours = {p.name for p in NUMBERED if abs(int(p.name[:2]) - number) == 1}
    assert neighbours <= set(links)
    if path == NUMBERED[-1]:
        assert "99_wrap_up.ipynb" in links


def test_every_exercise_is_an_answer_widget_used_once():
    used = [n for p in NUMBERED for n in re.findall(r"exercise\('([^']+)'", _text(p, "code"))]
    assert sorted(used) == sorted(EXERCISES) and len(used) == len(set(used))
    for p in NUMBERED:                        # nothing left to edit by hand in a page
        assert "check(" not in _text(p, "code") and "answer = None" not in _text(p, "code"), p.name


@pytest.mark.parametrize("path", NUMBERED, ids=lambda p: p.name)
def test_a_prediction_comes_before_the_main_interactive(path):
    cells = [c for c in json.loads(path.read_text())["cells"] if c["cell_type"] == "code"]
    sources = ["".join(c["source"]) for c in cells]
    # the first cell that runs the model for the student to look at; a prediction must come first
    # (in an earlier cell, or earlier in the same cell, whose results it then hides)
    for kind in (r"Dashboard\(|monte_carlo\(|speed_sweep\(", r"simulate\(", r"MeshView\(|mesh_stiffness\("):
        runs = re.compile(kind)                  # a lesson whose interactive is its own runs, or the mesh
        if any(runs.search(s) for s in sources):
            break
    interactive = next(i for i, s in enumerate(sources) if runs.search(s))
    predictions = [i for i, s in enumerate(sources) if re.search(r"predict\('([^']+)'\)", s)]
    assert predictions and predictions[0] <= interactive
    if predictions[0] == interactive:
        text = sources[interactive]
        assert text.index("predict(") < runs.search(text).start()
    for i in predictions:
        assert re.search(r"predict\('([^']+)'\)", sources[i]).group(1) in PREDICTIONS


@pytest.mark.parametrize("path", LESSONS, ids=lambda p: p.name)
def test_no_link_leads_to_a_missing_file(path):
    for link in re.findall(r"\]\(([^)#]+\.ipynb)\)", _text(path, "markdown")):
        assert (path.parent / link).exists(), link


def test_index_links_every_lesson_in_order():
    links = re.findall(r"\]\(([^)]+\.ipynb)\)", _text(ROOT / "lessons" / "00_index.ipynb", "markdown"))
    assert links == [p.name for p in LESSONS if p.name != "00_index.ipynb"]


def _contact_ratio(teeth, module, alpha, tip_radius):
    """ε of an equal pair from its geometry alone (no gearlab)."""
    r = teeth * module / 2
    rb = r * math.cos(alpha)
    return (2 * math.sqrt(tip_radius**2 - rb**2) - 2 * r * math.sin(alpha)) / (math.pi * module * math.cos(alpha))


#: worked answers computed here by hand or taken from the seeds, not by the library
INDEPENDENT = {
    "contact-ratio-unity": _contact_ratio(28, 0.0254 / 8, math.radians(20), 0.09495 / 2),
    "mesh-frequency-3000": 33 * 3000 / 60,
    "rk4-limit": 2 * math.sqrt(2) / (2 * math.pi * 4294),
    "ci-half-width": 2.0639 * 10 / 5,                              # t(0.975, 24) = 2.0639
    "mu-clipped-fraction": 0.5 * math.erfc(0.109 / 0.05 / math.sqrt(2)),
    "pitch-point-arm": 33 * 0.007 / 2 * math.sin(math.radians(20)),  # r_p sin α = r_bp tan α
    "lower-gear-sideband": 1100 - 2000 / 60 * 33 / 26,
    "sideband-spacing": "pinion",
    "step-dependent-model": "step",
    "waves-per-pitch": round(857 * math.pi * 0.0254 / 8 * math.cos(math.radians(20))),
}


@pytest.mark.parametrize("name", sorted(INDEPENDENT))
def test_worked_solutions_agree_with_independent_values(name):
    right, expected = solution(name), INDEPENDENT[name]
    if isinstance(expected, str):
        assert right == expected
    else:
        assert right == pytest.approx(expected, rel=2e-3)
    assert check(name, expected).ok


@pytest.mark.parametrize("name", sorted(EXERCISES))
def test_check_rejects_a_typical_wrong_answer(name):
    right = solution(name)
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
