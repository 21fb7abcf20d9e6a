"""gearlab's kernel client reads a kernel's message that arrived while its wake-up was lost
within a second; jupyter_client's own waits for its whole timeout (the stall once seen in CI)."""

import asyncio
import time

import pytest
import zmq
import zmq.asyncio
from jupyter_client.channels import AsyncZMQSocketChannel
from jupyter_client.session import Session

from gearlab.serving.client import REPOLL, RepollingKernelClient
from helpers import in_thread


async def _wait_with_lost_wakeup(channel_class, timeout):
    ctx = zmq.asyncio.Context()
    kernel, client = ctx.socket(zmq.PAIR), ctx.socket(zmq.PAIR)
    client.connect(f"tcp://127.0.0.1:{kernel.bind_to_random_port('tcp://127.0.0.1')}")
    session = Session()
    channel = channel_class(client, session)
    try:
        waiting = asyncio.ensure_future(channel.get_msg(timeout=timeout))
        await asyncio.sleep(0.1)                                  # the wait is armed ...
        asyncio.get_running_loop().remove_reader(client.FD)       # ... and its wake-up is lost
        session.send(kernel, "execute_reply", {"status": "ok"})
        t0 = time.monotonic()
        msg = await waiting
        return time.monotonic() - t0, msg["msg_type"]
    finally:
        kernel.close(linger=0)
        client.close(linger=0)
        ctx.term()


def test_a_reply_whose_wakeup_was_lost_is_read_within_a_repoll():
    cls = RepollingKernelClient.shell_channel_class.default_value
    waited, kind = in_thread(lambda: _wait_with_lost_wakeup(cls, timeout=30))
    assert kind == "execute_reply" and waited < REPOLL + 0.5


def test_jupyter_clients_own_channel_waits_out_its_timeout_there():
    """The failure the repolling client is for, so that the test above means something."""
    waited, kind = in_thread(lambda: _wait_with_lost_wakeup(AsyncZMQSocketChannel, timeout=3))
    assert kind == "execute_reply" and waited == pytest.approx(3, abs=0.5)


def test_every_channel_of_the_client_repolls():
    for name in ("shell", "iopub", "stdin", "control"):
        cls = getattr(RepollingKernelClient, f"{name}_channel_class").default_value
        assert cls is RepollingKernelClient.shell_channel_class.default_value, name
