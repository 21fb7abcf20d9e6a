"""Hunt for a lost ZeroMQ wake-up, outside gearlab (the write-up is docs/upstream.md).

Four levels, each bounded in time (``--seconds``) and count (``--rounds``):

``zmq``      plain pyzmq + asyncio: a peer process (sync pyzmq, a ROUTER "shell" and a PUB "iopub"
             written from a second thread, as ipykernel does) answers requests; the client waits as
             jupyter_client's ``AsyncZMQSocketChannel.get_msg`` does (``await socket.poll(timeout)``,
             then ``recv_multipart``), on both sockets at once, with a 1 s ticker beside them.
``channel``  jupyter_client's ``AsyncKernelManager``/``AsyncKernelClient`` and a real ipykernel:
             execute a cell that prints and returns, wait for its reply and its idle status;
             ``--burst N`` sends N kernel_info requests just before each execute_request, so
             that replies cross requests. A shell wait that ends with nothing at the client is
             a request the kernel holds (STRANDED: ipykernel 7.0-7.3's own lost wake-up); the
             kernel is the one on ``PYTHONPATH`` (an unpacked wheel there, to compare versions).
``nbclient`` nbclient's ``NotebookClient`` executing a trivial notebook, once per round.
``stale``    a socket closed under its registered reader (a ``ZMQStream`` whose socket is closed
             first), then a new socket that gets the same file descriptor number.

Every wait has a timeout (``--timeout``); a wait that runs into it while the socket holds a
message (``zmq_poll(0)`` says POLLIN) is a lost wake-up and is counted as LOST. Options add
the suspected triggers: ``--events-coroutine`` (``sock.get(zmq.EVENTS)`` from another coroutine),
``--events-thread`` (``ZMQ_EVENTS`` read on the same socket from another thread, as #2173
describes), ``--outside-loop`` (sockets created before the loop runs), ``--tornado`` (tornado's
IOLoop instead of ``asyncio.run``). Run ``python3 -c "while True: pass" &`` beside it for load.

Prints one line per level: rounds, lost wake-ups, requests the kernel held, and the waits'
median and maximum.
"""

from __future__ import annotations

import argparse
import asyncio
import json
import os
import statistics
import subprocess
import sys
import threading
import time
from queue import Empty

import zmq
import zmq.asyncio


def _peer(shell_port: int, iopub_port: int, outputs: int) -> None:
    """The kernel stand-in: for every request publish ``outputs`` messages from the iopub thread,
    reply on the shell socket, then publish "idle"; the main thread and the iopub thread share
    the work as ipykernel's do."""
    import queue
    import random
    ctx = zmq.Context()
    shell = ctx.socket(zmq.ROUTER)
    shell.bind(f"tcp://127.0.0.1:{shell_port}")
    pending: queue.Queue = queue.Queue()

    def iopub_thread() -> None:
        pub = ctx.socket(zmq.PUB)
        pub.bind(f"tcp://127.0.0.1:{iopub_port}")
        while True:
            item = pending.get()
            if item is None:
                break
            pub.send_multipart([b"iopub", json.dumps(item).encode()])
        pub.close(linger=0)

    t = threading.Thread(target=iopub_thread, daemon=True)
    t.start()
    while True:
        ident, body = shell.recv_multipart()
        req = json.loads(body)
        if req.get("stop"):
            break
        for k in range(outputs):
            pending.put({"n": req["n"], "k": k, "t": time.monotonic()})
        time.sleep(random.uniform(0, 0.02))
        shell.send_multipart([ident, json.dumps({"n": req["n"], "t": time.monotonic()}).encode()])
        pending.put({"n": req["n"], "idle": True, "t": time.monotonic()})
    pending.put(None)
    t.join(5)
    shell.close(linger=0)
    ctx.term()


def _has_message(sock: zmq.Socket) -> bool:
    return bool(zmq.Socket.shadow(sock.underlying).poll(0))


class Stats:
    def __init__(self) -> None:
        self.waits: list[float] = []
        self.lost: list[str] = []
        self.stranded: list[str] = []

    def note(self, waited: float, timeout: float, got: bool, what: str) -> None:
        """A wait that ended by its own timer with a message there is a lost wake-up (the
        timer's ``zmq_poll(0)`` then finds the message, so the wait even reports it ready)."""
        self.waits.append(waited)
        if got and waited >= 0.9 * timeout:
            self.lost.append(f"{what} after {waited:.1f} s")

    def line(self, level: str, rounds: int, elapsed: float) -> str:
        w = sorted(self.waits) or [float("nan")]
        return (f"{level}: {rounds} rounds in {elapsed:.0f} s, LOST={len(self.lost)}, "
                f"wait median {statistics.median(w) * 1e3:.1f} ms, max {w[-1] * 1e3:.0f} ms"
                + (f"; lost: {self.lost[:5]}" if self.lost else "")
                + (f"; kernel held the request (STRANDED={len(self.stranded)}): {self.stranded[:5]}"
                   if self.stranded else ""))


async def _get_msg(sock: zmq.asyncio.Socket, timeout: float, stats: Stats, what: str) -> list | None:
    """jupyter_client's AsyncZMQSocketChannel.get_msg: poll with a timeout, then recv."""
    t0 = time.monotonic()
    ready = await sock.poll(int(timeout * 1000))
    stats.note(time.monotonic() - t0, timeout, bool(ready) or _has_message(sock), what)
    return await sock.recv_multipart() if ready else None


def _prober_thread(sock: zmq.Socket, stop: threading.Event) -> threading.Thread:
    """Reads ZMQ_EVENTS of ``sock`` from another thread (not thread-safe: what #2173 describes)."""
    raw = zmq.Socket.shadow(sock.underlying)

    def run() -> None:
        while not stop.is_set():
            raw.get(zmq.EVENTS)
            time.sleep(0.0005)
    t = threading.Thread(target=run, daemon=True)
    t.start()
    return t


async def level_zmq(args, sockets=None) -> str:
    ctx, shell, iopub = sockets or _client_sockets()
    shell_port, iopub_port = args.ports
    peer = subprocess.Popen([sys.executable, __file__, "_peer", str(shell_port), str(iopub_port),
                             str(args.outputs)])
    shell.connect(f"tcp://127.0.0.1:{shell_port}")
    iopub.connect(f"tcp://127.0.0.1:{iopub_port}")
    iopub.subscribe(b"")
    stats = Stats()
    stop = threading.Event()
    probers = []
    if args.events_thread:
        probers = [_prober_thread(shell, stop), _prober_thread(iopub, stop)]

    async def ticker() -> None:                       # nbclient's kernel-alive poll, and more
        while True:
            await asyncio.sleep(1 if not args.events_coroutine else 0.001)
            if args.events_coroutine:
                shell.get(zmq.EVENTS)
                iopub.get(zmq.EVENTS)

    tick = asyncio.ensure_future(ticker())
    joined = time.monotonic() + 30                    # until the SUB has joined (jupyter's "nudge")
    while time.monotonic() < joined:
        await shell.send_multipart([json.dumps({"n": 0}).encode()])
        await shell.recv_multipart()
        if await iopub.poll(200):
            break
    while await iopub.poll(200):
        await iopub.recv_multipart()
    while await shell.poll(200):
        await shell.recv_multipart()
    t_start = time.monotonic()
    rounds = 0
    try:
        while rounds < args.rounds and time.monotonic() - t_start < args.seconds:
            rounds += 1
            await shell.send_multipart([json.dumps({"n": rounds}).encode()])

            async def outputs() -> None:
                while True:
                    msg = await _get_msg(iopub, args.timeout, stats, f"iopub round {rounds}")
                    if msg is not None and json.loads(msg[1]).get("idle") and json.loads(msg[1])["n"] == rounds:
                        return
            out = asyncio.ensure_future(outputs())
            while True:
                reply = await _get_msg(shell, args.timeout, stats, f"shell round {rounds}")
                if reply is not None:
                    break
            try:
                await asyncio.wait_for(out, 3 * args.timeout)
            except asyncio.TimeoutError:
                stats.lost.append(f"iopub round {rounds}: no idle in {3 * args.timeout:.0f} s, "
                                  f"message there: {_has_message(iopub)}")
    finally:
        tick.cancel()
        stop.set()
        for p in probers:
            p.join(2)
        await shell.send_multipart([json.dumps({"stop": True}).encode()])
        peer.wait(10)
        shell.close(linger=0)
        iopub.close(linger=0)
        ctx.term()
    return stats.line("zmq" + _variant(args), rounds, time.monotonic() - t_start)


def _client_sockets():
    ctx = zmq.asyncio.Context()
    return ctx, ctx.socket(zmq.DEALER), ctx.socket(zmq.SUB)


def _variant(args) -> str:
    names = [n for n in ("events_coroutine", "events_thread", "outside_loop", "tornado") if getattr(args, n)]
    return f" [{', '.join(names) or 'plain'}, outputs={args.outputs}]"


async def level_channel(args) -> str:
    """jupyter_client's own classes against a real ipykernel."""
    from jupyter_client.manager import AsyncKernelManager
    km = AsyncKernelManager(kernel_name="python3")
    await km.start_kernel()
    kc = km.client()
    kc.start_channels()
    stats = Stats()
    stop = threading.Event()
    probers = []
    try:
        await kc.wait_for_ready(timeout=120)
        if args.events_thread:
            probers = [_prober_thread(kc.shell_channel.socket, stop), _prober_thread(kc.iopub_channel.socket, stop)]
        code = f"for i in range({args.outputs}): print(i)\n1"
        t_start = time.monotonic()
        rounds = 0
        while rounds < args.rounds and time.monotonic() - t_start < args.seconds:
            rounds += 1
            for _ in range(args.burst):             # requests whose replies cross the execute_request
                kc.kernel_info()
            msg_id = kc.execute(code)
            give_up = time.monotonic() + 4 * args.timeout
            for channel, kind in ((kc.shell_channel, "execute_reply"), (kc.iopub_channel, "status")):
                while True:
                    t0 = time.monotonic()
                    if t0 > give_up:
                        stats.stranded.append(f"round {rounds}: no {kind} in {4 * args.timeout:.0f} s")
                        break
                    try:
                        msg = await channel.get_msg(timeout=args.timeout)
                    except Empty:                   # the wait ran into its timeout
                        there = _has_message(channel.socket)
                        stats.note(time.monotonic() - t0, args.timeout, there, f"{kind} round {rounds}")
                        if not there and channel is kc.shell_channel:
                            # nothing came: the kernel holds the request (its own lost wake-up)
                            # until another message reaches its shell socket
                            stats.stranded.append(f"round {rounds}")
                            kc.kernel_info()
                        continue
                    stats.note(time.monotonic() - t0, args.timeout, True, f"{kind} round {rounds}")
                    if (msg["parent_header"].get("msg_id") == msg_id and msg["msg_type"] == kind
                            and (kind != "status" or msg["content"]["execution_state"] == "idle")):
                        break
    finally:
        stop.set()
        for p in probers:
            p.join(2)
        kc.stop_channels()
        await km.shutdown_kernel(now=True)
    return stats.line("channel" + _variant(args), rounds, time.monotonic() - t_start)


def level_nbclient(args) -> str:
    """nbclient executing a trivial notebook, each round in a fresh kernel."""
    import nbformat
    from nbclient import NotebookClient
    nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell(f"for i in range({args.outputs}): print(i)"),
                                         nbformat.v4.new_code_cell("1 + 1")])
    durations = []
    t_start = time.monotonic()
    rounds = 0
    while rounds < args.rounds and time.monotonic() - t_start < args.seconds:
        rounds += 1
        t0 = time.monotonic()
        NotebookClient(nb, timeout=int(args.timeout), kernel_name="python3").execute()
        durations.append(time.monotonic() - t0)
    d = sorted(durations)
    slow = [f"{x:.1f}" for x in durations if x > args.timeout * 0.9]
    return (f"nbclient [outputs={args.outputs}]: {rounds} notebooks in {time.monotonic() - t_start:.0f} s, "
            f"median {statistics.median(d):.2f} s, max {d[-1]:.2f} s, near the {args.timeout:.0f} s cell "
            f"timeout: {len(slow)} {slow[:5]}")


async def level_stale(args) -> str:
    """A socket closed under its registered reader leaves its FD number in the loop's selector;
    a new socket that gets the same number is then never watched (``add_reader`` on a known FD
    with the same event mask makes ``selectors`` skip ``epoll_ctl``): its waits end by their timers."""
    import warnings
    from zmq.eventloop.zmqstream import ZMQStream
    warnings.simplefilter("ignore")                   # pyzmq warns about exactly this misuse
    stats = Stats()
    ctx = zmq.asyncio.Context()
    peer = ctx.socket(zmq.ROUTER)
    port = peer.bind_to_random_port("tcp://127.0.0.1")
    t_start = time.monotonic()
    rounds = 0
    while rounds < min(args.rounds, 20) and time.monotonic() - t_start < args.seconds:
        rounds += 1
        old = ctx.socket(zmq.DEALER)
        old.connect(f"tcp://127.0.0.1:{port}")
        stream = ZMQStream(old)
        stream.on_recv(lambda msg: None)
        old.close(linger=0)                           # closed under its stream, not stream.close()
        await asyncio.sleep(0.2)                      # libzmq's reaper closes its eventfd
        new = ctx.socket(zmq.DEALER)
        new.connect(f"tcp://127.0.0.1:{port}")
        await new.send(b"request")
        ident, _ = await asyncio.wait_for(peer.recv_multipart(), 30)
        await peer.send_multipart([ident, b"reply"])
        await _get_msg(new, args.timeout, stats, f"round {rounds}, FD reused: {new.FD == stream._fd}")
        new.close(linger=0)
        stream.close()
    peer.close(linger=0)
    ctx.term()
    return stats.line("stale", rounds, time.monotonic() - t_start)


def main(argv=None) -> int:
    if argv is None and len(sys.argv) > 1 and sys.argv[1] == "_peer":
        _peer(int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4]))
        return 0
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("level", choices=("zmq", "channel", "nbclient", "stale"))
    p.add_argument("--seconds", type=float, default=60.0, help="stop after this long, s")
    p.add_argument("--rounds", type=int, default=100000, help="stop after this many requests")
    p.add_argument("--timeout", type=float, default=5.0, help="each wait's timeout, s")
    p.add_argument("--outputs", type=int, default=20, help="output messages per request")
    p.add_argument("--burst", type=int, default=0,
                   help="channel: kernel_info requests sent just before each execute_request")
    p.add_argument("--events-coroutine", action="store_true")
    p.add_argument("--events-thread", action="store_true")
    p.add_argument("--outside-loop", action="store_true")
    p.add_argument("--tornado", action="store_true")
    p.add_argument("--ports", type=int, nargs=2, default=(47311, 47312))
    args = p.parse_args(argv)
    print(f"pyzmq {zmq.__version__}, libzmq {zmq.zmq_version()}, python {sys.version.split()[0]}, "
          f"pid {os.getpid()}", flush=True)
    if args.level == "nbclient":
        print(level_nbclient(args))
        return 0
    if args.level == "zmq":
        sockets = _client_sockets() if args.outside_loop else None
        coro = lambda: level_zmq(args, sockets)     # noqa: E731
    elif args.level == "stale":
        coro = lambda: level_stale(args)            # noqa: E731
    else:
        coro = lambda: level_channel(args)          # noqa: E731
    if args.tornado:
        from tornado.ioloop import IOLoop
        print(IOLoop.current().run_sync(coro))
    else:
        print(asyncio.run(coro()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
