"""A kernel as Voila serves it (SERVER_SOFTWARE=voila/…), started as gearlab's servers start
every kernel (gearlab.serving.kernel.KERNEL_ARGUMENTS): an exception in a widget callback reaches
the page as one line, never a traceback with server paths, and kernel_info names no versions; the
same kernel outside Voila is left alone, and importing gearlab changes nothing in a kernel."""

import os

import nbformat
import pytest

from gearlab.serving.kernel import KERNEL_ARGUMENTS
from helpers import execute_notebook

CELLS = ["""import gearlab.ui, ipywidgets as W
b = W.Button()
def boom(_):
    raise RuntimeError('secret /srv/path')
b.on_click(boom)
b.click()""",
         """k = get_ipython().kernel
print('VERSION', repr(k.kernel_info['implementation_version']), repr(k.kernel_info['language_info']['version']),
      repr(k.kernel_info['banner'].strip()))"""]


SERVED = {"a page": ("SERVER_SOFTWARE", "voila/test"), "the pool": ("VOILA_PREHEAT", "True"), None: None}


def _outputs(monkeypatch, served, started=KERNEL_ARGUMENTS):
    for name in ("SERVER_SOFTWARE", "VOILA_PREHEAT"):
        monkeypatch.delenv(name, raising=False)
    if served:
        monkeypatch.setenv(*SERVED[served])
    nb = execute_notebook(nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell(c) for c in CELLS]), 120,
                          extra_arguments=started)
    return [" ".join(str(o.get(k, "")) for k in ("text", "traceback", "ename", "evalue")) for o in nb.cells[0].outputs], \
        "".join(o.get("text", "") for o in nb.cells[1].outputs)


@pytest.mark.parametrize("served", list(SERVED))
def test_a_served_kernel_sends_no_traceback_or_versions(monkeypatch, served):
    """Served as a page's kernel, or as one of the pool's (whose page's environment comes after
    its start), it is hardened from its start; outside Voila it is not."""
    first, second = _outputs(monkeypatch, served)
    text = " ".join(first)
    if served:
        assert "something went wrong here (RuntimeError)" in text
        assert "secret" not in text and "Traceback" not in text and ".py" not in text
        assert "VERSION '' '' ''" in second
    else:
        assert "secret /srv/path" in text                         # a notebook user sees their error
        assert "VERSION ''" not in second


def test_importing_gearlab_changes_nothing_in_a_kernel(monkeypatch):
    """Hardening is the server's doing at a kernel's start: a kernel started otherwise that
    imports gearlab.ui keeps its tracebacks and versions, served or not."""
    first, second = _outputs(monkeypatch, "a page", started=())
    assert "secret /srv/path" in " ".join(first) and "VERSION ''" not in second


def test_a_served_kernel_gets_the_memory_cap_the_server_sets():
    """GEARLAB_KERNEL_MEMORY (a class server's: 1500M) caps a served kernel's data size: an
    allocation past it is a MemoryError in that kernel, one under it works; a bad size is refused
    naming the variable; outside Voila nothing is capped."""
    import subprocess
    import sys
    code = ("from gearlab.serving import kernel\nkernel.load_ipython_extension(None)\nimport numpy\n"   # its start
            "a = numpy.ones(20_000_000)\n"                          # 160 MB: fine
            "try:\n    numpy.empty(400_000_000)\nexcept MemoryError:\n    print('REFUSED')\n"   # 3.2 GB
            "else:\n    print('ALLOWED')\n")

    def run(**env):
        import os
        return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120,
                              env={**{k: v for k, v in os.environ.items()
                                      if k not in ("SERVER_SOFTWARE", "VOILA_PREHEAT")}, **env})
    for name, value in filter(None, SERVED.values()):                # a page's kernel, the pool's
        served = run(**{name: value}, GEARLAB_KERNEL_MEMORY="1500M")
        assert served.stdout.strip() == "REFUSED", (name, served.stderr[-500:])
    assert run(GEARLAB_KERNEL_MEMORY="1500M").stdout.strip() == "ALLOWED"
    bad = run(SERVER_SOFTWARE="voila/test", GEARLAB_KERNEL_MEMORY="lots")
    assert bad.returncode != 0 and "GEARLAB_KERNEL_MEMORY = 'lots'" in bad.stderr


def test_preheat_loads_the_page_at_the_lowest_priority_and_leaves_the_kernel_at_its_own():
    """A kernel of the pool loads the widgets, scipy's signal package and the solver in a thread at
    nice 19 (so that a refilling pool yields to students' kernels); the kernel itself keeps its
    priority, and importing gearlab.ui alone loads none of it."""
    import subprocess
    import sys
    script = """
import os, sys
import gearlab
from gearlab.serving import kernel as serve
heavy = ("gearlab.ui.dashboard", "gearlab.ui.noise", "gearlab.ui.question", "scipy.signal", "bqplot")
before = [m for m in heavy if m in sys.modules]
seen = []
gearlab.warmup = lambda: seen.append(os.getpriority(os.PRIO_PROCESS, 0))
serve.preheat()
print(before, seen, os.getpriority(os.PRIO_PROCESS, 0), [m for m in heavy if m not in sys.modules])
"""
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr[-2000:]
    assert out.stdout.split() == ["[]", "[19]", "0", "[]"]


def test_a_preheated_kernel_takes_its_students_request_from_voilas_socket(monkeypatch):
    """gearlab.serving.kernel.wait_for_request reads the request Voila's own handler hands a preheated
    kernel (voila.request_info_handler, as Voila's app routes it), without importing Voila into
    the kernel; with no server to answer it warns and the page keeps its defaults."""
    import asyncio
    import json
    import threading
    import uuid

    from tornado.web import Application
    from voila.request_info_handler import RequestInfoSocketHandler

    from gearlab.serving import kernel as serve
    from serving import free_port

    kernel_id, port = str(uuid.uuid4()), free_port()
    monkeypatch.setenv("VOILA_PREHEAT", "True")
    monkeypatch.setenv("VOILA_KERNEL_ID", kernel_id)
    monkeypatch.setenv("VOILA_APP_PORT", str(port))
    monkeypatch.setenv("VOILA_SERVER_URL", "/base/")
    monkeypatch.delenv("QUERY_STRING", raising=False)
    with pytest.warns(UserWarning, match="no request from ws://127.0.0.1"):
        serve.wait_for_request()                        # nobody listening
    assert "QUERY_STRING" not in os.environ

    ready, stop = threading.Event(), {}

    def server():
        async def main():
            app = Application([(r"/base/voila/query/(?P<kernel_id>\w+-\w+-\w+-\w+-\w+)", RequestInfoSocketHandler)])
            listening = app.listen(port, "127.0.0.1")
            stop["event"], stop["loop"] = asyncio.Event(), asyncio.get_running_loop()
            RequestInfoSocketHandler.send_updates({"kernel_id": kernel_id, "payload": json.dumps(
                {"QUERY_STRING": "preset=unity&random_error=true", "SERVER_PORT": str(port)})})
            ready.set()
            await stop["event"].wait()
            listening.stop()
        asyncio.run(main())

    thread = threading.Thread(target=server)
    thread.start()
    try:
        assert ready.wait(10)
        serve.wait_for_request()
        assert os.environ["QUERY_STRING"] == "preset=unity&random_error=true"
        assert os.environ["SERVER_PORT"] == str(port)
    finally:
        stop["loop"].call_soon_threadsafe(stop["event"].set)
        thread.join(10)


# -- crafted widget messages to a served explorer: no traceback reaches the page ---------------

#: a cell added to the explorer: a button whose callback raises, one that warns, one that
#: starts a thread that raises (what a page can make a kernel do with a click)
_TRAPS = """import threading, warnings
import ipywidgets as W
def boom(_):
    raise RuntimeError('secret /srv/boom.py')
traps = [W.Button(description=d) for d in ('boom', 'warn', 'thread')]
traps[0].on_click(boom)
traps[1].on_click(lambda _: warnings.warn('secret /srv/warn.py'))
traps[2].on_click(lambda _: threading.Thread(target=lambda: 1 / 0, name='trap').start())
display(W.HBox(traps))"""


@pytest.fixture(scope="module")
def served_explorer(tmp_path_factory):
    """(base URL, Voila's log) of the explorer, plus :data:`_TRAPS`, served as ``make app`` does."""
    import pathlib

    from serving import start_voila, stop
    root = pathlib.Path(__file__).resolve().parents[2]
    folder = tmp_path_factory.mktemp("served")
    nb = nbformat.read(root / "apps" / "explorer.ipynb", as_version=4)
    nb.cells.append(nbformat.v4.new_code_cell(_TRAPS))
    nbformat.write(nb, folder / "explorer.ipynb")
    log = folder / "voila.log"
    # ipykernel pipes a kernel's stderr descriptor to the page except under pytest, which it
    # recognises by this variable: without it the kernel is the one a class gets
    os.environ.pop("PYTEST_CURRENT_TEST", None)
    proc, url = start_voila(folder / "explorer.ipynb", log, env={"NUMBA_CACHE_DIR": str(root / ".numba-cache")}
                            if (root / ".numba-cache").is_dir() else None, timeout=120)
    yield url, log
    stop(proc)


def _crafted(c):
    """(name, coroutine function sending it, what the server's log must then hold, whether the
    page gets the one-line notice) for each kind of message a page can craft."""
    speed = c.find("FloatSliderModel", description="speed (rpm)")
    preset = c.find("DropdownModel", description="preset")
    boom, warn, thread = (c.find("ButtonModel", description=d) for d in ("boom", "warn", "thread"))
    assert None not in (speed, preset, boom, warn, thread)

    def update(model, state, **extra):
        return lambda: c._send({"comm_id": model, "data": {"method": "update", "state": state,
                                                             "buffer_paths": [], **extra}}, "comm_msg")

    def raw(content, kind="comm_msg"):
        return lambda: c._send(content, kind)
    click = {"method": "custom", "content": {"event": "click"}}
    return [
        ("a wrong-type value to the speed slider", update(speed, {"value": "DROP TABLE"}), "TraitError", True),
        ("an out-of-range value", update(speed, {"value": 1e12}), None, False),
        ("an unknown trait", update(speed, {"no_such_trait": 3}), None, False),
        ("an index past the preset's options", update(preset, {"index": 99}), "TraitError", True),
        ("a state that is not a table", update(speed, "DROP TABLE"), "Traceback", True),
        ("a buffer path with no buffer", update(speed, {"value": 3000}, buffer_paths=[["value"]]), None, False),
        ("a message without a method", raw({"comm_id": speed, "data": {}}), "Traceback", True),
        ("a comm message without a comm", raw({"data": {"method": "update"}}), "Exception in message handler", False),
        ("a widget the kernel does not have", raw({"comm_id": "x" * 32, "target_name": "jupyter.widget",
                                                   "data": {"state": {"_model_name": "NoSuchModel"}}}, "comm_open"),
         "Exception opening comm", False),
        ("a comm target the kernel does not have", raw({"comm_id": "y" * 32, "target_name": "no.such", "data": {}},
                                                       "comm_open"), "No such comm target", False),
        ("a click on a button whose callback raises", raw({"comm_id": boom, "data": click}), "secret /srv/boom.py", True),
        ("a click on a button that warns", raw({"comm_id": warn, "data": click}), "secret /srv/warn.py", False),
        ("a click that starts a thread that raises", raw({"comm_id": thread, "data": click}), "ZeroDivisionError",
         False),
    ]


def test_no_crafted_widget_message_gets_a_traceback_to_the_page(served_explorer):
    """Every kind of message a page can craft to a served explorer (issue 32's red team): the
    page gets at most the one line naming the exception's type, never a traceback, a server
    path or the exception's text; the server's log gets the traceback."""
    import asyncio
    import time

    from client import DashboardClient
    from helpers import in_thread
    from gearlab._hardening import NOTICE

    url, log = served_explorer

    async def attack():
        seen = {}
        async with await DashboardClient.open(url, timeout=300) as c:
            assert await c.wait_for_dashboard("f_m =", timeout=300)
            for name, send, logged, notice in _crafted(c):
                start, mark = len(c.outputs), log.stat().st_size
                sent = await send()
                assert await c._until(lambda: sent in c._idle, 30), name
                deadline = time.monotonic() + 10                # a thread's error comes after idle
                while logged and logged not in log.read_text()[mark:] and time.monotonic() < deadline:
                    await asyncio.sleep(0.2)
                await asyncio.sleep(0.5)
                lines = [line for o in c.outputs[start:] for line in
                         (o["content"].get("text", "") + "\n".join(o["content"].get("traceback", []))).splitlines()]
                seen[name] = lines, log.read_text()[mark:]
                assert logged is None or logged in seen[name][1], (name, seen[name][1][-2000:])
                if name == "an out-of-range value":
                    assert c.value(c.find("FloatSliderModel", description="speed (rpm)")) == 35000   # clamped
                if notice:
                    assert len(lines) == 1 and lines[0].startswith(NOTICE.split("(")[0]), (name, lines)
                else:
                    assert lines == [], (name, lines)
        return seen

    seen = in_thread(attack)
    page = "\n".join(line for lines, _ in seen.values() for line in lines)
    for leak in ("Traceback", "secret", ".py", "/work", "/srv", "File \""):
        assert leak not in page, leak
    assert "TraitError" in page and "RuntimeError" in page           # the type is named
