"""Walks over narrow bumps and dips on flat ground: how many fall (StepJudge._narrow; README "How the map copes").

Every combination of 6 positions (0.45-1.33 m), 7 widths (5 mm-6 cm) and 8 heights (4-30 mm up, 6-20 mm
down) of one feature on the flat 2.8 m tread, walked with the default parameters (2 seeds under noise):

    python benchmarks/narrow_features.py [--noise 0.002]   (from the checkout root)

prints the outcomes and the falls with the feature that caused them.
"""

from __future__ import annotations

import argparse
import collections

from meltran_viz import WalkParams, simulate
from meltran_viz.terrain_gen import feature

POSITIONS = (0.45, 0.62, 0.8, 0.97, 1.15, 1.33)  # [m] where the feature starts
WIDTHS = (0.005, 0.01, 0.015, 0.02, 0.03, 0.045, 0.06)  # [m]
HEIGHTS = (0.004, 0.006, 0.01, 0.02, 0.03, -0.006, -0.01, -0.02)  # [m] above (below) the tread


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--noise", type=float, default=0.0, help="sensor_noise [m] (default 0)")
    args = parser.parse_args()
    seeds = (0, 1) if args.noise else (0,)
    outcomes: collections.Counter[str] = collections.Counter()
    falls = []
    for x in POSITIONS:
        for width in WIDTHS:
            for height in HEIGHTS:
                for seed in seeds:
                    result = simulate(feature(x, width, height), WalkParams(sensor_noise=args.noise), seed=seed)
                    outcomes[result.outcome] += 1
                    if result.outcome == "fell":
                        falls.append(
                            f"  x={x} m, {width * 1000:g} mm x {height * 1000:+g} mm, seed {seed}: {result.reason}"
                        )
    print(
        f"{sum(outcomes.values())} walks, sensor_noise {args.noise} m: "
        + ", ".join(f"{k} {v}" for k, v in sorted(outcomes.items()))
    )
    print("\n".join(falls))


if __name__ == "__main__":
    main()
