"""The reference forces of a simulated run, aligned to the estimator's samples.

The reference model writes per wheelset ``ws<i>`` (docs/reference-model.md):

* ``/truth/<ws>/left/contact_wrench``, ``/truth/<ws>/right/contact_wrench``
  (geometry_msgs/WrenchStamped): force of the rail on the wheel in the track
  frame, so the wheel's load on the rail is ``Q = force.z`` and its lateral
  force on the rail ``Y = -force.y`` (docs/physics.md section 1);
* ``/truth/<ws>/track`` (sensor_msgs/JointState used as a named vector):
  ``chainage_m, curvature_1_per_m, cant_angle_rad, cant_m, section, speed_m_s``.

Each truth sample is matched to the estimator sample of the same header stamp
(:func:`wr_force_monitor.offline.inputs.match_stamps`); estimator samples
without a truth sample within the tolerance get NaN and drop out of every metric.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from wr_force_monitor.bag.reader import BagReader
from wr_force_monitor.bag.series import (
    JointStateArrays,
    TopicArrays,
    WrenchArrays,
)
from wr_force_monitor.errors import InputDataError
from wr_force_monitor.interface import (
    TRACK_NAMES,
    TRUTH_PREFIX,
    truth_track_topic,
    truth_wrench_topic,
    wheel_on_rail_force,
)
from wr_force_monitor.offline.inputs import Recording, match_stamps

FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True)
class TruthTopics:
    left: str
    right: str
    track: str

    @classmethod
    def of(cls, wheelset_id: str) -> TruthTopics:
        return cls(
            truth_wrench_topic(wheelset_id, "left"),
            truth_wrench_topic(wheelset_id, "right"),
            truth_track_topic(wheelset_id),
        )

    def all(self) -> tuple[str, str, str]:
        return (self.left, self.right, self.track)


@dataclass(frozen=True)
class WheelsetTruth:
    """Reference forces by the wheel on the rail [N] and the true track, per estimator sample."""

    Q_L: FloatArray
    Q_R: FloatArray
    Y_L: FloatArray
    Y_R: FloatArray
    chainage_m: FloatArray
    curvature: FloatArray
    cant_angle: FloatArray
    section: FloatArray  # codes of wr_force_monitor.evaluation.sections, NaN if unmatched
    speed_m_s: FloatArray

    @property
    def H(self) -> FloatArray:
        return self.Y_L + self.Y_R

    def __len__(self) -> int:
        return int(self.Q_L.shape[0])


def _take(values: FloatArray, idx: npt.NDArray[np.int64]) -> FloatArray:
    out = np.full(idx.shape, np.nan)
    ok = idx >= 0
    out[ok] = values[idx[ok]]
    return out


def truth_wheelsets(path: str | os.PathLike[str]) -> list[str]:
    """Wheelset ids that have all three truth topics in a recording (sorted)."""
    with BagReader(path) as reader:
        return wheelsets_with_truth(set(reader.topics()))


def wheelsets_with_truth(topics: set[str]) -> list[str]:
    """Wheelset ids of which ``topics`` (a recording's) hold all three truth topics (sorted)."""
    ids = sorted(
        {t.split("/")[2] for t in topics if t.startswith(f"{TRUTH_PREFIX}/") and t.count("/") >= 3}
    )
    return [w for w in ids if all(t in topics for t in TruthTopics.of(w).all())]


def truth_topics(name: str, wheelsets: list[str], available: set[str]) -> list[str]:
    """The truth topics of ``wheelsets``; InputDataError naming the first one missing.

    A recording without them is one of a real vehicle, not a simulation.
    """
    wanted: list[str] = []
    for wid in wheelsets:
        for topic in TruthTopics.of(wid).all():
            if topic not in available:
                raise InputDataError(
                    f"{name}: has no truth topic {topic}; calibrate and evaluate need a "
                    "simulated run (wr-force-monitor simulate) or a CSV export with reference forces"
                )
            wanted.append(topic)
    return wanted


def truth_from_arrays(
    left: WrenchArrays,
    right: WrenchArrays,
    track: JointStateArrays,
    reference_ns: npt.NDArray[np.int64],
    tolerance_s: float,
    where: str,
) -> WheelsetTruth:
    """Align one wheelset's truth topics to the estimator's stamps."""
    missing = [f for f in TRACK_NAMES if f not in track.names]
    if missing:
        raise InputDataError(
            f"{where}: truth track topic has names {list(track.names)}; missing {missing}"
        )
    il = match_stamps(reference_ns, left.stamp_ns, tolerance_s)
    ir = match_stamps(reference_ns, right.stamp_ns, tolerance_s)
    it = match_stamps(reference_ns, track.stamp_ns, tolerance_s)
    col = {f: track.position[:, track.column(f)] for f in TRACK_NAMES}
    Q_L, Y_L, _ = wheel_on_rail_force(left.force[:, 0], left.force[:, 1], left.force[:, 2])
    Q_R, Y_R, _ = wheel_on_rail_force(right.force[:, 0], right.force[:, 1], right.force[:, 2])
    return WheelsetTruth(
        Q_L=_take(Q_L, il),
        Q_R=_take(Q_R, ir),
        Y_L=_take(Y_L, il),
        Y_R=_take(Y_R, ir),
        chainage_m=_take(col["chainage_m"], it),
        curvature=_take(col["curvature_1_per_m"], it),
        cant_angle=_take(col["cant_angle_rad"], it),
        section=_take(col["section"], it),
        speed_m_s=_take(col["speed_m_s"], it),
    )


def truth_of(
    name: str, recording: Recording, topics: Mapping[str, TopicArrays], tolerance_s: float
) -> dict[str, WheelsetTruth]:
    """Truth of every wheelset of ``recording`` from its truth topics' arrays."""
    out: dict[str, WheelsetTruth] = {}
    for wid in recording.signals:
        tt = TruthTopics.of(wid)
        left, right, track = topics[tt.left], topics[tt.right], topics[tt.track]
        if not isinstance(left, WrenchArrays) or not isinstance(right, WrenchArrays):
            raise InputDataError(f"{name}: truth wrench topics of {wid} must be WrenchStamped")
        if not isinstance(track, JointStateArrays):
            raise InputDataError(f"{name}: truth topic {tt.track} must be sensor_msgs/JointState")
        truth = truth_from_arrays(
            left, right, track, recording.stamp_ns[wid], tolerance_s, f"{name}: {tt.track}"
        )
        if not np.isfinite(truth.Q_L).any():
            raise InputDataError(
                f"{name}: no truth sample of {wid} matches a sensor sample within "
                f"{tolerance_s} s (inputs.stamp_tolerance_s)"
            )
        out[wid] = truth
    return out
