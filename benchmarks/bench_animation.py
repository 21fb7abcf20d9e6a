"""The mesh animation's frame rate in a real browser, against the browser's own.

Run: ``.venv/bin/python benchmarks/bench_animation.py``. Serves ``lessons/02_mesh_stiffness.ipynb``
with Voila on loopback and drives Debian's Chromium with Playwright. Prints the frames per second
the animation reports (``data-fps``, counted in the page) beside the frames per second of a blank
page counting ``requestAnimationFrame`` in the same browser (the most any animation gets there),
and their ratio (target: the animation above 10 fps, near 1.0x of the blank page).
"""

from __future__ import annotations

import pathlib
import sys
import time

from playwright.sync_api import sync_playwright

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "tests"))  # the serving helpers
from serving import CHROMIUM, CHROMIUM_FLAGS, OPEN, start_voila, stop

ROOT = pathlib.Path(__file__).resolve().parents[1]
BLANK_FPS = """() => new Promise(done => { let n = 0; const t0 = performance.now();
  const tick = now => (now - t0 < 3000) ? (n++, requestAnimationFrame(tick)) : done(n * 1000 / (now - t0));
  requestAnimationFrame(tick); })"""


def main(samples: int = 5) -> None:
    out = ROOT / "test-output" / "bench"
    out.mkdir(parents=True, exist_ok=True)
    proc, url = start_voila(ROOT / "lessons", out / "voila-lessons.log")
    try:
        with sync_playwright() as p:
            browser = p.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_FLAGS)
            blank = browser.new_page().evaluate(BLANK_FPS)
            page = browser.new_page(viewport={"width": 1200, "height": 1000})
            page.goto(url + "voila/render/02_mesh_stiffness.ipynb", **OPEN)
            view = page.locator(".gearlab-mesh").first
            view.wait_for(timeout=120_000)
            page.wait_for_function("el => el.dataset.fps", arg=view.element_handle(), timeout=30_000)
            fps = []
            for _ in range(samples):                        # the page updates data-fps every second
                time.sleep(1.1)
                fps.append(float(view.get_attribute("data-fps")))
            browser.close()
    finally:
        stop(proc)
    median = sorted(fps)[len(fps) // 2]
    print(f"mesh animation: median {median:.0f} fps over {samples} s; a blank page's frames: {blank:.0f} fps; "
          f"ratio {median / blank:.2f}x (target: above 10 fps)")


if __name__ == "__main__":
    main()
