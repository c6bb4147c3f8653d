"""Signal conditioning with Kalman filters (filterpy): deflection rates, curvature, cant.

Every filter here is a time-invariant Kalman filter run at its steady-state
gain for the nominal sample period. The gain is designed with filterpy (the
filter is iterated until its gain converges), after which the filter is a
linear time-invariant recursion. That recursion is run

- in batch with :func:`scipy.signal.lfilter` (vectorised, any length), and
- sample by sample by :meth:`SteadyStateFilter.step_scalar`,

and both give the same numbers (tested); a cross-check test runs filterpy's
own ``KalmanFilter`` sample by sample and agrees once its gain has settled.
Initial state: the filter starts as if the first sample had been constant
forever (position = first measurement, rate = 0).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np
import numpy.typing as npt
from filterpy.common import Q_discrete_white_noise
from filterpy.kalman import KalmanFilter
from scipy.signal import lfilter, lfilter_zi, ss2tf

FloatArray = npt.NDArray[np.float64]


def steady_state_gain(
    F: FloatArray, H: FloatArray, Q: FloatArray, R: FloatArray, *, max_iter: int = 100000
) -> FloatArray:
    """Converged Kalman gain of filterpy's KalmanFilter for this model."""
    dim_x, dim_z = F.shape[0], H.shape[0]
    kf = KalmanFilter(dim_x=dim_x, dim_z=dim_z)
    kf.F, kf.H, kf.Q, kf.R = F, H, Q, R
    kf.P = np.eye(dim_x) * 1.0e3
    last = np.full((dim_x, dim_z), np.inf)
    for _ in range(max_iter):
        kf.predict()
        kf.update(np.zeros(dim_z))
        K = np.array(kf.K, dtype=np.float64)
        if np.allclose(K, last, rtol=1e-13, atol=1e-15):
            return K
        last = K
    raise RuntimeError("Kalman gain did not converge")  # pragma: no cover - model error


@dataclass
class SteadyStateFilter:
    """``x_k = A x_{k-1} + B z_k``, output ``y_k = C x_k``: one scalar input, outputs C rows.

    Stored as one transfer function per output (``b``, ``a``) for lfilter, and
    as direct-form-II-transposed states for sample-by-sample stepping.
    """

    A: FloatArray
    B: FloatArray  # (dim_x,)
    C: FloatArray  # (n_out, dim_x)
    b: list[FloatArray] = field(init=False)
    a: list[FloatArray] = field(init=False)
    # b and a of each output as tuples of Python floats, for step_scalar
    _scalar_coeffs: list[tuple[tuple[float, ...], tuple[float, ...]]] = field(
        init=False, repr=False, compare=False
    )

    def __post_init__(self) -> None:
        self.b, self.a = [], []
        for row in self.C:
            # s_k = x_{k-1}: s_{k+1} = A s_k + B z_k ; y_k = C A s_k + C B z_k
            num, den = ss2tf(
                self.A, self.B[:, None], (row @ self.A)[None, :], np.array([[row @ self.B]])
            )
            den = np.asarray(den, dtype=np.float64)
            self.b.append(np.asarray(num[0], dtype=np.float64) / den[0])
            self.a.append(den / den[0])
        self._scalar_coeffs = [
            (tuple(float(x) for x in b), tuple(float(x) for x in a))
            for b, a in zip(self.b, self.a, strict=True)
        ]

    def initial_states(self, z0: float | FloatArray) -> list[FloatArray]:
        """DF-II-T states for a filter that has seen ``z0`` forever."""
        z = np.asarray(z0, dtype=np.float64)
        return [np.multiply.outer(lfilter_zi(b, a), z) for b, a in zip(self.b, self.a, strict=True)]

    def run(self, z: FloatArray) -> list[FloatArray]:
        """Batch: filter the whole signal ``z`` (axis 0 = time); one array per output."""
        z = np.asarray(z, dtype=np.float64)
        if z.shape[0] == 0:
            return [np.zeros_like(z) for _ in self.b]
        zis = self.initial_states(z[0])
        return [
            lfilter(b, a, z, axis=0, zi=zi)[0] for b, a, zi in zip(self.b, self.a, zis, strict=True)
        ]

    def initial_state_scalar(self, output: int, z0: float) -> list[float]:
        """DF-II-T state (Python floats) of one output for a filter that has seen ``z0`` forever."""
        return [float(x) * z0 for x in lfilter_zi(self.b[output], self.a[output])]

    def scalar_coefficients(self, output: int) -> tuple[tuple[float, ...], tuple[float, ...]]:
        """(b, a) of one output as Python floats (a[0] == 1), for callers that inline the step."""
        return self._scalar_coeffs[output]

    def step_scalar(self, output: int, z: float, state: list[float]) -> float:
        """One sample of one output on Python floats (the streaming fast path); updates ``state``.

        Direct form II transposed, the recursion of lfilter in its order of operations.
        """
        b, a = self._scalar_coeffs[output]
        y = b[0] * z + state[0]
        n = len(state)
        if n == 1:  # the level filters: written out, this runs once per streamed sample
            state[0] = b[1] * z - a[1] * y
            return y
        for i in range(n - 1):
            state[i] = b[i + 1] * z + state[i + 1] - a[i + 1] * y
        state[n - 1] = b[n] * z - a[n] * y
        return y


@lru_cache(maxsize=64)
def rate_filter(dt_s: float, measurement_noise: float, rate_change: float) -> SteadyStateFilter:
    """Position + rate from noisy position (constant-velocity model).

    ``measurement_noise`` [unit]: standard deviation of one position sample;
    ``rate_change`` [unit/s^2]: standard deviation of the white acceleration
    driving the rate. Outputs: (position, rate).
    """
    F = np.array([[1.0, dt_s], [0.0, 1.0]])
    H = np.array([[1.0, 0.0]])
    Q = np.asarray(Q_discrete_white_noise(dim=2, dt=dt_s, var=rate_change**2), dtype=np.float64)
    R = np.array([[measurement_noise**2]])
    K = steady_state_gain(F, H, Q, R)[:, 0]
    A = (np.eye(2) - np.outer(K, H[0])) @ F
    return SteadyStateFilter(A=A, B=K, C=np.eye(2))


@lru_cache(maxsize=64)
def level_filter(
    dt_s: float, measurement_noise: float, level_change_per_s: float
) -> SteadyStateFilter:
    """A slowly varying level from noisy samples (random-walk model). Output: (level,)."""
    F = np.array([[1.0]])
    H = np.array([[1.0]])
    Q = np.array([[(level_change_per_s * dt_s) ** 2]])
    R = np.array([[measurement_noise**2]])
    K = steady_state_gain(F, H, Q, R)[:, 0]
    A = (np.eye(1) - np.outer(K, H[0])) @ F
    return SteadyStateFilter(A=A, B=K, C=np.eye(1))


def curvature_measurement(
    yaw_rate: FloatArray, speed_m_s: FloatArray, min_speed_m_s: float
) -> FloatArray:
    """kappa = yaw rate / speed where the speed allows it; held (last value) below it.

    Before the first sample above ``min_speed_m_s`` the curvature is 0.
    """
    yaw = np.asarray(yaw_rate, dtype=np.float64)
    v = np.asarray(speed_m_s, dtype=np.float64)
    ok = np.isfinite(yaw) & np.isfinite(v) & (v >= min_speed_m_s)
    with np.errstate(divide="ignore", invalid="ignore"):
        raw = np.where(ok, yaw / np.where(ok, v, 1.0), 0.0)
    idx = np.where(ok, np.arange(len(raw)), -1)
    last = np.maximum.accumulate(idx) if len(idx) else idx
    return np.asarray(np.where(last >= 0, raw[np.maximum(last, 0)], 0.0))


def cant_angle_measurement(
    lateral_specific_force: FloatArray, speed_m_s: FloatArray, curvature: FloatArray, g: float
) -> FloatArray:
    """phi_se from ``f_y = V^2 kappa cos(phi) + g sin(phi)``.

    Small-angle form: sin(phi) ~ (f_y - V^2 kappa) / g, clipped to +-0.2.
    """
    fy = np.asarray(lateral_specific_force, dtype=np.float64)
    v2k = np.asarray(speed_m_s, dtype=np.float64) ** 2 * np.asarray(curvature, dtype=np.float64)
    return np.asarray(np.arcsin(np.clip((fy - v2k) / g, -0.2, 0.2)))


#: Time constant [s] of each of the two first-order high-passes of the track-roughness
#: indicator (cut-off 1 / (2 pi 0.5 s) = 0.32 Hz): below it lie the quasi-static lateral
#: acceleration of curves and their transitions (two stages, so a ramp of V^2/R through a
#: transition leaves no steady output), above it the wheelset's response to lateral
#: irregularities (wavelengths up to ~30 m at 36 km/h).
ROUGHNESS_HIGHPASS_S = 0.5
#: Time constant [s] of the indicator's running mean square (its "1-s rms").
ROUGHNESS_WINDOW_S = 1.0


class RoughnessFilter:
    """The track-roughness indicator [m/s^2]: the rms, over about
    :data:`ROUGHNESS_WINDOW_S`, of the wheelset's lateral specific force high-passed
    twice at :data:`ROUGHNESS_HIGHPASS_S` (docs/estimator.md, "Track roughness").

    Three first-order recursions, all causal:

        h1_k = c (x_k - x_{k-1}) + c h1_{k-1}          c = exp(-dt / T_hp)
        h2_k = c (h1_k - h1_{k-1}) + c h2_{k-1}
        m_k  = e h2_k^2 + (1 - e) m_{k-1}              e = 1 - exp(-dt / T_rms)
        r_k  = sqrt(m_k)

    each as the transfer function (``b``, ``a``) that :meth:`run` gives to lfilter and
    :meth:`step` applies in lfilter's order of operations (direct form II transposed),
    so batch and stream agree bit for bit. The filter starts as if the first sample had
    been constant forever (h1 = h2 = m = 0).
    """

    __slots__ = ("_c", "_e", "_mc", "_me")

    def __init__(self, dt_s: float) -> None:
        if not (math.isfinite(dt_s) and dt_s > 0.0):
            raise ValueError(f"roughness filter: sample period {dt_s!r} s must be > 0")
        self._c = math.exp(-dt_s / ROUGHNESS_HIGHPASS_S)
        self._mc = -self._c  # b1 = a1 of the high-passes
        self._e = -math.expm1(-dt_s / ROUGHNESS_WINDOW_S)
        self._me = -(1.0 - self._e)  # a1 of the mean square

    def run(self, x: FloatArray) -> FloatArray:
        """Batch: the indicator of the whole signal ``x`` (finite, 1-D)."""
        x = np.asarray(x, dtype=np.float64)
        if x.shape[0] == 0:
            return np.zeros_like(x)
        hp_b, hp_a = np.array([self._c, self._mc]), np.array([1.0, self._mc])
        h1 = lfilter(hp_b, hp_a, x, zi=np.array([self._mc * x[0]]))[0]
        h2 = lfilter(hp_b, hp_a, h1, zi=np.zeros(1))[0]
        m = lfilter(np.array([self._e, 0.0]), np.array([1.0, self._me]), h2 * h2, zi=np.zeros(1))
        return np.asarray(np.sqrt(m[0]))

    def initial_state(self, x0: float) -> list[float]:
        """The states (h1, h2, m) of a filter that has seen ``x0`` forever."""
        return [self._mc * x0, 0.0, 0.0]

    def step(self, x: float, state: list[float]) -> float:
        """One sample on Python floats (the streaming path); updates ``state``."""
        mc, me = self._mc, self._me
        h1 = self._c * x + state[0]
        state[0] = mc * x - mc * h1
        h2 = self._c * h1 + state[1]
        state[1] = mc * h1 - mc * h2
        sq = h2 * h2
        m = self._e * sq + state[2]
        state[2] = 0.0 * sq - me * m
        return math.sqrt(m)


@lru_cache(maxsize=64)
def roughness_filter(dt_s: float) -> RoughnessFilter:
    """The :class:`RoughnessFilter` of a sample period (cached like the Kalman designs)."""
    return RoughnessFilter(dt_s)
