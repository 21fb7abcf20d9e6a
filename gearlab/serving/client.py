"""The kernel client of gearlab's servers, tests and lesson runner: jupyter_client's, except that
a wait for a kernel's message looks at the socket again every :data:`REPOLL` s, and that a
kernel manager knows whether a client of its kernel is open (:func:`open_clients`: in a server,
Voila drawing a page). A server-side module: the settings name it (:mod:`gearlab.serving.settings`)."""

from __future__ import annotations

import time
import weakref
from queue import Empty

from jupyter_client.asynchronous import AsyncKernelClient
from jupyter_client.channels import AsyncZMQSocketChannel
from traitlets import Type

__all__ = ["REPOLL", "RepollingKernelClient", "open_clients"]

#: the longest a wait for a kernel's message goes without looking at the socket again, s
REPOLL = 1.0

_CLIENTS: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()   # kernel manager -> its started clients


def open_clients(manager: object) -> int:
    """How many clients that kernel manager ``manager`` made (``manager.client()``, of
    :class:`RepollingKernelClient`) have their channels open now.

    In a server that is Voila drawing a page of the kernel: its executor is such a client from
    the kernel's start until the page's last cell has run, and it talks to the kernel over
    sockets of its own, which jupyter-server's count of a kernel's connections (its websockets)
    does not see."""
    return sum(bool(client.channels_running) for client in _CLIENTS.get(manager, ()))


class _RepollingChannel(AsyncZMQSocketChannel):
    """A kernel channel whose waits look at the socket again every :data:`REPOLL` seconds."""

    async def get_msg(self, timeout: float | None = None) -> dict:
        """The next message, waiting up to ``timeout`` s (None: as long as it takes).

        Raises
        ------
        queue.Empty
            When none came within ``timeout``.
        """
        deadline = None if timeout is None else time.monotonic() + timeout
        while True:
            left = REPOLL if deadline is None else min(REPOLL, max(0.0, deadline - time.monotonic()))
            try:
                return await super().get_msg(timeout=left)
            except Empty:
                if deadline is not None and time.monotonic() >= deadline:
                    raise


class RepollingKernelClient(AsyncKernelClient):
    """The kernel client of gearlab's servers and notebook tests: jupyter_client's, except that a
    wait for a kernel's reply or output looks at the socket again at least every
    :data:`REPOLL` s.

    The wait of an asyncio ZeroMQ socket is woken by an edge-triggered descriptor, and a missed
    edge leaves a message that has arrived unread until the wait's own timeout: in fresh-clone
    test runs a lesson page waited forever (Voila waits for a cell without a timeout) and a
    notebook run waited out its whole cell time limit, each time with the kernel idle, its reply
    sent. Looking again costs a timer a second; a missed wake-up then costs under a second.

    A client whose channels are started counts among its kernel manager's :func:`open_clients`
    until they are stopped (or the client is gone).
    """

    shell_channel_class = Type(_RepollingChannel)
    iopub_channel_class = Type(_RepollingChannel)
    stdin_channel_class = Type(_RepollingChannel)
    control_channel_class = Type(_RepollingChannel)

    def start_channels(self, *args, **kwargs) -> None:
        """Start the channels (jupyter_client's), and count among the :func:`open_clients` of
        the kernel manager that made this client (its ``parent``), if one did."""
        super().start_channels(*args, **kwargs)
        if self.parent is not None:
            _CLIENTS.setdefault(self.parent, weakref.WeakSet()).add(self)
