"""The steps the CLI commands and the demo share: calibrate files, evaluate files, write outputs."""

from __future__ import annotations

import sys
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from wr_force_monitor.config.params import (
    MonitorParams,
    load_params,
    original_mapping,
    params_to_yaml,
)
from wr_force_monitor.evaluation.calibration import CalibrationResult, calibrate
from wr_force_monitor.evaluation.compare import DEFAULT_SKIP_START_S, RunEvaluation, evaluate_run
from wr_force_monitor.evaluation.csv_import import CsvMap
from wr_force_monitor.evaluation.runs import RunData
from wr_force_monitor.evaluation.sources import load_runs
from wr_force_monitor.progress import progress_iter


def calibrated_yaml(result: CalibrationResult, base_path: Path) -> str:
    header = "\n".join(
        [
            "# Written by `wr-force-monitor calibrate` (docs/calibration.md).",
            f"# Base parameters: {base_path}",
            f"# Calibration runs: {', '.join(result.runs)}",
            f"# Distribution model: {result.params.estimator.distribution.model}",
            "# Uncertainty (model part): cross-validated on the calibration runs"
            + (
                f", validation component on {', '.join(result.uncertainty.validation_runs)}"
                if result.uncertainty.validation_runs
                else " (no validation runs)"
            ),
        ]
    )
    return params_to_yaml(result.params, original_mapping(base_path), header=header)


def write_calibrated(result: CalibrationResult, base_path: Path, output: Path) -> None:
    output.parent.mkdir(parents=True, exist_ok=True)
    output.write_text(calibrated_yaml(result, base_path), encoding="utf-8")


@dataclass(frozen=True)
class LoadedRuns:
    params: MonitorParams
    runs: list[RunData]


def load(
    params_path: Path,
    run_paths: Sequence[Path],
    csv_map: CsvMap | None,
    command: str = "",
    *,
    progress: bool = False,
) -> LoadedRuns:
    """The parameter file and the runs; with ``command``, warns as that command when the
    file's coefficients were not calibrated for its vehicle."""
    params = load_params(params_path)
    warning = params.coefficient_warning() if command else None
    if warning is not None:
        print(f"wr-force-monitor {command}: warning: {warning}", file=sys.stderr)
    return LoadedRuns(params, load_runs(run_paths, params, csv_map, progress=progress))


def calibrate_runs(
    runs: Sequence[RunData],
    base: MonitorParams,
    *,
    per_wheelset: bool,
    distribution_model: str | None,
    validation: Sequence[RunData] = (),
) -> CalibrationResult:
    return calibrate(
        runs,
        base,
        per_wheelset=per_wheelset,
        distribution_model=distribution_model,
        validation=validation,
    )


def evaluate_runs(
    runs: Sequence[RunData],
    params: MonitorParams,
    skip_start_s: float = DEFAULT_SKIP_START_S,
    lowpass_hz: float | None = None,
    *,
    progress: bool = False,
) -> list[RunEvaluation]:
    return [
        evaluate_run(r, params, skip_start_s, lowpass_hz)
        for r in progress_iter(runs, "evaluate", "run", enabled=progress)
    ]
