"""Lesson 09's "listen and compare" step in Voila (issue 27, item 6): two players labelled Run A
and Run B, each holding a WAV, neither playing until the student starts it (WCAG 1.4.2), and the
choice of which has the random waviness judged in the page."""

from serving import axe_violations


def test_lesson_09_plays_two_runs_only_when_asked_and_judges_the_choice(lessons_server, browser):
    page = browser.new_page(viewport={"width": 1280, "height": 1000})
    page.goto(lessons_server + "voila/render/09_waviness_sound.ipynb", wait_until="commit", timeout=180_000)
    question = page.locator(".gearlab-question", has_text="Exercise 9.3.")
    question.wait_for(timeout=180_000)
    players = page.locator(".gearlab-listen audio")
    players.nth(1).wait_for(state="attached", timeout=60_000)
    assert players.count() == 2
    for i, name in enumerate(("Run A", "Run B")):
        state = players.nth(i).evaluate("a => ({paused: a.paused, autoplay: a.autoplay, controls: a.controls,"
                                        " src: a.src.slice(0, 5)})")
        assert state == {"paused": True, "autoplay": False, "controls": True, "src": "blob:"}, (name, state)
        assert page.locator(".gearlab-listen").get_by_text(name, exact=True).count() == 1
    assert not axe_violations(page), axe_violations(page)
    question.locator("input[type=radio]").nth(1).check()                       # Run B: the smooth flanks
    question.locator("button.gearlab-check").click()
    question.get_by_text("is not it").wait_for(timeout=30_000)
    question.locator("input[type=radio]").nth(0).check()
    question.locator("button.gearlab-check").click()
    question.get_by_text("shaft order").wait_for(timeout=30_000)
    assert not axe_violations(page), ("answered", axe_violations(page))
    page.close()
