"""A run to calibrate on or evaluate: sensor signals and the aligned truth.

Both sources give the same :class:`RunData`: an MCAP recording of the
reference model (:func:`load_mcap_run`) and a CSV export of another
multibody program (:mod:`wr_force_monitor.evaluation.csv_import`).
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path

from wr_force_monitor.config.params import MonitorParams
from wr_force_monitor.core.estimator import WheelsetEstimate
from wr_force_monitor.errors import InputDataError
from wr_force_monitor.evaluation.truth import (
    WheelsetTruth,
    read_truth,
    scenario_metadata,
    truth_wheelsets,
)
from wr_force_monitor.offline.inputs import Recording, load_recording
from wr_force_monitor.offline.run import estimate_recording


@dataclass(frozen=True)
class RunData:
    name: str
    recording: Recording
    truth: dict[str, WheelsetTruth]
    scenario: dict[str, str] = field(default_factory=dict)

    def estimate(self, params: MonitorParams) -> dict[str, WheelsetEstimate]:
        return estimate_recording(params, self.recording)


def run_name(path: str | os.PathLike[str]) -> str:
    return Path(path).stem


def load_mcap_run(path: str | os.PathLike[str], params: MonitorParams) -> RunData:
    """Sensor topics (as the parameter file names them) and truth topics of a recording.

    The wheelsets read are those of the parameter file that have truth in the
    recording: a run of the reference model's one-bogie set-up (ws1, ws2 of the
    tram) is evaluated on its two wheelsets. A truth wheelset the file does not
    know is an error; a recording without truth reads every wheelset of the file
    (and :func:`read_truth` then says it has no truth).
    """
    known = [w.id for w in params.vehicle.wheelsets]
    simulated = truth_wheelsets(path)
    unknown = [w for w in simulated if w not in known]
    if unknown:
        raise InputDataError(
            f"{path}: has truth of wheelset(s) {', '.join(unknown)} that the parameter file "
            f"does not list (vehicle.wheelset_ids: {', '.join(known)})"
        )
    subset = [w for w in known if w in simulated]
    rec = load_recording(path, params, wheelsets=subset or None)
    truth = read_truth(path, rec, params.inputs.stamp_tolerance_s)
    return RunData(run_name(path), rec, truth, scenario_metadata(path))
