"""The lessons in Voila: the navigation links work, and lesson 1's interactive appears."""

import time

from helpers import OUTPUT


def test_lesson_links_work_in_voila_and_time_to_the_first_interactive(lessons_server, browser):
    page = browser.new_page(viewport={"width": 1200, "height": 900})
    t0 = time.perf_counter()
    page.goto(lessons_server + "voila/render/00_index.ipynb")
    page.get_by_role("link", name="The spur pair: geometry, contact ratio, frequencies").click()
    page.wait_for_selector("text=Learning objectives", timeout=90_000)
    page.wait_for_selector(".widget-slider", timeout=90_000)            # the interactive is up
    first_interactive = time.perf_counter() - t0
    assert "contact ratio 1.648" in page.inner_text("body")
    (OUTPUT / "browser").mkdir(parents=True, exist_ok=True)
    with open(OUTPUT / "browser" / "lesson_times.txt", "w") as fh:
        fh.write(f"index -> lesson 1 first interactive: {first_interactive:.1f} s\n")
    page.screenshot(path=str(OUTPUT / "browser" / "lesson01.png"), full_page=True)
    page.get_by_role("link", name="02 Mesh stiffness by the potential-energy method →").first.click()
    page.wait_for_selector("text=One tooth as a cantilever", timeout=90_000)
    assert "Traceback" not in page.inner_text("body")
    page.get_by_role("link", name="Index").first.click()
    page.wait_for_selector("text=a self-paced course", timeout=60_000)
    page.close()
