"""Peer instruction for real: students answer in lesson pages served with a class log, the
instructor's page (``make class``) shows the class's answers as they come, a second vote
starts from nothing, and no student's page can see another's answer or fetch the log."""

import json
import shutil
import time
import urllib.error
import urllib.request

import pytest

from helpers import OUTPUT
from serving import OPEN, start_voila, stop

OUT = OUTPUT / "browser"
ROOT = OUTPUT.parent


@pytest.fixture(scope="module")
def class_servers(tmp_path_factory):
    """(lessons URL, class view URL, lessons folder): the lessons copied to a folder that also
    holds the class log (the worst place for it), served as `make lessons CLASS_LOG=…` and
    `make class CLASS_LOG=…` do."""
    folder = tmp_path_factory.mktemp("class") / "lessons"
    shutil.copytree(ROOT / "lessons", folder)
    env = {"GEARLAB_CLASS_LOG": str(folder / "class.sqlite"), "GEARLAB_CLASS_SECRET": "browser-test",
           "GEARLAB_CLASS_SPOOL": str(folder.parent / "spool")}
    OUT.mkdir(parents=True, exist_ok=True)
    lessons, lessons_url = start_voila(folder, OUT / "voila-class-lessons.log", env=env)
    view, view_url = start_voila(ROOT / "apps" / "class.ipynb", OUT / "voila-classview.log", env=env)
    yield lessons_url, view_url, folder
    stop(lessons)
    stop(view)


def _answer(browser, url, text):
    """A student (a browser of their own) answers exercise 1.1; returns the page and when."""
    page = browser.new_page(viewport={"width": 1200, "height": 900})
    page.goto(url + "voila/render/01_spur_pair.ipynb", **OPEN)
    q = page.locator(".gearlab-question", has_text="Exercise 1.1.")
    q.wait_for(timeout=90_000)
    q.get_by_label("Your answer").fill(text)              # the field has a label of its own
    sent = time.perf_counter()
    q.locator("button.gearlab-check").click()
    page.wait_for_function("q => q.dataset.attempts === '1'", arg=q.element_handle(), timeout=30_000)
    verdict = q.get_by_role("status")                      # announced: a live region
    assert "✔" in verdict.inner_text() or "✘" in verdict.inner_text()
    token = page.evaluate("localStorage.getItem('gearlab:v1:student')")
    assert token and token.count(".") == 1                 # the server's signed pseudonym, kept by the page
    return page, sent


def test_the_instructor_sees_the_class_answer_and_can_start_a_second_vote(class_servers, browser):
    lessons_url, view_url, folder = class_servers
    teacher = browser.new_page(viewport={"width": 1200, "height": 900})
    teacher.goto(view_url, **OPEN)
    teacher.wait_for_selector("text=No answers yet", timeout=90_000)

    ana, sent = _answer(browser, lessons_url, "1.57103")
    teacher.wait_for_selector("text=1 student answered", timeout=30_000)
    latency = time.perf_counter() - sent
    ben, _ = _answer(browser, lessons_url, "2.46813")
    teacher.wait_for_selector("text=2 students answered", timeout=30_000)
    body = teacher.inner_text("body")
    assert "exercise contact-ratio-unity" in body and "50 % right" in body
    assert "1.57103" in body and "2.46813" in body
    teacher.screenshot(path=str(OUT / "classview.png"), full_page=True)

    # no student sees the other's answer, nor can fetch the log from the server
    assert "1.57103" not in ben.inner_text("body") and "2.46813" not in ana.inner_text("body")
    for path in ("voila/files/class.sqlite", "voila/files/./class.sqlite", "files/class.sqlite",
                 "voila/static/../files/class.sqlite"):
        try:
            status = urllib.request.urlopen(lessons_url + path, timeout=10).status
        except urllib.error.HTTPError as exc:
            status = exc.code
        assert status >= 400, path
    assert (folder / "class.sqlite").stat().st_size > 0

    teacher.get_by_role("button", name="Start a second vote").click()
    teacher.wait_for_selector("text=No answers yet in this round", timeout=30_000)
    teacher.get_by_role("button", name="Export CSV").click()
    link = teacher.wait_for_selector("a[download='class_log.csv']", timeout=30_000)
    assert "(2 attempts)" in teacher.inner_text("body") and link.get_attribute("href").startswith("data:text/csv")
    (OUT / "classview_latency.json").write_text(json.dumps({"answer_to_instructor_s": round(latency, 2)}))
    for page in (teacher, ana, ben):
        page.close()
