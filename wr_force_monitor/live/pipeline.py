"""One wheelset's live processing: matched sample -> estimate (no ROS, no clock).

The same arithmetic as replay (:func:`wr_force_monitor.offline.inputs.load_recording`
followed by the batch estimator), one sample at a time:

- time axis: deflection stamp minus the wheelset's first stamp;
- specific force at the wheelset centre: mean of the two axle-box IMUs;
- distance: trapezoidal rule over the valid speed (:class:`DistanceStream`);
- curvature and cant: the track-geometry file at the chainage, or the
  onboard estimate (:class:`OnboardTrackStream`);
- the estimator: :class:`~wr_force_monitor.core.estimator.StreamingEstimator`
  with the distance passed explicitly.

Staleness is judged here too, on receive times passed in by the caller.
"""

from __future__ import annotations

from pathlib import Path
from typing import NamedTuple

import numpy as np

from wr_force_monitor.config.params import MonitorParams, onboard_track_params
from wr_force_monitor.config.track_file import TrackGeometryFile
from wr_force_monitor.core.estimator import SampleEstimate, StreamingEstimator, limits_for
from wr_force_monitor.core.safety import SafetyParams
from wr_force_monitor.core.track_estimation import DistanceStream, OnboardTrackStream
from wr_force_monitor.live.matching import MatchedSample


class PipelineOutput(NamedTuple):
    """What the node publishes for one sample (only when ``estimate.valid``).

    A NamedTuple: one is built per sample, cheaper than a frozen dataclass."""

    stamp_ns: int
    estimate: SampleEstimate
    curvature: float
    cant_angle: float


class WheelsetPipeline:
    def __init__(
        self,
        params: MonitorParams,
        wheelset_id: str,
        track_file: TrackGeometryFile | None = None,
    ) -> None:
        if params.track.source == "file" and track_file is None:
            track_file = TrackGeometryFile.load(Path(params.track.file))
        self.params = params
        self.wheelset_id = wheelset_id
        self.wheelset = params.vehicle.wheelset(wheelset_id)
        self.estimator = StreamingEstimator(params.estimator, wheelset_id)
        self.track_file = track_file
        self._track = OnboardTrackStream(onboard_track_params(params))
        self._distance = DistanceStream()
        self._t0_ns: int | None = None
        self._last_stamp_ns = 0
        self._period_ns = round(1e9 / params.inputs.nominal_rate_hz)
        self._sensor_rates = params.inputs.deflection_rates == "sensor"
        self.safety = params.estimator.safety
        self.limits = limits_for(params.vehicle, wheelset_id, self.safety)
        self.last_complete_received_ns: int | None = None
        self.last_output: PipelineOutput | None = None
        self.samples = 0
        self.incomplete = 0

    def set_safety(self, safety: SafetyParams) -> None:
        """New limits at run time; the 2 m windows restart only when their length changes."""
        self.safety = safety
        self.limits = limits_for(self.params.vehicle, self.wheelset_id, safety)
        self.estimator.set_safety(safety)

    def process(self, m: MatchedSample, received_ns: int) -> PipelineOutput:
        if self._t0_ns is None:
            self._t0_ns = m.stamp_ns
        elif m.stamp_ns <= self._last_stamp_ns:
            # the deflection's clock was reset (input_rules.StampOrder): time goes on one
            # period after the last sample, as replay's continuous_time_ns
            self._t0_ns += m.stamp_ns - self._last_stamp_ns - self._period_ns
        self._last_stamp_ns = m.stamp_ns
        t = m.stamp_ns * 1e-9 - self._t0_ns * 1e-9
        f_y = 0.5 * (m.left_force[1] + m.right_force[1])
        f_z = 0.5 * (m.left_force[2] + m.right_force[2])
        v = m.speed_m_s
        s = self._distance.push(t, v)
        if self.track_file is not None:
            chainage = self.params.track.start_chainage_m + s - self.wheelset.position_m
            k_a, p_a = self.track_file.at(np.array([chainage]))
            kappa, phi = float(k_a[0]), float(p_a[0])
        else:
            kappa, phi = self._track.push(m.yaw_rate, v, f_y)
        dzl, dzr, dyl, dyr = m.position
        est = self.estimator.push(
            t,
            f_y,
            f_z,
            dzl,
            dzr,
            dyl,
            dyr,
            v,
            kappa,
            phi,
            rates=m.velocity if self._sensor_rates else None,
            distance_m=s,
        )
        self.samples += 1
        if m.complete:
            self.last_complete_received_ns = received_ns
        else:
            self.incomplete += 1
        out = PipelineOutput(m.stamp_ns, est, kappa, phi)
        if est.valid:
            self.last_output = out
        return out

    @property
    def distance_m(self) -> float:
        """Distance travelled up to the newest sample (0 before the first)."""
        return self._distance.distance_m

    def is_stale(self, now_ns: int, started_ns: int) -> bool:
        """No complete sample for ``inputs.stale_timeout_s`` (since start when none yet)."""
        last = self.last_complete_received_ns
        since = started_ns if last is None else last
        return now_ns - since > round(self.params.inputs.stale_timeout_s * 1e9)
