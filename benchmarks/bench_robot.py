"""Benchmark of the Meltran II model: cost of one control tick's kinematics, the sensor pose and RNEA.

Prints microseconds per call. Target: configuration() + frame_positions() + com()
well under 50 us (the control loop runs at 1 kHz, §3).

    python -m benchmarks.bench_robot [--repeat N]   (from the checkout root)
"""

from __future__ import annotations

import argparse
import math
import time
from collections.abc import Callable

import numpy as np

from meltran_viz.robot import MeltranModel


def per_call_us(fn: Callable[[int], object], n: int) -> float:
    """Best of three runs of n calls, [us] per call."""
    best = math.inf
    for _ in range(3):
        start = time.perf_counter()
        for i in range(n):
            fn(i)
        best = min(best, time.perf_counter() - start)
    return 1e6 * best / n


def main(repeat: int = 20000) -> None:
    robot = MeltranModel()
    phases = np.linspace(0.0, 1.0, 97)

    def pose(i: int) -> tuple[tuple[float, float], float, tuple[float, float], tuple[float, float]]:
        f = phases[i % len(phases)]
        hip = (-0.06 + 0.12 * f, 0.25)
        swing = (-0.12 + 0.24 * f, 0.03 * math.sin(math.pi * f))
        return hip, 0.01 * math.sin(6.0 * f), (0.0, 0.0), swing

    poses = [pose(i) for i in range(len(phases))]
    qs = [robot.configuration(*p) for p in poses]
    rng = np.random.default_rng(0)
    vs = rng.normal(size=(len(qs), robot.model.nv))
    as_ = rng.normal(size=(len(qs), robot.model.nv))
    m = len(poses)

    def tick(i: int) -> None:
        q = robot.configuration(*poses[i % m])
        robot.frame_positions(q)
        robot.com(q)

    rows = [
        ("configuration", lambda i: robot.configuration(*poses[i % m])),
        ("frame_positions", lambda i: robot.frame_positions(qs[i % m])),
        ("com", lambda i: robot.com(qs[i % m])),
        ("tick: configuration + frame_positions + com", tick),
        ("sensor_pose", lambda i: robot.sensor_pose(poses[i % m][0], poses[i % m][1])),
        ("joint_torques", lambda i: robot.joint_torques(qs[i % m], vs[i % m], as_[i % m], "left")),
        ("zmp", lambda i: robot.zmp(qs[i % m], vs[i % m], as_[i % m], "left")),
    ]
    for name, fn in rows:
        print(f"{name:45s} {per_call_us(fn, repeat):8.2f} us/call")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=20000, help="calls per timing run")
    main(parser.parse_args().repeat)
