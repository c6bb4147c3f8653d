"""``wr-force-monitor evaluate``: estimates vs. truth per run, wheelset, quantity and section."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from wr_force_monitor.cli.params_option import add_params_argument, params_path
from wr_force_monitor.cli.progress import add_progress_argument

DESCRIPTION = """\
Runs the estimator over the sensor topics of each run (as replay does) and
compares uncorrected and corrected estimates with the reference forces per
wheelset, quantity (H, Q outer/inner, Y outer/inner) and section (tangent,
curve, total): agreement as the paper's Eq. 37, RMSE, max |error| and bias.
Prints tables in the layout of the paper's Tables 4-6; --json writes the
layout of docs/evaluation.md, --plots writes PNG figures and report.html."""


def register(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "evaluate",
        help="compare estimates with the reference forces of runs (paper Tables 4-6)",
        description=DESCRIPTION,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument(
        "runs", nargs="+", type=Path, metavar="RUN", help=".mcap recording or .csv export"
    )
    add_params_argument(p)
    p.add_argument("--json", type=Path, default=None, help="write the metrics as JSON")
    p.add_argument(
        "--plots", type=Path, default=None, help="write PNG figures and report.html here"
    )
    p.add_argument("--csv-map", type=Path, default=None, help="column map for CSV exports")
    p.add_argument(
        "--skip-start-s",
        type=float,
        default=1.0,
        help="leave the first seconds of each run out of the metrics (default 1.0)",
    )
    p.add_argument(
        "--lowpass-hz",
        type=float,
        default=None,
        help="zero-phase low-pass of reference and estimate before the metrics "
        "(e.g. 20, as EN 14363; default: raw signals as the paper)",
    )
    add_progress_argument(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from wr_force_monitor.errors import InputDataError
    from wr_force_monitor.evaluation import workflow
    from wr_force_monitor.evaluation.compare import write_json
    from wr_force_monitor.evaluation.csv_import import load_csv_map
    from wr_force_monitor.evaluation.tables import format_tables

    if args.plots:  # before the work: a missing [report] extra is said at once
        from wr_force_monitor.evaluation.report import write_report
    csv_map = load_csv_map(args.csv_map) if args.csv_map else None
    loaded = workflow.load(
        params_path(args), args.runs, csv_map, command="evaluate", progress=args.progress
    )
    if not args.skip_start_s >= 0.0:
        raise InputDataError(f"--skip-start-s = {args.skip_start_s} must be >= 0")
    evaluations = workflow.evaluate_runs(
        loaded.runs, loaded.params, args.skip_start_s, args.lowpass_hz, progress=args.progress
    )
    print(format_tables(evaluations))
    if args.json:
        write_json(evaluations, args.json)
        print(f"wrote {args.json}")
    if args.plots:
        html = write_report(
            args.plots,
            evaluations,
            loaded.params,
            title="wr-force-monitor evaluate",
            progress=args.progress,
        )
        print(f"wrote figures and {html}")
    return 0
