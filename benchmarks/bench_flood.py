"""Another student's first dashboard during a flood of page loads, on a class's server.

Run: ``.venv/bin/python benchmarks/bench_flood.py [--loads 50] [--flood get|pages]``.
Serves ``apps/explorer.ipynb`` as ``make serve`` does (``apps/voila.py``: the ``serve`` column
of :mod:`gearlab.serving.settings`, its preheated pool, ``max_kernels`` 40), waits for the pool,
then times one student's first dashboard in Chromium (the page opened until its three panels are
drawn, ``DRAWN_JS``) three times alone, each in a fresh browser context. Then ``--loads`` page
loads come at once, as one flooding student's script would send them: plain HTTP GETs of the
page from another address (``get``, from ``--source``: each renders the notebook in a kernel of
its own and no page ever connects to it, unless the server's pace for that address refuses it),
or headless pages that open and close (``pages``, from the server's own unpaced 127.0.0.1: each
one's kernel then has a closed page, which the cap may take for a new page). Two seconds in, the other student opens the dashboard
again. Printed: the first dashboard alone (median of three) and during the flood, their ratio
(the target: within 2x), what the flood's loads got (HTTP codes, or why none came), the kernels
the server kept at the end and their memory. ``--voila-option`` changes a setting (for example the
kernels' priority, on a machine whose other work would starve them).
"""

from __future__ import annotations

import argparse
import asyncio
import collections
import concurrent.futures
import http.client
import pathlib
import statistics
import sys
import threading
import time
import urllib.parse

import psutil
from playwright.sync_api import TimeoutError as PlaywrightTimeout, sync_playwright

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "tests"))  # the serving helpers
from serving import CHROMIUM, CHROMIUM_FLAGS, DRAWN_JS, OPEN, kernels, start_voila, stop  # noqa: E402

from gearlab.serving.settings import config  # noqa: E402
from load_test import wait_for_pool  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[1]
DRAWN = f"[0, 1, 2].every(i => ({DRAWN_JS})(i).length > 1000)"


def first_dashboard(browser, url: str, log: pathlib.Path | None = None) -> float | str:
    """Seconds from opening the page in a fresh context until its three panels are drawn, or
    what happened instead: a refusal, or (with ``log``, the server's log, where this page's is
    the only kernel starting) its kernel failing to start."""
    context = browser.new_context(viewport={"width": 1400, "height": 1100})
    page = context.new_page()
    seen = len(log.read_text(errors="replace")) if log else 0
    try:
        t0 = time.perf_counter()
        try:
            response = page.goto(url, **OPEN)
        except PlaywrightTimeout:
            return f"the page did not load within {OPEN['timeout'] / 1000:g} s"
        if response is not None and response.status >= 400:
            return f"HTTP {response.status}: {page.inner_text('body')[:160]!r}"
        while True:
            try:
                page.wait_for_function(DRAWN, timeout=1000)
                return time.perf_counter() - t0
            except PlaywrightTimeout:
                failed = [line for line in (log.read_text(errors="replace")[seen:] if log else "").splitlines()
                          if "Error occurred while starting new kernel client" in line]
                if failed:
                    return f"its kernel did not start: {failed[0].rpartition(': ')[2]!r} ({log.name})"
                if time.perf_counter() - t0 > 300:
                    return "not drawn within 300 s"
    finally:
        context.close()


def get(url: str, source: str) -> str:
    """One plain page load from address ``source``: its HTTP status (the whole page read), or
    the error."""
    address = urllib.parse.urlsplit(url)
    connection = http.client.HTTPConnection(address.hostname, address.port, timeout=600, source_address=(source, 0))
    try:
        connection.request("GET", address.path or "/")
        response = connection.getresponse()
        response.read()
        return str(response.status)
    except OSError as exc:
        return type(exc).__name__
    finally:
        connection.close()


async def _pages(url: str, n: int) -> list[str]:
    """``n`` headless pages at once, each opening the dashboard and closing once it has connected
    to its kernel (a tab opened and closed): each one's HTTP status, or what stopped it."""
    from playwright.async_api import async_playwright

    async def one(browser) -> str:
        page = await browser.new_page()
        connected = asyncio.Event()
        page.on("websocket", lambda _: connected.set())
        try:
            response = await page.goto(url, wait_until="commit", timeout=600_000)
            if response is not None and response.status < 400:
                await asyncio.wait_for(connected.wait(), 600)
            return str(response.status) if response is not None else "no response"
        except Exception as exc:                   # a load that never came: what stopped it
            return type(exc).__name__
        finally:
            await page.close()

    async with async_playwright() as p:
        browser = await p.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_FLAGS)
        try:
            return list(await asyncio.gather(*(one(browser) for _ in range(n))))
        finally:
            await browser.close()


def flood(url: str, n: int, kind: str, source: str) -> list[str]:
    """What each of ``n`` page loads at once got (see the module doc)."""
    if kind == "pages":
        return asyncio.run(_pages(url, n))
    with concurrent.futures.ThreadPoolExecutor(n) as loads:
        return list(loads.map(get, [url] * n, [source] * n))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--loads", type=int, default=50)
    parser.add_argument("--flood", choices=("get", "pages"), default="get")
    parser.add_argument("--source", default="127.0.0.2", metavar="ADDRESS",
                        help="the address the GETs come from: a machine of its own, as a flooding student's on a "
                             "class's network (the server's own 127.0.0.1 is not paced)")
    parser.add_argument("--voila-option", action="append", default=[], metavar="--Class.trait=VALUE",
                        help="a Voila option over make serve's settings (repeatable), e.g. "
                             "--MappingKernelManager.kernel_manager_class=jupyter_server.services.kernels."
                             "kernelmanager.ServerKernelManager: kernels at the server's priority")
    args = parser.parse_args()
    if args.loads < 1:
        parser.error("--loads must be >= 1")
    settings = config("serve")
    pool, cap = settings["VoilaConfiguration"]["default_pool_size"], settings["CappedKernelManager"]["max_kernels"]
    out = ROOT / "test-output" / "bench"
    out.mkdir(parents=True, exist_ok=True)
    log = out / "voila-flood.log"
    proc, url = start_voila(ROOT / "apps" / "explorer.ipynb", log, classroom=True, timeout=120,
                            flags=tuple(args.voila_option))
    server = psutil.Process(proc.pid)
    started: set[psutil.Process] = set()
    try:
        print(f"make serve's server (pool {pool}, max_kernels {cap}{''.join(', ' + o for o in args.voila_option)}): "
              f"pool ready in "
              f"{wait_for_pool(server, pool, log):.0f} s")
        with sync_playwright() as p:
            student = p.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_FLAGS)
            alone = []
            while len(alone) < 3:
                alone.append(first_dashboard(student, url, log))
                if not isinstance(alone[-1], float):
                    sys.exit(f"a first dashboard alone failed: {alone[-1]}")
            done: dict = {}
            t0 = time.perf_counter()

            def loads_at_once() -> None:
                done["got"] = flood(url, args.loads, args.flood, args.source)
                done["took"] = time.perf_counter() - t0
            loads = threading.Thread(target=loads_at_once)
            loads.start()
            time.sleep(2.0)
            during = first_dashboard(student, url)
            loads.join()
            student.close()
        kept = kernels(server)
        started.update(kept)
        memory = sum(k.memory_info().rss for k in kept) / 2**30
    finally:
        try:
            started.update(kernels(server))
        except psutil.Error:
            pass
        stop(proc)
        for k in started:                           # none left behind if the server was killed
            try:
                k.kill()
            except psutil.Error:
                pass
    median = statistics.median(alone)
    print(f"first dashboard alone (3 times): {', '.join(f'{t:.2f}' for t in alone)} s, median {median:.2f} s")
    if isinstance(during, float):
        print(f"first dashboard during a flood of {args.loads} page loads ({args.flood}): {during:.2f} s, "
              f"{during / median:.1f}x alone (target: within 2x)")
    else:
        print(f"first dashboard during a flood of {args.loads} page loads ({args.flood}): refused: {during}")
    codes = ", ".join(f"{code} x{n}" for code, n in collections.Counter(done["got"]).most_common())
    print(f"the flood's loads got: {codes} (all done in {done['took']:.0f} s); the server kept {len(kept)} kernels "
          f"at the end, {memory:.1f} GiB resident")


if __name__ == "__main__":
    main()
