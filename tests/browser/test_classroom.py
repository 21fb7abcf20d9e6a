"""Serving a class: the shipped Voila configuration, a preheated kernel that still reads the
student's URL, and widget messages crafted outside the page (clamped or refused, never fatal)."""

import asyncio
import json
import pathlib
import time

import psutil

from client import DashboardClient
from serving import start_voila, stop
from helpers import OUTPUT as _OUT, in_thread

ROOT = pathlib.Path(__file__).resolve().parents[2]
OUTPUT = _OUT / "browser"



def test_the_shipped_configuration_serves_a_class_safely():
    cfg = json.loads((ROOT / "apps" / "voila.json").read_text())
    vc = cfg["VoilaConfiguration"]
    assert vc["preheat_kernel"] and vc["default_pool_size"] >= 1
    assert vc["show_tracebacks"] is False and vc["strip_sources"] is True
    assert cfg["Voila"]["ip"] == "127.0.0.1"
    cull = cfg["MappingKernelManager"]
    assert 0 < cull["cull_idle_timeout"] and cull["cull_connected"] is False   # open pages are kept
    assert cfg["VoilaKernelManager"]["fill_delay"] >= 10     # refill after the rush, not during it
    assert cfg["KernelManager"]["transport"] == "ipc"        # kernels on Unix sockets, not TCP ports


def test_a_preheated_kernel_still_starts_from_the_students_url(tmp_path):
    """With the pool, the notebook runs before anyone asks; it waits for the request, so
    ?preset=unity still reaches the dashboard."""
    OUTPUT.mkdir(parents=True, exist_ok=True)
    apps = tmp_path / "apps"
    apps.mkdir()
    (apps / "explorer.ipynb").write_text((ROOT / "apps" / "explorer.ipynb").read_text())
    cfg = json.loads((ROOT / "apps" / "voila.json").read_text())
    cfg["VoilaConfiguration"]["default_pool_size"] = 1
    (apps / "voila.json").write_text(json.dumps(cfg))
    proc, url = start_voila(apps / "explorer.ipynb", OUTPUT / "voila-classroom.log", classroom=True)
    try:
        server = psutil.Process(proc.pid)
        deadline = time.time() + 120
        while not [c for c in server.children(recursive=True) if "ipykernel" in " ".join(c.cmdline())]:
            assert time.time() < deadline, "no pool kernel"
            time.sleep(0.5)
        time.sleep(8)                                    # let it warm up and wait for a request

        async def visit():
            async with await DashboardClient.open(url, "?preset=unity&torque=45.2") as c:
                assert await c.wait_for_dashboard("f_m = 1867 Hz")
                return c.states[c.find("HTMLModel", value="f_m =")]["state"]["value"]
        message = in_thread(visit)
        assert "unity pair" in message and "45.2 N·m" in message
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


def test_the_kernel_of_a_closed_page_is_shut_down_once_idle_and_an_open_one_is_kept():
    """`make app` and `make lessons` cull as `make serve` does (VOILA_FLAGS), here with seconds
    instead of 30 minutes: a page that has gone gives its kernel back; one still open keeps it."""
    OUTPUT.mkdir(parents=True, exist_ok=True)
    proc, url = start_voila(ROOT / "apps" / "explorer.ipynb", OUTPUT / "voila-cull.log",
                            flags=("--MappingKernelManager.cull_idle_timeout=4",
                                   "--MappingKernelManager.cull_interval=1"))
    server = psutil.Process(proc.pid)

    def kernels():
        found = []
        for child in server.children(recursive=True):
            try:
                if "ipykernel" in " ".join(child.cmdline()):
                    found.append(child)
            except psutil.Error:            # one that has just ended (a zombie, or gone)
                pass
        return found

    async def visits():
        kept = await DashboardClient.open(url)
        async with await DashboardClient.open(url) as gone:
            assert await gone.wait_for_dashboard("f_m =") and await kept.wait_for_dashboard("f_m =")
        assert len(kernels()) == 2
        deadline = time.time() + 40
        while len(kernels()) > 1 and time.time() < deadline:
            await asyncio.sleep(0.5)
        left = len(kernels())
        kept.close()
        return left
    try:
        assert in_thread(visits) == 1
    finally:
        stop(proc)
