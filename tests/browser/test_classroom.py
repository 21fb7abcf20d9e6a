"""Serving a class: the shipped Voila configuration, a preheated kernel that still reads the
student's URL, and widget messages crafted outside the page (clamped or refused, never fatal)."""

import asyncio
import json
import pathlib
import time

import psutil

from client import DashboardClient
from gearlab.serving.settings import config
from serving import kernels, start_voila, stop
from helpers import OUTPUT as _OUT, in_thread

ROOT = pathlib.Path(__file__).resolve().parents[2]
OUTPUT = _OUT / "browser"



def test_the_shipped_configuration_serves_a_class_safely():
    cfg = config("serve")
    vc = cfg["VoilaConfiguration"]
    assert vc["preheat_kernel"] and vc["default_pool_size"] >= 1
    assert vc["show_tracebacks"] is False and vc["strip_sources"] is True
    assert cfg["Voila"]["ip"] == "127.0.0.1"
    cull = cfg["MappingKernelManager"]
    assert 0 < cull["cull_idle_timeout"] <= 150 and cull["cull_connected"] is False   # open pages are kept
    assert cfg["CappedKernelManager"]["max_kernels"] > vc["default_pool_size"]
    assert cfg["VoilaKernelManager"]["fill_delay"] >= 10     # refill after the rush, not during it
    assert cfg["KernelManager"]["transport"] == "ipc"        # kernels on Unix sockets, not TCP ports


def test_a_preheated_kernel_still_starts_from_the_students_url(tmp_path):
    """With the pool, the notebook runs before anyone asks; it waits for the request, so
    ?preset=unity still reaches the dashboard. The kernel is served as a page's is: its memory
    capped at the class server's GEARLAB_KERNEL_MEMORY (it imported gearlab.ui before any request)."""
    OUTPUT.mkdir(parents=True, exist_ok=True)
    apps = tmp_path / "apps"
    apps.mkdir()
    (apps / "explorer.ipynb").write_text((ROOT / "apps" / "explorer.ipynb").read_text())
    cfg = config("serve")
    cfg["VoilaConfiguration"]["default_pool_size"] = 1
    (apps / "voila.json").write_text(json.dumps(cfg))
    proc, url = start_voila(apps / "explorer.ipynb", OUTPUT / "voila-classroom.log", classroom=True)
    try:
        server = psutil.Process(proc.pid)

        def data_limit():                                # the kernel's soft limit, or None before it
            found = kernels(server)
            lines = pathlib.Path(f"/proc/{found[0].pid}/limits").read_text().splitlines() if found else []
            soft = next((line.split()[3] for line in lines if line.startswith("Max data size")), "unlimited")
            return None if soft == "unlimited" else soft
        # the kernel caps itself as it starts: on a busy machine that can take a minute (Voila
        # says the pool is filled once the kernel is launched, before)
        deadline = time.time() + 300
        while data_limit() is None:
            assert time.time() < deadline and proc.poll() is None, "no pool kernel capped its memory"
            time.sleep(0.5)
        assert data_limit() == str(1500 << 20), data_limit()
        kernel = kernels(server)[0]
        busy = 1.0                                      # then it preheats, and waits for its student
        while busy > 0.05:
            assert time.time() < deadline, "the pool kernel did not finish preheating"
            before = sum(kernel.cpu_times()[:2])
            time.sleep(1.0)
            busy = sum(kernel.cpu_times()[:2]) - before

        async def visit():
            async with await DashboardClient.open(url, "?preset=unity&torque=45.2") as c:
                assert await c.wait_for_dashboard("f_m = 1867 Hz")
                return c.states[c.find("HTMLModel", value="f_m =")]["state"]["value"]
        message = in_thread(visit)
        assert "unity pair" in message and "45.2 N·m" in message
    finally:
        stop(proc)


def test_the_pools_kernels_preheat_one_at_a_time(tmp_path):
    """gearlab.serving.managers.TurnTakingKernelManager (a class server's) fills a pool of three, a
    kernel at a time, and every kernel keeps the priority of the server: at the lowest (Linux
    autogroup nice 19, as once) a kernel got no core while any other program used them, and took
    over a minute to start ('Kernel didn't respond in 60 seconds'). (When a pool kernel counts as
    done with its preheating is tested on a fake clock in tests/unit/test_kernel_activity.py.)"""
    apps = tmp_path / "apps"
    apps.mkdir()
    (apps / "explorer.ipynb").write_text((ROOT / "apps" / "explorer.ipynb").read_text())
    cfg = config("serve")
    assert cfg["MappingKernelManager"]["kernel_manager_class"] == "gearlab.serving.managers.TurnTakingKernelManager"
    cfg["VoilaConfiguration"]["default_pool_size"] = 3
    cfg["TurnTakingKernelManager"] = {"turns": 1}             # as on two cores, whatever this machine has
    (apps / "voila.json").write_text(json.dumps(cfg))
    OUTPUT.mkdir(parents=True, exist_ok=True)
    log = OUTPUT / "voila-yielding.log"
    proc, _ = start_voila(apps / "explorer.ipynb", log, classroom=True)
    try:
        server = psutil.Process(proc.pid)
        seen, deadline = {}, time.time() + 300
        while "is filled with 3 kernel" not in log.read_text(errors="replace"):
            assert time.time() < deadline, "the pool did not fill"
            for c in kernels(server):
                seen.setdefault(c.pid, c)
            time.sleep(0.1)
        assert len(seen) == 3, seen
        if pathlib.Path("/proc/self/autogroup").exists():          # Linux with autogroups: each kernel a
            nice = {pid: (pathlib.Path(f"/proc/{pid}/autogroup").read_text().split() or ["0"])[-1]
                    for pid in seen}                         # session of its own, at the default nice
            assert set(nice.values()) == {"0"}, nice
    finally:
        stop(proc)


def test_crafted_widget_messages_are_clamped_or_refused_and_the_kernel_carries_on(voila):
    url, log = voila

    async def attack():
        async with await DashboardClient.open(url) as c:
            assert await c.wait_for_dashboard("standard deviation")
            speed = c.find("FloatSliderModel", description="speed (rpm)")
            stats = c.find("HTMLModel", value="standard deviation")
            message = c.find("HTMLModel", value="f_m =")
            seed = c.find("BoundedIntTextModel", description="seed")
            preset = c.find("DropdownModel", description="preset")
            out = {}
            out["huge"] = await c.change(speed, 1e12, done_by=stats)          # clamped to the slider's max
            out["huge_value"] = c.value(speed)
            out["text"] = await c.change(speed, "DROP TABLE", done_by=stats, timeout=3)   # refused
            out["nan"] = await c.change(speed, float("nan"), done_by=stats, timeout=3)   # refused
            out["list"] = await c.change(seed, [1, 2], done_by=stats, timeout=3)
            out["index"] = await c.change(preset, 99, done_by=stats, timeout=3)   # no such option
            out["ok"] = await c.change(speed, 3000.0, done_by=stats)
            out["message"] = c.states[message]["state"]["value"]
            return out
    out = in_thread(attack)
    from gearlab.ui import Dashboard
    assert out["huge"] is not None and out["huge_value"] == Dashboard.controls_spec["speed_rpm"][1]["max"]
    assert out["text"] is None and out["list"] is None and out["index"] is None and out["nan"] is None
    assert out["ok"] is not None and "3000 rpm" in out["message"] and "⚠" not in out["message"]


def test_a_page_that_floods_its_kernel_is_metered_and_the_others_are_answered():
    """The server passes a page's messages on at the metered rate (here 50 a second after a burst
    of 20, 100 waiting at most): a page that sends 300 speed changes at once has them passed on in
    order at that rate, and those that come while 100 wait dropped (the log says so); another student's
    change meanwhile is answered (how fast: benchmarks/load_test.py), the flooding page works again after, and when it
    goes with changes still waiting they go with it."""
    OUTPUT.mkdir(parents=True, exist_ok=True)
    log = OUTPUT / "voila-meter.log"
    proc, url = start_voila(ROOT / "apps" / "explorer.ipynb", log,
                            flags=("--MeteredConnection.rate=50", "--MeteredConnection.burst=20",
                                   "--MeteredConnection.queue=100"))

    async def flood():
        async with await DashboardClient.open(url) as flooder, await DashboardClient.open(url) as other:
            assert await flooder.wait_for_dashboard("standard deviation")
            assert await other.wait_for_dashboard("standard deviation")
            stats = other.find("HTMLModel", value="standard deviation")
            other_speed = other.find("FloatSliderModel", description="speed (rpm)")
            alone = await other.change(other_speed, 2500.0, done_by=stats)
            speed = flooder.find("FloatSliderModel", description="speed (rpm)")
            t0 = time.perf_counter()
            for k in range(300):
                await flooder.set(speed, 1000.0 + 10 * k)
            during = await other.change(other_speed, 3500.0, done_by=stats)
            # the kernel's echo of the flooder's value: when it has the 120th change, and where it ends
            reached, seen, settled = None, flooder.value(speed), time.perf_counter()
            while time.perf_counter() - settled < 1.5 and time.perf_counter() - t0 < 20:
                await asyncio.sleep(0.02)
                if reached is None and flooder.value(speed) >= 1000.0 + 10 * 119:
                    reached = time.perf_counter() - t0
                if flooder.value(speed) != seen:
                    seen, settled = flooder.value(speed), time.perf_counter()
            kept = flooder.value(speed)
            after = await flooder.change(speed, 4000.0, done_by=flooder.find("HTMLModel", value="standard deviation"))
            for k in range(300):                           # and it goes with a full queue
                await flooder.set(speed, 1000.0 + 10 * k)
        await asyncio.sleep(3.0)
        return alone, during, reached, (kept - 1000.0) / 10, after
    try:
        alone, during, reached, kept, after = in_thread(flood)
        server_mb = psutil.Process(proc.pid).memory_info().rss / 1e6
    finally:
        stop(proc)
    assert server_mb < 600                              # what it left waiting went with it
    # the first 120 changes reached the kernel in order, no faster than 50 a second after the burst
    # of 20; later ones were dropped while 100 waited, so the kernel never got the last
    assert reached is not None and reached >= 0.8 * (120 - 20) / 50
    assert 119 <= kept < 299
    assert alone is not None and during is not None     # the other page is answered meanwhile
    assert after is not None                            # and the flooding page works again
    assert "dropping" in log.read_text()


def test_the_kernel_of_a_closed_page_is_shut_down_once_idle_and_an_open_one_is_kept():
    """Every gearlab server culls (gearlab.serving.settings: after 2 idle minutes), here
    after 4 s: a page that has gone gives its kernel back within that grace; one still open
    keeps it."""
    OUTPUT.mkdir(parents=True, exist_ok=True)
    grace = 4
    proc, url = start_voila(ROOT / "apps" / "explorer.ipynb", OUTPUT / "voila-cull.log",
                            flags=(f"--MappingKernelManager.cull_idle_timeout={grace}",
                                   "--MappingKernelManager.cull_interval=1"))
    server = psutil.Process(proc.pid)

    async def visits():
        kept = await DashboardClient.open(url)
        async with await DashboardClient.open(url) as gone:
            assert await gone.wait_for_dashboard("f_m =") and await kept.wait_for_dashboard("f_m =")
        closed = time.monotonic()
        assert len(kernels(server)) == 2
        while len(kernels(server)) > 1 and time.monotonic() - closed < 40:
            await asyncio.sleep(0.25)
        left, taken = len(kernels(server)), time.monotonic() - closed
        kept.close()
        return left, taken
    try:
        left, taken = in_thread(visits)
    finally:
        stop(proc)
    # back within the grace, the culler's interval and a shutdown (the wait's 40 s are for a loaded machine)
    assert left == 1, taken


def test_a_page_being_drawn_keeps_its_kernel_past_the_grace_and_gives_it_back_once_drawn(tmp_path):
    """The culler never takes the kernel of a page Voila is still drawing, even with the server
    reading no busy status of it (``execute_request`` untracked here, as when one is missed: what
    took lesson 10's kernel mid-draw, 'Culling idle kernel with 0 connections', then 'Kernel died
    while waiting for execute reply'): a cell silent for four times the 2 s grace runs to its end
    and the page is drawn whole. No browser connects to it, so once drawn its kernel is culled."""
    import nbformat
    import urllib.request
    OUTPUT.mkdir(parents=True, exist_ok=True)
    notebook = tmp_path / "silent.ipynb"
    nb = nbformat.v4.new_notebook(metadata={"kernelspec": {"name": "python3", "display_name": "Python 3",
                                                           "language": "python"}})
    nb.cells = [nbformat.v4.new_code_cell("import time"),
                nbformat.v4.new_code_cell("time.sleep(8)\nprint('drawn ' + 'to its end')")]
    nbformat.write(nb, notebook)
    log = OUTPUT / "voila-drawing.log"
    proc, url = start_voila(notebook, log, flags=("--MappingKernelManager.cull_idle_timeout=2",
                                                  "--MappingKernelManager.cull_interval=1",
                                                  "--MappingKernelManager.untracked_message_types=execute_request"))
    server = psutil.Process(proc.pid)
    try:
        page = urllib.request.urlopen(url, timeout=180).read().decode()      # returns once drawn
        deadline = time.monotonic() + 60                                      # (a loaded machine's bound)
        while kernels(server) and time.monotonic() < deadline:
            time.sleep(0.25)
        left = kernels(server)
    finally:
        stop(proc)
    assert "drawn to its end" in page and "voila_finish" in page
    assert "Kernel died" not in log.read_text()
    assert not left and "Culling 'idle' kernel" in log.read_text()


def test_fifty_page_loads_never_hold_more_kernels_than_the_cap(tmp_path):
    """gearlab.serving.settings caps the kernels of every gearlab server (``max_kernels``, here
    3): five floods of ten pages loaded at once, each flood's pages closed before the next, hold
    as many kernels as the cap and never more. In each flood some pages are served (taking the
    kernels of the pages closed before), the others refused with the message saying why; a flood
    refused whole (the server has not yet noticed the last one's pages gone) comes again."""
    from tornado.httpclient import HTTPClientError
    OUTPUT.mkdir(parents=True, exist_ok=True)
    notebook = tmp_path / "page.ipynb"
    notebook.write_text(json.dumps({"cells": [{"cell_type": "code", "execution_count": None, "metadata": {},
                                               "outputs": [], "source": "print('drawn')"}],
                                    "metadata": {"kernelspec": {"name": "python3", "display_name": "Python 3",
                                                                "language": "python"}},
                                    "nbformat": 4, "nbformat_minor": 5}))
    cap = 3
    proc, url = start_voila(notebook, OUTPUT / "voila-cap.log", flags=(f"--CappedKernelManager.max_kernels={cap}",))
    server = psutil.Process(proc.pid)

    async def load():
        try:
            return await DashboardClient.open(url)
        except HTTPClientError as exc:
            return exc

    async def floods():
        most, served, refused = 0, [], []

        async def count():
            nonlocal most
            while True:
                most = max(most, len(kernels(server)))
                await asyncio.sleep(0.05)
        counting = asyncio.ensure_future(count())
        try:
            for _ in range(5):
                for _ in range(60):
                    # until the server has noticed the last flood's pages gone, it keeps their
                    # kernels and refuses every page of this one: then the flood comes again
                    pages = await asyncio.gather(*(load() for _ in range(10)))
                    opened = [p for p in pages if isinstance(p, DashboardClient)]
                    refused += [p for p in pages if not isinstance(p, DashboardClient)]
                    if opened:
                        break
                    await asyncio.sleep(0.5)
                served.append(len(opened))
                for page in opened:
                    page.close()
        finally:
            counting.cancel()
        return most, served, refused
    try:
        most, served, refused = in_thread(floods)
    finally:
        stop(proc)
    assert most == cap and len(served) == 5 and all(1 <= n <= cap for n in served), (most, served)
    assert all(r.code == 503 and "Too many pages open" in r.response.body.decode() for r in refused)


def test_a_server_keeps_max_kernels_a_new_page_taking_the_kernel_of_a_closed_one():
    """A hub's student server keeps three kernels at most (``max_kernels``, deploy/); here two. A
    page opened past them takes the kernel of the page closed, not of one still open nor of one
    whose page has not connected yet; with none closed it gets Voila's error page saying what to
    do, and the open page carries on."""
    from tornado.httpclient import AsyncHTTPClient, HTTPClientError
    OUTPUT.mkdir(parents=True, exist_ok=True)
    proc, url = start_voila(ROOT / "apps" / "explorer.ipynb", OUTPUT / "voila-max-kernels.log",
                            flags=("--VoilaConfiguration.multi_kernel_manager_class="
                                   "gearlab.serving.managers.CappedKernelManager",
                                   "--CappedKernelManager.max_kernels=2"))
    server = psutil.Process(proc.pid)

    def kernel_ids(clients):
        lines = [" ".join(c.cmdline()) for c in server.children(recursive=True) if c.is_running()]
        return [c.kernel_id for c in clients if any(c.kernel_id in line for line in lines)]

    async def visits():
        kept, gone = await DashboardClient.open(url), await DashboardClient.open(url)
        assert await kept.wait_for_dashboard("f_m =") and await gone.wait_for_dashboard("f_m =")
        gone.close()
        await asyncio.sleep(1.0)                               # (the server notices the page has gone)
        http = AsyncHTTPClient(force_instance=True)
        try:
            await http.fetch(url, request_timeout=120)        # a page not yet connected to its kernel
            assert kernel_ids([kept, gone]) == [kept.kernel_id]           # the closed page's taken
            try:
                await http.fetch(url, request_timeout=120)
                refused = None
            except HTTPClientError as exc:
                refused = exc
        finally:
            http.close()
        speed = kept.find("FloatSliderModel", description="speed (rpm)")
        stats = kept.find("HTMLModel", value="standard deviation")
        redrawn = await kept.change(speed, 2500.0, done_by=stats)
        kept.close()
        return refused, redrawn

    try:
        refused, redrawn = in_thread(visits)
    finally:
        stop(proc)
    assert refused is not None and refused.code == 503
    assert "keeps 2 pages running at once and every one is still open. Close a tab" in refused.response.body.decode()
    assert redrawn is not None


def test_a_class_server_paces_the_pages_each_address_opens_and_the_others_are_served(tmp_path):
    """A class's server (the ``serve`` settings' identity provider, here 2 pages at once) serves
    one address its first pages and refuses the next with HTTP 429 and a message saying how long
    to wait, while another address and the server's own machine are still served."""
    import http.client
    import nbformat
    OUTPUT.mkdir(parents=True, exist_ok=True)
    notebook = tmp_path / "page.ipynb"
    nb = nbformat.v4.new_notebook(metadata={"kernelspec": {"name": "python3", "display_name": "Python 3",
                                                           "language": "python"}})
    nb.cells = [nbformat.v4.new_code_cell("print('drawn')")]
    nbformat.write(nb, notebook)
    log = OUTPUT / "voila-pacing.log"
    provider = config("serve")["Voila"]["identity_provider_class"]
    proc, url = start_voila(notebook, log, flags=(f"--Voila.identity_provider_class={provider}",
                                                  "--PacedIdentityProvider.burst=2",
                                                  "--PacedIdentityProvider.per_minute=0.5"))
    port = int(url.rsplit(":", 1)[1].strip("/"))

    def get(source: str) -> tuple[int, str]:
        connection = http.client.HTTPConnection("127.0.0.1", port, timeout=180, source_address=(source, 0))
        try:
            connection.request("GET", "/")
            response = connection.getresponse()
            return response.status, response.read().decode()
        finally:
            connection.close()
    try:
        flood = [get("127.0.0.2") for _ in range(3)]
        other, own = get("127.0.0.3"), [get("127.0.0.1") for _ in range(3)]
    finally:
        stop(proc)
    assert [status for status, _ in flood] == [200, 200, 429], flood
    assert all("drawn" in page for _, page in flood[:2])
    assert "Too many pages opened from your address" in flood[2][1] and "Wait 120 s" in flood[2][1]
    assert "drawn" not in flood[2][1]
    assert other[0] == 200 and "drawn" in other[1]
    assert [status for status, _ in own] == [200] * 3
    assert "a page for 127.0.0.2 refused" in log.read_text()
