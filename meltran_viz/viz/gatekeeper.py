"""The door of the viser server: request checks before viser sees a request, and a watch on every client.

viser serves its page and its WebSocket from one ``websockets`` server whose
``process_request`` hook sees every HTTP request and every upgrade before the
handshake. ``Gatekeeper.install`` wraps that hook on this server only (nothing
in viser or websockets is changed): a request the ``AccessPolicy`` refuses,
or an upgrade beyond ``max_sessions`` live connections, gets a plain HTTP
refusal (403 or 503) and one line in the server log.

``Gatekeeper.sweep`` (called periodically by the playground) closes clients
that do not read: a client that has left more than ``STALL_BYTES`` unread (in
the transport's buffer and the socket's send queue) for ``stall_timeout``, or
whose queue holds more than ``max_queue`` messages, is cut off, which frees
its session (viser keeps only the latest update of each element in a queue,
so a queue stays short; the unread bytes are what grows); a connection that never became a session
(it never sent the page's hello) is closed after ``hello_timeout``.
"""

from __future__ import annotations

import asyncio
import contextlib
import fcntl
import http.client
import struct
import sys
import termios
import threading
import time
from collections.abc import Container
from dataclasses import dataclass, field
from typing import Any

import viser
import websockets.asyncio.server

from ..errors import one_line
from .access import AccessPolicy, Refusal

STALL_TIMEOUT = 30.0  # [s] a client that leaves more than STALL_BYTES unread this long is closed
STALL_BYTES = 1 << 20  # [bytes] unread data a client may leave in its socket without being deemed stalled
HELLO_TIMEOUT = 60.0  # [s] a connection that has not said hello (become a session) by then is closed
MAX_QUEUE = 5000  # [messages] most messages waiting for one client before it is closed
LOG_EVERY = 1.0  # [s] at most one refusal line per this interval (the rest are counted)


@dataclass
class _Seen:
    """What the sweep knows of one live connection."""

    since: float  # [s] monotonic time it was first seen
    stalled_since: float | None = None  # [s] when its socket was first seen full (None: draining)


@dataclass
class Gatekeeper:
    """Checks requests against ``policy`` and caps live connections at ``max_sessions``."""

    policy: AccessPolicy
    max_sessions: int
    stall_timeout: float = STALL_TIMEOUT
    hello_timeout: float = HELLO_TIMEOUT
    max_queue: int = MAX_QUEUE
    refused: dict[str, int] = field(default_factory=dict)  # refusals by kind, for the log and the benchmarks
    dropped: int = 0  # clients closed by the sweep
    _seen: dict[int, _Seen] = field(default_factory=dict)
    _lock: threading.Lock = field(default_factory=threading.Lock)
    _probing: bool = False  # the start-up self-check is under way (its refusal is not logged)
    _logged_at: float = -1e9
    _unlogged: int = 0

    def install(self, server: viser.ViserServer) -> None:
        """Put the checks in front of ``server``'s own request handler (raises RuntimeError if it cannot)."""
        self._infra = server._websock_server
        ws_server = _websockets_server(self._infra)
        viser_handler = ws_server.process_request

        def process_request(connection: Any, request: Any) -> Any:
            refusal = self.check(request.path, request.headers)
            if refusal is not None:
                return connection.respond(refusal.status, refusal.reason + "\n")
            response = viser_handler(connection, request) if viser_handler is not None else None
            cookie = self.policy.set_cookie()
            if response is not None and cookie is not None and response.status_code == 200:
                response.headers["Set-Cookie"] = cookie
            return response

        ws_server.process_request = process_request
        for connection in list(self._infra._live_connections.values()):  # none should have come in before
            self._close(connection)
        self._probe(server.get_host(), server.get_port())

    def _probe(self, host: str, port: int) -> None:
        """Fail closed: a request naming a foreign Host must be refused, or the server does not start."""
        address = {"0.0.0.0": "127.0.0.1", "::": "::1", "": "127.0.0.1"}.get(host, host)
        self._probing = True
        try:
            conn = http.client.HTTPConnection(address, port, timeout=10.0)
            conn.putrequest("GET", "/", skip_host=True)
            conn.putheader("Host", "probe.invalid")
            conn.endheaders()
            status = conn.getresponse().status
            conn.close()
        except OSError as err:
            raise RuntimeError(f"cannot check the request guard on {host}:{port}: {err}") from None
        finally:
            self._probing = False
        if status != 403:
            raise RuntimeError(f"the request guard is not in place (a foreign Host got {status}): refusing to serve")

    def check(self, path: str, headers: Any) -> Refusal | None:
        """The refusal for one request (logged and counted), or None to serve it."""
        refusal = self.policy.check(path, headers)
        upgrade = (headers.get("Upgrade") or "").lower() == "websocket"
        if refusal is None and upgrade and len(self._infra._live_connections) >= self.max_sessions:
            refusal = Refusal(503, f"too many sessions: {self.max_sessions} are open; close a tab and reload")
        if refusal is not None and not self._probing:
            self._log(refusal)
        return refusal

    def _log(self, refusal: Refusal) -> None:
        kind = refusal.reason.split(" ", 1)[0].lower()
        with self._lock:
            self.refused[kind] = self.refused.get(kind, 0) + 1
            now = time.monotonic()
            if now - self._logged_at < LOG_EVERY:
                self._unlogged += 1
                return
            more = f" (and {self._unlogged} more refused)" if self._unlogged else ""
            self._logged_at, self._unlogged = now, 0
        print(f"meltran_viz: refused a request ({refusal.status}): {one_line(refusal.reason)}{more}", file=sys.stderr)

    # -- the watch on live clients ---------------------------------------------------------------

    def sweep(self, sessions: Container[int], now: float | None = None) -> list[int]:
        """Close clients that do not read or never became a session; returns their ids."""
        now = time.monotonic() if now is None else now
        live = dict(self._infra._live_connections)
        for gone in set(self._seen) - set(live):
            del self._seen[gone]
        closed = []
        for client_id, connection in live.items():
            seen = self._seen.setdefault(client_id, _Seen(now))
            why = "it does not read what it is sent" if self._stuck(client_id, connection, seen, now) else ""
            if not why and client_id not in sessions and now - seen.since > self.hello_timeout:
                why = f"it did not open a session within {self.hello_timeout:g} s"
            if why:
                print(f"meltran_viz: closed connection {client_id}: {why}", file=sys.stderr)
                self._close(connection)
                closed.append(client_id)
        self.dropped += len(closed)
        return closed

    def _stuck(self, client_id: int, connection: Any, seen: _Seen, now: float) -> bool:
        """True once the client left over ``STALL_BYTES`` unread for ``stall_timeout``, or its queue is full."""
        state = self._infra._client_state_from_id.get(client_id)
        queued = len(state.message_buffer.message_from_id) if state is not None else 0
        if unread_bytes(connection.transport) <= STALL_BYTES:
            seen.stalled_since = None
        elif seen.stalled_since is None:
            seen.stalled_since = now
        stalled = seen.stalled_since is not None and now - seen.stalled_since > self.stall_timeout
        return queued > self.max_queue or stalled

    def _close(self, connection: Any) -> None:
        """Cut the connection at once (a client that does not read would never finish a close handshake)."""
        loop = self._infra._background_event_loop
        if loop is not None and connection.transport is not None:
            with contextlib.suppress(RuntimeError):  # the loop is closed: the server is stopping
                loop.call_soon_threadsafe(connection.transport.abort)


def unread_bytes(transport: Any) -> int:
    """[bytes] sent to a client and not yet read by it: the transport's buffer plus the socket's send queue."""
    if transport is None:
        return 0
    pending = transport.get_write_buffer_size()
    sock = transport.get_extra_info("socket")
    if sock is not None and hasattr(termios, "TIOCOUTQ"):
        with contextlib.suppress(OSError, ValueError):
            pending += struct.unpack("i", fcntl.ioctl(sock.fileno(), termios.TIOCOUTQ, b"\0\0\0\0"))[0]
    return int(pending)


def _websockets_server(infra: Any) -> Any:
    """The ``websockets`` server object viser's event loop is serving (found through its serving task)."""
    loop: asyncio.AbstractEventLoop | None = infra._background_event_loop
    if loop is None:
        raise RuntimeError("the viser server is not running")

    async def find() -> Any:
        for task in asyncio.all_tasks():
            frame = getattr(task.get_coro(), "cr_frame", None)
            serving = frame.f_locals.get("serve_future") if frame is not None else None
            if isinstance(serving, websockets.asyncio.server.Server):
                return serving
        return None

    found = asyncio.run_coroutine_threadsafe(find(), loop).result(timeout=10.0)
    if found is None:
        raise RuntimeError("cannot find viser's websockets server to guard (viser changed?): refusing to serve")
    return found
