"""The recordings as Dask tasks (the only module that imports dask).

``LocalCluster(n_workers=workers, threads_per_worker=1, processes=True)``:
one recording per worker process at a time, as many processes as asked
(the estimator and the decoders hold the GIL, so threads would not add
throughput). With ``scheduler`` the client joins an existing cluster
instead (``dask scheduler`` and ``dask worker`` started by the operator).

Each task returns its :class:`~wr_force_monitor.fleet.recording.RecordingResult`;
``as_completed`` hands them to the caller as they finish. A task that
dies (its worker killed, out of memory) comes back as a FAILED result for
that recording; the others go on.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from typing import Any

from wr_force_monitor.config.params import MonitorParams
from wr_force_monitor.errors import InputDataError
from wr_force_monitor.fleet.recording import (
    FleetSettings,
    RecordingResult,
    failed,
    process_recording,
)


def default_workers() -> int:
    """Workers of the default LocalCluster: the cores this process may use."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # not on Linux
        return max(1, os.cpu_count() or 1)


def local_cluster(workers: int) -> Any:
    """The LocalCluster the fleet job starts: ``workers`` single-thread processes, no
    dashboard, only the workers' errors logged (a ``distributed.LocalCluster``)."""
    from distributed import LocalCluster

    return LocalCluster(
        n_workers=workers,
        threads_per_worker=1,
        processes=True,
        dashboard_address=None,
        silence_logs=40,
    )


def run_on_dask(
    todo: list[tuple[str, str]],
    params: MonitorParams,
    settings: FleetSettings,
    finished: Callable[[RecordingResult], None],
    *,
    workers: int,
    scheduler: str | None,
) -> None:
    """Process ``(path, content hash)`` pairs on Dask; ``finished`` gets each result."""
    import dask
    from distributed import Client, as_completed

    cluster = None
    with dask.config.set({"distributed.worker.daemon": False, "logging.distributed": "error"}):
        try:
            if scheduler is None:
                cluster = local_cluster(workers)
                client = Client(cluster)
            else:
                client = Client(scheduler, timeout=30)
        except OSError as exc:
            where = scheduler or "a LocalCluster"
            raise InputDataError(f"--scheduler: cannot connect to {where} ({exc})") from None
        try:
            params_future = client.scatter(params, broadcast=True)
            futures = {
                client.submit(
                    process_recording,
                    path,
                    params_future,
                    settings,
                    digest,
                    key=f"fleet-{digest[:16]}-{i}",
                    pure=False,
                ): (path, digest)
                for i, (path, digest) in enumerate(todo)
            }
            for future in as_completed(futures):
                path, digest = futures[future]
                try:
                    result = future.result()
                except Exception as exc:  # the task itself died (worker lost, killed)
                    result = failed(path, digest, f"task failed: {type(exc).__name__}: {exc}")
                finished(result)
        finally:
            client.close()
            if cluster is not None:
                cluster.close()
