"""The server's end of a page's kernel websocket, metered: one page cannot flood its kernel and
the server that carries every student's messages. A server-side module (it subclasses
jupyter-server's connection, which a kernel never imports); the served settings name it
(:mod:`gearlab.serving.settings`)."""

from __future__ import annotations

import time
from collections import deque

from jupyter_server.services.kernels.connection.channels import ZMQChannelsWebsocketConnection
from tornado.ioloop import IOLoop
from traitlets import Float, Int

__all__ = ["MeteredConnection"]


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
