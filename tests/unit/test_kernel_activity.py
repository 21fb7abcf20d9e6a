"""gearlab.serving.managers: the kernel managers' cap, culler, pool and turns, on real kernels
(and the turns on a fake clock)."""

import asyncio

from gearlab.serving.managers import CappedKernelManager
from helpers import in_thread


def test_a_page_that_finds_the_pool_refilling_is_not_made_to_wait_for_it():
    """Voila's pool counts a kernel still waiting for its refill (a minute's ``fill_delay``, then
    its preheating) as in the pool, and a page that came meanwhile waited for it (13-58 s where a
    kernel of its own takes 4). Under the capped manager only the ready kernels count, they come
    first (Voila takes the first), and one that failed to start leaves the pool to be refilled."""

    class Pooled(CappedKernelManager):           # as Voila's pool manager subclasses its base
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


def test_the_capped_manager_starts_every_kernel_hardened_if_it_is_served():
    """Every gearlab server starts its kernels through the capped manager, which loads
    gearlab.serving.kernel at their start: a kernel Voila serves names no versions from its first
    reply (whatever its notebook imports); one the same manager starts outside Voila does."""
    import os

    async def info(served: bool) -> str:
        manager = CappedKernelManager()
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
        manager = CappedKernelManager(config=config, cull_idle_timeout=60)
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


def test_a_kernel_listed_before_it_is_ready_counts_once_against_max_kernels():
    """jupyter-server lists a kernel before it is ready: a page coming meanwhile must see one
    kernel, not two, and the cap refuses only past it (it said 65 of 40 under a flood). The
    first kernel is held between its listing and its readiness (a slow start on a busy machine),
    so that the second page comes in that window every time."""
    from tornado.web import HTTPError

    class Held(CappedKernelManager):
        gate: asyncio.Event | None = None

        async def _finish_kernel_start(self, kernel_id):
            if self.gate is None:                        # (the first kernel only)
                self.gate = asyncio.Event()
                await self.gate.wait()
            await super()._finish_kernel_start(kernel_id)

    async def run():
        manager = Held(max_kernels=2)
        first = asyncio.ensure_future(manager.start_kernel())
        while not manager.list_kernel_ids():
            await asyncio.sleep(0.01)
        listed_before_ready = not first.done()
        second = await manager.start_kernel()
        manager.gate.set()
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
    assert listed_before_ready and both, (listed_before_ready, both)
    assert refused is not None and refused.status_code == 503 and "keeps 2 pages running" in refused.reason
