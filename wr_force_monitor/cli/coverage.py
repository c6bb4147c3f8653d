"""``wr-force-monitor coverage``: how often the truth lies inside the published 95 % band."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from wr_force_monitor.cli.params_option import add_params_argument, params_path
from wr_force_monitor.cli.progress import add_progress_argument

DESCRIPTION = """\
Runs the estimator over each run as replay does and counts, per quantity
(H, Q outer/inner, Y outer/inner, Y/Q outer/inner) and section (tangent,
curve, total), the share of samples whose reference value lies within
+-1.96 u of the estimate, u the standard uncertainty the estimator publishes
(docs/estimator.md, "Uncertainty"). One table row per run and section, then
the runs pooled; --group NAME=RUN,RUN,... pools named groups instead (e.g.
condition classes). The goal is 93-97 %."""


def register(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "coverage",
        help="coverage of the published uncertainty's 95 % band on runs with truth",
        description=DESCRIPTION,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("runs", nargs="+", type=Path, metavar="RUN", help=".mcap recording")
    add_params_argument(p)
    p.add_argument(
        "--group",
        action="append",
        default=[],
        metavar="NAME=RUN,RUN",
        help="pool these runs (file stems) under NAME; repeatable",
    )
    p.add_argument(
        "--skip-start-s",
        type=float,
        default=1.0,
        help="leave the first seconds of each run out (default 1.0, as evaluate)",
    )
    add_progress_argument(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from wr_force_monitor.errors import InputDataError
    from wr_force_monitor.evaluation import workflow
    from wr_force_monitor.evaluation.coverage import coverage_table, pooled, run_coverage

    if not args.skip_start_s >= 0.0:
        raise InputDataError(f"--skip-start-s = {args.skip_start_s} must be >= 0")
    groups: dict[str, list[str]] = {}
    for g in args.group:
        name, sep, members = g.partition("=")
        if not sep or not name or not members:
            raise InputDataError(f"--group {g!r}: must be NAME=RUN,RUN,...")
        groups[name] = [m for m in members.split(",") if m]
    loaded = workflow.load(
        params_path(args), args.runs, None, command="coverage", progress=args.progress
    )
    per_run = {r.name: run_coverage(r, loaded.params, args.skip_start_s) for r in loaded.runs}
    for name, members in groups.items():
        unknown = [m for m in members if m not in per_run]
        if unknown:
            raise InputDataError(
                f"--group {name}: {', '.join(unknown)} not among the runs ({', '.join(per_run)})"
            )
    rows = [(name, pooled([cov])) for name, cov in per_run.items()]
    if groups:
        rows += [(name, pooled([per_run[m] for m in ms])) for name, ms in groups.items()]
    else:
        rows.append(("all runs", pooled(per_run.values())))
    print(coverage_table(rows))
    return 0
