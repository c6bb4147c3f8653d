"""``wr-force-monitor simulate SCENARIO.yaml -o RUN.mcap``: one reference run."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from wr_force_monitor.config.files import REFERENCE_VEHICLE, config_path


def add_run_arguments(parser: argparse.ArgumentParser) -> None:
    """SCENARIO.yaml, --vehicle and --duration of every command that runs the reference model."""
    parser.add_argument("scenario", metavar="SCENARIO.yaml", help="scenario file")
    parser.add_argument(
        "--vehicle",
        default=None,
        metavar="FILE",
        help=f"the reference model's vehicle file (default: the package's config/{REFERENCE_VEHICLE})",
    )
    parser.add_argument(
        "--duration",
        type=float,
        default=None,
        metavar="S",
        help="simulated seconds (default: the scenario's, or until the first "
        "wheelset leaves the layout)",
    )


def vehicle_path(args: argparse.Namespace) -> Path:
    """``--vehicle``, or the package's reference-model vehicle file."""
    given: str | None = args.vehicle
    return Path(given) if given is not None else config_path(REFERENCE_VEHICLE)


def check_duration(args: argparse.Namespace) -> None:
    from wr_force_monitor.errors import ConfigError

    if args.duration is not None and not args.duration > 0:
        raise ConfigError(f"--duration = {args.duration} must be > 0")


def register(sub: Any) -> None:
    parser = sub.add_parser(
        "simulate",
        help="simulate a scenario on the reference vehicle model and record it (MCAP)",
        description=(
            "Run the open reference vehicle model (docs/reference-model.md) through a scenario "
            "(docs/scenarios.md) and record what the sensors read and the true contact forces "
            "as ROS 2 messages in an MCAP file, written block by block as the simulation goes."
        ),
    )
    add_run_arguments(parser)
    parser.add_argument(
        "-o", "--output", required=True, metavar="RUN.mcap", help="recording to write"
    )
    parser.add_argument("--no-progress", action="store_true", help="no progress bar on stderr")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from wr_force_monitor.sim.recording import simulate
    from wr_force_monitor.sim.scenario import load_scenario

    check_duration(args)
    scenario = load_scenario(args.scenario)
    vehicle = vehicle_path(args)
    summary = simulate(
        scenario, vehicle, args.output, progress=not args.no_progress, duration_s=args.duration
    )
    print(
        f"{summary.scenario}: {summary.simulated_s:.2f} s simulated in {summary.wall_s:.1f} s "
        f"({summary.real_time_factor:.2f} x real time, step {summary.step_s * 1e3:.3f} ms), "
        f"{summary.samples} samples, {summary.messages} messages -> {summary.output_path}",
        file=sys.stdout,
    )
    if summary.stop is not None:
        # a derailment is a result of the run, not an error: the recording is complete up
        # to that instant and says so in its run_end metadata
        print(f"{summary.scenario}: {summary.stop.message}", file=sys.stdout)
    return 0
