"""Fleet throughput and its scaling with workers: 0 (in process), 1 and 2 workers.

Generates ``--recordings`` six-wheelset 100 Hz recordings of ``--minutes`` each
(bench_replay's generator, with run metadata: vehicle, start chainage,
direction), then, ``--rounds`` times, interleaved so all see the same machine
load:

- **cold**: the fleet job as the command runs it (``run_fleet(workers=N)``: a
  LocalCluster started, its worker processes importing numpy, scipy and the
  package, then the tasks), wall time and CPU time of this process and its
  waited-for workers;
- **warm** (``--warm``, for 1 and more workers): the same job on a LocalCluster
  started and warmed up beforehand (the package imported on every worker), joined
  through its scheduler address as ``--scheduler`` does: the processing alone,
  without the start-up that a day's 720 recording-hours would not notice. It
  reports the wall time, the workers' CPU time (``time.process_time`` read on
  each worker before and after), the cores the workers actually got (CPU /
  wall: on a machine shared with other jobs, less than the worker count) and
  the speed-up over one worker.

Prints the medians, the load average, and the projection for a fleet of 40 trams
x 18 h a day from the CPU time per recording-hour.

    .venv/bin/python benchmarks/bench_fleet.py [--recordings 4] [--minutes 10] [--rounds 2]
        [--workers 0 1 2] [--warm]
"""

from __future__ import annotations

import argparse
import os
import shutil
import statistics
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault("AMENT_PREFIX_PATH", sys.prefix)
ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))

from bench_replay import generate  # noqa: E402

from wr_force_monitor.config.params import load_params  # noqa: E402
from wr_force_monitor.fleet.recording import FleetSettings  # noqa: E402
from wr_force_monitor.fleet.run import find_recordings, run_fleet  # noqa: E402

FLEET_RECORDING_HOURS_PER_DAY = 40 * 18
#: os.times() fields: this process and its waited-for descendants (the cluster's workers)
CPU_FIELDS = ("user", "system", "children_user", "children_system")


def warm_cluster(workers: int) -> tuple[object, object]:
    """A LocalCluster of ``workers`` single-thread processes with the package imported."""
    from distributed import Client

    from wr_force_monitor.fleet.cluster import local_cluster

    cluster = local_cluster(workers)
    client = Client(cluster)
    client.run(_import_the_package)
    return cluster, client


def _import_the_package() -> None:
    import wr_force_monitor.fleet.recording
    import wr_force_monitor.offline.run  # noqa: F401


def _worker_cpu() -> float:
    return time.process_time()


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--recordings", type=int, default=4)
    ap.add_argument("--minutes", type=float, default=10.0)
    ap.add_argument("--rounds", type=int, default=2)
    ap.add_argument("--workers", type=int, nargs="+", default=[0, 1, 2])
    ap.add_argument(
        "--warm", action="store_true", help="also time the processing on a started cluster"
    )
    args = ap.parse_args()
    folder = Path(tempfile.mkdtemp(prefix="bench_fleet_"))
    params_path = ROOT / "config" / "ita_tram.yaml"
    params = load_params(params_path)
    try:
        for k in range(args.recordings):
            meta = {
                "run": {
                    "vehicle": f"T{k % 3 + 1}",
                    "start_chainage_m": "0",
                    "direction": "increasing" if k % 2 == 0 else "decreasing",
                }
            }
            generate(
                folder / f"rec{k}.mcap",
                args.minutes,
                metadata=meta,
                start_s=1_700_000_000 + 86400 * k,
            )
        paths = find_recordings([str(folder)])
        hours = args.recordings * args.minutes / 60.0
        settings = FleetSettings(bin_length_m=10.0)
        times: dict[int, list[float]] = {w: [] for w in args.workers}
        cpus: dict[int, list[float]] = {w: [] for w in args.workers}
        warm_workers = [w for w in args.workers if w > 0] if args.warm else []
        warm_times: dict[int, list[float]] = {w: [] for w in warm_workers}
        warm_cpus: dict[int, list[float]] = {w: [] for w in warm_workers}
        for r in range(args.rounds):
            for w in args.workers:
                c0 = os.times()
                t = time.perf_counter()
                result = run_fleet(paths, params, str(params_path), settings, workers=w)
                took = time.perf_counter() - t
                c1 = os.times()
                cpu = sum(getattr(c1, f) - getattr(c0, f) for f in CPU_FIELDS)
                assert not result.failed, [f.message for f in result.failed]
                times[w].append(took)
                cpus[w].append(cpu)
                print(
                    f"round {r + 1}, cold, workers {w}: {took:.1f} s wall, {cpu:.1f} s CPU; "
                    f"load {os.getloadavg()[0]:.1f}",
                    flush=True,
                )
            for w in warm_workers:
                cluster, client = warm_cluster(w)
                try:
                    address = cluster.scheduler_address  # type: ignore[attr-defined]
                    before = client.run(_worker_cpu)  # type: ignore[attr-defined]
                    t = time.perf_counter()
                    result = run_fleet(paths, params, str(params_path), settings, scheduler=address)
                    took = time.perf_counter() - t
                    after = client.run(_worker_cpu)  # type: ignore[attr-defined]
                finally:
                    client.close()  # type: ignore[attr-defined]
                    cluster.close()  # type: ignore[attr-defined]
                assert not result.failed, [f.message for f in result.failed]
                cpu = sum(after[k] - before[k] for k in after)
                warm_times[w].append(took)
                warm_cpus[w].append(cpu)
                print(
                    f"round {r + 1}, warm, workers {w}: {took:.1f} s wall, {cpu:.1f} s worker "
                    f"CPU = {cpu / took:.2f} cores used; load {os.getloadavg()[0]:.1f}",
                    flush=True,
                )
        load = os.getloadavg()
        print(
            f"{args.recordings} recordings x {args.minutes:g} min ({hours:.2f} recording-hours); "
            f"load average {load[0]:.1f} {load[1]:.1f} {load[2]:.1f}"
        )
        base = statistics.median(times[1]) if 1 in times else None
        for w, ts in times.items():
            med = statistics.median(ts)
            cpu = statistics.median(cpus[w])
            per_hour = med / hours
            cpu_per_hour = cpu / hours
            core_h = FLEET_RECORDING_HOURS_PER_DAY * cpu_per_hour / 3600.0
            speedup = f", {base / med:.2f}x one worker" if base and w > 1 else ""
            print(
                f"cold, workers {w}: median {med:.1f} s wall = {3600.0 / per_hour:.0f} "
                f"recording-hours per hour{speedup}; CPU {cpu_per_hour:.1f} s per "
                f"recording-hour -> 40 trams x 18 h a day = {core_h:.1f} core-hours a day"
            )
        warm_base = statistics.median(warm_times[1]) if 1 in warm_times else None
        for w, ts in warm_times.items():
            med = statistics.median(ts)
            cpu = statistics.median(warm_cpus[w])
            speedup = f", {warm_base / med:.2f}x one worker" if warm_base and w > 1 else ""
            print(
                f"warm, workers {w}: median {med:.1f} s wall = {3600.0 * hours / med:.0f} "
                f"recording-hours per hour{speedup}; workers' CPU {cpu / hours:.1f} s per "
                f"recording-hour, {cpu / med:.2f} cores used"
            )
    finally:
        shutil.rmtree(folder)
    return 0


if __name__ == "__main__":
    sys.exit(main())
