"""The estimator over a whole recording: every wheelset, vectorised."""

from __future__ import annotations

import os

from wr_force_monitor.config.params import MonitorParams
from wr_force_monitor.core.estimator import WheelsetEstimate, estimate_wheelset
from wr_force_monitor.offline.inputs import Recording, load_recording


def estimate_recording(params: MonitorParams, recording: Recording) -> dict[str, WheelsetEstimate]:
    """Wheelset id -> estimate, from the signals of :func:`load_recording`.

    Each wheelset's filters are designed for its measured sample period
    (:meth:`Recording.params_for`, core/sample_period.py).
    """
    return {
        wid: estimate_wheelset(
            recording.params_for(params, wid).estimator,
            wid,
            sig,
            distance_m=recording.distance_m[wid],
        )
        for wid, sig in recording.signals.items()
    }


def estimate_file(
    path: str | os.PathLike[str], params: MonitorParams, *, namespace: str = "/"
) -> tuple[Recording, dict[str, WheelsetEstimate]]:
    rec = load_recording(path, params, namespace=namespace)
    return rec, estimate_recording(params, rec)
