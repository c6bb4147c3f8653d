"""Open a run from any supported source: MCAP recording or CSV export."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from wr_force_monitor.config.params import MonitorParams
from wr_force_monitor.errors import InputDataError
from wr_force_monitor.evaluation.csv_import import CsvMap, load_csv_run
from wr_force_monitor.evaluation.runs import RunData, load_mcap_run
from wr_force_monitor.progress import progress_iter


def load_run(path: Path, params: MonitorParams, csv_map: CsvMap | None = None) -> RunData:
    if not path.exists():
        raise InputDataError(f"run {path} does not exist")
    if path.suffix.lower() == ".csv":
        return load_csv_run(path, params, csv_map)
    if path.suffix.lower() == ".mcap":
        return load_mcap_run(path, params)
    raise InputDataError(f"run {path}: must be an .mcap recording or a .csv export")


def load_runs(
    paths: Sequence[Path],
    params: MonitorParams,
    csv_map: CsvMap | None = None,
    *,
    progress: bool = False,
) -> list[RunData]:
    runs = [
        load_run(p, params, csv_map) for p in progress_iter(paths, "load", "run", enabled=progress)
    ]
    names = [r.name for r in runs]
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise InputDataError(f"runs {dup} are given twice (runs are named by their file stem)")
    return runs
