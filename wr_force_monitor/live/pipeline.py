"""One wheelset's live processing: matched sample -> estimate (no ROS, no clock).

The same arithmetic as replay (:func:`wr_force_monitor.offline.inputs.load_recording`
followed by the batch estimator), one sample at a time:

- time axis: deflection stamp minus the wheelset's first stamp;
- specific force at the wheelset centre: mean of the two axle-box IMUs;
- distance: trapezoidal rule over the valid speed (:class:`DistanceStream`);
- curvature and cant: the track-geometry file at the chainage, or the
  onboard estimate (:class:`OnboardTrackStream`);
- the estimator: :class:`~wr_force_monitor.core.estimator.StreamingEstimator`
  with the distance passed explicitly;
- the filters designed for the wheelset's measured sample period
  (:mod:`wr_force_monitor.core.sample_period`): its first samples are held
  until the period is known.

Staleness is judged here too, on receive times passed in by the caller.
"""

from __future__ import annotations

from pathlib import Path
from typing import NamedTuple

import numpy as np

from wr_force_monitor.config.params import MonitorParams, at_sample_period, onboard_track_params
from wr_force_monitor.config.track_file import TrackGeometryFile
from wr_force_monitor.core.estimator import SampleEstimate, StreamingEstimator, limits_for
from wr_force_monitor.core.safety import SafetyParams
from wr_force_monitor.core.sample_period import (
    PERIOD_INTERVALS,
    declared_period_ns,
    sample_period_ns,
)
from wr_force_monitor.core.track_estimation import DistanceStream, OnboardTrackStream
from wr_force_monitor.live.matching import MatchedSample


class PipelineOutput(NamedTuple):
    """What the node publishes for one sample (only when ``estimate.valid``).

    A NamedTuple: one is built per sample, cheaper than a frozen dataclass."""

    stamp_ns: int
    estimate: SampleEstimate
    curvature: float
    cant_angle: float
    complete: bool  # every input topic had a sample for the stamp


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
        self.track_file = track_file
        self._declared_ns = declared_period_ns(params.inputs.nominal_rate_hz)
        #: the samples held until the sample period is measured (None once it is)
        self._held: list[tuple[MatchedSample, int]] | None = []
        self._design(self._declared_ns)
        self._distance = DistanceStream()
        self._t0_ns: int | None = None
        self._last_stamp_ns = 0
        self._sensor_rates = params.inputs.deflection_rates == "sensor"
        self.safety = params.estimator.safety
        self.limits = limits_for(params.vehicle, wheelset_id, self.safety)
        self.last_complete_received_ns: int | None = None
        self.last_output: PipelineOutput | None = None
        self.samples = 0
        self.incomplete = 0

    def _design(self, period_ns: int) -> None:
        """The estimator and the onboard track filters for samples ``period_ns`` apart."""
        designed = at_sample_period(self.params, period_ns)
        self.sample_period_ns = period_ns
        self.estimator = StreamingEstimator(designed.estimator, self.wheelset_id)
        self._track = OnboardTrackStream(onboard_track_params(designed))

    def set_safety(self, safety: SafetyParams) -> None:
        """New limits at run time; the 2 m windows restart only when their length changes."""
        self.safety = safety
        self.limits = limits_for(self.params.vehicle, self.wheelset_id, safety)
        self.estimator.set_safety(safety)

    def process(self, m: MatchedSample, received_ns: int) -> list[PipelineOutput]:
        """The outputs of ``m``: one, or none while the first samples are held.

        The first ``PERIOD_INTERVALS + 1`` samples are held until the sample period
        is measured from their stamps (core/sample_period.py); the filters are then
        designed for it and the held samples estimated in order, as replay does.
        """
        held = self._held
        if held is None:
            return [self._estimate(m, received_ns)]
        held.append((m, received_ns))
        if m.complete:  # received: a wheelset warming up is not stale
            self.last_complete_received_ns = received_ns
        if len(held) <= PERIOD_INTERVALS:
            return []
        self._held = None
        period = sample_period_ns([h.stamp_ns for h, _ in held], self._declared_ns)
        if period != self._declared_ns:
            self._design(period)
            self.estimator.set_safety(self.safety)
        return [self._estimate(h, r) for h, r in held]

    def _estimate(self, m: MatchedSample, received_ns: int) -> PipelineOutput:
        if self._t0_ns is None:
            self._t0_ns = m.stamp_ns
        elif m.stamp_ns <= self._last_stamp_ns:
            # the deflection's clock was reset (input_rules.StampOrder): time goes on one
            # period after the last sample, as replay's continuous_time_ns
            self._t0_ns += m.stamp_ns - self._last_stamp_ns - self.sample_period_ns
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
        out = PipelineOutput(m.stamp_ns, est, kappa, phi, m.complete)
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
