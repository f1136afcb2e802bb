"""Who may drive the playground: the Host, Origin and token checks of every request (no viser here).

A web page the user happens to visit can open a WebSocket to a server on
their loopback address, and DNS rebinding can make any name point at it; so,
as Jupyter's server does:

- an HTTP request must name, in ``Host``, a name or address the server was
  bound to (loopback: ``localhost``, ``127.0.0.1``, ``[::1]``, with the port);
  other names only if ``allow_origins`` lists them;
- a WebSocket upgrade must come from the server's own page (``Origin`` equal
  to ``http://`` + the request's Host) or from an origin in ``allow_origins``;
  ``null`` and look-alikes (``http://127.0.0.1.evil.example``) are refused; a
  client that sends no Origin is not a browser, so no page can be behind it;
- a server reachable from other machines also needs the access token: in
  ``?token=``, an ``Authorization: token ...`` header or the cookie the page
  got with it.

``check`` returns None to let a request through, or a ``Refusal`` (status and
one printable line).
"""

from __future__ import annotations

import hmac
import ipaddress
import secrets
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from urllib.parse import parse_qs, urlsplit

from ..errors import MeltranError, safe_text

LOOPBACK_NAMES = ("localhost", "127.0.0.1", "::1")
WILDCARDS = ("0.0.0.0", "::", "")


class AccessError(MeltranError):
    """A server option (host, allowed origin) cannot be used."""


@dataclass(frozen=True)
class Refusal:
    """Why a request is refused: an HTTP status and one line for the log and the response body."""

    status: int
    reason: str


@dataclass(frozen=True)
class AccessPolicy:
    """The checks for one server bound to ``host``:``port``."""

    host: str  # the address the server listens on
    port: int  # the port it serves
    allow_origins: tuple[str, ...] = ()  # extra origins allowed, "scheme://host[:port]"
    token: str | None = None  # required on every request when set
    cookie: str = field(init=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "allow_origins", tuple(normalise_origin(o) for o in self.allow_origins))
        object.__setattr__(self, "cookie", f"meltran_token_{self.port}")

    @classmethod
    def for_server(
        cls, host: str, port: int, allow_origins: Iterable[str] = (), require_token: bool | None = None
    ) -> AccessPolicy:
        """A fresh random token (printed in the URL) beyond loopback, or when ``require_token``."""
        needed = not is_loopback(host) if require_token is None else require_token
        return cls(host, port, tuple(allow_origins), secrets.token_urlsafe(24) if needed else None)

    def allowed_hosts(self) -> set[str]:
        """The host names (lower case, IPv6 in brackets, no port) a request may name."""
        names = {_bracket(n) for n in LOOPBACK_NAMES}
        if self.host not in WILDCARDS:
            names.add(_bracket(self.host.lower()))
        names.update(_bracket(urlsplit(o).hostname or "") for o in self.allow_origins)
        return names

    def _host_ok(self, host_header: str | None) -> bool:
        parsed = _split_host(host_header)
        if parsed is None:
            return False
        name, port = parsed
        if port != self.port:
            return False
        if name in self.allowed_hosts():
            return True
        # Bound to every address: any IP literal of this machine may be typed; names need the allow list.
        return self.host in WILDCARDS and _is_ip(name)

    def _origin_ok(self, origin: str | None) -> bool:
        """The page that opens a WebSocket is this server's own (any name it answers to) or allowed."""
        if origin is None:
            return True  # not a browser: no web page can be behind it
        try:
            origin = normalise_origin(origin)
        except AccessError:
            return False
        if origin in self.allow_origins:
            return True
        parts = urlsplit(origin)
        port = parts.port or {"http": 80, "https": 443}[parts.scheme]
        return self._host_ok(f"{_bracket(parts.hostname or '')}:{port}")

    def _token_ok(self, path: str, headers: Mapping[str, str]) -> bool:
        if self.token is None:
            return True
        given = parse_qs(urlsplit(path).query).get("token", [""])[-1]
        auth = headers.get("Authorization") or ""
        if auth.lower().startswith("token "):
            given = given or auth[6:].strip()
        given = given or _cookie(headers.get("Cookie") or "", self.cookie)
        return hmac.compare_digest(given.encode(), self.token.encode())

    def check(self, path: str, headers: Mapping[str, str]) -> Refusal | None:
        """None if the request (its path and headers) may go on, else the refusal."""
        host = headers.get("Host")
        if not self._host_ok(host):
            return Refusal(403, f"Host {safe_text(host, 60)!r} is not an address this playground serves")
        is_upgrade = (headers.get("Upgrade") or "").lower() == "websocket"
        if is_upgrade and not self._origin_ok(headers.get("Origin")):
            return Refusal(403, f"Origin {safe_text(headers.get('Origin'), 60)!r} is not this playground's page")
        if not self._token_ok(path, headers):
            return Refusal(403, "missing or wrong access token: open the URL the server printed (?token=...)")
        return None

    def set_cookie(self) -> str | None:
        """The Set-Cookie value that lets the page's own requests carry the token (None without a token)."""
        if self.token is None:
            return None
        return f"{self.cookie}={self.token}; Path=/; HttpOnly; SameSite=Strict"


def is_loopback(host: str) -> bool:
    """True if ``host`` is a loopback name or address (only this machine can reach it)."""
    if host.lower() == "localhost":
        return True
    try:
        return ipaddress.ip_address(host.strip("[]")).is_loopback
    except ValueError:
        return False


def normalise_origin(origin: str) -> str:
    """``scheme://host[:port]`` in lower case, default ports dropped; AccessError if it is not one."""
    text = origin.strip()
    try:
        parts = urlsplit(text)
        port = parts.port
    except ValueError:
        raise AccessError(f"origin {safe_text(origin, 60)!r}: not scheme://host[:port]") from None
    if parts.scheme not in ("http", "https") or not parts.hostname or parts.path not in ("", "/"):
        raise AccessError(f"origin {safe_text(origin, 60)!r}: expected http(s)://host[:port], nothing after it")
    if parts.query or parts.fragment or parts.username or parts.password:
        raise AccessError(f"origin {safe_text(origin, 60)!r}: expected http(s)://host[:port], nothing after it")
    default = {"http": 80, "https": 443}[parts.scheme]
    netloc = _bracket(parts.hostname.lower()) + (f":{port}" if port not in (None, default) else "")
    return f"{parts.scheme}://{netloc}"


def _split_host(header: str | None) -> tuple[str, int] | None:
    """(name, port) of a Host header (IPv6 in brackets); None if malformed."""
    if not header or len(header) > 300:
        return None
    try:
        parts = urlsplit(f"//{header.strip()}")
        name, port = parts.hostname, parts.port
    except ValueError:
        return None
    if not name or parts.path or parts.username or parts.password:
        return None
    return _bracket(name.lower()), port if port is not None else 80


def _bracket(name: str) -> str:
    return f"[{name}]" if ":" in name and not name.startswith("[") else name


def _is_ip(name: str) -> bool:
    try:
        ipaddress.ip_address(name.strip("[]"))
    except ValueError:
        return False
    return True


def _cookie(header: str, name: str) -> str:
    for part in header.split(";"):
        key, _, value = part.strip().partition("=")
        if key == name:
            return value
    return ""
