#!/usr/bin/env python3
"""Dynamic wheel loads of the reference model against Eisenmann's relation.

Runs the tram on tangent track with random irregularities of each quality
class (very_good, good, poor; sim/irregularities.py) at tram speeds and prints,
per run, the standard deviation of every wheel's Q about its mean as a
fraction of that mean (mean and largest over the twelve wheels) beside
Eisenmann's n phi(V) (sim/eisenmann.py), and the hand check of the model's
own figure: the quasi-static load transfer of each bogie on its primary
springs under the run's twist (sim.eisenmann.twist_load_fraction).
docs/reference-model.md quotes its output.

Usage: ``python scripts/check_eisenmann.py [--speeds 20 40] [--seeds 1 2]
[--duration 12] [--structure ballasted] [--topology tram]``
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from wr_force_monitor.sim.eisenmann import (  # noqa: E402
    EISENMANN_N,
    eisenmann_fraction,
    run_statistics,
)
from wr_force_monitor.sim.irregularities import QUALITY_CLASSES  # noqa: E402

VEHICLE = ROOT / "config" / "ita_tram_reference_model.yaml"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--speeds", type=float, nargs="+", default=[20.0, 40.0])
    parser.add_argument("--seeds", type=int, nargs="+", default=[1, 2])
    parser.add_argument("--duration", type=float, default=12.0, help="simulated s per run")
    parser.add_argument("--structure", default="ballasted", help="track.structure")
    parser.add_argument("--topology", default="tram", choices=["tram", "one_bogie"])
    args = parser.parse_args()
    print(
        f"{'quality':10s} {'sigma D1 mm':>11s} {'V km/h':>6s} {'seed':>4s} "
        f"{'std Q/Q0 mean':>13s} {'max':>6s} {'Eisenmann':>9s} {'ratio':>6s} "
        f"{'twist hand':>10s} {'model/twist':>11s} {'wall s':>6s}",
        flush=True,
    )
    for quality in EISENMANN_N:
        sigma = QUALITY_CLASSES[quality].sigma_level_m * 1e3
        for speed in args.speeds:
            for seed in args.seeds:
                t0 = time.perf_counter()
                stats = run_statistics(
                    VEHICLE, quality, speed, seed, args.duration, args.topology, args.structure
                )
                anchor = eisenmann_fraction(quality, speed)
                print(
                    f"{quality:10s} {sigma:11.2f} {speed:6.0f} {seed:4d} "
                    f"{stats.mean_fraction:13.3f} {stats.std_fraction.max():6.3f} "
                    f"{anchor:9.2f} {stats.mean_fraction / anchor:6.2f} "
                    f"{stats.twist_fraction:10.3f} {stats.mean_fraction / stats.twist_fraction:11.2f} "
                    f"{time.perf_counter() - t0:6.1f}",
                    flush=True,
                )
    return 0


if __name__ == "__main__":
    sys.exit(main())
