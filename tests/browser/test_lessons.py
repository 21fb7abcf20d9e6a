"""The course in Voila as a student with only a browser meets it (sources stripped, as
`make lessons` serves): navigation, answering exercises, predictions, the mesh animation."""

import json
import re
import time

import pytest

from helpers import OUTPUT
from serving import OPEN

OUT = OUTPUT / "browser"


def _question(page, label):
    return page.locator(".gearlab-question", has_text=label)


def test_lesson_links_work_in_voila_and_time_to_the_first_interactive(lessons_server, browser):
    page = browser.new_page(viewport={"width": 1200, "height": 900})
    t0 = time.perf_counter()
    page.goto(lessons_server + "voila/render/00_index.ipynb", **OPEN)
    page.get_by_role("link", name="The spur pair: geometry, contact ratio, frequencies").click(no_wait_after=True)
    page.wait_for_selector("text=Learning objectives", timeout=90_000)
    page.wait_for_selector(".widget-slider", timeout=90_000)            # the interactive is up
    first_interactive = time.perf_counter() - t0
    assert "contact ratio 1.648" in page.inner_text("body")
    OUT.mkdir(parents=True, exist_ok=True)
    with open(OUT / "lesson_times.txt", "a") as fh:
        fh.write(f"index -> lesson 1 first interactive: {first_interactive:.1f} s\n")
    page.get_by_role("link", name="02 Mesh stiffness by the potential-energy method →").first.click(no_wait_after=True)
    page.wait_for_selector("text=One tooth as a cantilever", timeout=90_000)
    assert "Traceback" not in page.inner_text("body")
    page.get_by_role("link", name="Index").first.click(no_wait_after=True)
    page.wait_for_selector("text=a self-paced course", timeout=60_000)
    page.close()


def test_an_exercise_is_answered_in_the_page_and_survives_a_reload(lessons_server, browser):
    context = browser.new_context(viewport={"width": 1200, "height": 1000})
    page = context.new_page()
    t0 = time.perf_counter()
    page.goto(lessons_server + "voila/render/01_spur_pair.ipynb", **OPEN)
    q = _question(page, "Exercise 1.2.")
    q.wait_for(timeout=90_000)
    feedback = q.locator(".gearlab-feedback")
    assert feedback.inner_text() == "" and q.get_attribute("data-state") == "unanswered"   # no verdict yet
    answer, check = q.locator("input.gearlab-answer"), q.locator("button.gearlab-check")
    answer.fill("99 kHz")                                  # rpm read as Hz: f_m × 60
    check.click()
    page.wait_for_function("q => q.dataset.attempts === '1'", arg=q.element_handle(), timeout=30_000)
    assert "rpm where Hz is asked" in feedback.inner_text()
    answer.fill("1.65 kHz")
    check.click()
    page.wait_for_function("q => q.dataset.state === 'right'", arg=q.element_handle(), timeout=30_000)
    answered = time.perf_counter() - t0
    text = feedback.inner_text()
    assert "is right" in text and "z_p n_p / 60" in text
    page.screenshot(path=str(OUT / "lesson01_answered.png"), full_page=True)
    with open(OUT / "lesson_times.txt", "a") as fh:
        fh.write(f"lesson 1 opened -> exercise 1.2 answered right: {answered:.1f} s\n")

    # three wrong attempts open the worked solution
    q1 = _question(page, "Exercise 1.1.")
    for wrong in ("2", "1.9", "3"):
        q1.locator("input.gearlab-answer").fill(wrong)
        q1.locator("button.gearlab-check").click()
        page.wait_for_function(f"q => q.dataset.attempts === '{['2', '1.9', '3'].index(wrong) + 1}'",
                               arg=q1.element_handle(), timeout=30_000)
    reveal = q1.locator("button.gearlab-reveal")
    assert reveal.is_visible()
    reveal.click()
    q1.locator(".gearlab-solution", has_text="Answer: 1.571").wait_for(timeout=30_000)

    # a reload (a new kernel) replays the answers from the browser's storage
    page.reload(**OPEN)
    q = _question(page, "Exercise 1.2.")
    q.wait_for(timeout=90_000)
    page.wait_for_function("q => q.dataset.state === 'right'", arg=q.element_handle(), timeout=60_000)
    assert q.locator("input.gearlab-answer").input_value() == "1.65 kHz"
    q1 = _question(page, "Exercise 1.1.")
    q1.locator(".gearlab-solution", has_text="Answer: 1.571").wait_for(timeout=30_000)
    context.close()


def test_a_prediction_hides_its_explanation_until_committed(lessons_server, browser):
    page = browser.new_page(viewport={"width": 1200, "height": 1000})
    page.goto(lessons_server + "voila/render/05_random_friction.ipynb", **OPEN)
    q = _question(page, "Predict first.")
    q.wait_for(timeout=90_000)
    explanation = q.locator(".gearlab-explanation")
    assert not explanation.is_visible()
    assert not page.get_by_text("constant friction parameters").first.is_visible()     # the measurement waits too
    q.get_by_label("y (along the line of action)").check()
    q.locator("button.gearlab-check").click()
    explanation.wait_for(state="visible", timeout=30_000)
    page.get_by_text("constant friction parameters").first.wait_for(state="visible", timeout=30_000)
    assert "friction acts along the flank" in explanation.inner_text()
    assert "The model says: x (off the line of action)" in q.locator(".gearlab-feedback").inner_text()
    page.close()


def test_the_mesh_animation_moves_in_step_with_its_stiffness(lessons_server, browser):
    from gearlab import mesh_stiffness, presets
    k = mesh_stiffness(presets.study_pair(), n=360)
    page = browser.new_page(viewport={"width": 1200, "height": 1000})
    page.goto(lessons_server + "voila/render/02_mesh_stiffness.ipynb", **OPEN)
    view = page.locator(".gearlab-mesh").first
    view.wait_for(timeout=90_000)
    state_js = """el => ({phase: Number(el.dataset.phase), pairs: Number(el.dataset.pairs),
        cursor: Number(el.dataset.cursor), dots: Array.from(el.querySelectorAll('circle'))
        .filter(c => Number(c.getAttribute('r')) > 0 && c.getAttribute('fill') === '#d62728')
        .map(c => c.getAttribute('cx'))})"""
    seen = []
    # sampled until it has shown one pair and two in contact at seven phases, however fast the
    # machine draws (its frame rate is a benchmark: benchmarks/bench_dashboard.py)
    while not ({1, 2} <= {s["pairs"] for s in seen} and len({s["phase"] for s in seen}) > 6):
        assert len(seen) < 400, f"the animation showed only {seen[-3:]}"
        seen.append(page.evaluate(state_js, view.element_handle()))
        time.sleep(0.1)
    for s in seen:
        i = min(359, int(s["phase"] * 360))
        assert s["pairs"] == int((k.pairs[:, i] > 0).sum())         # the pairs shown follow k(t)
        assert abs(s["cursor"] - (40 + s["phase"] * 390)) < 0.05    # the cursor is at the same phase
        assert len(s["dots"]) == 2 * s["pairs"]                     # two views, one dot per pair in contact
    assert len({tuple(s["dots"]) for s in seen}) > 6                # the contact points travel
    page.screenshot(path=str(OUT / "lesson02_mesh.png"), full_page=True)
    page.close()


@pytest.mark.slow  # ~220 s: every lesson in Chromium; CI runs it
def test_every_lesson_renders_without_an_error(lessons_server, browser):
    """Each page as a student opens it, kept as a screenshot to look at. Two pages load at once
    (a kernel each, one per core): the times kept are each page's with one other loading."""
    import collections
    import pathlib
    # the last cell is on the page once every cell before it has run
    last = {"00_index.ipynb": "text=Show the worked solution", "99_wrap_up.ipynb": "text=Where to go next"}
    explorers = {p.name for p in pathlib.Path(__file__).resolve().parents[2].joinpath("lessons").glob("*.ipynb")
                 if re.search(r"\bDashboard\(", p.read_text())}
    times, loading = {}, collections.deque()

    def check(name, page, t0):
        from playwright.sync_api import TimeoutError as Timeout
        try:                                           # (a hang's bound: two pages load at once, on a busy machine)
            page.wait_for_selector(last.get(name, "hr"), timeout=300_000)
            if name not in last:
                page.wait_for_function("() => document.querySelectorAll('a[href=\"00_index.ipynb\"]').length >= 2",
                                       timeout=300_000)
        except Timeout:
            page.screenshot(path=str(OUT / f"lesson_{pathlib.Path(name).stem}.png"), full_page=True)
            raise AssertionError(f"{name} was not drawn to its end in 300 s") from None
        times[name] = round(time.perf_counter() - t0, 1)
        if name[:2] in ("01", "02"):                   # a prediction first
            page.locator(".gearlab-question", has_text="Predict first.").first.wait_for(timeout=60_000)
        if name[:2] == "02":                           # the mesh picture names the pair
            page.locator(".gearlab-mesh svg text", has_text="pinion").first.wait_for(timeout=60_000)
        if name[:2] == "01":                           # and waits for lesson 01's prediction, whose answer it shows
            page.locator(".gearlab-mesh").first.wait_for(state="attached", timeout=60_000)
            assert not page.locator(".gearlab-mesh").first.is_visible(), "the mesh picture gives the answer away"
        if name in explorers:                          # the run's summary, which says how it started
            page.wait_for_selector("text=teeth out of contact", timeout=120_000)
        body = page.inner_text("body")
        assert "Traceback" not in body and "There was an error" not in body, name
        assert not re.search(r"Newton|Floquet|shooting|period map", body), name      # no solver internals
        page.screenshot(path=str(OUT / f"lesson_{pathlib.Path(name).stem}.png"), full_page=True)
        page.close()

    for path in sorted(pathlib.Path(__file__).resolve().parents[2].joinpath("lessons").glob("*.ipynb")):
        if len(loading) == 2:
            check(*loading.popleft())
        page = browser.new_page(viewport={"width": 1280, "height": 1000})
        t0 = time.perf_counter()
        page.goto(lessons_server + f"voila/render/{path.name}", wait_until="commit", timeout=180_000)
        loading.append((path.name, page, t0))
    while loading:
        check(*loading.popleft())
    (OUT / "lesson_page_times.json").write_text(json.dumps(times, indent=1))
