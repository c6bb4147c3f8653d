"""``wr-force-monitor demo`` (what ``make demo`` runs): the whole method on the reference model."""

from __future__ import annotations

import argparse
import os
from pathlib import Path
from typing import Any

from wr_force_monitor.config.files import (
    CAMPAIGN,
    DEFAULT_PARAMS,
    PAPER_PARAMS,
    REFERENCE_VEHICLE,
    SCENARIOS,
    config_path,
)

DESCRIPTION = """\
Simulates the evaluation campaign of CAMPAIGN/ (calibration.yaml, validation.yaml,
test.yaml: docs/evaluation.md) with the reference model, reusing runs in OUT/runs
whose scenario and model are unchanged; calibrates on the calibration runs only,
compares the paper's distribution family with the creep model (global and
per-wheelset coefficients, three correction bases: the base file's, rich,
piecewise) on the validation runs only,
evaluates the test runs with the chosen file, and writes OUT/calibrated.yaml,
OUT/evaluation.json and OUT/report.html. Without the reference model it runs
the estimator over the bundled recording and prints a per-wheelset summary.

OUT is out/demo (out/demo-quick with --quick, so that the quick campaign never
touches the full one's runs and calibrated file). The package's files are the
defaults (the repository's config/ in a checkout, else the installed share
directory): --params config/ita_tram_paper.yaml (the base whose correction
bases are calibrated), --vehicle config/ita_tram_reference_model.yaml,
--scenarios config/scenarios. `make calibrated-config` copies the full demo's
OUT/calibrated.yaml to config/ita_tram.yaml, the file shipped as the default."""

#: Output folders of the full and the quick campaign.
DEFAULT_OUT = Path("out/demo")
QUICK_OUT = Path("out/demo-quick")


def register(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "demo",
        help="simulate, calibrate, evaluate and report (the full pipeline)",
        description=DESCRIPTION,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument(
        "--out",
        type=Path,
        default=None,
        help=f"output folder (default: {DEFAULT_OUT}, with --quick {QUICK_OUT})",
    )
    p.add_argument(
        "--params", type=Path, default=None, help=f"base parameter file (default: {PAPER_PARAMS})"
    )
    p.add_argument(
        "--vehicle",
        type=Path,
        default=None,
        help=f"reference model's vehicle file (default: {REFERENCE_VEHICLE})",
    )
    p.add_argument("--scenarios", type=Path, default=None, help="folder with S1-S4 and grid.yaml")
    p.add_argument(
        "--campaign",
        type=Path,
        default=None,
        help=f"folder with calibration.yaml, validation.yaml, test.yaml (default: config/{CAMPAIGN})",
    )
    p.add_argument(
        "--simulate-only",
        action="store_true",
        help="simulate the campaign's runs into OUT/runs and stop",
    )
    p.add_argument("--fresh", action="store_true", help="simulate every run again")
    p.add_argument("--quick", action="store_true", help="a tiny campaign (smoke test, ~1 min)")
    p.add_argument(
        "--no-simulation",
        action="store_true",
        help="only run the estimator over the bundled recording",
    )
    p.add_argument("--no-progress", action="store_true", help="no progress bars")
    p.add_argument(
        "--jobs",
        type=int,
        default=min(2, os.cpu_count() or 1),
        help="runs simulated at once (default: up to 2, the cores of this machine)",
    )
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from wr_force_monitor.errors import InputDataError
    from wr_force_monitor.evaluation.campaign import (
        ROLES,
        ensure_runs,
        simulated_campaign,
        simulator_available,
    )
    from wr_force_monitor.evaluation.demo import recording_demo, run_campaign

    params_path = args.params or config_path(PAPER_PARAMS)
    vehicle_path = args.vehicle or config_path(REFERENCE_VEHICLE)
    scenario_dir = args.scenarios or config_path(SCENARIOS)
    out_dir = args.out or (QUICK_OUT if args.quick else DEFAULT_OUT)
    if args.no_simulation or not simulator_available():
        print(recording_demo(args.params or config_path(DEFAULT_PARAMS)))
        print()
        print(
            "Note: this is the estimator alone on a recording without reference forces. The full "
            "pipeline (simulate -> calibrate -> evaluate -> report) needs the reference model "
            "wr_force_monitor.sim"
            + ("" if args.no_simulation else ", which is not available here")
            + "."
        )
        return 0
    # with several workers, one bar over runs; per-run bars only when simulating one at a time
    specs = simulated_campaign(
        scenario_dir,
        vehicle_path,
        campaign_dir=args.campaign or config_path(CAMPAIGN),
        quick=args.quick,
        progress=not args.no_progress and args.jobs == 1,
    )
    if args.jobs < 1:
        raise InputDataError(f"--jobs = {args.jobs} must be >= 1")
    if args.simulate_only:
        paths = ensure_runs(
            specs,
            out_dir / "runs",
            fresh=args.fresh,
            progress=not args.no_progress,
            jobs=args.jobs,
        )
        for role in ROLES:
            names = [s.name for s in specs if s.role == role]
            print(f"{role}: {len(names)} run(s) in {out_dir / 'runs'}: {', '.join(names)}")
        print(f"{len(paths)} recording(s) ready")
        return 0
    outcome = run_campaign(
        specs,
        params_path,
        out_dir,
        fresh=args.fresh,
        progress=not args.no_progress,
        jobs=args.jobs,
    )
    print(f"\ndemo finished: coefficients chosen on validation runs: {outcome.chosen}")
    print(f"  calibrated parameters: {outcome.calibrated}")
    print(f"  metrics (JSON):        {outcome.evaluation_json}")
    print(f"  report:                {outcome.report}")
    return 0
