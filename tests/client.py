"""A minimal client of a served dashboard that speaks the Jupyter widget protocol, without a browser.

It opens the page (Voila starts or hands over a kernel), connects to that kernel's websocket,
reads every widget's state (ipywidgets' ``jupyter.widget.control`` comm), and changes controls
the way a page does (``comm_msg`` ``update``). Used by ``benchmarks/load_test.py`` to simulate a
classroom and by the tests to send messages no page would send. Loopback servers only.

Example (inside ``asyncio.run``)::

    async with await DashboardClient.open("http://127.0.0.1:8866/") as c:
        box = c.find("Checkbox", description="random transmission error")
        latency = await c.change(box, True)        # s, until the statistics panel is redrawn
"""

from __future__ import annotations

import asyncio
import json
import re
import struct
import time
import urllib.parse
import uuid

from tornado.httpclient import AsyncHTTPClient
from tornado.websocket import websocket_connect

__all__ = ["DashboardClient"]

_KERNEL_ID = re.compile(r"""kernelId": ["']([0-9a-zA-Z-]+)["']""")


_PROTOCOL = "v1.kernel.websocket.jupyter.org"     # what JupyterLab and Voila's pages speak
_PARTS = ("header", "parent_header", "metadata", "content")


def _parts(frame: bytes) -> list[bytes]:
    """The parts of a v1-protocol frame (u64 count, u64 offsets; channel, header, parent,
    metadata, content, buffers), undecoded, without its buffers."""
    n = struct.unpack("<Q", frame[:8])[0]
    offsets = struct.unpack("<" + "Q" * n, frame[8: 8 * (n + 1)]) + (len(frame),)
    return [frame[offsets[i]:offsets[i + 1]] for i in range(min(n, 5))]


def _decode(frame: bytes) -> dict:
    """A v1-protocol frame as a message dict, without its buffers."""
    parts = _parts(frame)
    msg = {name: json.loads(part) for name, part in zip(_PARTS, parts[1:])}
    msg["channel"] = parts[0].decode()
    msg["msg_type"] = msg["header"]["msg_type"]
    return msg


def _idle_after(parts: list[bytes]) -> str | None:
    """The id of the message after which the kernel says it is idle, if these parts are that."""
    if json.loads(parts[1]).get("msg_type") == "status" and json.loads(parts[4]).get("execution_state") == "idle":
        return json.loads(parts[2]).get("msg_id")
    return None


def _encode(channel: str, msg: dict) -> bytes:
    parts = [channel.encode()] + [json.dumps(msg[name]).encode() for name in _PARTS]
    offsets = [8 * (len(parts) + 2)]
    for part in parts:
        offsets.append(offsets[-1] + len(part))
    return struct.pack("<" + "Q" * (len(offsets) + 1), len(offsets), *offsets) + b"".join(parts)


class DashboardClient:
    """One simulated student on one dashboard page (see the module doc)."""

    def __init__(self, url: str, kernel_id: str, ws):
        self.url, self.kernel_id, self._ws = url, kernel_id, ws
        self.session = uuid.uuid4().hex
        self.states: dict[str, dict] = {}          # model id → {"model_name", "state"}
        self._updates: list[tuple[float, str, dict]] = []
        self.outputs: list[dict] = []              # what the page would show: stream and error messages
        self._idle: set[str] = set()               # ids of the messages the kernel has finished
        self._new = asyncio.Event()
        self._reader = asyncio.ensure_future(self._read())

    @classmethod
    async def open(cls, url: str, query: str = "", timeout: float = 120.0) -> "DashboardClient":
        """GET the page (which gives this student a kernel) and connect to that kernel."""
        host = urllib.parse.urlsplit(url).hostname
        if host not in ("127.0.0.1", "localhost", "::1"):
            raise ValueError(f"DashboardClient talks to loopback servers only, not {host!r}")
        http = AsyncHTTPClient(force_instance=True)         # its own: no queue shared with others
        try:
            page = await http.fetch(url + query, request_timeout=timeout)
        finally:
            http.close()
        found = _KERNEL_ID.findall(page.body.decode())
        if not found:
            raise RuntimeError("no kernel id in the page: is this a Voila dashboard?")
        ws_url = url.replace("http://", "ws://") + f"api/kernels/{found[0]}/channels?session_id={uuid.uuid4()}"
        return cls(url, found[0], await websocket_connect(ws_url, max_message_size=1 << 28,
                                                          subprotocols=[_PROTOCOL]))

    async def __aenter__(self):
        return self

    async def __aexit__(self, *exc):
        self.close()

    def close(self) -> None:
        self._reader.cancel()
        self._ws.close()

    async def _read(self) -> None:
        while True:
            frame = await self._ws.read_message()
            if frame is None:
                return
            msg = _decode(frame)
            if msg["msg_type"] == "status" and msg["content"].get("execution_state") == "idle":
                self._idle.add(msg["parent_header"].get("msg_id"))
                self._new.set()
            if msg["msg_type"] in ("stream", "error"):
                self.outputs.append(msg)
            if msg.get("msg_type") != "comm_msg":
                continue
            content = msg["content"]
            data = content.get("data", {})
            if data.get("method") == "update_states":          # the control comm's answer
                for model_id, s in data["states"].items():
                    self.states[model_id] = {"model_name": s["model_name"], "state": s["state"]}
            elif data.get("method") in ("update", "echo_update"):     # echo: what the kernel kept
                model = self.states.setdefault(content["comm_id"], {"model_name": "?", "state": {}})
                model["state"].update(data.get("state", {}))
                if data["method"] == "update":
                    self._updates.append((time.perf_counter(), content["comm_id"], data.get("state", {})))
            self._new.set()

    def stop_decoding(self) -> None:
        """From now on read only whether the kernel is idle after a message and drop the rest
        undecoded (states are no longer followed): a page that only sends, whose decoding would
        be its own machine's work."""
        self._reader.cancel()

        async def skim():
            while (frame := await self._ws.read_message()) is not None:
                if (done := _idle_after(_parts(frame))) is not None:
                    self._idle.add(done)
                    self._new.set()
        self._reader = asyncio.ensure_future(skim())

    async def _send(self, content: dict, msg_type: str, metadata: dict | None = None) -> str:
        msg_id = uuid.uuid4().hex
        msg = {"header": {"msg_id": msg_id, "username": "student", "session": self.session,
                          "msg_type": msg_type, "version": "5.3"},
               "metadata": metadata or {}, "parent_header": {}, "content": content}
        await self._ws.write_message(_encode("shell", msg), binary=True)
        return msg_id

    async def _until(self, condition, timeout: float) -> bool:
        deadline = time.perf_counter() + timeout
        while not condition():
            self._new.clear()
            left = deadline - time.perf_counter()
            if left <= 0:
                return False
            try:
                await asyncio.wait_for(self._new.wait(), left)
            except asyncio.TimeoutError:
                return False
        return True

    async def refresh(self, timeout: float = 30.0) -> bool:
        """Ask the kernel for every widget's state; True once it has answered."""
        self.states.clear()
        comm = uuid.uuid4().hex
        await self._send({"comm_id": comm, "target_name": "jupyter.widget.control", "data": {}}, "comm_open",
                         {"version": "1.0.0"})           # ipywidgets' control protocol
        await self._send({"comm_id": comm, "data": {"method": "request_states"}}, "comm_msg")
        return await self._until(lambda: bool(self.states), timeout)

    def find(self, model_name: str, **state) -> str | None:
        """Id of the first widget of this model (e.g. ``"Checkbox"``) whose state matches ``state``
        (a string value matches when it is contained in the widget's)."""
        for model_id, m in self.states.items():
            if m["model_name"].startswith(model_name) and all(
                    (v in m["state"].get(k, "")) if isinstance(v, str) else m["state"].get(k) == v
                    for k, v in state.items()):
                return model_id
        return None

    async def wait_for_dashboard(self, marker: str, timeout: float = 120.0) -> bool:
        """Poll the widget states until an HTML widget contains ``marker`` (the first run is drawn)."""
        deadline = time.perf_counter() + timeout
        while time.perf_counter() < deadline:
            if await self.refresh(min(10.0, deadline - time.perf_counter())) and \
                    self.find("HTMLModel", value=marker):
                return True
            await asyncio.sleep(0.2)
        return False

    async def set(self, model_id: str, value) -> str:
        """Set widget ``model_id``'s value as a page does, waiting for nothing; the message's id."""
        return await self._send({"comm_id": model_id, "data": {"method": "update", "state": {"value": value},
                                                                "buffer_paths": []}}, "comm_msg")

    async def drag(self, model_id: str, value, timeout: float = 20.0) -> bool:
        """Set widget ``model_id``'s value as a browser's widget does while its slider is dragged:
        send it and wait until the kernel is idle after it (ipywidgets' front end keeps one
        message pending per widget and sends the next on that idle). True once it is."""
        sent = await self.set(model_id, value)
        return await self._until(lambda: sent in self._idle, timeout)

    async def change(self, model_id: str, value, done_by: str | None = None, timeout: float = 20.0):
        """Set widget ``model_id``'s value as a page does; return the seconds until widget
        ``done_by`` (by default the model itself) is updated, or None if that does not happen."""
        start = len(self._updates)
        target = done_by or model_id
        t0 = time.perf_counter()
        await self.set(model_id, value)
        ok = await self._until(lambda: any(mid == target for _, mid, _ in self._updates[start:]), timeout)
        if not ok:
            return None
        return next(t for t, mid, _ in self._updates[start:] if mid == target) - t0

    def value(self, model_id: str):
        """The last known value of a widget."""
        return self.states[model_id]["state"].get("value")
