"""The kernel client of gearlab's servers, tests and lesson runner: jupyter_client's, except that
a wait for a kernel's message looks at the socket again every :data:`REPOLL` s. A server-side
module: the settings name it (:mod:`gearlab.serving.settings`)."""

from __future__ import annotations

import time
from queue import Empty

from jupyter_client.asynchronous import AsyncKernelClient
from jupyter_client.channels import AsyncZMQSocketChannel
from traitlets import Type

__all__ = ["REPOLL", "RepollingKernelClient"]

#: the longest a wait for a kernel's message goes without looking at the socket again, s
REPOLL = 1.0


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
    """

    shell_channel_class = Type(_RepollingChannel)
    iopub_channel_class = Type(_RepollingChannel)
    stdin_channel_class = Type(_RepollingChannel)
    control_channel_class = Type(_RepollingChannel)
