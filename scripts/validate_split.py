"""Two parameter files on the same runs: the split of H in curves and the alarm validation.

    python scripts/validate_split.py BEFORE.yaml AFTER.yaml RUN.mcap [RUN.mcap ...]

Prints, per run and wheelset, the corrected Eq. 37 agreement [%] and RMSE [kN] of
Y_outer and Y_inner in curves (transitions and arc) with BEFORE -> AFTER, the worst
and mean over the wheelsets, and for each file the alarm validation of the runs
(evaluation.alarms: recall, latency, false alarms per km on quiet runs), the same
functions `wr-force-monitor evaluate` and the demo use (docs/evaluation.md,
"Tight curves and the Nadal check's bound"). Choices are made on calibration and
validation runs only; test runs only for final figures.
"""

from __future__ import annotations

import sys
from pathlib import Path

from wr_force_monitor.config.params import load_params
from wr_force_monitor.evaluation.alarms import (
    RunAlarms,
    criterion_scores,
    run_table,
    score_table,
)
from wr_force_monitor.evaluation.compare import MetricTree, evaluate_run
from wr_force_monitor.evaluation.demo import run_alarms
from wr_force_monitor.evaluation.sources import load_run

QUANTITIES = ("Y_outer", "Y_inner")


def _cell(tree: MetricTree, ws: str, q: str) -> tuple[float, float]:
    m = tree["corrected"][ws][q]["curve"]
    agreement = m.agreement_pct if m.agreement_pct is not None else float("nan")
    return agreement, m.rmse_n / 1e3


def main(argv: list[str]) -> int:
    if len(argv) < 3:
        print(__doc__, file=sys.stderr)
        return 2
    files = [Path(argv[0]), Path(argv[1])]
    params = [load_params(f) for f in files]
    alarms: list[list[RunAlarms]] = [[], []]
    for path in map(Path, argv[2:]):
        run = load_run(path, params[0])
        evs = [evaluate_run(run, p) for p in params]
        print(
            f"{evs[0].name}: Y in curves, agreement % (RMSE kN), {files[0].name} -> {files[1].name}"
        )
        for ws in sorted(evs[0].metrics["corrected"]):
            cells = []
            for q in QUANTITIES:
                (a0, r0), (a1, r1) = (_cell(e.metrics, ws, q) for e in evs)
                cells.append(f"{q} {a0:6.1f} ({r0:4.2f}) -> {a1:6.1f} ({r1:4.2f})")
            print(f"  {ws}: " + "  ".join(cells))
        for q in QUANTITIES:
            worst, mean = [], []
            for e in evs:
                a = [_cell(e.metrics, ws, q)[0] for ws in e.metrics["corrected"]]
                worst.append(min(a))
                mean.append(sum(a) / len(a))
            print(
                f"  {q}: worst {worst[0]:.1f} -> {worst[1]:.1f}, mean {mean[0]:.1f} -> {mean[1]:.1f}"
            )
        for i, (e, p) in enumerate(zip(evs, params, strict=True)):
            alarms[i].append(run_alarms(e, p))
    for f, ra in zip(files, alarms, strict=True):
        print(f"\nAlarm validation with {f}:")
        print(score_table(criterion_scores(ra), ra))
        print(run_table(ra))
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
