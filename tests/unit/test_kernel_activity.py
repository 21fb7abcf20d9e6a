"""gearlab.serving.managers.LeanMappingKernelManager records a kernel's activity as jupyter-server's own
manager does (what the idle culler goes by), from real kernels' messages."""

import asyncio
import time

from jupyter_server.services.kernels.kernelmanager import AsyncMappingKernelManager

from gearlab.serving.managers import LeanMappingKernelManager
from helpers import in_thread


async def _watch(manager_class) -> dict:
    """Start a kernel under ``manager_class``; what it records while idle, when asked for its
    info (an untracked message), and while running code."""
    manager = manager_class()
    kid = await manager.start_kernel()
    kernel = manager.get_kernel(kid)
    client = kernel.client()
    client.start_channels()
    try:
        await client.wait_for_ready(timeout=60)
        deadline = time.monotonic() + 30
        while kernel.execution_state == "starting" and time.monotonic() < deadline:
            # the manager's IOPub subscription may have joined after the statuses of
            # wait_for_ready's requests (ZeroMQ's slow joiner): ask again, the kernel answers each
            # with a status, and both managers leave "starting" on the first they read
            await client.kernel_info(reply=True, timeout=30)
            await asyncio.sleep(0.2)
        seen = {"after start": kernel.execution_state}
        await asyncio.sleep(0.3)
        idle_since = kernel.last_activity
        await client.kernel_info(reply=True, timeout=30)
        await asyncio.sleep(0.3)
        seen["kernel info counts as activity"] = kernel.last_activity > idle_since
        before = kernel.last_activity
        states = set()

        async def watch():
            while True:
                states.add(kernel.execution_state)
                await asyncio.sleep(0.05)
        watching = asyncio.ensure_future(watch())
        await client.execute("import time; time.sleep(0.6)", reply=True, timeout=30)
        watching.cancel()
        await asyncio.sleep(0.3)
        seen["busy while running"] = "busy" in states
        seen["after running"] = kernel.execution_state
        seen["running counts as activity"] = kernel.last_activity > before
        seen["the manager's last activity"] = manager.last_kernel_activity >= kernel.last_activity
        return seen
    finally:
        client.stop_channels()
        await manager.shutdown_kernel(kid, now=True)


def test_the_lean_manager_records_what_jupyter_servers_own_records():
    lean = in_thread(lambda: _watch(LeanMappingKernelManager))
    own = in_thread(lambda: _watch(AsyncMappingKernelManager))
    assert lean == own
    assert lean == {"after start": "idle", "kernel info counts as activity": False, "busy while running": True,
                    "after running": "idle", "running counts as activity": True,
                    "the manager's last activity": True}


def test_a_page_that_finds_the_pool_refilling_is_not_made_to_wait_for_it():
    """Voila's pool counts a kernel still waiting for its refill (a minute's ``fill_delay``, then
    its preheating) as in the pool, and a page that came meanwhile waited for it (13-58 s where a
    kernel of its own takes 4). Under the lean manager only the ready kernels count, they come
    first (Voila takes the first), and one that failed to start leaves the pool to be refilled."""

    class Pooled(LeanMappingKernelManager):           # as Voila's pool manager subclasses its base
        def get_pool_size(self, notebook_name):
            return len(self._pools.get(notebook_name, []))

        def fill_if_needed(self, notebook_name=None, **_):
            self.refilled.append(notebook_name)

    async def check():
        manager = Pooled()
        manager.refilled = []
        loop = asyncio.get_running_loop()
        refilling, ready, failed = loop.create_future(), loop.create_future(), loop.create_future()
        ready.set_result({"kernel_id": "ready"})
        failed.set_exception(RuntimeError("refused at max_kernels"))
        manager._pools = {"a.ipynb": [refilling, failed, ready], "b.ipynb": [loop.create_future()]}
        sizes = {name: manager.get_pool_size(name) for name in ("a.ipynb", "b.ipynb", "c.ipynb")}
        return sizes, manager._pools["a.ipynb"], (refilling, ready), manager.refilled

    sizes, pool, (refilling, ready), refilled = in_thread(check)
    assert sizes == {"a.ipynb": 1, "b.ipynb": 0, "c.ipynb": 0}
    assert pool == [ready, refilling] and refilled == ["a.ipynb"]


def test_the_lean_manager_starts_every_kernel_hardened_if_it_is_served():
    """Every gearlab server starts its kernels through the lean manager, which loads
    gearlab.serving.kernel at their start: a kernel Voila serves names no versions from its first
    reply (whatever its notebook imports); one the same manager starts outside Voila does."""
    import os

    async def info(served: bool) -> str:
        manager = LeanMappingKernelManager()
        env = {k: v for k, v in os.environ.items() if k not in ("SERVER_SOFTWARE", "VOILA_PREHEAT")}
        kid = await manager.start_kernel(env={**env, "SERVER_SOFTWARE": "voila/test"} if served else env)
        client = manager.get_kernel(kid).client()
        client.start_channels()
        try:
            await client.wait_for_ready(timeout=60)
            reply = await client.kernel_info(reply=True, timeout=30)
            return reply["content"]["implementation_version"]
        finally:
            client.stop_channels()
            await manager.shutdown_kernel(kid, now=True)
    assert in_thread(lambda: info(True)) == ""
    assert in_thread(lambda: info(False)) != ""


def test_a_pool_kernel_is_at_work_until_its_cpu_goes_quiet_or_it_settles(monkeypatch):
    """TurnTakingKernelManager's turn-taking on a fake clock and fake CPU times: a pool kernel
    using its core is at work; one that used less than ``quiet`` CPU s a second over the last
    second has done its preheating; one still busy ``settle`` s after its launch counts as done
    anyway (a kernel that never goes quiet cannot hold the pool back)."""
    from gearlab.serving import managers
    clock, cpu = [100.0], {7: 0.0}
    monkeypatch.setattr(managers.time, "monotonic", lambda: clock[0])
    monkeypatch.setattr(managers, "_cpu_seconds", lambda pid: cpu.get(pid))
    cls = managers.TurnTakingKernelManager
    monkeypatch.setattr(cls, "_at_work", [[7, clock[0], []]])
    manager = cls.__new__(cls)                      # the traits' defaults: quiet 0.05, settle 30
    manager._trait_values = {"quiet": 0.05, "settle": 30.0}

    def tick(seconds, used):
        for _ in range(int(seconds / 0.25)):
            clock[0] += 0.25
            cpu[7] += used * 0.25
            if manager._one_done():
                return True
        return False

    assert not tick(5.0, used=0.9)                  # preheating: a core's worth
    assert tick(2.0, used=0.01) and cls._at_work == []     # quiet over a second: done
    monkeypatch.setattr(cls, "_at_work", [[7, clock[0], []]])
    assert not tick(29.0, used=0.9) and tick(2.0, used=0.9)  # busy past settle: done all the same
    monkeypatch.setattr(cls, "_at_work", [[8, clock[0], []]])
    assert manager._one_done()                      # a kernel gone (no CPU time to read): done


def test_the_culler_never_takes_a_kernel_whose_page_is_being_drawn():
    """A kernel idle past ``cull_idle_timeout`` with no page connected is culled, except while a
    client of its own (Voila's executor drawing its page) has its channels open: then it counts
    as active now. The idleness is set by hand an hour back (no waiting on a clock)."""
    from datetime import timedelta

    from jupyter_server._tz import utcnow
    from traitlets.config import Config

    from gearlab.serving.client import RepollingKernelClient, open_clients

    async def check() -> dict:
        config = Config({"KernelManager": {"client_class": "gearlab.serving.client.RepollingKernelClient"}})
        manager = LeanMappingKernelManager(config=config, cull_idle_timeout=60)
        kid = await manager.start_kernel()
        kernel = manager.get_kernel(kid)
        drawing = kernel.client()                     # as Voila's executor makes its client
        seen = {"a client of the server's class": isinstance(drawing, RepollingKernelClient)}
        drawing.start_channels()
        try:
            await drawing.wait_for_ready(timeout=60)
            seen["open while drawing"] = open_clients(kernel)
            long_ago = utcnow() - timedelta(hours=1)
            kernel.last_activity, kernel.execution_state = long_ago, "idle"
            await manager.cull_kernel_if_idle(kid)
            seen["kept while drawing"] = kid in manager
            seen["active now"] = kernel.last_activity > long_ago
        finally:
            drawing.stop_channels()
        seen["open once drawn"] = open_clients(kernel)
        kernel.last_activity = utcnow() - timedelta(hours=1)
        await manager.cull_kernel_if_idle(kid)
        seen["culled once drawn"] = kid not in manager
        if kid in manager:
            await manager.shutdown_kernel(kid, now=True)
        return seen

    assert in_thread(check) == {"a client of the server's class": True, "open while drawing": 1,
                                "kept while drawing": True, "active now": True, "open once drawn": 0,
                                "culled once drawn": True}


def test_a_status_without_a_parent_header_is_read_as_jupyter_server_reads_it():
    """A kernel may send a message whose parent header is null (the protocol allows an empty
    one; jupyter-server reads a null one as none): both managers' readings record it alike, and
    the lean one does not raise (an exception in the reading would leave its stream unread)."""
    from datetime import timedelta

    from jupyter_server._tz import utcnow

    async def read(manager_class) -> tuple:
        manager = manager_class()
        kid = await manager.start_kernel()
        try:
            kernel = manager.get_kernel(kid)
            msg = kernel.session.msg("status", {"execution_state": "busy"})
            msg["parent_header"] = None
            frames = kernel.session.serialize(msg)
            long_ago = utcnow() - timedelta(hours=1)
            kernel.last_activity, kernel.execution_state = long_ago, "idle"
            kernel._activity_stream._recv_callback(frames)
            return kernel.execution_state, kernel.last_activity > long_ago
        finally:
            await manager.shutdown_kernel(kid, now=True)

    assert in_thread(lambda: read(LeanMappingKernelManager)) == in_thread(lambda: read(AsyncMappingKernelManager))


def test_a_message_the_lean_reading_cannot_read_is_skipped_and_the_next_ones_are_read():
    """An exception in an activity stream's callback leaves every later message unread (pyzmq's
    ZMQStream): the lean reading logs a message it cannot read and goes on with the next."""
    from datetime import timedelta

    from jupyter_server._tz import utcnow

    async def read() -> tuple:
        manager = LeanMappingKernelManager()
        kid = await manager.start_kernel()
        try:
            kernel = manager.get_kernel(kid)
            kernel._activity_stream._recv_callback([b"not a message"])
            status = kernel.session.msg("status", {"execution_state": "busy"},
                                        parent=kernel.session.msg("execute_request", {}))
            long_ago = utcnow() - timedelta(hours=1)
            kernel.last_activity = long_ago
            kernel._activity_stream._recv_callback(kernel.session.serialize(status))
            return kernel.execution_state, kernel.last_activity > long_ago
        finally:
            await manager.shutdown_kernel(kid, now=True)

    assert in_thread(read) == ("busy", True)


def test_a_kernel_listed_before_it_is_ready_counts_once_against_max_kernels():
    """jupyter-server lists a kernel before it is ready: a page coming meanwhile must see one
    kernel, not two, and the cap refuses only past it (it said 65 of 40 under a flood)."""
    from tornado.web import HTTPError

    async def run():
        manager = LeanMappingKernelManager(max_kernels=2)
        first = asyncio.ensure_future(manager.start_kernel())
        while not manager.list_kernel_ids():
            await asyncio.sleep(0.01)
        listed_before_ready = not first.done()
        second = await manager.start_kernel()
        await first
        try:
            await manager.start_kernel()
            refused = None
        except HTTPError as exc:
            refused = exc
        ids = set(manager.list_kernel_ids())
        await manager.shutdown_all()
        return listed_before_ready, second in ids and first.result() in ids, refused

    listed_before_ready, both, refused = in_thread(run)
    assert listed_before_ready and both
    assert refused is not None and refused.status_code == 503 and "keeps 2 pages running" in refused.reason
