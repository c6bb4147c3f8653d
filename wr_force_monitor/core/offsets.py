"""Sensor-offset zeroing on tangent track (docs/estimator.md, "Sensor offsets").

A displacement sensor's zero drifts with temperature and mounting, an
accelerometer has a bias; neither is removed by the surrogate corrections,
which act only in curves. A 50 um offset of a lateral deflection is
``Kpy * 50 um = 250 N`` of lateral primary force per axle box, a constant
error of H (physics.md section 4) and, through ``r0/Lc * H``, of Q.

Observables. On tangent, uncanted track with the vehicle moving, the
wheelset carries no steady lateral load, so over a long stretch:

- the mean lateral primary deflections ``dy_L``, ``dy_R`` are zero (no mean
  lateral force between bogie frame and wheelset);
- the mean lateral specific force ``f_y`` is zero (``g sin(phi) = 0``,
  ``V^2 kappa = 0``; the wheelset's lateral motion averages out);
- the mean vertical specific force ``f_z`` is ``g`` (the wheelset stays on the
  rails, so its mean vertical acceleration is zero; a 4 % gradient changes
  ``g cos`` by 0.08 %, 0.008 m/s^2).

The offset of each channel is the mean of its last ``window_s`` of such
samples minus that target. Qualifying samples: valid, ``|kappa| <=
max_curvature_1_per_m`` (curvature from the track source: the gyro or the
track file, never from the channels zeroed here), speed ``>= min_speed_m_s``.
Longitudinal acceleration does not enter these channels (their axes are
lateral and vertical), so no steady-speed condition is needed.

Not zeroed: the vertical deflections ``dz``. Their tangent-track mean is the
payload's compression, which changes at every stop; an offset cannot be told
apart from passengers without a known load (a weighing at the depot).

Limits: an offset beyond ``max_deflection_offset_m`` /
``max_acceleration_offset_m_s2`` is a sensor or mounting fault, not a zero
drift: the applied offset is held at the limit and the node reports it on
/diagnostics (:func:`wr_force_monitor.outputs.offset_fields`). Until
``min_time_s`` after the first qualifying sample (by the stamps, so a lost
sample does not move the start) no offset is applied (NaN estimate).

Batch (:func:`estimate_offsets`) and stream (:class:`OffsetStream`) compute
the window means from the same running sums in the same order, so they are
bitwise equal.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from wr_force_monitor.constants import GRAVITY

FloatArray = npt.NDArray[np.float64]
BoolArray = npt.NDArray[np.bool_]

#: The zeroed channels, in the order of the offset columns.
OFFSET_CHANNELS: tuple[str, ...] = ("dy_L", "dy_R", "f_y", "f_z")
#: Units of the channels (for messages).
OFFSET_UNITS: tuple[str, ...] = ("m", "m", "m/s^2", "m/s^2")
#: The tangent-track mean of each channel (see the module docstring).
OFFSET_TARGETS: tuple[float, ...] = (0.0, 0.0, 0.0, GRAVITY)


@dataclass(frozen=True)
class ZeroingParams:
    """Tuning of the offset zeroing (the ``zeroing.*`` keys of the parameter file)."""

    enabled: bool = True
    #: |kappa| at or below this counts as tangent track (R >= 10 km).
    max_curvature_1_per_m: float = 1.0e-4
    #: Below this speed no sample qualifies (standstill: the springs may carry a lean).
    min_speed_m_s: float = 2.0
    #: Qualifying running time averaged (a sliding window over qualifying samples).
    window_s: float = 60.0
    #: Time from the first qualifying sample before an offset is applied.
    min_time_s: float = 3.0
    #: Offsets beyond these are faults: held at the limit and reported.
    max_deflection_offset_m: float = 5.0e-4  # 2.5 kN of lateral primary force per axle box
    max_acceleration_offset_m_s2: float = 0.3  # 3 % of g, 330 N on a 1100 kg wheelset

    def window_samples(self, rate_hz: float) -> int:
        return max(1, round(self.window_s * rate_hz))

    def limits(self) -> tuple[float, float, float, float]:
        d, a = self.max_deflection_offset_m, self.max_acceleration_offset_m_s2
        return (d, d, a, a)


@dataclass(frozen=True)
class OffsetEstimate:
    """Per sample: the offset estimate of each channel (NaN before ``min_time_s``) and the
    offset applied (0 before, held at the limit beyond it); shapes (n, 4)."""

    estimate: FloatArray
    applied: FloatArray


def qualifies(
    good: BoolArray, curvature: FloatArray, speed_m_s: FloatArray, params: ZeroingParams
) -> BoolArray:
    """Samples that count for the zeroing: valid, tangent, moving."""
    with np.errstate(invalid="ignore"):
        return np.asarray(
            good
            & (np.abs(curvature) <= params.max_curvature_1_per_m)
            & (speed_m_s >= params.min_speed_m_s)
        )


def _applied(estimate: FloatArray, limits: tuple[float, ...]) -> FloatArray:
    lim = np.asarray(limits, dtype=np.float64)
    return np.where(np.isfinite(estimate), np.clip(estimate, -lim, lim), 0.0)


def estimate_offsets(
    t_s: FloatArray,
    channels: FloatArray,
    qualifying: BoolArray,
    params: ZeroingParams,
    rate_hz: float,
) -> OffsetEstimate:
    """Batch: ``channels`` (n, 4) in the order of :data:`OFFSET_CHANNELS`."""
    x = np.asarray(channels, dtype=np.float64)
    n = x.shape[0]
    est = np.full((n, len(OFFSET_CHANNELS)), np.nan)
    if not params.enabled:
        return OffsetEstimate(est, np.zeros_like(est))
    idx = np.flatnonzero(qualifying)
    if idx.size:
        dev = x[idx] - np.asarray(OFFSET_TARGETS)
        csum = np.concatenate((np.zeros((1, dev.shape[1])), np.cumsum(dev, axis=0)))
        k = np.arange(1, idx.size + 1)
        start = np.maximum(k - params.window_samples(rate_hz), 0)
        means = (csum[k] - csum[start]) / (k - start)[:, None]
        t_q = np.asarray(t_s, dtype=np.float64)[idx]
        means[~(t_q - t_q[0] >= params.min_time_s)] = np.nan
        # each sample holds the value of the last qualifying sample at or before it
        last = np.searchsorted(idx, np.arange(n), side="right") - 1
        have = last >= 0
        est[have] = means[last[have]]
    return OffsetEstimate(est, _applied(est, params.limits()))


class OffsetStream:
    """Sample-by-sample form of :func:`estimate_offsets` (bitwise equal).

    Memory: the running sums of the last ``window_s`` of qualifying samples.
    """

    __slots__ = (
        "_applied",
        "_enabled",
        "_estimate",
        "_history",
        "_limits",
        "_max_kappa",
        "_min_speed",
        "_min_time",
        "_sums",
        "_t_first",
        "_window",
    )

    def __init__(self, params: ZeroingParams, rate_hz: float) -> None:
        self._enabled = params.enabled
        self._max_kappa = params.max_curvature_1_per_m
        self._min_speed = params.min_speed_m_s
        self._window = params.window_samples(rate_hz)
        self._min_time = params.min_time_s
        self._t_first: float | None = None
        self._limits = params.limits()
        self._sums = (0.0, 0.0, 0.0, 0.0)
        # the running sums before each of the last `window` qualifying samples
        self._history: deque[tuple[float, float, float, float]] = deque(maxlen=self._window)
        nan = math.nan
        self._estimate = (nan, nan, nan, nan)
        self._applied = (0.0, 0.0, 0.0, 0.0)

    @property
    def estimate(self) -> tuple[float, float, float, float]:
        """The current offset estimate of each channel (NaN before ``min_time_s``)."""
        return self._estimate

    @property
    def applied(self) -> tuple[float, float, float, float]:
        """The offsets now subtracted (0 before ``min_time_s``, held at a limit beyond it)."""
        return self._applied

    def push(
        self,
        t_s: float,
        good: bool,
        curvature: float,
        speed_m_s: float,
        dy_L: float,
        dy_R: float,
        f_y: float,
        f_z: float,
    ) -> tuple[float, float, float, float]:
        """One sample; returns the offsets to subtract from it (dy_L, dy_R, f_y, f_z)."""
        if not (
            self._enabled
            and good
            and abs(curvature) <= self._max_kappa
            and speed_m_s >= self._min_speed
        ):
            return self._applied
        hist = self._history
        s0, s1, s2, s3 = sums = self._sums
        # the sums before this sample join; the oldest falls out (it starts no later window)
        hist.append(sums)
        b0, b1, b2, b3 = hist[0]  # the sums before the window's first sample
        m = len(hist)
        s0 = s0 + (dy_L - 0.0)
        s1 = s1 + (dy_R - 0.0)
        s2 = s2 + (f_y - 0.0)
        s3 = s3 + (f_z - GRAVITY)
        self._sums = (s0, s1, s2, s3)
        if self._t_first is None:
            self._t_first = t_s
        if not t_s - self._t_first >= self._min_time:
            return self._applied
        e = ((s0 - b0) / m, (s1 - b1) / m, (s2 - b2) / m, (s3 - b3) / m)
        self._estimate = e
        la, lb, lc, ld = self._limits
        self._applied = (
            min(max(e[0], -la), la),
            min(max(e[1], -lb), lb),
            min(max(e[2], -lc), lc),
            min(max(e[3], -ld), ld),
        )
        return self._applied


def beyond_limits(estimate: tuple[float, ...], params: ZeroingParams) -> tuple[bool, ...]:
    """Per channel: is the offset estimate beyond its limit (a fault)?"""
    return tuple(
        math.isfinite(e) and abs(e) > lim for e, lim in zip(estimate, params.limits(), strict=True)
    )
