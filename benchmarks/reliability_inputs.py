"""Reliability of the inputs and the server: how hostile input is refused, and what a crowd of clients costs.

Run from the checkout: ``python benchmarks/reliability_inputs.py`` (``--quick`` for a smaller run).
Prints one table:

- terrain files: seeded generated documents (wrong types, NaN/Inf, huge and tiny numbers, many
  segments, deep nesting, BOM, duplicate keys, non-UTF-8) plus special files (FIFO, directory,
  /dev/zero, symlinks), each given to ``meltran-viz walk``: walked (exit 0), refused (exit 2, one
  clean line) or anything else (a traceback, several lines, a hang);
- argument sets: generated ``--set``/``--seed``/``--max-time`` lists, the same way;
- GUI values: values sent by a raw tab to fields, numbers, sliders and buttons of a playground:
  refused in the page, applied, or a dead session;
- the session cap: tabs opened beyond ``--max-sessions``, how many were refused (503), and the
  time a legitimate page request took meanwhile;
- memory: the server's RSS and threads before, after each cycle of a soak (open N tabs, wait for
  their sessions, close them) and at the end.

CPU time is ``time.process_time``, wall time ``time.perf_counter``.
"""

from __future__ import annotations

import argparse
import asyncio
import contextlib
import gc
import io
import json
import os
import random
import shutil
import sys
import tempfile
import threading
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tests"))

from viser_client import RawTab, stalled_session  # noqa: E402

from meltran_viz.cli import main as cli  # noqa: E402
from meltran_viz.resources import preset_path, terrains_dir  # noqa: E402
from meltran_viz.terrain import Terrain  # noqa: E402
from meltran_viz.viz.server import WATCH_PERIOD, Playground  # noqa: E402
from meltran_viz.walk import default_model  # noqa: E402

NUMBERS = [0, -0.0, 1e-300, 5e-324, 1e59, 1e308, 10**400, -(10**400), 0.3, 1.0, 0.019, -1, "NaN", "Infinity", True]
TEXTS = ["", "a\nb", "\x1b[31mred", "x" * 100_000, "\u2028", "ok"]


def _clean_line(text: str) -> bool:
    lines = text.splitlines()
    return len(lines) == 1 and lines[0].isprintable() and len(lines[0]) <= 420 and "Traceback" not in text


def _cli(argv: list[str]) -> str:
    """'walked', 'refused' or 'BROKEN' for one command line (run in this process)."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = cli(argv)
        except BaseException:  # noqa: BLE001 - anything escaping main is what this counts
            return "BROKEN"
    if code == 0 and _clean_line(err.getvalue()):
        return "walked"
    if code == 2 and _clean_line(err.getvalue()) and out.getvalue() == "":
        return "refused"
    return "BROKEN"


def _value(rng: random.Random) -> object:
    pick = rng.random()
    if pick < 0.45:
        value = rng.choice(NUMBERS)
        return float("nan") if value == "NaN" else float("inf") if value == "Infinity" else value
    if pick < 0.6:
        return rng.choice(TEXTS)
    if pick < 0.7:
        return rng.choice([None, [], {}, [1, [2]], {"length": 1}])
    return round(rng.uniform(-0.1, 1.5), 3)


def _document(rng: random.Random) -> bytes:
    junk = rng.random() < 0.7  # else a plausible file (it should walk)
    segments: list[dict[str, object]] = [{"length": 0.9, "height": 0.0}]
    for _ in range(rng.choice([1, 2, 4, 1200] if junk else [1, 2, 4])):
        length = _value(rng) if junk and rng.random() < 0.3 else rng.choice([0.2, 0.3])
        height = _value(rng) if junk and rng.random() < 0.3 else rng.choice([0.0, 0.02, None])
        segments.append({"length": length, "height": height})
    goal = _value(rng) if junk and rng.random() < 0.3 else 1.0
    doc: dict[str, object] = {"format": "meltran-terrain/1", "goal": goal, "segments": segments}
    for key in rng.sample(["x0", "start", "name", "description", "colour", ""], rng.randint(0, 2) if junk else 0):
        doc[key] = _value(rng)
    text = json.dumps(doc, allow_nan=True)
    how = rng.choice(["none"] * 4 + ["bom", "latin1", "dup", "nest", "truncate"]) if junk else "none"
    data = text.encode()
    if how == "bom":
        data = b"\xef\xbb\xbf" + data
    elif how == "latin1":
        data = data.replace(b"o", b"\xf6", 1)
    elif how == "dup":
        data = data.replace(b'"goal":', b'"goal": 1, "goal":', 1)
    elif how == "nest":
        data = data.replace(b'"segments": [', b'"segments": [' + b"[" * 990 + b"]" * 990 + b",", 1)
    elif how == "truncate":
        data = data[: len(data) // 2]
    return data


def terrain_files(n: int, tmp: Path) -> dict[str, int]:
    rng = random.Random(12)
    counts = {"walked": 0, "refused": 0, "BROKEN": 0}
    special = []
    os.mkfifo(tmp / "fifo")
    (tmp / "dir").mkdir()
    for name, target in (("zero.json", "/dev/zero"), ("fifo.json", str(tmp / "fifo")), ("dir.json", str(tmp / "dir"))):
        (tmp / name).symlink_to(target)
        special.append(str(tmp / name))
    special += [str(tmp / "fifo"), str(tmp / "dir"), "/dev/zero", "/dev/null"]
    for i in range(n):
        path = tmp / f"t{i}.json"
        path.write_bytes(_document(rng))
        counts[_cli(["walk", str(path), "--max-time", "0.5", "--out", str(tmp / "out.json")])] += 1
    for path in special:
        counts[_cli(["walk", path])] += 1
    return counts


def argument_sets(n: int) -> dict[str, int]:
    from meltran_viz.params import field_names

    rng = random.Random(34)
    names = [*field_names(), "s_m\x1b[31max", "", "nonsense"]
    counts = {"walked": 0, "refused": 0, "BROKEN": 0}
    for _ in range(n):
        argv = [
            "walk",
            str(preset_path(rng.choice(["flat", "paper_stairs"]))),
            "--max-time",
            rng.choice(["0.5", "0", "nan", "1e400", "x"]),
        ]
        for _ in range(rng.randint(0, 3)):
            value = _value(rng)
            argv += [
                "--set",
                f"{rng.choice(names)}={value!r}" if not isinstance(value, str) else f"{rng.choice(names)}={value}",
            ]
        if rng.random() < 0.3:
            argv.append(f"--seed={rng.choice(['-1', '1.5', '9' * 30, 'x', '3'])}")
        counts[_cli(argv)] += 1
    return counts


class _Loop:
    def __init__(self) -> None:
        self.loop = asyncio.new_event_loop()
        self.thread = threading.Thread(target=self.loop.run_forever, daemon=True)
        self.thread.start()

    def run(self, coroutine: object, timeout: float = 120.0) -> object:
        return asyncio.run_coroutine_threadsafe(coroutine, self.loop).result(timeout)  # type: ignore[arg-type]

    def stop(self) -> None:
        self.loop.call_soon_threadsafe(self.loop.stop)
        self.thread.join(10)


def _playground(tmp: Path, **options: object) -> Playground:
    folder = tmp / f"terrains{time.monotonic_ns()}"
    shutil.copytree(terrains_dir(), folder)
    return Playground(
        Terrain.load(folder / "paper_stairs.json"),
        host="127.0.0.1",
        port=0,
        model=default_model(),
        folder=folder,
        **options,
    )  # type: ignore[arg-type]


def _applied(session: object, last: float) -> bool:
    """The session has applied what was sent (queues empty, an update since ``last``), or it is dead."""
    s = session
    times = s._update_times  # type: ignore[attr-defined]
    quiet = s._inputs.empty() and len(s._debounce) == 0 and bool(times) and times[-1] > last  # type: ignore[attr-defined]
    return quiet or not s._thread.is_alive()  # type: ignore[attr-defined]


def gui_values(n: int, tmp: Path, loop: _Loop) -> dict[str, int]:
    rng = random.Random(56)
    pg = _playground(tmp)
    counts = {"refused in the page": 0, "applied": 0, "dead session": 0}
    try:
        tab = RawTab(f"ws://127.0.0.1:{pg.port}")
        loop.run(tab.__aenter__())
        loop.run(tab.wait_for(lambda: "Walk" in tab.gui and "1: length [m]" in tab.gui))
        session = next(iter(pg.sessions.values()))
        labels = [
            k for k in tab.gui if k not in ("Camera follows", "Save to terrains/", "Overwrite", "Load preset", "Preset")
        ]
        for _ in range(n):
            label = rng.choice(labels)
            value = _value(rng)
            if label in ("Walk", "Pause", "Step", "Reset") or label.startswith(("Add", "Remove", "Random")):
                value = True
            elif label not in ("Segment #", "Seed", "Speed ×", "Time [s]"):
                value = value if isinstance(value, str) else repr(value)
            elif not isinstance(value, float | int) or isinstance(value, bool) or abs(value) > 1e300:
                value = float("nan") if rng.random() < 0.5 else 1e30
            before = (len(tab.notifications()), len(tab.html("meltran-param-error")) + len(tab.html("meltran-message")))
            loop.run(tab.set(label, value))
            last = session._update_times[-1] if session._update_times else 0.0
            loop.run(tab.wait_for(lambda last=last: _applied(session, last), 60.0))
            time.sleep(0.05)  # let the tab receive what the update sent (counted, not asserted)
            after = (len(tab.notifications()), len(tab.html("meltran-param-error")) + len(tab.html("meltran-message")))
            if not session._thread.is_alive() or session.client.client_id not in pg.sessions:
                counts["dead session"] += 1
                break
            counts["refused in the page" if after != before else "applied"] += 1
        loop.run(tab.__aexit__(None, None, None))
    finally:
        pg.stop()
    return counts


def beyond_the_cap(tmp: Path, cap: int, extra: int) -> dict[str, object]:
    import http.client

    pg = _playground(tmp, max_sessions=cap)
    socks = []
    try:
        for _ in range(cap):
            socks.append(stalled_session("127.0.0.1", pg.port))
        refused = 0
        for _ in range(extra):
            try:
                socks.append(stalled_session("127.0.0.1", pg.port))
            except ConnectionRefusedError:
                refused += 1
        wall = time.perf_counter()
        conn = http.client.HTTPConnection("127.0.0.1", pg.port, timeout=30)
        conn.request("GET", "/")
        status = conn.getresponse().status
        ms = 1e3 * (time.perf_counter() - wall)
        return {
            "opened": cap + extra,
            "cap": cap,
            "refused 503": refused,
            "page status": status,
            "page ms": round(ms, 1),
        }
    finally:
        for s in socks:
            s.close()
        pg.stop()


def _rss_mb() -> float:
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024
    return float("nan")


def soak(tmp: Path, loop: _Loop, tabs: int, cycles: int) -> list[tuple[str, float, int]]:
    pg = _playground(tmp, max_sessions=tabs + 1)
    rows = [("start", _rss_mb(), threading.active_count())]

    async def cycle() -> None:
        opened = [RawTab(f"ws://127.0.0.1:{pg.port}") for _ in range(tabs)]
        for tab in opened:
            await tab.__aenter__()
        for tab in opened:
            await tab.wait_for(lambda tab=tab: "Walk" in tab.gui, 120.0)
            await tab.set("Walk", True)
        await asyncio.sleep(1.0)
        for tab in opened:
            await tab.__aexit__(None, None, None)
        await opened[0].wait_for(lambda: not pg.sessions, 60.0)

    try:
        for i in range(cycles):
            loop.run(cycle(), 600.0)
            time.sleep(2 * WATCH_PERIOD)  # the playground's watch gives the closed tabs' memory back
            gc.collect()
            rows.append((f"after cycle {i + 1}", _rss_mb(), threading.active_count()))
    finally:
        pg.stop()
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--quick", action="store_true", help="a smaller run (for a quick look)")
    args = parser.parse_args()
    n_files, n_args, n_gui, tabs, cycles = (200, 200, 60, 5, 3) if args.quick else (1000, 1000, 300, 10, 6)
    default_model()
    loop = _Loop()
    with tempfile.TemporaryDirectory() as tmp_name:
        tmp = Path(tmp_name)
        rows = []
        for what, run in (
            ("terrain files", lambda: terrain_files(n_files, tmp / "files")),
            ("argument sets", lambda: argument_sets(n_args)),
            ("GUI values", lambda: gui_values(n_gui, tmp, loop)),
        ):
            if what == "terrain files":
                (tmp / "files").mkdir()
            cpu, wall = time.process_time(), time.perf_counter()
            counts = run()
            rows.append((what, counts, time.process_time() - cpu, time.perf_counter() - wall))
        print("| inputs | tried | outcome | CPU [s] | wall [s] |")
        print("|---|---|---|---|---|")
        for what, counts, cpu, wall in rows:
            shown = ", ".join(f"{k} {v}" for k, v in counts.items())
            print(f"| {what} | {sum(counts.values())} | {shown} | {cpu:.1f} | {wall:.1f} |")
        cap = beyond_the_cap(tmp, 4, 12)
        print(f"\nsession cap: {cap}")
        print(f"\nsoak: {tabs} tabs opened, walked and closed per cycle")
        print("| when | RSS [MB] | threads |")
        print("|---|---|---|")
        for when, rss, threads in soak(tmp, loop, tabs, cycles):
            print(f"| {when} | {rss:.0f} | {threads} |")
    loop.stop()


if __name__ == "__main__":
    main()
