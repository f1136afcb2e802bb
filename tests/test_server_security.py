"""Only the playground's own pages drive it: Host, Origin and token checks, the session cap, slow clients.

Every test runs a real Playground on 127.0.0.1 (port 0) and talks to it with
raw HTTP and raw WebSocket clients (the ``websockets`` package viser uses).
"""

from __future__ import annotations

import asyncio
import http.client
import shutil
import socket
import sys
from collections.abc import Iterator
from pathlib import Path

import pytest
import websockets
from viser_client import SUBPROTOCOL, RawTab, run_async, stalled_session
from waiting import wait_until

from meltran_viz.errors import PlannerError
from meltran_viz.resources import terrains_dir
from meltran_viz.terrain import Terrain
from meltran_viz.viz.access import AccessError, AccessPolicy, normalise_origin
from meltran_viz.viz.gui_planners import PlannerPolicy
from meltran_viz.viz.inputs import Press
from meltran_viz.viz.server import Playground, check_server_args
from meltran_viz.walk import default_model

MODEL = default_model()


def serve(tmp_path: Path, **options: object) -> Playground:
    folder = tmp_path / "terrains"
    shutil.copytree(terrains_dir(), folder)
    return Playground(
        Terrain.load(folder / "flat.json"), host="127.0.0.1", port=0, model=MODEL, folder=folder, **options
    )  # type: ignore[arg-type]


@pytest.fixture
def playground(tmp_path: Path) -> Iterator[Playground]:
    pg = serve(tmp_path)
    try:
        yield pg
    finally:
        pg.stop()


def get(port: int, host: str | None, path: str = "/", headers: dict[str, str] | None = None) -> tuple[int, bytes, str]:
    """(status, body, Set-Cookie) of a GET sent with exactly this Host header (None: none at all)."""
    conn = http.client.HTTPConnection("127.0.0.1", port, timeout=20)
    conn.putrequest("GET", path, skip_host=True)
    if host is not None:
        conn.putheader("Host", host)
    for key, value in (headers or {}).items():
        conn.putheader(key, value)
    conn.endheaders()
    response = conn.getresponse()
    body = response.read()
    conn.close()
    return response.status, body, response.getheader("Set-Cookie") or ""


async def upgrade(url: str, origin: str | None = None, headers: dict[str, str] | None = None, **tcp: object) -> int:
    """The HTTP status the WebSocket upgrade gets (101 when it opens); ``tcp`` can aim it elsewhere than ``url``."""
    try:
        async with websockets.connect(
            url,
            **tcp,  # type: ignore[arg-type]
            origin=origin,  # type: ignore[arg-type]
            additional_headers=headers,
            subprotocols=[SUBPROTOCOL],  # type: ignore[list-item]
            open_timeout=20,
        ):
            return 101
    except websockets.InvalidStatus as err:
        body = err.response.body.decode()
        assert body.endswith("\n") and body[:-1].isprintable() and len(body) < 200  # one printable line
        return err.response.status_code


def test_http_with_a_foreign_host_is_refused(playground: Playground) -> None:
    """DNS rebinding: a request naming any other Host (or port, or none) gets 403 and one line; loopback names 200."""
    port = playground.port
    for host in ("evil.example", f"evil.example:{port}", f"127.0.0.1:{port + 1}", f"127.0.0.1.evil.example:{port}"):
        status, body, _ = get(port, host)
        assert status == 403, host
        assert body.decode().count("\n") == 1 and "Host" in body.decode()
    assert get(port, None)[0] == 403
    for host in (f"127.0.0.1:{port}", f"localhost:{port}", f"[::1]:{port}", f"LOCALHOST:{port}"):
        assert get(port, host)[0] == 200, host


@pytest.mark.parametrize(
    "origin",
    ["http://evil.example", "null", "http://127.0.0.1.evil.example:{port}", "http://127.0.0.1:{other}", "file://"],
)
def test_websocket_from_a_foreign_origin_is_refused(playground: Playground, origin: str) -> None:
    """A page of another origin (or null, or a look-alike name, or another port) cannot open a session."""
    port = playground.port
    origin = origin.format(port=port, other=port + 1)
    assert run_async(upgrade(f"ws://127.0.0.1:{port}", origin)) == 403
    assert playground.sessions == {}
    assert playground.gate.refused.get("origin", 0) >= 1


def test_the_own_page_gets_a_session(playground: Playground) -> None:
    """The server's own origin (under any loopback name it answers to) gets a session with its controls."""
    port = playground.port

    async def run() -> None:
        for origin in (f"http://127.0.0.1:{port}", f"http://localhost:{port}"):
            async with RawTab(f"ws://127.0.0.1:{port}", origin=origin) as tab:
                await tab.wait_for(lambda tab=tab: "Walk" in tab.gui, what="the Walk button")

    run_async(run())


def test_a_websocket_with_a_foreign_host_is_refused(playground: Playground) -> None:
    """The upgrade request itself must name this server in Host."""
    port = playground.port
    status = run_async(upgrade(f"ws://evil.example:{port}", host="127.0.0.1", port=port))
    assert status == 403


def test_the_token_is_needed_everywhere(tmp_path: Path) -> None:
    """With a token, HTTP and WebSocket need it (query, header or the page's cookie); wrong or missing: 403."""
    pg = serve(tmp_path, require_token=True)
    try:
        port, token = pg.port, pg.token
        assert token and f"?token={token}" in pg.url()
        host = f"127.0.0.1:{port}"
        assert get(port, host)[0] == 403
        assert get(port, host, "/?token=wrong")[0] == 403
        status, _, cookie = get(port, host, f"/?token={token}")
        assert status == 200 and token in cookie and "HttpOnly" in cookie
        name_value = cookie.split(";")[0]
        assert get(port, host, "/", {"Cookie": name_value})[0] == 200
        url = f"ws://127.0.0.1:{port}"
        assert run_async(upgrade(url)) == 403
        assert run_async(upgrade(url + "/?token=" + "x" * len(token))) == 403
        assert run_async(upgrade(url + f"/?token={token}")) == 101
        assert run_async(upgrade(url, headers={"Cookie": name_value})) == 101
        assert run_async(upgrade(url, headers={"Authorization": f"token {token}"})) == 101
    finally:
        pg.stop()


def test_more_clients_than_the_cap_leave_the_server_responsive(tmp_path: Path) -> None:
    """Beyond max_sessions, upgrades get 503 at once; a tab already open still answers, and the page is served."""
    pg = serve(tmp_path, max_sessions=3)
    stalled: list[socket.socket] = []
    try:
        port = pg.port

        async def run() -> None:
            async with RawTab(f"ws://127.0.0.1:{port}") as tab:
                await tab.wait_for(lambda: "Walk" in tab.gui, what="the legitimate tab's controls")
                stalled.extend(stalled_session("127.0.0.1", port) for _ in range(2))
                await tab.wait_for(lambda: len(pg.sessions) == 3, what="three sessions")
                refused = 0
                for _ in range(5):
                    with pytest.raises(ConnectionRefusedError, match="503"):
                        stalled_session("127.0.0.1", port)
                    refused += 1
                assert refused == 5 and pg.gate.refused.get("too", 0) == 5
                assert get(port, f"127.0.0.1:{port}")[0] == 200
                before = len(tab.html("Pattern"))
                await tab.set("Walk", True)  # the legitimate tab still drives its walk
                await tab.wait_for(lambda: len(tab.html("Pattern")) > before + 5, what="status updates after Walk")

        run_async(run())
    finally:
        for sock in stalled:
            sock.close()
        pg.stop()


def test_a_client_that_does_not_read_is_dropped_and_its_session_freed(tmp_path: Path) -> None:
    """A tab that stops reading while its walk plays is cut off; its session and thread end; a new tab gets in."""
    pg = serve(tmp_path, max_sessions=1, stall_timeout=0.5)
    sock = None
    try:
        port = pg.port
        sock = stalled_session("127.0.0.1", port)
        wait_until(lambda: len(pg.sessions) == 1, what="the stalled tab's session")
        session = next(iter(pg.sessions.values()))
        session.emit(Press("walk"))  # the walk plays: scene updates pile up unread
        wait_until(lambda: pg.gate.dropped >= 1 and not pg.sessions, 60.0, "the stalled tab dropped")
        wait_until(lambda: not session._thread.is_alive(), what="its session thread ended")

        async def run() -> None:
            async with RawTab(f"ws://127.0.0.1:{port}") as tab:
                await tab.wait_for(lambda: "Walk" in tab.gui, what="a new tab's controls")

        run_async(run())
    finally:
        if sock is not None:
            sock.close()
        pg.stop()


def test_a_connection_that_never_says_hello_is_closed(tmp_path: Path) -> None:
    """A WebSocket that never becomes a session (no hello) does not hold a slot past hello_timeout."""
    pg = serve(tmp_path, max_sessions=1, hello_timeout=0.5)
    try:
        port = pg.port

        async def run() -> None:
            async with websockets.connect(
                f"ws://127.0.0.1:{port}",
                subprotocols=[SUBPROTOCOL],  # type: ignore[list-item]
                open_timeout=20,
            ) as ws:
                with pytest.raises(websockets.ConnectionClosed):
                    while True:  # the server's messages, until it closes the connection
                        await asyncio.wait_for(ws.recv(), 30.0)

        run_async(run())
        wait_until(lambda: not pg.server._websock_server._live_connections, what="the connection closed")
    finally:
        pg.stop()


def test_server_options_are_checked() -> None:
    """Ports, caps, hosts and origins that cannot work are refused in one line naming the option."""
    for args, word in (
        (("127.0.0.1", 99999, (), 16), "--port"),
        (("127.0.0.1", 8080, (), 0), "--max-sessions"),
        (("bad host\n", 8080, (), 16), "--host"),
        (("127.0.0.1", 8080, ("evil.example",), 16), "origin"),
        (("127.0.0.1", 8080, ("http://a.example/path",), 16), "origin"),
    ):
        with pytest.raises(AccessError, match=word) as err:
            check_server_args(*args)  # type: ignore[arg-type]
        assert "\n" not in str(err.value)
    assert normalise_origin("HTTPS://Example.COM:443") == "https://example.com"


def test_policy_beyond_loopback_needs_a_token_and_names() -> None:
    """Bound to every address: a token is made; IP literals are served, other names only when allowed."""
    policy = AccessPolicy.for_server("0.0.0.0", 8080, ["https://lab.example"])
    assert policy.token
    ok = {"Host": "192.168.1.5:8080", "Authorization": f"token {policy.token}"}
    assert policy.check("/", ok) is None
    assert policy.check("/", {**ok, "Host": "rebind.example:8080"}) is not None
    assert policy.check("/", {**ok, "Host": "lab.example:8080"}) is None
    up = {**ok, "Upgrade": "websocket", "Origin": "https://lab.example"}
    assert policy.check("/", up) is None
    assert policy.check("/", {**up, "Origin": "https://evil.example"}) is not None
    assert policy.check("/", {"Host": "192.168.1.5:8080"}) is not None  # no token


@pytest.mark.parametrize(
    ("args", "word"),
    [
        (["--port", "abc"], "--port"),
        (["--port", "99999"], "--port"),
        (["--max-sessions", "0"], "--max-sessions"),
        (["--allow-origin", "evil.example"], "origin"),
        (["--bogus"], "--bogus"),
        (["--planner", "no_such_module_xyz:plan", "--port", "0"], "planner 'no_such_module_xyz:plan'"),
    ],
)
def test_app_arguments_are_refused_in_one_line(args: list[str], word: str) -> None:
    """python app.py with a bad option: exit 2 and one line naming it (not a library's usage box), nothing served."""
    import subprocess
    import sys

    app = Path(__file__).resolve().parent.parent / "app.py"
    run = subprocess.run([sys.executable, str(app), *args], capture_output=True, text=True, timeout=120)
    assert run.returncode == 2 and run.stdout == ""
    (line,) = run.stderr.splitlines()
    assert line.startswith("app.py: error: ") and word in line and line.isprintable()


def test_beyond_loopback_a_page_walks_only_the_planners_offered(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Served beyond loopback (here: told so), a MODULE:NAME typed in the Params or Compare tab is refused in one
    line and never imported (whoever holds the URL would choose server-side code); the built-ins and the
    planners named at start-up (``--planner``) walk."""
    canary = "meltran_canary_planner_xyz"
    (tmp_path / f"{canary}.py").write_text("raise SystemExit('imported')\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    with pytest.raises(PlannerError, match="no_such_module_xyz"):  # an offered planner is loaded at start-up
        serve(tmp_path / "bad", planners=("no_such_module_xyz:plan",))
    pg = serve(tmp_path, planners=("examples.my_planner:plan",), planner_imports=False)
    try:

        async def run() -> None:
            async with RawTab(f"ws://127.0.0.1:{pg.port}") as tab:
                field = "name or MODULE:NAME"
                await tab.wait_for(lambda: field in tab.gui and "planner B" in tab.gui, what="the planner fields")
                await tab.wait_for(lambda: pg.sessions, what="the session")
                session = next(iter(pg.sessions.values()))
                await tab.set(field, f"{canary}:plan")
                await tab.wait_for(lambda: tab.html("serves other machines"), what="the refusal")
                assert session.runner.params.planner == "paper"
                await tab.set(field, "examples.my_planner:plan")
                await tab.wait_for(lambda: session.runner.params.planner == "examples.my_planner:plan", what="walk")
                await tab.set("planner B", f"{canary}:plan")
                await tab.set("Compare planners", True)
                await tab.wait_for(lambda: tab.html('data-outcome-b="error"'), timeout=120, what="B's error row")
                assert "serves other machines" in tab.html("data-outcome-b")[-1]
                await tab.set("parameter →", "planner")  # not in the dropdown: a page could still send it
                await tab.set("values →", f"{canary}:plan")
                await tab.set("Run study", True)
                await tab.wait_for(lambda: tab.html("not one the Study tab sweeps"), what="the study's refusal")

        run_async(run())
    finally:
        pg.stop()
    assert canary not in sys.modules
    assert PlannerPolicy().check("anything:at_all") is None  # on loopback (the default) a page may name any
