"""Speed of the reference model: simulated seconds per wall second, on one core.

Requirement (docs/reference-model.md): >= 1 for the six-wheelset tram with the
track model (goal >= 5 from `simulate` to MCAP). Prints, per case, the
integration alone (in memory) and the full `simulate` to MCAP; the scenarios'
track structure is their own (ballasted) unless a case says rigid.

    .venv/bin/python benchmarks/bench_sim.py [--quick]
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
os.environ.setdefault("AMENT_PREFIX_PATH", sys.prefix)

from wr_force_monitor.sim.recording import simulate  # noqa: E402
from wr_force_monitor.sim.runner import prepare, run_blocks  # noqa: E402
from wr_force_monitor.sim.scenario import load_scenario  # noqa: E402

VEHICLE = ROOT / "config" / "ita_tram_reference_model.yaml"


def integrate_only(
    scenario_path: Path,
    topology: str,
    duration: float,
    jacobian_interval: int = 1,
    structure: str | None = None,
) -> tuple[float, float, float]:
    from dataclasses import replace

    sc = replace(
        load_scenario(scenario_path), topology=topology, jacobian_interval=jacobian_interval
    )
    if structure is not None:
        sc = replace(sc, track=replace(sc.track, structure=structure))
    t0 = time.perf_counter()
    sim = prepare(sc, VEHICLE, duration_s=duration)
    t1 = time.perf_counter()
    for _ in run_blocks(sim):
        pass
    t2 = time.perf_counter()
    return sim.duration_s, t1 - t0, t2 - t1


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="shorter runs")
    args = parser.parse_args()
    duration = 5.0 if args.quick else 15.0
    scen = ROOT / "config" / "scenarios"
    print(f"{'case':44s} {'sim s':>7s} {'setup s':>8s} {'wall s':>7s} {'sim/wall':>9s}")
    for name, topology, jac, structure in (
        ("S2", "tram", 1, None),
        ("S4", "tram", 1, None),
        ("S4", "tram", 2, None),
        ("S4", "one_bogie", 1, None),
        ("S4", "tram", 1, "rigid"),
    ):
        sim_s, setup, wall = integrate_only(
            scen / f"{name}.yaml", topology, duration, jac, structure
        )
        label = f"integrate {name} {topology} (jacobian every {jac} step)"
        if structure is not None:
            label = f"integrate {name} {topology} {structure} track"
        print(f"{label:44s} {sim_s:7.2f} {setup:8.2f} {wall:7.2f} {sim_s / wall:9.2f}")
    with tempfile.TemporaryDirectory() as tmp:
        for name in ("S1", "S4"):
            sc = load_scenario(scen / f"{name}.yaml")
            summary = simulate(
                sc, VEHICLE, Path(tmp) / f"{name}.mcap", progress=False, duration_s=duration
            )
            size = (Path(tmp) / f"{name}.mcap").stat().st_size / 1e6
            label = f"simulate {name} tram -> MCAP ({size:.1f} MB)"
            print(
                f"{label:44s} {summary.simulated_s:7.2f} {'-':>8s} {summary.wall_s:7.2f} "
                f"{summary.real_time_factor:9.2f}"
            )
    return 0


if __name__ == "__main__":
    sys.exit(main())
