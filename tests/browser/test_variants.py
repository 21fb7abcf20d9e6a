"""Each student's own variant, in the browser (issue 31): two students (two browser contexts,
each its own storage) served by Voila with variants on get different numbers, each one's own
right answer is right, and a reload shows the same numbers again."""

import json
import re

from serving import start_voila, stop
from helpers import OUTPUT as _OUT

OUTPUT = _OUT / "browser"
NOTEBOOK = {"cells": [{"cell_type": "code", "execution_count": None, "metadata": {}, "outputs": [],
                       "source": "from gearlab.ui import exercise\nexercise('mesh-frequency-3000', 'Exercise 1.')"}],
            "metadata": {"kernelspec": {"display_name": "Python 3", "language": "python", "name": "python3"}},
            "nbformat": 4, "nbformat_minor": 5}


def _question(page):
    q = page.locator(".gearlab-question", has_text="Exercise 1.")
    q.wait_for(timeout=90_000)
    page.wait_for_function("q => /rpm\\?/.test(q.innerText)", arg=q.element_handle(), timeout=60_000)
    return q


def _mesh_frequency(text: str) -> float:
    """The answer a student computes from the question: z n / 60."""
    teeth = re.search(r"(\d+)(?:-tooth pinion| teeth,)", text).group(1)
    speed = re.search(r"pinion at (\d+(?:\.\d+)?) rpm", text).group(1)
    return int(teeth) * float(speed) / 60


def test_two_students_get_their_own_numbers_and_keep_them_after_a_reload(browser, tmp_path):
    OUTPUT.mkdir(parents=True, exist_ok=True)
    (tmp_path / "ex.ipynb").write_text(json.dumps(NOTEBOOK))
    env = {"GEARLAB_VARIANTS": "on", "GEARLAB_VARIANT_SALT": "browser-test",
           "GEARLAB_CLASS_SECRET": "browser-test-secret", "GEARLAB_CLASS_LOG": str(tmp_path / "class.sqlite"),
           "GEARLAB_CLASS_SPOOL": str(tmp_path / "spool")}
    proc, url = start_voila(tmp_path / "ex.ipynb", OUTPUT / "voila-variants.log", env=env)
    try:
        texts = []
        for student in ("first", "second"):
            context = browser.new_context(viewport={"width": 1200, "height": 900})
            page = context.new_page()
            page.goto(url, timeout=90_000)
            q = _question(page)
            text = q.inner_text()
            q.locator("input.gearlab-answer").fill(f"{_mesh_frequency(text):.6g} Hz")
            q.locator("button.gearlab-check").click()
            page.wait_for_function("q => q.dataset.state === 'right'", arg=q.element_handle(), timeout=30_000)
            page.reload()
            again = _question(page)
            assert again.inner_text().split("Your answer")[0] == text.split("Your answer")[0], student
            page.wait_for_function("q => q.dataset.state === 'right'", arg=again.element_handle(), timeout=60_000)
            texts.append(text.split("Your answer")[0])
            context.close()
        assert texts[0] != texts[1], texts
    finally:
        stop(proc)
    from gearlab import gradebook
    rows = gradebook.read_log(tmp_path / "class.sqlite")
    assert len({r.student for r in rows}) == 2 and all(r.correct and r.variant for r in rows)
