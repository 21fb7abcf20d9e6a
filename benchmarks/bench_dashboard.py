"""The explorer in a real browser: time to the first complete dashboard, and its redraw against
a trivial app's.

Run: ``.venv/bin/python benchmarks/bench_dashboard.py [CHANGES]``. Serves ``apps/explorer.ipynb``
and a trivial bqplot app (one line of 2000 points, one checkbox that redraws it: :data:`TRIVIAL`)
with Voila on loopback, as ``make app`` does, and drives Debian's Chromium with Playwright. Prints

* the time from opening the URL to the first complete dashboard (all three plots drawn),
  with a cold numba cache (a fresh, empty cache directory) and then warm;
* the latency from a control change (a click on a checkbox: alternating random error and
  random friction in the explorer) to the last of its plots redrawn, measured inside the page
  with ``performance.now()``, over CHANGES changes of each app taking turns (24 by default):
  median and 95th percentile, and the explorer's against the trivial app's (target ≤ 1.3x).
"""

from __future__ import annotations

import pathlib
import statistics
import sys
import tempfile
import time

import nbformat
from playwright.sync_api import sync_playwright

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "tests"))  # the serving helpers
from serving import CHROMIUM, CHROMIUM_FLAGS, DRAWN_JS, start_voila, stop

ROOT = pathlib.Path(__file__).resolve().parents[1]
CHANGE = """async ([label, figures]) => {
  const longest = %s;
  const panels = [...Array(figures).keys()];
  const before = panels.map(longest);
  const box = Array.from(document.querySelectorAll('.widget-checkbox'))
                   .find(e => e.textContent.includes(label)).querySelector('input');
  const t0 = performance.now();
  box.click();
  return await new Promise(done => {
    const check = () => panels.every(i => longest(i) !== before[i])
        ? done(performance.now() - t0) : requestAnimationFrame(check);
    check();
  });
}""" % DRAWN_JS


#: the trivial app: one bqplot line and one checkbox that redraws it (the baseline of a redraw)
TRIVIAL = """import bqplot as bq
import ipywidgets as widgets
import numpy as np

t = np.linspace(0.0, 0.2, 2000)
rng = np.random.default_rng(0)
line = bq.Lines(x=t, y=np.sin(2 * np.pi * 1100 * t), scales={"x": bq.LinearScale(), "y": bq.LinearScale()})
axes = [bq.Axis(scale=line.scales["x"], label="t (s)"),
        bq.Axis(scale=line.scales["y"], orientation="vertical", label="a (m/s²)")]
box = widgets.Checkbox(description="random transmission error")
box.observe(lambda change: setattr(line, "y", np.sin(2 * np.pi * 1100 * t)
                                   + (0.3 * rng.standard_normal(t.size) if change["new"] else 0.0)), "value")
widgets.VBox([box, bq.Figure(marks=[line], axes=axes)])"""


def open_dashboard(browser, url, figures: int = 3, ready: str = "text=f_m = 1100 Hz"):
    page = browser.new_page(viewport={"width": 1400, "height": 1100})
    t0 = time.perf_counter()
    page.goto(url)
    page.wait_for_selector(ready, timeout=180_000)
    page.wait_for_function(f"[...Array({figures}).keys()].every(i => ({DRAWN_JS})(i).length > 1000)",
                           timeout=60_000)
    return page, time.perf_counter() - t0


def summary(latencies: list[float]) -> tuple[float, float]:
    """The median and 95th percentile of ``latencies``."""
    ordered = sorted(latencies)
    return statistics.median(ordered), ordered[min(len(ordered) - 1, round(0.95 * (len(ordered) - 1)))]


def main(changes: int = 24):
    out = ROOT / "test-output" / "bench"
    out.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory() as cache, sync_playwright() as p:
        trivial = pathlib.Path(cache) / "trivial.ipynb"
        nbformat.write(nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell(TRIVIAL)], metadata={
            "kernelspec": {"name": "python3", "display_name": "Python 3", "language": "python"}}), trivial)
        proc, url = start_voila(ROOT / "apps" / "explorer.ipynb", out / "voila.log",
                                env={"NUMBA_CACHE_DIR": cache})
        base_proc, base_url = start_voila(trivial, out / "voila-trivial.log")
        try:
            browser = p.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_FLAGS)
            page, cold = open_dashboard(browser, url)
            page.close()
            page, warm = open_dashboard(browser, url)
            base, _ = open_dashboard(browser, base_url, figures=1, ready="text=random transmission error")
            print(f"first complete dashboard: cold numba cache {cold:.2f} s, warm cache {warm:.2f} s")
            explorer, baseline = [], []
            for i in range(changes):                          # (taking turns: the same hour for both)
                explorer.append(page.evaluate(CHANGE, [("random transmission error",
                                                        "random friction parameters")[i % 2], 3]))
                baseline.append(base.evaluate(CHANGE, ["random transmission error", 1]))
            page.screenshot(path=str(out / "explorer.png"), full_page=True)
            browser.close()
        finally:
            stop(proc)
            stop(base_proc)
    (median, p95), (base_median, base_p95) = summary(explorer), summary(baseline)
    print(f"control change → last panel redrawn, {changes} changes each, taking turns: the explorer median "
          f"{median:.0f} ms, p95 {p95:.0f} ms; the trivial app median {base_median:.0f} ms, p95 {base_p95:.0f} ms; "
          f"the explorer {median / base_median:.2f}x (median), {p95 / base_p95:.2f}x (p95) the trivial app "
          f"(target <= 1.3x)")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 24)   # optional: number of changes
