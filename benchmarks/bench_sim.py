"""Speed of the reference model: simulated seconds per wall second, on one core.

Requirement (docs/reference-model.md): >= 1 for the six-wheelset tram with the
track model (goal >= 5 from `simulate` to MCAP). Prints, per case, the
integration alone (in memory) and the full `simulate` to MCAP; the scenarios'
track structure is their own (ballasted) unless a case says rigid.

    .venv/bin/python benchmarks/bench_sim.py [--quick]
        [--baseline REV --rounds 3 --clock cpu|wall]

``--baseline REV`` instead times the code of a git revision and this tree, in
separate processes, old and new interleaved (``--rounds`` pairs), so both see the
same machine load: per round the integration of S4 (tram, its own ballasted track)
and `simulate` S1 to MCAP, by their CPU time (``--clock cpu``, default: what a
shared busy machine disturbs least) or wall time, as simulated seconds per
second (x real time; set-up excluded for the integration, included for
`simulate`). It prints each figure, the medians and their ratio, the load average,
and whether the two trees' recordings hold the same messages (topic, log time,
publish time, bytes).
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
os.environ.setdefault("AMENT_PREFIX_PATH", sys.prefix)

from benchmarks.baseline import add_baseline_arguments, extract, run_child  # noqa: E402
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


#: Run in a child process with the tree to time on sys.path: the integration of S4 and
#: `simulate` S1 to MCAP; prints simulated s, integration s, simulate s (on the clock).
CHILD = """
import os, sys, time
from pathlib import Path
tree = Path(sys.argv[1])
sys.path.insert(0, str(tree))
from wr_force_monitor.sim.recording import simulate
from wr_force_monitor.sim.runner import prepare, run_blocks
from wr_force_monitor.sim.scenario import load_scenario
clock = time.process_time if sys.argv[4] == "cpu" else time.perf_counter
duration = float(sys.argv[3])
vehicle = tree / "config" / "ita_tram_reference_model.yaml"
scen = tree / "config" / "scenarios"
warm = prepare(load_scenario(scen / "S4.yaml"), vehicle, duration_s=0.05)
for _ in run_blocks(warm):  # compiled contact kernel loaded (numba cache)
    pass
sim = prepare(load_scenario(scen / "S4.yaml"), vehicle, duration_s=duration)
t0 = clock()
for _ in run_blocks(sim):
    pass
t1 = clock()
simulate(load_scenario(scen / "S1.yaml"), vehicle, sys.argv[2], progress=False, duration_s=duration)
t2 = clock()
print(f"{sim.duration_s:.6f} {t1 - t0:.6f} {t2 - t1:.6f}")
"""


def _timed(tree: Path, out: Path, duration: float, clock: str) -> list[float]:
    printed = run_child(CHILD, tree, str(out), str(duration), clock)
    return [float(x) for x in printed.split()[-3:]]


def _messages(path: Path) -> list[tuple[str, int, int, bytes]]:
    from mcap.reader import make_reader

    with path.open("rb") as f:
        return [
            (channel.topic, m.log_time, m.publish_time, m.data)
            for _, channel, m in make_reader(f).iter_messages(log_time_order=False)
        ]


def compare(baseline: str, rounds: int, duration: float, clock: str) -> None:
    """Old (``baseline``) and new interleaved, each in its own process."""
    with tempfile.TemporaryDirectory(prefix="bench_sim_") as tmp:
        folder = Path(tmp)
        old_tree = extract(baseline, folder / "baseline")
        rates: dict[str, list[tuple[float, float]]] = {"old": [], "new": []}
        for k in range(rounds):
            for label, tree in (("old", old_tree), ("new", ROOT)):
                sim_s, integ, simul = _timed(tree, folder / f"{label}.mcap", duration, clock)
                rates[label].append((sim_s / integ, sim_s / simul))
                print(
                    f"round {k + 1} {label}: integrate S4 tram {sim_s / integ:.2f} x real time, "
                    f"simulate S1 tram -> MCAP {sim_s / simul:.2f} x ({clock} time)",
                    flush=True,
                )
        load = os.getloadavg()
        med = {
            label: [statistics.median(r[i] for r in v) for i in range(2)]
            for label, v in rates.items()
        }
        print(
            f"{clock} time, {duration:g} s simulated, median of {rounds}: integrate S4 tram "
            f"old {med['old'][0]:.2f} x, new {med['new'][0]:.2f} x (new/old "
            f"{med['new'][0] / med['old'][0]:.2f}); simulate S1 tram -> MCAP old "
            f"{med['old'][1]:.2f} x, new {med['new'][1]:.2f} x (new/old "
            f"{med['new'][1] / med['old'][1]:.2f}); load average {load[0]:.1f} {load[1]:.1f} "
            f"{load[2]:.1f}"
        )
        same = _messages(folder / "old.mcap") == _messages(folder / "new.mcap")
        print(f"S1 recordings hold the same messages (topic, log/publish time, bytes): {same}")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="shorter runs")
    add_baseline_arguments(parser)
    args = parser.parse_args()
    duration = 5.0 if args.quick else 15.0
    if args.baseline:
        compare(args.baseline, args.rounds, duration, args.clock)
        return 0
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
