"""``wr-force-monitor budget SCENARIO.yaml``: the force budget of a reference run."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any


def register(sub: Any) -> None:
    from wr_force_monitor.cli.progress import add_progress_argument
    from wr_force_monitor.cli.simulate import add_run_arguments

    parser = sub.add_parser(
        "budget",
        help="force budget of a reference run: what the onboard balance neglects, in N",
        description=(
            "Simulate a scenario on the reference vehicle model and split each wheelset's "
            "equations into their terms (springs, dampers, inertia, curve acceleration, gravity, "
            "roll inertia, gyroscopic moment, contact-point shift and height, ...), each as its "
            "share of H, Q_left and Q_right. Prints mean / rms / max of every term, of the "
            "contact force, of what the onboard balance accounts for and of the residual "
            "(docs/reference-model.md, 'Force budget')."
        ),
    )
    add_run_arguments(parser)
    parser.add_argument(
        "--wheelset",
        action="append",
        default=None,
        metavar="ID",
        help="print only this wheelset (repeatable; default: all)",
    )
    parser.add_argument(
        "--section",
        choices=("total", "tangent", "curve"),
        default="total",
        help="samples the statistics cover (default: total)",
    )
    parser.add_argument(
        "--summary",
        action="store_true",
        help="print one Markdown row per wheelset and force (residual and neglected terms) "
        "instead of the full table",
    )
    parser.add_argument("--csv", metavar="FILE", help="write every sample's terms (CSV)")
    parser.add_argument(
        "--plot", metavar="FILE.png", help="write the figure (neglected terms vs residual)"
    )
    parser.add_argument(
        "--plot-wheelset",
        default=None,
        metavar="ID",
        help="wheelset of the figure's time series (default: the first)",
    )
    add_progress_argument(parser)
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from wr_force_monitor.cli.simulate import check_duration, vehicle_path
    from wr_force_monitor.errors import ConfigError
    from wr_force_monitor.evaluation.force_budget import (
        budget_table,
        run_force_budget,
        summary_table,
        write_csv,
    )
    from wr_force_monitor.sim.scenario import load_scenario
    from wr_force_monitor.sim.vehicle_model import load_reference_vehicle

    check_duration(args)
    scenario = load_scenario(args.scenario)
    vehicle = vehicle_path(args)
    ids = [w.wid for w in load_reference_vehicle(vehicle, scenario.topology).wheelsets]
    for wid in (args.wheelset or []) + ([args.plot_wheelset] if args.plot_wheelset else []):
        if wid not in ids:  # before the run, not after it
            raise ConfigError(f"wheelset {wid!r}: not in this run (wheelsets: {', '.join(ids)})")
    show = True if args.progress is None else bool(args.progress)
    budget = run_force_budget(scenario, vehicle, args.duration, progress=show)
    if args.summary:
        print(summary_table(budget, args.section), file=sys.stdout)
    else:
        print(budget_table(budget, args.wheelset, args.section), file=sys.stdout)
    if args.csv:
        print(f"samples -> {write_csv(budget, args.csv)}", file=sys.stdout)
    if args.plot:
        from wr_force_monitor.evaluation.force_budget_plot import plot_force_budget
        from wr_force_monitor.evaluation.plots import save

        fig = plot_force_budget(budget, args.plot_wheelset or budget.wheelsets[0])
        print(f"figure -> {save(fig, Path(args.plot))}", file=sys.stdout)
    return 0
