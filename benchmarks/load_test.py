"""A classroom on one server: N simulated students open the dashboard at once and move controls.

Run: ``.venv/bin/python benchmarks/load_test.py [--students 5 10 20] [--duration 60]``.
Loopback only, bounded in students and time. For each N it serves ``apps/explorer.ipynb`` as
``make serve`` does (``gearlab.serving.settings``' class server: preheated kernel pool, here of N kernels), waits for the
pool, then starts N students together. Each student is a :class:`tests/client.py DashboardClient`
speaking the widget protocol over the kernel websocket, as a page does, but without a browser
(so the figures are the server's, not Chromium's rendering). Every 1.5–2.5 s (seeded jitter) a
student toggles random error or moves the speed or torque slider, and times the change until
the statistics panel (the last of the burst that redraws every panel) arrives.

Prints per N: time to first dashboard (GET until the first run is drawn) median and max, update
latency median / p95 / max (over the whole class, by quarter minute, and in session: from the
last first dashboard until Voila refills its pool, a minute after the rush), memory (USS of each
kernel, the server's RSS), updates lost (no redraw within 20 s), errors (an error message
shown on the page), and the CPU the server, a student's kernel and a hammering page's kernel
took over the class (cores).

``--hammer K`` makes K of the N students drag the speed slider nonstop, as fast as the widget
protocol allows: each change sent as soon as the kernel is idle after the last, as a browser's
widget sends them (ipywidgets keeps one message pending per widget), never waiting for a redraw;
``--flood`` makes them send a change every 10 ms regardless, as only a script would. Each runs in a
process of its own, as on a machine of its own, reading only the kernel's idle statuses of what it
sends. The script then first runs one student alone and prints the others' p95 against the one
student's, the figure a hammering page must not double. ``--share S`` serves the pool's kernels
with ``GEARLAB_MAX_SHARE=S`` instead of the class server's, to size a class's share of a core.
``--set Class.trait=VALUE`` changes one of the class server's settings (a JSON value, else a
string), e.g. to take out one of gearlab's overrides and measure what it buys (the meter:
``--set Voila.kernel_websocket_connection_class=jupyter_server.services.kernels.connection.channels.ZMQChannelsWebsocketConnection``).
"""

from __future__ import annotations

import argparse
import asyncio
import json
import multiprocessing
import os
import pathlib
import random
import statistics
import tempfile
import sys
import time

import psutil

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "tests"))  # the serving helpers
from client import DashboardClient
from serving import kernels, start_voila, stop

from gearlab.serving.settings import config as server_config

ROOT = pathlib.Path(__file__).resolve().parents[1]


def cpu_seconds(process: psutil.Process) -> float:
    """The CPU time a process has used (user and system), s."""
    times = process.cpu_times()
    return times.user + times.system


def wait_for_pool(server: psutil.Process, n: int, log: pathlib.Path, timeout: float = 300.0) -> float:
    """Seconds until Voila says the pool of n kernels is filled (``log``) and they have gone quiet."""
    t0 = time.perf_counter()
    while time.perf_counter() - t0 < timeout:
        ks = kernels(server)
        if len(ks) >= n and f"is filled with {n} kernel" in log.read_text(errors="replace"):
            try:
                for k in ks:
                    k.cpu_percent(interval=None)          # starts each process's CPU clock
                time.sleep(2.0)
                if sum(k.cpu_percent(interval=None) for k in ks) < 10:
                    return time.perf_counter() - t0
            except psutil.Error:                          # one ended meanwhile: look again
                pass
        else:
            time.sleep(0.5)
    raise RuntimeError(f"the pool of {n} kernels did not warm up within {timeout:g} s")


async def student(i: int, url: str, duration: float, out: dict) -> None:
    rng = random.Random(i)
    t0 = time.perf_counter()
    try:
        client = await DashboardClient.open(url)
    except Exception as exc:                               # a refused or failed page is an error
        out["errors"].append(f"student {i}: page failed ({type(exc).__name__}: {exc})")
        return
    out["kernels"].append(client.kernel_id)
    try:
        if not await client.wait_for_dashboard("standard deviation"):
            out["errors"].append(f"student {i}: no dashboard")
            return
        out["first"].append(time.perf_counter() - t0)
        box = client.find("CheckboxModel", description="random transmission error")
        speed = client.find("FloatSliderModel", description="speed (rpm)")
        torque = client.find("FloatSliderModel", description="torque (N·m)")
        stats = client.find("HTMLModel", value="standard deviation")
        message = client.find("HTMLModel", value="f_m =")
        current = {box: client.value(box), speed: client.value(speed), torque: client.value(torque)}
        choices = {box: lambda: not current[box], speed: lambda: float(rng.randrange(1000, 4001, 50)),
                   torque: lambda: float(rng.randrange(500, 3001, 10))}
        end = time.perf_counter() + duration
        while time.perf_counter() < end:
            await asyncio.sleep(rng.uniform(1.5, 2.5))
            model = rng.choice(list(choices))
            value = choices[model]()
            while value == current[model]:                 # a change that changes something
                value = choices[model]()
            current[model] = value
            asked = time.perf_counter()
            latency = await client.change(model, value, done_by=stats)
            if latency is None:
                out["lost"] += 1
            else:
                out["latency"].append(latency)
                out["when"].append(asked - out["start"])
            if "⚠" in client.states[message]["state"].get("value", ""):
                out["errors"].append(f"student {i}: {client.states[message]['state']['value'][:120]}")
    finally:
        client.close()


async def hammer(i: int, url: str, duration: float, out: dict, flood: bool = False) -> None:
    """A page that drags the speed slider nonstop for ``duration`` s, as fast as the widget
    protocol allows (each change sent once the kernel is idle after the last, as a browser's
    widget does); ``flood``: a change every 10 ms without waiting for anything."""
    client = await DashboardClient.open(url)
    out["kernels"].append(client.kernel_id)
    try:
        if not await client.wait_for_dashboard("standard deviation"):
            out["errors"].append(f"hammer {i}: no dashboard")
            return
        speed = client.find("FloatSliderModel", description="speed (rpm)")
        client.stop_decoding()
        end, k = time.perf_counter() + duration, 0
        while time.perf_counter() < end:
            value = float(1000 + 50 * (k % 60))
            k += 1
            if flood:
                await client.set(speed, value)
                await asyncio.sleep(0.01)
            elif not await client.drag(speed, value, timeout=max(0.1, end - time.perf_counter())):
                break                                      # (the class ended while it waited)
        out["hammered"] += k
    finally:
        client.close()


def _hammer_process(i: int, url: str, duration: float, results, flood: bool = False) -> None:
    """A hammering page in a process of its own, as it would be on a machine of its own: its
    reading and decoding do not share the measuring students' event loop."""
    out = {"errors": [], "kernels": [], "hammered": 0}
    os.setsid()                                            # a session of its own, at the lowest priority
    try:                                                   # (as the kernels): its work is not the server's
        pathlib.Path("/proc/self/autogroup").write_text("19")
    except OSError:
        os.nice(19)
    asyncio.run(hammer(i, url, duration, out, flood))
    results.put(out)


async def classroom(url: str, n: int, duration: float, hammers: int = 0, flood: bool = False) -> dict:
    out = {"first": [], "latency": [], "when": [], "lost": 0, "errors": [], "kernels": [], "hammered": 0,
           "hammer_kernels": [],
           "start": time.perf_counter()}
    results = multiprocessing.Queue()
    pages = [multiprocessing.Process(target=_hammer_process, args=(i, url, duration, results, flood))
             for i in range(hammers)]
    for page in pages:
        page.start()
    await asyncio.gather(*(student(i, url, duration, out) for i in range(hammers, n)))
    for _ in pages:
        got = await asyncio.get_running_loop().run_in_executor(None, results.get)
        out["errors"] += got["errors"]
        out["kernels"] += got["kernels"]
        out["hammer_kernels"] += got["kernels"]
        out["hammered"] += got["hammered"]
    for page in pages:
        page.join()
    return out


def pct(values, q):
    values = sorted(values)
    return values[min(len(values) - 1, round(q * (len(values) - 1)))] if values else float("nan")


def run(n: int, duration: float, hammers: int = 0, flood: bool = False, share: str | None = None,
        changes: tuple[str, ...] = ()) -> dict:
    out_dir = ROOT / "test-output" / "bench"
    out_dir.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        config = pathlib.Path(tmp) / "apps"
        config.mkdir()
        notebook = config / "explorer.ipynb"
        notebook.write_text((ROOT / "apps" / "explorer.ipynb").read_text())
        settings = server_config("serve")
        settings["VoilaConfiguration"]["default_pool_size"] = n
        if share is not None:
            settings["VoilaKernelManager"]["default_env_variables"]["GEARLAB_MAX_SHARE"] = share
        for change in changes:
            name, _, value = change.partition("=")
            section, _, trait = name.partition(".")
            try:
                value = json.loads(value)
            except ValueError:
                pass                                     # (a string: a class's name)
            settings.setdefault(section, {})[trait] = value
        (config / "voila.json").write_text(json.dumps(settings))
        refill = settings["VoilaKernelManager"]["fill_delay"]
        log = out_dir / f"voila-load-{n}.log"
        proc, url = start_voila(notebook, log, classroom=True, timeout=120)
        try:
            server = psutil.Process(proc.pid)
            warm = wait_for_pool(server, n, log)
            pool = {k.pid: cpu_seconds(k) for k in kernels(server)}
            began, server_cpu = time.perf_counter(), cpu_seconds(server)
            result = asyncio.run(classroom(url, n, duration, hammers, flood))
            took = time.perf_counter() - began
            used = [k for k in kernels(server) if any(kid in " ".join(k.cmdline()) for kid in result["kernels"])]
            cores = {kid: (cpu_seconds(k) - pool.get(k.pid, 0.0)) / took for k in used
                     for kid in result["kernels"] if kid in " ".join(k.cmdline())}
            result.update(server_cores=(cpu_seconds(server) - server_cpu) / took,
                          hammer_cores=[c for kid, c in cores.items() if kid in result["hammer_kernels"]],
                          student_cores=[c for kid, c in cores.items() if kid not in result["hammer_kernels"]])
            result.update(pool=warm, refill=refill, kernel_mb=[k.memory_full_info().uss / 1e6 for k in used],
                          kernel_rss=[k.memory_info().rss / 1e6 for k in used],
                          all_kernels=len(kernels(server)), server_mb=server.memory_info().rss / 1e6)
        finally:
            stop(proc)
    return result


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--students", type=int, nargs="+", default=[5, 10, 20])
    ap.add_argument("--duration", type=float, default=60.0, help="seconds of control changes per class")
    ap.add_argument("--hammer", type=int, default=0,
                    help="how many of the students drag a slider as fast as the widget protocol allows "
                         "(first: one student alone)")
    ap.add_argument("--share", help="each kernel's share of a core while changes keep coming (the pool's "
                                    "GEARLAB_MAX_SHARE; by default the class server's)")
    ap.add_argument("--flood", action="store_true",
                    help="the hammering students send a change every 10 ms without waiting for the kernel")
    ap.add_argument("--set", action="append", default=[], metavar="Class.trait=VALUE", dest="changes",
                    help="one of the class server's settings changed (repeatable)")
    args = ap.parse_args()
    if any("=" not in c or "." not in c.partition("=")[0] for c in args.changes):
        ap.error("--set takes Class.trait=VALUE")
    if max(args.students) > 40 or args.duration > 600 or not 0 <= args.hammer < min(args.students):
        raise SystemExit("bounded: at most 40 students and 600 s, and fewer hammering than students")
    alone = None
    if args.hammer:
        alone = pct([x * 1e3 for x in run(1, args.duration, share=args.share, changes=args.changes)["latency"]], 0.95)
        print(f"one student alone: update p95 {alone:.0f} ms")
    print(f"classroom load test: apps/explorer.ipynb served as `make serve`, {psutil.cpu_count()} cores, "
          f"{args.duration:g} s of changes per class" + "".join(f", {c}" for c in args.changes))
    for n in args.students:
        r = run(n, args.duration, args.hammer, args.flood, args.share, tuple(args.changes))
        lat = [x * 1e3 for x in r["latency"]]
        first = r["first"] or [float("nan")]
        print(f"\n{n} students (pool of {n} preheated in {r['pool']:.0f} s):")
        print(f"  first dashboard: median {statistics.median(first):.2f} s, max {max(first):.2f} s "
              f"({len(r['first'])}/{n} students)")
        if lat:
            print(f"  update latency over {len(lat)} changes: median {statistics.median(lat):.0f} ms, "
                  f"p95 {pct(lat, 0.95):.0f} ms, max {max(lat):.0f} ms")
        print(f"  memory of a student's kernel: {statistics.mean(r['kernel_mb']):.0f} MB unique "
              f"({statistics.mean(r['kernel_rss']):.0f} MB resident); {len(r['kernel_mb'])} in use, "
              f"{r['all_kernels']} kernels with the refilled pool; server {r['server_mb']:.0f} MB")
        if lat:
            spans = [(t0, t0 + 15) for t0 in range(0, int(max(r["when"])) + 1, 15)]
            print("  p95 by when the change was made: " + ", ".join(
                f"{a}-{b} s {pct([x for x, w in zip(lat, r['when']) if a <= w < b], 0.95):.0f} ms" for a, b in spans))
            # the class in session: every first dashboard shown, the pool not yet refilling
            since, until = max(r["first"]), r["refill"]
            session = [x for x, w in zip(lat, r["when"]) if since <= w < until]
            print(f"  in session ({since:.0f}-{until:.0f} s: after the last first dashboard, before the pool "
                  f"refills): p95 {pct(session, 0.95):.0f} ms over {len(session)} changes")
        print(f"  updates lost: {r['lost']}, errors: {len(r['errors'])}")
        print(f"  CPU over the class ({args.duration:g} s of changes and the first dashboards): the server "
              f"{r['server_cores']:.2f} of a core, a student's kernel {statistics.mean(r['student_cores']):.3f}"
              + (f", a hammering page's kernel {statistics.mean(r['hammer_cores']):.3f}" if r["hammer_cores"] else ""))
        if args.hammer and lat:
            print(f"  {args.hammer} {'flooding' if args.flood else 'hammering'} ({r['hammered']} changes sent): the other {n - args.hammer}'s p95 "
                  f"{pct(lat, 0.95):.0f} ms = {pct(lat, 0.95) / alone:.2f}x one student alone; in session "
                  f"{pct(session, 0.95):.0f} ms = {pct(session, 0.95) / alone:.2f}x")
        for e in r["errors"][:5]:
            print(f"    {e}")


if __name__ == "__main__":
    main()
