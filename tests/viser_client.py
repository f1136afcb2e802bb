"""A raw viser client for tests: a WebSocket that speaks viser's wire format, without a browser.

It connects with viser's subprotocol, says hello as the page does (a camera
message, after which the server makes the tab's session), decodes what the
server sends (zstd-compressed msgpack windows), finds GUI elements by label
and sends GUI updates as the page would. Waiting is always on a condition
with a deadline.
"""

from __future__ import annotations

import asyncio
import concurrent.futures
import socket
import threading
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from typing import Any

import msgspec
import viser
import websockets
import zstandard
from waiting import wait_until_async
from websockets.client import ClientProtocol
from websockets.uri import parse_uri


def run_async(coroutine: Any, timeout: float = 300.0) -> Any:
    """``asyncio.run(coroutine)`` in a thread of its own: the browser tests' Playwright keeps an event loop
    running in the main thread for the whole session, and ``asyncio.run`` refuses to nest in it."""
    with concurrent.futures.ThreadPoolExecutor(1) as pool:
        return pool.submit(asyncio.run, coroutine).result(timeout)


SUBPROTOCOL = f"viser-v{viser.__version__}"


@contextmanager
def callbacks_held(server: viser.ViserServer, timeout: float = 120.0) -> Iterator[None]:
    """Every thread of viser's callback pool busy until the block ends (at most ``timeout`` [s]), as on a
    loaded machine where the pool runs late: viser has already set a control's value from the tab's
    message, a callback of its pool waits."""
    executor = server._thread_executor
    release = threading.Event()
    started = threading.Semaphore(0)

    def hold() -> None:
        started.release()
        release.wait(timeout)

    workers = executor._max_workers
    for _ in range(workers):
        executor.submit(hold)
    try:
        for _ in range(workers):  # every thread of the pool is held, none is idle
            assert started.acquire(timeout=timeout), "viser's callback pool did not start"
        yield
    finally:
        release.set()


def encode(message: dict[str, Any]) -> bytes:
    return msgspec.msgpack.encode(message)


def camera(position: Sequence[float] = (0.0, -2.0, 0.4), look_at: Sequence[float] = (0.0, 0.0, 0.1)) -> bytes:
    """The hello of a page: its viewer camera (a 640x480 canvas), or any later report of it [m]."""
    return encode(
        {
            "type": "ViewerCameraMessage",
            "wxyz": (1.0, 0.0, 0.0, 0.0),
            "position": tuple(position),
            "fov": 0.8,
            "near": 0.01,
            "far": 100.0,
            "image_height": 480,
            "image_width": 640,
            "look_at": tuple(look_at),
            "up_direction": (0.0, 0.0, 1.0),
        }
    )


def decode(frame: bytes) -> list[dict[str, Any]]:
    """The messages of one server window: [8 B size][8 B compressed size][zstd msgpack][binary buffers]."""
    size = int.from_bytes(frame[:8], "little")
    compressed = int.from_bytes(frame[8:16], "little")
    inner = zstandard.ZstdDecompressor().decompress(frame[16 : 16 + compressed], max_output_size=size)
    return list(msgspec.msgpack.decode(inner)["messages"])


class RawTab:
    """One tab: ``messages`` holds everything received; ``gui`` maps labels to uuids."""

    def __init__(self, url: str, origin: str | None = None, headers: dict[str, str] | None = None) -> None:
        self.url, self.origin, self.headers = url, origin, headers or {}
        self.messages: list[dict[str, Any]] = []
        self.gui: dict[str, str] = {}
        self.values: dict[str, Any] = {}  # uuid -> latest value or html content

    async def __aenter__(self) -> RawTab:
        self.ws = await websockets.connect(
            self.url,
            origin=self.origin,  # type: ignore[arg-type]
            additional_headers=self.headers,
            subprotocols=[SUBPROTOCOL],  # type: ignore[list-item]
            open_timeout=20,
            max_size=None,
        )
        self._reader = asyncio.create_task(self._read())
        await self.ws.send(camera())
        return self

    async def __aexit__(self, *exc: object) -> None:
        self._reader.cancel()
        await self.ws.close()

    async def _read(self) -> None:
        try:
            async for frame in self.ws:
                assert isinstance(frame, bytes)
                for message in decode(frame):
                    self._note(message)
        except websockets.ConnectionClosed:
            pass

    def _note(self, message: dict[str, Any]) -> None:
        self.messages.append(message)
        props = message.get("props")
        if isinstance(props, dict) and "label" in props and "uuid" in message:
            self.gui[props["label"]] = message["uuid"]
            self.values[message["uuid"]] = message.get("value", props.get("content"))
        if message.get("type") == "GuiUpdateMessage":
            updates = message["updates"]
            for key in ("value", "content"):
                if key in updates:
                    self.values[message["uuid"]] = updates[key]

    async def wait_for(self, condition: Callable[[], object], timeout: float = 30.0, what: str = "") -> Any:
        """Wait until ``condition()`` is truthy (checked as messages arrive); its value, or TimeoutError."""
        return await wait_until_async(condition, timeout, what)

    async def set(self, label: str, value: Any) -> None:
        """Send what the page sends when the user sets the element ``label`` to ``value`` (or clicks it)."""
        await self.ws.send(encode({"type": "GuiUpdateMessage", "uuid": self.gui[label], "updates": {"value": value}}))

    def notifications(self) -> list[str]:
        return [m["props"]["body"] for m in self.messages if m.get("type") == "NotificationShowMessage"]

    def html(self, needle: str) -> list[str]:
        """Every HTML content received that contains ``needle``."""
        out = []
        for m in self.messages:
            content = m.get("props", {}).get("content") if isinstance(m.get("props"), dict) else None
            if m.get("type") == "GuiUpdateMessage":
                content = m["updates"].get("content")
            if isinstance(content, str) and needle in content:
                out.append(content)
        return out


def stalled_session(host: str, port: int, rcvbuf: int = 4096) -> socket.socket:
    """A tab that says hello and then never reads: a raw socket, its receive buffer kept small."""
    protocol = ClientProtocol(parse_uri(f"ws://{host}:{port}/"), subprotocols=[SUBPROTOCOL])  # type: ignore[list-item]
    protocol.send_request(protocol.connect())
    sock = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, rcvbuf)
    sock.settimeout(20)
    sock.connect((host, port))
    sock.sendall(b"".join(protocol.data_to_send()))
    response = b""
    while b"\r\n\r\n" not in response:
        chunk = sock.recv(1)  # byte by byte: read the handshake and nothing after it
        if not chunk:
            raise ConnectionError("closed during the handshake")
        response += chunk
    if not response.startswith(b"HTTP/1.1 101"):
        raise ConnectionRefusedError(response.split(b"\r\n", 1)[0].decode())
    protocol.receive_data(response)
    protocol.events_received()
    if protocol.handshake_exc is not None:
        raise protocol.handshake_exc
    protocol.send_binary(camera())
    sock.sendall(b"".join(protocol.data_to_send()))
    return sock
