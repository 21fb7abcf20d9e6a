"""The kernel managers of gearlab's servers: :class:`CappedKernelManager` (every server's: a cap
on its kernels, a culler that never takes the kernel of a page being drawn, a pool that never
makes a page wait for its refill, each kernel started hardened) and
:class:`TurnTakingKernelManager` (a class server's kernels: the pool preheats a few at a time).
A server-side module: the settings name them (:mod:`gearlab.serving.settings`)."""

from __future__ import annotations

import asyncio
import os
import time
import uuid

from jupyter_server._tz import utcnow
from jupyter_server.services.kernels.kernelmanager import AsyncMappingKernelManager, ServerKernelManager
from tornado.web import HTTPError
from traitlets import Float, Int, Set

from .client import open_clients
from .kernel import KERNEL_ARGUMENTS

__all__ = ["TurnTakingKernelManager", "CappedKernelManager"]


def _cpu_seconds(pid: int) -> float | None:
    """The CPU time process ``pid`` has used (user and system), s; None if it is gone (or this
    system has no ``/proc``)."""
    try:
        with open(f"/proc/{pid}/stat") as stat:
            fields = stat.read().rsplit(")", 1)[1].split()
    except (OSError, IndexError):
        return None
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


class TurnTakingKernelManager(ServerKernelManager):
    """jupyter-server's kernel manager, whose pool kernels preheat one at a time.

    Voila refills its pool all at once a minute after a class has come: twenty kernels starting
    and preheating together took 1.3-1.9 of the two cores for 40 s, and a student's kernel, one
    session among twenty, answered in 0.5-0.7 s instead of 0.05 (measured on 2 cores). So a
    kernel of the pool (Voila's ``VOILA_PREHEAT``) launches only once fewer than ``turns`` of the
    pool kernels launched before it are still at work: a pool kernel is at work until it has used
    less than ``quiet`` s of CPU over a second (preheated, it waits for its student) or ``settle``
    s have passed since its launch. A refill then takes one core at most,
    its kernels ready one after another, the first within seconds; the kernel a student's page
    asks for when the pool is empty launches at once.
    """

    turns = Int(0, config=True, help="pool kernels preheating at once (0: a quarter of the cores, at least one)")
    settle = Float(30.0, config=True, help="the longest a pool kernel counts as at work after its launch, s")
    quiet = Float(0.05, config=True, help="CPU seconds a second below which a pool kernel has done its work")
    _launching: asyncio.Lock | None = None         # one pool kernel's turn awaited at a time, shared by the server
    _at_work: list = []                           # [pid, launched, [(when, CPU s) over the last second]]

    async def _async_launch_kernel(self, kernel_cmd, **kw):
        cls = TurnTakingKernelManager
        if kw.get("env", {}).get("VOILA_PREHEAT") != "True":
            await super()._async_launch_kernel(kernel_cmd, **kw)
        else:
            if cls._launching is None:
                cls._launching = asyncio.Lock()
            async with cls._launching:
                turns = self.turns or max(1, (os.cpu_count() or 1) // 4)
                while len(cls._at_work) >= turns and not self._one_done():
                    await asyncio.sleep(0.25)
                await super()._async_launch_kernel(kernel_cmd, **kw)
                cls._at_work.append([getattr(self.provisioner, "pid", None), time.monotonic(), []])

    def _one_done(self) -> bool:
        """Look at the pool kernels at work once more; True if one of them has done its work."""
        now, before = time.monotonic(), len(TurnTakingKernelManager._at_work)
        kept = []
        for pid, launched, seen in TurnTakingKernelManager._at_work:
            cpu = _cpu_seconds(pid) if pid is not None else None
            seen.append((now, cpu))
            while now - seen[0][0] > 1.0:
                seen.pop(0)
            done = cpu is None or now - launched > self.settle or (
                now - seen[0][0] >= 0.75 and cpu - seen[0][1] < self.quiet * (now - seen[0][0]))
            if not done:
                kept.append([pid, launched, seen])
        TurnTakingKernelManager._at_work = kept
        return len(kept) < before


class CappedKernelManager(AsyncMappingKernelManager):
    """jupyter-server's manager of a server's kernels, with a cap on them.

    The idle culler takes a kernel no page is connected to once it has been idle for
    ``cull_idle_timeout``, but never one whose page Voila is still drawing
    (:meth:`cull_kernel_if_idle`).

    Every kernel starts with :data:`gearlab.serving.kernel.KERNEL_ARGUMENTS`: hardened if it is
    served (no tracebacks or versions sent to its page, its memory capped).

    ``max_kernels`` caps the kernels the server keeps (each page Voila renders starts one, ~250
    MB): a page opened past the cap takes the place of the kernel whose page was closed longest
    ago (the culler would keep it for ``cull_idle_timeout``), and with every kernel's page still
    open it is refused with a message saying so. Kernels no page has ever connected to (Voila's
    preheated pool) are never taken.
    """

    max_kernels = Int(0, config=True, help="kernels kept at most (0: no cap); past it a new page takes the "
                                           "kernel of the page closed longest ago, or is refused")
    _had_page = Set()                               # ids of the kernels a page has connected to

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self._starting: set = set()                 # ids of the kernels being started
        self._leaving: set = set()                  # ids of the kernels being shut down for a new page
        if hasattr(type(self), "get_pool_size"):
            # Voila's pool manager subclasses this one, so its methods would come first: an
            # instance's attribute comes before both
            self.get_pool_size = self._ready_pool_size

    def _ready_pool_size(self, notebook_name: str) -> int:
        """The preheated kernels of ``notebook_name``'s pool ready now, put first in the pool.

        Voila counts a kernel still waiting for its refill (``fill_delay``, then its turn and
        its preheating) as in the pool, and a page that comes meanwhile waits for it: 13-58 s
        under load where a kernel of its own takes 4. Counting only the ready ones gives such a
        page a kernel of its own at once, and Voila takes the first of the pool, now a ready one.
        A kernel that failed to start (refused at ``max_kernels``) leaves the pool, so that the
        next refill replaces it.
        """
        pool = self._pools.get(notebook_name, [])
        failed = [t for t in pool if t.done() and (t.cancelled() or t.exception() is not None)]
        for task in failed:
            pool.remove(task)
            self.log.warning("gearlab: a kernel of %s's pool did not start: %s", notebook_name,
                             "cancelled" if task.cancelled() else task.exception())
        if failed:
            self.fill_if_needed(notebook_name=notebook_name)
        pool.sort(key=lambda task: not task.done())          # (stable: in their order otherwise)
        return sum(task.done() for task in pool)

    def notify_connect(self, kernel_id: str) -> None:
        """Notice a page connecting to kernel ``kernel_id``."""
        super().notify_connect(kernel_id)
        self._had_page.add(kernel_id)

    async def start_kernel(self, *args, **kwargs) -> str:
        """Start a kernel (jupyter-server's, hardened), first shutting down the one whose page
        was closed longest ago if the server already keeps ``max_kernels``; return its id.

        Kernels still starting count, and one already being shut down for another page does not,
        so that pages that come together cannot pass the cap.

        Raises
        ------
        tornado.web.HTTPError
            503, if the server keeps ``max_kernels`` and every one of them has a page open.
        """
        self._had_page &= set(self.list_kernel_ids())        # (those shut down since)
        if kwargs.get("kernel_id") in self:                   # (an existing kernel: jupyter-server's to reuse)
            return await super().start_kernel(*args, **kwargs)
        oldest = None
        kernel_id = kwargs.setdefault("kernel_id", str(uuid.uuid4()))
        # a kernel is listed before it is ready (and before start_kernel returns): counted once
        kept = len((set(self.list_kernel_ids()) | self._starting) - self._leaving)
        if self.max_kernels and kept >= self.max_kernels:
            closed = [k for k in self.list_kernel_ids()
                      if k in self._had_page and k not in self._leaving and not self._kernel_connections.get(k)]
            if not closed:
                message = (f"Too many pages open: this server keeps {kept} page{'s' * (kept > 1)} running at once and "
                           f"every one is still open. Close a tab of this course you no longer need, or wait a "
                           f"few minutes, then reload this page.")
                self.log.warning("gearlab: a page refused, %d kernels with their pages open (max_kernels)", kept)
                raise HTTPError(503, message, reason=message)           # (Voila's error page shows the reason)
            oldest = min(closed, key=lambda k: self._kernels[k].last_activity)
            self._leaving.add(oldest)
        self._starting.add(kernel_id)
        try:
            if oldest is not None:
                self.log.info("gearlab: %d kernels (max_kernels): shutting down %s, its page closed", kept, oldest)
                try:
                    await self.shutdown_kernel(oldest)
                finally:
                    self._leaving.discard(oldest)
            kwargs["extra_arguments"] = [*kwargs.get("extra_arguments", []), *KERNEL_ARGUMENTS]   # hardened
            return await super().start_kernel(*args, **kwargs)
        finally:
            self._starting.discard(kernel_id)

    async def cull_kernel_if_idle(self, kernel_id: str) -> None:
        """Shut kernel ``kernel_id`` down if jupyter-server's culler would (no page connected,
        not busy, idle for ``cull_idle_timeout``), unless Voila is drawing a page of it: then it
        is active now, and its page has the whole timeout to connect once drawn.

        Voila's executor runs the page's cells over sockets of its own (a kernel client,
        :func:`gearlab.serving.client.open_clients`), which the count of connections (the
        pages' websockets) does not see, so that the culler otherwise keeps a page being drawn
        only while the status messages it has read say the kernel is busy: not between cells,
        nor past a busy status it missed (2 minutes took the kernel of lesson 10's page mid-draw).
        """
        kernel = self._kernels.get(kernel_id)
        if kernel is not None and open_clients(kernel):
            kernel.last_activity = utcnow()
            return
        await super().cull_kernel_if_idle(kernel_id)
