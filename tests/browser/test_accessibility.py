"""WCAG 2.1 AA in a real browser: axe-core (axe-playwright-python, tags wcag2a, wcag2aa, wcag21a,
wcag21aa) finds no violation on the explorer, the noise dashboard, the class view and every lesson
(lessons 00 and 03-99 with the slow tests), served as `make app`, `make noise`, `make class` and
`make lessons` serve them, each once drawn and again after the interactions a student makes; and
the explorer works from the keyboard alone."""

import time

import pytest

from helpers import OUTPUT
from serving import as_a_student, axe_violations, start_voila, stop

OUT = OUTPUT / "browser"
ROOT = OUTPUT.parent
OPEN = dict(wait_until="commit", timeout=180_000)


def clean(page, when: str) -> None:
    found = axe_violations(page)
    assert not found, f"{when}: {found}"


@pytest.fixture(scope="module")
def noise_server():
    OUT.mkdir(parents=True, exist_ok=True)
    proc, url = start_voila(ROOT / "apps" / "noise.ipynb", OUT / "voila-noise-a11y.log")
    yield url
    stop(proc)


@pytest.fixture(scope="module")
def class_server(tmp_path_factory):
    OUT.mkdir(parents=True, exist_ok=True)
    env = {"GEARLAB_CLASS_LOG": str(tmp_path_factory.mktemp("a11y") / "class.sqlite")}
    proc, url = start_voila(ROOT / "apps" / "class.ipynb", OUT / "voila-class-a11y.log", env=env)
    yield url
    stop(proc)


def _drawn(page, text: str) -> None:
    page.wait_for_selector(f"text={text}", timeout=180_000)
    page.wait_for_function("() => document.querySelectorAll('.bqplot.figure[role=img]').length >= 2", timeout=60_000)


def test_the_explorer_has_no_violations_drawn_with_the_mesh_open_and_a_baseline(voila, browser):
    url, _ = voila
    page = browser.new_page(viewport={"width": 1280, "height": 1000})
    page.goto(url, **OPEN)
    _drawn(page, "f_m = 1100 Hz")
    clean(page, "explorer drawn")
    page.get_by_role("button", name="the gears in mesh (animated)").click()
    page.wait_for_selector(".gearlab-mesh", timeout=60_000)
    page.get_by_role("button", name="keep as baseline").click()
    page.get_by_role("checkbox", name="random transmission error").click()
    page.wait_for_selector("text=(grey: the baseline run)", timeout=60_000)
    clean(page, "explorer with the mesh panel open and a baseline kept")
    page.close()


def test_the_noise_dashboard_has_no_violations(noise_server, browser):
    page = browser.new_page(viewport={"width": 1280, "height": 1000})
    page.goto(noise_server, **OPEN)
    _drawn(page, "f_m = 1867 Hz")
    clean(page, "noise dashboard drawn")
    page.get_by_role("button", name="keep as baseline").click()
    page.wait_for_selector("text=(grey: change against the baseline)", timeout=60_000)
    clean(page, "noise dashboard with a baseline")
    page.close()


def test_the_class_view_has_no_violations(class_server, browser):
    page = browser.new_page(viewport={"width": 1280, "height": 1000})
    page.goto(class_server, **OPEN)
    page.wait_for_selector("text=No answers yet", timeout=180_000)
    clean(page, "class view")
    page.close()


#: every lesson page; lessons 01 and 02 in the default suite, the others with the slow tests (CI)
LESSONS = [name if name[:2] in ("01", "02") else pytest.param(name, marks=pytest.mark.slow)
           for name in sorted(p.stem for p in (ROOT / "lessons").glob("*.ipynb"))]


@pytest.mark.parametrize("lesson", LESSONS)
def test_lessons_have_no_violations(lessons_server, browser, lesson):
    """Every lesson page, one at a time, scanned drawn and after each step of
    ``serving.as_a_student`` (a prediction committed, an answer checked, a worked solution
    revealed). Lesson 01's mesh picture, which shows how many pairs carry the load, appears only
    once its prediction is committed (kept as screenshots to look at)."""
    page = browser.new_page(viewport={"width": 1280, "height": 1000})
    # (Voila streams the cells: the document is complete once the last has run)
    page.goto(lessons_server + f"voila/render/{lesson}.ipynb", wait_until="domcontentloaded", timeout=300_000)
    mesh = page.locator(".gearlab-mesh").first
    for step in as_a_student(page, ROOT / "lessons" / f"{lesson}.ipynb", timeout=300_000):
        if lesson.startswith("01") and step == "drawn":
            mesh.wait_for(state="attached", timeout=60_000)
            assert not mesh.is_visible(), "the mesh picture gives the prediction's answer away"
        elif lesson[:2] in ("01", "02"):
            mesh.locator("svg text", has_text="pinion").first.wait_for(timeout=60_000)
        if lesson.startswith("01") and step in ("drawn", "prediction committed"):
            page.screenshot(path=str(OUT / f"{lesson}_{step.replace(' ', '_')}.png"), full_page=True)
        clean(page, f"lesson {lesson}, {step}")
    page.close()


def _tab_to(page, predicate: str, most: int = 80) -> None:
    """Press Tab until the focused element satisfies the JavaScript ``predicate(el)``."""
    for _ in range(most):
        page.keyboard.press("Tab")
        if page.evaluate(f"() => ({predicate})(document.activeElement)"):
            return
    raise AssertionError(f"no element with {predicate} reached by Tab")


def test_the_explorer_from_the_keyboard_alone(voila, browser):
    """Tab to the speed slider and move it with the arrows; Tab to the mesh panel's button, open it
    with Enter, Tab to its pause button and pause it with Space; each focused control shows a
    focus ring (kept as screenshots to look at)."""
    url, _ = voila
    page = browser.new_page(viewport={"width": 1280, "height": 1000})
    page.goto(url, **OPEN)
    _drawn(page, "f_m = 1100 Hz")
    _tab_to(page, "el => el.getAttribute('aria-label') === 'speed (rpm)'")
    page.keyboard.press("ArrowRight")
    page.keyboard.press("ArrowRight")
    page.wait_for_selector("text=2100 rpm", timeout=60_000)        # 2 steps of 50 rpm, and a run
    page.screenshot(path=str(OUT / "keyboard_speed.png"))
    _tab_to(page, "el => el.textContent.includes('the gears in mesh')")
    ring = page.evaluate("() => getComputedStyle(document.activeElement).outlineWidth")
    assert ring == "3px", ring
    page.screenshot(path=str(OUT / "keyboard_mesh_button.png"))
    page.keyboard.press("Enter")
    view = page.locator(".gearlab-mesh")
    view.wait_for(timeout=60_000)
    assert page.evaluate("() => document.activeElement.getAttribute('aria-expanded')") == "true"
    _tab_to(page, "el => el.classList.contains('gearlab-mesh-play')", most=10)
    page.keyboard.press(" ")
    assert page.locator(".gearlab-mesh-play").inner_text() == "play"
    phase = view.get_attribute("data-phase")
    time.sleep(0.5)
    assert view.get_attribute("data-phase") == phase                # paused
    page.screenshot(path=str(OUT / "keyboard_mesh_paused.png"))
    page.close()


def test_lesson_01_from_the_keyboard_alone(lessons_server, browser):
    """From the top of lesson 01, Tab, arrows, Space and Enter alone commit the prediction (the mesh
    picture then appears) and answer Exercise 1.2 right; each focused control shows a focus ring
    (kept as screenshots to look at)."""
    page = browser.new_page(viewport={"width": 1280, "height": 1000})
    page.goto(lessons_server + "voila/render/01_spur_pair.ipynb", **OPEN)
    prediction = page.locator(".gearlab-question", has_text="Predict first.").first
    prediction.wait_for(timeout=180_000)
    page.wait_for_function("() => document.querySelectorAll('.gearlab-question').length >= 3", timeout=120_000)
    assert not page.locator(".gearlab-mesh").first.is_visible()        # hidden until the commit
    _tab_to(page, "el => el.type === 'radio'")
    page.keyboard.press("ArrowDown")                                    # the second choice
    assert page.evaluate("() => document.activeElement.checked")
    _tab_to(page, "el => el.textContent.trim() === 'Commit my prediction'", most=10)
    assert page.evaluate("() => getComputedStyle(document.activeElement).outlineWidth") == "3px"
    page.screenshot(path=str(OUT / "keyboard_lesson01_commit.png"))
    page.keyboard.press("Enter")
    page.wait_for_function("q => q.dataset.state === 'committed'", arg=prediction.element_handle(), timeout=60_000)
    page.locator(".gearlab-mesh svg text", has_text="pinion").first.wait_for(timeout=60_000)
    in_exercise = "el.closest('.gearlab-question')?.textContent.includes('Exercise 1.2.')"
    _tab_to(page, f"el => el.type === 'text' && {in_exercise}")
    assert page.evaluate("() => getComputedStyle(document.activeElement).outlineWidth") == "3px"
    page.keyboard.type("1.65 kHz")
    _tab_to(page, f"el => el.tagName === 'BUTTON' && el.textContent.trim() === 'Check' && {in_exercise}", most=5)
    assert page.evaluate("() => getComputedStyle(document.activeElement).outlineWidth") == "3px"
    page.keyboard.press("Enter")
    exercise = page.locator(".gearlab-question", has_text="Exercise 1.2.")
    page.wait_for_function("q => q.dataset.state === 'right'", arg=exercise.element_handle(), timeout=60_000)
    assert "is right" in exercise.get_by_role("status").inner_text()
    page.screenshot(path=str(OUT / "keyboard_lesson01_answered.png"))
    page.close()


def test_reduced_motion_starts_the_mesh_animation_paused(lessons_server, browser):
    context = browser.new_context(viewport={"width": 1200, "height": 1000}, reduced_motion="reduce")
    page = context.new_page()
    page.goto(lessons_server + "voila/render/02_mesh_stiffness.ipynb", **OPEN)
    view = page.locator(".gearlab-mesh").first
    view.wait_for(timeout=180_000)
    phase = view.get_attribute("data-phase")
    time.sleep(0.5)
    assert view.get_attribute("data-phase") == phase and view.locator(".gearlab-mesh-play").inner_text() == "play"
    context.close()


@pytest.mark.parametrize("app", ["explorer", "noise"])
def test_the_dashboards_reflow_to_one_column_at_320_css_px(voila, noise_server, browser, app):
    """400 % zoom of a 1280 px window: one column, no horizontal scrolling (kept as screenshots)."""
    url = voila[0] if app == "explorer" else noise_server
    page = browser.new_page(viewport={"width": 320, "height": 900})
    page.goto(url, **OPEN)
    _drawn(page, "f_m = ")
    assert page.evaluate("() => document.documentElement.scrollWidth") <= 320
    panels = page.evaluate("() => Array.from(document.querySelectorAll('.gearlab-panel'))"
                           ".map(p => Math.round(p.getBoundingClientRect().left))")
    assert len(panels) >= 2 and len(set(panels)) == 1, panels                 # stacked, one column
    page.screenshot(path=str(OUT / f"reflow_320_{app}.png"))
    page.close()
