"""The explorer in a real browser: time to the first complete dashboard, and update latency.

Run: ``.venv/bin/python benchmarks/bench_dashboard.py``. Serves ``apps/explorer.ipynb``
with Voila on loopback and drives Debian's Chromium with Playwright. Prints

* the time from opening the URL to the first complete dashboard (all three plots drawn),
  with a cold numba cache (a fresh, empty cache directory) and then warm;
* the latency from a control change (a click on a checkbox, alternating random error and
  random friction) to the last of the three plots redrawn, measured inside the page with
  ``performance.now()``, over 24 changes: median and 95th percentile (target p95 ≤ 150 ms).
"""

from __future__ import annotations

import pathlib
import statistics
import sys
import tempfile
import time

from playwright.sync_api import sync_playwright

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "tests"))  # the serving helpers
from serving import CHROMIUM, CHROMIUM_FLAGS, DRAWN_JS, start_voila, stop

ROOT = pathlib.Path(__file__).resolve().parents[1]
CHANGE = """async (label) => {
  const longest = %s;
  const before = [0, 1, 2].map(longest);
  const box = Array.from(document.querySelectorAll('.widget-checkbox'))
                   .find(e => e.textContent.includes(label)).querySelector('input');
  const t0 = performance.now();
  box.click();
  return await new Promise(done => {
    const check = () => [0, 1, 2].every(i => longest(i) !== before[i])
        ? done(performance.now() - t0) : requestAnimationFrame(check);
    check();
  });
}""" % DRAWN_JS


def open_dashboard(browser, url):
    page = browser.new_page(viewport={"width": 1400, "height": 1100})
    t0 = time.perf_counter()
    page.goto(url)
    page.wait_for_selector("text=f_m = 1100 Hz", timeout=180_000)
    page.wait_for_function(f"[0, 1, 2].every(i => ({DRAWN_JS})(i).length > 1000)", timeout=60_000)
    return page, time.perf_counter() - t0


def main(changes: int = 24):
    out = ROOT / "test-output" / "bench"
    out.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory() as cache, sync_playwright() as p:
        proc, url = start_voila(ROOT / "apps" / "explorer.ipynb", out / "voila.log",
                                env={"NUMBA_CACHE_DIR": cache})
        try:
            browser = p.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_FLAGS)
            page, cold = open_dashboard(browser, url)
            page.close()
            page, warm = open_dashboard(browser, url)
            print(f"first complete dashboard: cold numba cache {cold:.2f} s, warm cache {warm:.2f} s")
            latencies = [page.evaluate(CHANGE, ("random transmission error", "random friction parameters")[i % 2])
                         for i in range(changes)]
            page.screenshot(path=str(out / "explorer.png"), full_page=True)
            browser.close()
        finally:
            stop(proc)
    latencies.sort()
    p95 = latencies[min(len(latencies) - 1, round(0.95 * (len(latencies) - 1)))]
    print(f"control change → last panel redrawn, {changes} changes: median {statistics.median(latencies):.0f} ms, "
          f"p95 {p95:.0f} ms, max {latencies[-1]:.0f} ms (target p95 ≤ 150 ms)")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 24)   # optional: number of changes
