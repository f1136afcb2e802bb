"""Re-plan latency and scene update rate of the browser playground, measured on the server side.

Starts the playground in-process on a free loopback port, opens it in headless
Chromium (one real client), then feeds edits into that tab's session through
the same queue its GUI callbacks use:

* parameter edits (each restarts the walk from t = 0);
* terrain edits while the robot walks (each changes the ground from the
  playhead on: the past is kept, the future re-simulated).

Re-plan latency is the session's own figure: from the moment an edit arrived
to the end of the scene update that shows the new walk [ms] (target < 100 ms).
Also printed: the time until the whole re-planned walk is simulated, the
scene updates per second during playback at 1x and 4x (target >= 30), and, with
no browser, the CPU time of the session's runner simulating the whole walk in its
10 ms slices (``WalkRunner.extend``) against one ``simulate``.

    python -m benchmarks.bench_replan [--edits 20]   (from the checkout root; needs /usr/bin/chromium)
"""

from __future__ import annotations

import argparse
import statistics
import time

from playwright.sync_api import sync_playwright

from meltran_viz.resources import preset_path
from meltran_viz.viz.inputs import EditSegment, Input, Press, SetParam, SetSpeed
from meltran_viz.viz.server import Playground, load_start_terrain
from meltran_viz.viz.session import Session
from meltran_viz.walk import default_model

CHROMIUM_ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                 "--disable-background-networking", "--disable-component-update", "--disable-sync"]  # fmt: skip


def edit_and_time(session: Session, item: Input, timeout: float = 5.0) -> tuple[float, float]:
    """Send one edit; return (re-plan latency [ms], time until the walk is simulated to its end [ms])."""
    count = len(session.replan_ms)
    start = time.perf_counter()
    session.emit(item)
    while len(session.replan_ms) == count:
        if time.perf_counter() - start > timeout:
            raise TimeoutError(f"no scene update after {item}")
        time.sleep(0.0005)
    while not session.runner.walker.done and time.perf_counter() - start < timeout:
        time.sleep(0.0005)
    return session.replan_ms[-1], 1e3 * (time.perf_counter() - start)


def summary(name: str, values: list[float]) -> str:
    values = sorted(values)
    p95 = values[min(len(values) - 1, int(0.95 * len(values)))]
    return (
        f"{name:<44} median {statistics.median(values):6.1f}  p95 {p95:6.1f}  max {values[-1]:6.1f}  (n={len(values)})"
    )


def runner_cpu(repeats: int = 5) -> str:
    """The runner's whole walk of paper_stairs in the session's slices against one ``simulate``: CPU ms."""
    from meltran_viz import Terrain, WalkParams
    from meltran_viz.viz.runner import WalkRunner
    from meltran_viz.viz.session import SIM_BUDGET
    from meltran_viz.walk import simulate

    model, terrain = default_model(), Terrain.load(preset_path("paper_stairs"))
    simulate(terrain)  # warm
    sliced, whole = [], []
    for _ in range(repeats):
        runner = WalkRunner(terrain, WalkParams(), model)
        start = time.process_time()
        while not runner.walker.done:
            runner.extend(float("inf"), SIM_BUDGET)
        sliced.append(1e3 * (time.process_time() - start))
        start = time.process_time()
        simulate(terrain)
        whole.append(1e3 * (time.process_time() - start))
    ratio = statistics.median(sliced) / statistics.median(whole)
    return (
        f"runner, whole walk in {SIM_BUDGET * 1e3:.0f} ms slices: CPU {statistics.median(sliced):.1f} ms"
        f" [{min(sliced):.1f}, {max(sliced):.1f}]; one simulate: {statistics.median(whole):.1f} ms"
        f" [{min(whole):.1f}, {max(whole):.1f}] ({ratio:.2f}x; median [range] of {repeats})"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--edits", type=int, default=20, help="edits of each kind")
    args = parser.parse_args()
    model = default_model()
    playground = Playground(load_start_terrain(preset_path("paper_stairs"), model), port=0, model=model)
    try:
        with sync_playwright() as p:
            browser = p.chromium.launch(executable_path="/usr/bin/chromium", args=CHROMIUM_ARGS)
            page = browser.new_page(viewport={"width": 1280, "height": 800})
            page.goto(f"http://127.0.0.1:{playground.port}/")
            page.wait_for_selector("#meltran-status", timeout=60_000)
            (session,) = playground.sessions.values()
            run(session, args.edits)
            browser.close()
    finally:
        playground.stop()


def run(session: Session, edits: int) -> None:
    time.sleep(1.0)
    params, params_done = [], []
    for k in range(edits):
        latency, done = edit_and_time(session, SetParam("s_d", f"{0.120 + 0.002 * (k % 5):.3f}"))
        params.append(latency)
        params_done.append(done)
    session.emit(SetSpeed(1.0))
    session.emit(Press("walk"))
    time.sleep(3.0)
    rate_1x = session.update_rate
    terrain, terrain_done, playheads = [], [], []
    for k in range(edits):
        length = "0.22" if k % 2 else "0.24"  # the upper tread, ahead of the robot for most of the walk
        playheads.append(session.playback.t)
        latency, done = edit_and_time(session, EditSegment(2, length, "0.038"))
        terrain.append(latency)
        terrain_done.append(done)
        time.sleep(0.25)
    session.emit(Press("reset"))
    session.emit(SetSpeed(4.0))
    session.emit(Press("walk"))
    time.sleep(2.0)
    rate_4x = session.update_rate
    print("re-plan latency, edit -> scene updated [ms]:")
    print(summary("  parameter edit (restart from t = 0)", params))
    print(summary(f"  terrain edit at playhead {min(playheads):.1f}-{max(playheads):.1f} s", terrain))
    print("edit -> whole re-planned walk simulated [ms]:")
    print(summary("  parameter edit", params_done))
    print(summary("  terrain edit", terrain_done))
    print(f"scene updates per second while playing: {rate_1x:.1f} at 1x, {rate_4x:.1f} at 4x (target >= 30)")
    print(runner_cpu())


if __name__ == "__main__":
    main()
