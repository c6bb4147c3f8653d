"""``wr-force-monitor fleet RECORDINGS... [--params FILE]``: a fleet's recordings -> one map of the track.

Each recording is estimated (the node's processing), assessed after EN 14363
(2 m means) and reduced to fixed-edge histograms per location bin; the
results are merged and written as an HTML report and a CSV table of the
bins (docs/fleet.md). Runs on a Dask LocalCluster of one worker per core by
default, on an existing cluster with ``--scheduler``, or in this process
with ``--workers 0``. Results are cached per recording (content and
parameter hashes): a second run only processes what is new.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path
from typing import Any

from wr_force_monitor.cli.params_option import add_params_argument, load_checked, params_path
from wr_force_monitor.cli.progress import add_progress_argument
from wr_force_monitor.errors import WrForceMonitorError


class FleetError(WrForceMonitorError):
    """A request of the ``fleet`` command that cannot be met (names the option)."""


def register(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "fleet",
        help="many recordings of many vehicles -> track map, hot spots, trends, outliers",
        description=(
            "Estimate and assess (EN 14363 2 m means) every recording, place it on the line "
            "(position topic or the recording's run metadata), and merge fixed-edge histograms "
            "per location bin: an HTML report (track map against the limits, hot spots, trend "
            "per location, vehicles and wheelsets compared) and a CSV table of the bins. "
            "One Dask task per recording; corrupted recordings are reported and skipped; "
            "results are cached per recording."
        ),
    )
    p.add_argument(
        "recordings",
        nargs="+",
        metavar="RECORDING",
        help="MCAP files, folders (every *.mcap below) or glob patterns ('runs/**/*.mcap')",
    )
    add_params_argument(p)
    p.add_argument(
        "--track",
        metavar="TRACK.csv",
        help="the line's track-geometry file (chainage range and curvature of the map; "
        "default: the parameter file's track.file when track.source is 'file')",
    )
    p.add_argument(
        "-o",
        "--output",
        default="out/fleet",
        metavar="DIR",
        help="folder for report.html and bins.csv (default: out/fleet)",
    )
    p.add_argument("--cache", metavar="DIR", help="result cache (default: DIR/cache of --output)")
    p.add_argument("--no-cache", action="store_true", help="neither read nor write the cache")
    p.add_argument(
        "--workers",
        type=int,
        metavar="N",
        help="LocalCluster worker processes (default: the cores; 0: in this process, no Dask)",
    )
    p.add_argument(
        "--scheduler", metavar="ADDRESS", help="an existing Dask scheduler, e.g. tcp://host:8786"
    )
    p.add_argument(
        "--bin-m", type=float, default=10.0, metavar="M", help="location bin length (default 10 m)"
    )
    p.add_argument(
        "--period",
        choices=("day", "week", "month"),
        default="day",
        help="time step of the trends (default: day)",
    )
    p.add_argument(
        "--position-topic",
        default="/track_position",
        metavar="TOPIC",
        help="geometry_msgs/msg/PointStamped with point.x = chainage [m] (default /track_position)",
    )
    p.add_argument("--namespace", default="/", help="namespace the sensor topics were recorded in")
    add_progress_argument(p)
    p.set_defaults(func=run)


class _Progress:
    """tqdm on a terminal, one plain line per recording otherwise (logs)."""

    def __init__(self, show: bool | None, total: int) -> None:
        self.bar: Any = None
        tty = sys.stderr.isatty()
        if show if show is not None else tty:
            from tqdm import tqdm

            self.bar = tqdm(total=total, unit="rec", desc="fleet", file=sys.stderr)
        self.plain = show is None and not tty

    def __call__(self, done: int, total: int, result: Any, cached: bool) -> None:
        how = "cached" if cached else f"{result.seconds:.1f} s"
        note = f": {result.message}" if result.message else ""
        line = f"fleet: {done}/{total} {result.path} {result.status} ({how}){note}"
        if self.bar is not None:
            self.bar.update(1)
            if result.status != "ok":
                self.bar.write(line)
        elif self.plain:
            print(line, file=sys.stderr, flush=True)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


def run(args: argparse.Namespace) -> int:
    from wr_force_monitor.config.track_file import TrackGeometryFile
    from wr_force_monitor.fleet.cluster import default_workers
    from wr_force_monitor.fleet.recording import FleetSettings
    from wr_force_monitor.fleet.report import write_fleet_report
    from wr_force_monitor.fleet.run import find_recordings, run_fleet
    from wr_force_monitor.fleet.table import write_bins_csv

    if not math.isfinite(args.bin_m) or args.bin_m <= 0.0:
        raise FleetError(f"--bin-m {args.bin_m} must be a positive length in metres")
    if args.workers is not None and args.workers < 0:
        raise FleetError(f"--workers {args.workers} must be 0 (in process) or more")
    if args.scheduler is not None and args.workers is not None:
        raise FleetError("--workers and --scheduler exclude each other (the cluster has its own)")
    params_file = params_path(args)
    params = load_checked(params_file, "fleet")
    track_path = args.track
    if track_path is None and params.track.source == "file":
        track_path = params.track.file
    track = TrackGeometryFile.load(Path(track_path)) if track_path else None
    recordings = find_recordings(args.recordings)
    out = Path(args.output)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise FleetError(f"--output {out}: cannot be created ({exc.strerror})") from None
    cache = None if args.no_cache else Path(args.cache) if args.cache else out / "cache"
    workers = default_workers() if args.workers is None else args.workers
    settings = FleetSettings(
        bin_length_m=args.bin_m,
        period=args.period,
        position_topic=args.position_topic,
        namespace=args.namespace,
        track_file=track_path,
    )
    progress = _Progress(args.progress, len(recordings))
    where = args.scheduler or (f"LocalCluster of {workers} workers" if workers else "in process")
    print(f"fleet: {len(recordings)} recordings, {where}", file=sys.stderr, flush=True)
    try:
        fleet = run_fleet(
            recordings,
            params,
            str(params_file),
            settings,
            workers=workers if args.scheduler is None else 0,
            scheduler=args.scheduler,
            cache_folder=cache,
            progress=progress,
        )
    finally:
        progress.close()
    origin = float(track.chainage_m[0]) if track is not None else 0.0
    report = out / "report.html"
    write_fleet_report(
        report,
        fleet,
        origin_m=origin,
        bin_length_m=args.bin_m,
        track=track,
        warn_fraction=params.estimator.safety.warn_fraction,
    )
    rows = write_bins_csv(out / "bins.csv", fleet.histograms, origin, args.bin_m)
    for r in fleet.failed:
        print(f"fleet: skipped {r.path}: {r.message}", file=sys.stderr)
    located = sum(1 for r in fleet.results if r.status != "failed" and r.location_source != "none")
    print(
        f"fleet: {len(recordings)} recordings ({fleet.computed} processed, {fleet.cached} cached, "
        f"{len(fleet.failed)} failed, {located} located) -> {report}, {out / 'bins.csv'} "
        f"({rows} rows)"
    )
    return 0
