"""Checks of the playground's --host and --port before a server is started (docs/formats.md §4).

viser binds in a thread of its own and retries the next port on any error, so a
port out of range kills that thread (OverflowError) and an address that is not
this machine's makes it retry forever: both are refused here first, with one
line each.
"""

from __future__ import annotations

import errno
import ipaddress
import socket
import threading

from .errors import MeltranError

RESOLVE_TIMEOUT = 5.0  # [s] longest wait for a host name to resolve
PORT_MAX = 65535


class AddressError(MeltranError):
    """A host or port the playground cannot listen on."""


def check_port(port: int) -> int:
    """``port`` if it lies in 0..65535 (0: any free port), else ``AddressError``."""
    if isinstance(port, bool) or not isinstance(port, int) or not 0 <= port <= PORT_MAX:
        raise AddressError(f"--port: a port number in 0..{PORT_MAX} (0 = any free port), got {port}")
    return port


def resolve_host(host: str, timeout: float = RESOLVE_TIMEOUT) -> str:
    """The numeric address ``host`` stands for: an IP address as is, a name resolved within ``timeout`` [s]."""
    try:
        return str(ipaddress.ip_address(host))
    except ValueError:
        pass
    if not host or any(c.isspace() for c in host):
        raise AddressError(f"--host: an IP address or a host name, got '{host}'")
    found: list[str] = []
    failed: list[str] = []

    def lookup() -> None:
        try:
            found.append(str(socket.getaddrinfo(host, None, type=socket.SOCK_STREAM)[0][4][0]))
        except (OSError, UnicodeError) as err:
            failed.append(str(getattr(err, "strerror", None) or err))

    worker = threading.Thread(target=lookup, daemon=True)
    worker.start()
    worker.join(timeout)
    if found:
        return found[0]
    why = failed[0] if failed else f"no answer within {timeout:g} s"
    raise AddressError(f"--host: '{host}' is not an IP address and does not resolve ({why})")


def free_port(host: str, port: int) -> int:
    """The first port from ``port`` on that ``host`` can listen on (``port`` 0: any).

    Raises ``AddressError`` when ``host`` is not an address of this machine or
    no port up to 65535 is free.
    """
    address = resolve_host(host)
    family = socket.AF_INET6 if ":" in address else socket.AF_INET
    for candidate in range(check_port(port), PORT_MAX + 1):
        with socket.socket(family, socket.SOCK_STREAM) as probe:
            probe.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
            try:
                probe.bind((address, candidate))
            except OSError as err:
                if err.errno == errno.EADDRINUSE:
                    continue
                raise AddressError(
                    f"--host: cannot listen on {host} ({err.strerror or err}); "
                    "use an address of this machine, e.g. 127.0.0.1 or 0.0.0.0"
                ) from None
            return probe.getsockname()[1] if candidate == 0 else candidate
    raise AddressError(f"--port: no free port from {port} to {PORT_MAX} on {host}")
