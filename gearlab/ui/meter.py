"""The server's end of a page's kernel websocket, metered: one page cannot flood its kernel and
the server that carries every student's messages. A server-side module (it subclasses
jupyter-server's connection, which a kernel never imports); the served settings name it
(``gearlab.ui.serve.VOILA_FLAGS``, ``apps/voila.json``, the hub's single-user servers)."""

from __future__ import annotations

import asyncio
import math
import time
from collections import deque

from jupyter_server.services.kernels.connection.channels import ZMQChannelsWebsocketConnection
from jupyter_server._tz import utcnow
from jupyter_server.services.kernels.kernelmanager import AsyncMappingKernelManager, ServerKernelManager
from tornado.ioloop import IOLoop
from traitlets import Float, Int

__all__ = ["MeteredConnection", "YieldingKernelManager", "LeanMappingKernelManager"]


class MeteredConnection(ZMQChannelsWebsocketConnection):
    """The server's end of a page's kernel websocket, passing on at most ``rate`` messages a
    second from the page (after a burst of ``burst``), in order; a page that sends faster waits,
    and past ``queue`` messages waiting the newest are dropped (and the log says so).

    A browser's widgets send one change at a time and wait for the kernel, so a student never
    meets the meter; a page scripted to send as fast as the protocol allows would otherwise have
    its kernel and the one server process that carries every student's messages spend their time on
    it. (The server's own IOPub rate limit counts the other way, and is reset by every idle
    kernel.)
    """

    rate = Float(20.0, config=True, help="messages a second a page may send its kernel, sustained")
    burst = Int(20, config=True, help="messages a page may send at once (Voila's page sends 4 as it opens; a "
                                      "browser's widget, one pending at a time, 11 for 60 quick key presses)")
    queue = Int(1000, config=True, help="messages kept waiting before the newest are dropped")

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self._tokens = float(self.burst)
        self._filled = time.monotonic()
        self._waiting: deque = deque()
        self._dropped = 0

    def _refill(self) -> None:
        now = time.monotonic()
        self._tokens = min(float(self.burst), self._tokens + (now - self._filled) * self.rate)
        self._filled = now

    def handle_incoming_message(self, incoming_msg) -> None:
        """Pass the page's message on now if the meter allows, else queue it (or drop it)."""
        self._refill()
        if not self._waiting and self._tokens >= 1.0:
            self._tokens -= 1.0
            super().handle_incoming_message(incoming_msg)
            return
        if len(self._waiting) >= self.queue:
            if not self._dropped:
                self.log.warning("a page sends its kernel more than %g messages a second: dropping", self.rate)
            self._dropped += 1
            return
        self._waiting.append(incoming_msg)
        if len(self._waiting) == 1:
            self._schedule()

    def _schedule(self) -> None:
        IOLoop.current().call_later(max(0.0, (1.0 - self._tokens) / self.rate), self._drain)

    def _drain(self) -> None:
        if not self._waiting:                     # (disconnected meanwhile)
            return
        self._refill()
        while self._waiting and self._tokens >= 1.0:
            self._tokens -= 1.0
            super().handle_incoming_message(self._waiting.popleft())
        if self._waiting:
            self._schedule()

    def disconnect(self) -> None:
        """The page has gone: what it still had waiting is dropped with it (passed on later, it
        would only make its kernel compute for no one)."""
        self._waiting.clear()
        super().disconnect()


class YieldingKernelManager(ServerKernelManager):
    """jupyter-server's kernel manager, whose kernels yield the cores to the server and start one
    at a time.

    Linux shares the cores out per session (autogroups), and every kernel is a session of its
    own. Voila refills its pool all at once a minute after a class has come: twenty kernels
    starting together (some 2.5 s of a core each) left the one server process that carries
    every student's messages a twenty-first of the machine, and it answered nothing for up to
    17 s (measured on 2 cores). So each kernel's session is given the lowest priority when it
    starts (``/proc/<pid>/autogroup``, which a process may always raise for its own user), and
    kernels are launched one at a time, each ``pace`` seconds after the last one's launch ended
    (a launch delayed on a busy machine does not bring the next one closer): kernels share the
    cores among themselves, the server takes what it needs first, and a refill is a few starts at
    a time. Where there are no autogroups only the pacing applies.
    """

    pace = Float(1.0, config=True, help="seconds from one kernel's launch to the next one's, on this server")
    _launching: asyncio.Lock | None = None            # one launch at a time, shared by the server's kernels
    _launched = -math.inf                             # when the last launch ended (the loop's clock)

    async def _async_launch_kernel(self, kernel_cmd, **kw):
        cls, loop = YieldingKernelManager, IOLoop.current()
        if cls._launching is None:
            cls._launching = asyncio.Lock()
        async with cls._launching:
            await asyncio.sleep(max(0.0, cls._launched + self.pace - loop.time()))
            await super()._async_launch_kernel(kernel_cmd, **kw)
            cls._launched = loop.time()
        pid = getattr(self.provisioner, "pid", None)
        try:
            with open(f"/proc/{pid}/autogroup", "w") as group:
                group.write("19")
        except OSError as exc:                      # no autogroups here, or the kernel already gone
            self.log.debug("gearlab: kernel %s keeps its priority (%s)", pid, exc)


class LeanMappingKernelManager(AsyncMappingKernelManager):
    """jupyter-server's manager of a server's kernels, reading a kernel's activity (what the idle
    culler goes by) from the headers of its IOPub messages alone.

    The server reads every message each kernel publishes to record when it was last active and
    whether it is busy; jupyter-server's own reading checks each message's signature and parses
    its dates, and parses a status message twice. With twenty students it was the largest share
    of the one server process's time after relaying the messages themselves (30 % with two
    pages sending changes nonstop, measured with py-spy). Here the header, the parent's header
    and a status message's content are unpacked and nothing else; what is recorded, and when, is
    jupyter-server's (``untracked_message_types``, a busy kernel active throughout, a status
    after start read as idle).
    """

    def start_watching_activity(self, kernel_id: str) -> None:
        """Record the activity of kernel ``kernel_id`` from its IOPub messages."""
        kernel = self._kernels[kernel_id]
        kernel.reason = ""
        kernel.last_activity = utcnow()
        kernel._activity_stream = kernel.connect_iopub()
        session = kernel.session

        def record_activity(msg_list: list) -> None:
            _, parts = session.feed_identities(msg_list)      # signature, header, parent, metadata, content
            msg_type = session.unpack(parts[1]).get("msg_type")
            parent_type = session.unpack(parts[2]).get("msg_type")
            if self.track_message_type(msg_type) or self.track_message_type(parent_type) \
                    or kernel.execution_state == "busy":
                self.last_kernel_activity = kernel.last_activity = utcnow()
            if msg_type == "status":
                state = session.unpack(parts[4])["execution_state"]
                if self.track_message_type(parent_type):
                    kernel.execution_state = state
                elif kernel.execution_state == "starting" and state != "starting":
                    kernel.execution_state = "idle"

        kernel._activity_stream.on_recv(record_activity)
