"""Sensor-offset zeroing: hand-worked means, limits, stream = batch bitwise, the estimator."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from wr_force_monitor.constants import GRAVITY
from wr_force_monitor.core.estimator import StreamingEstimator, WheelsetSignals, estimate_wheelset
from wr_force_monitor.core.offsets import (
    OffsetStream,
    ZeroingParams,
    beyond_limits,
    estimate_offsets,
    qualifies,
)

from .helpers import ita_params

RATE = 10.0  # Hz: window 2 s = 20 samples, minimum 0.5 s = 5 samples
P = ZeroingParams(window_s=2.0, min_time_s=0.5)


def test_window_mean_by_hand() -> None:
    # channel dy_L = 0, 1, 2, ... (x 1e-5 m); every sample qualifies
    n = 30
    x = np.zeros((n, 4))
    x[:, 0] = np.arange(n) * 1e-5
    x[:, 3] = GRAVITY + 0.1  # f_z reads 0.1 m/s^2 high
    t = np.arange(n) / RATE
    est = estimate_offsets(t, x, np.ones(n, bool), P, RATE).estimate
    assert np.isnan(est[4, 0]) and np.isnan(est[3, 2])  # before min_time_s (0.5 s)
    assert est[5, 0] == pytest.approx(2.5e-5)  # 0.5 s after the first sample: mean of 0..5
    assert est[19, 0] == pytest.approx(9.5e-5)  # mean of 0..19: the window is full
    assert est[29, 0] == pytest.approx(19.5e-5)  # mean of 10..29: slid by 10
    assert est[29, 3] == pytest.approx(0.1)  # minus the target g
    assert est[29, 2] == 0.0


def test_only_tangent_moving_valid_samples_count_and_the_last_value_holds() -> None:
    good = np.array([True, True, False, True, True])
    kappa = np.array([0.0, 1 / 300, 0.0, 0.0, 5e-5])
    v = np.array([5.0, 5.0, 5.0, 1.0, 5.0])
    assert qualifies(good, kappa, v, P).tolist() == [True, False, False, False, True]
    x = np.zeros((5, 4))
    x[:, 1] = [1e-4, 9.0, 9.0, 9.0, 3e-4]
    one = replace(P, min_time_s=0.0)
    t = np.arange(5) / RATE
    est = estimate_offsets(t, x, qualifies(good, kappa, v, one), one, RATE).estimate
    assert est[:, 1].tolist() == pytest.approx([1e-4, 1e-4, 1e-4, 1e-4, 2e-4])


def test_an_offset_beyond_its_limit_is_held_there_and_reported() -> None:
    x = np.zeros((10, 4))
    x[:, 0] = 8e-4  # 0.8 mm: beyond the 0.5 mm limit
    x[:, 2] = -0.05
    x[:, 3] = GRAVITY
    r = estimate_offsets(np.arange(10) / RATE, x, np.ones(10, bool), P, RATE)
    assert r.applied[-1].tolist() == pytest.approx([5e-4, 0.0, -0.05, 0.0])
    assert r.applied[0].tolist() == [0.0, 0.0, 0.0, 0.0]  # before min_time_s: nothing
    assert beyond_limits(tuple(r.estimate[-1]), P) == (True, False, False, False)
    assert beyond_limits((math.nan,) * 4, P) == (False,) * 4


def test_disabled_applies_nothing() -> None:
    x = np.full((10, 4), 1e-4)
    r = estimate_offsets(
        np.arange(10) / RATE, x, np.ones(10, bool), replace(P, enabled=False), RATE
    )
    assert np.all(r.applied == 0.0) and np.all(np.isnan(r.estimate))
    s = OffsetStream(replace(P, enabled=False), RATE)
    assert s.push(0.0, True, 0.0, 5.0, 1e-4, 1e-4, 1e-4, 1e-4) == (0.0, 0.0, 0.0, 0.0)


_row = st.tuples(
    st.floats(0.001, 0.2),  # time step [s]
    st.booleans(),  # valid
    st.sampled_from([0.0, 5e-5, -5e-5, 1 / 300, -1 / 89]),  # curvature
    st.sampled_from([0.0, 1.0, 3.0, 8.0]),  # speed
    st.floats(-1e-3, 1e-3),
    st.floats(-1e-3, 1e-3),
    st.floats(-1.0, 1.0),
    st.floats(9.0, 10.5),
)


@settings(max_examples=80, deadline=None)
@given(st.lists(_row, min_size=1, max_size=120), st.sampled_from([0.4, 2.0, 100.0]))
def test_stream_equals_batch_bitwise(rows: list[tuple[object, ...]], window_s: float) -> None:
    p = replace(P, window_s=window_s, max_deflection_offset_m=4e-4)
    t = np.cumsum([r[0] for r in rows])
    good = np.array([r[1] for r in rows], dtype=bool)
    kappa, v = (np.array([r[i] for r in rows], dtype=np.float64) for i in (2, 3))
    x = np.array([r[4:] for r in rows], dtype=np.float64)
    batch = estimate_offsets(t, x, qualifies(good, kappa, v, p), p, RATE)
    s = OffsetStream(p, RATE)
    applied, est = [], []
    for i in range(len(rows)):
        applied.append(
            s.push(float(t[i]), bool(good[i]), float(kappa[i]), float(v[i]), *map(float, x[i]))
        )
        est.append(s.estimate)
    np.testing.assert_array_equal(np.array(applied), batch.applied)
    np.testing.assert_array_equal(np.array(est), batch.estimate)


def _tangent_run(n: int, bias_m: float, accel_bias: float) -> WheelsetSignals:
    """A wheelset on tangent track at 5 m/s with biased lateral sensors and nothing else."""
    rng = np.random.default_rng(3)
    t = np.arange(n) / 100.0
    dy = bias_m + 2e-5 * rng.standard_normal((2, n))
    z = np.zeros(n)
    return WheelsetSignals(
        t,
        accel_bias + 0.02 * rng.standard_normal(n),
        np.full(n, GRAVITY),
        z,
        z,
        dy[0],
        dy[1],
        np.full(n, 5.0),
        z,
        z,
    )


def test_the_estimator_removes_lateral_offsets_on_tangent_track() -> None:
    p = ita_params().estimator
    sig = _tangent_run(2000, 5e-5, 0.05)  # 20 s; window 60 s, applied after 3 s
    e = estimate_wheelset(p, "ws1", sig)
    # uncorrected offset: 2 Kpy 50 um - m 0.05 = 500 - 55 = 445 N
    ky, m = p.vehicle.primary.ky_n_per_m, p.vehicle.wheelset("ws1").mass_kg
    assert 2 * ky * 5e-5 - m * 0.05 == pytest.approx(445.0)
    before = e.H[100:290]
    after = e.H[1500:]
    assert np.mean(before) == pytest.approx(445.0, abs=30.0)
    assert abs(np.mean(after)) < 15.0  # the mean of 12-20 s of noise is the residual
    assert e.offsets[-1, 0] == pytest.approx(5e-5, abs=1e-6)
    assert e.offsets[-1, 2] == pytest.approx(0.05, abs=2e-3)
    assert e.offsets[298, 0] == 0.0 and e.offsets[300, 0] != 0.0  # applied after 3 s
    # the stream gives the same bits
    s = StreamingEstimator(p, "ws1")
    fields = ("t_s", "f_y", "f_z", "dz_L", "dz_R", "dy_L", "dy_R", "speed_m_s", "curvature")
    cols = [np.asarray(getattr(sig, f)) for f in (*fields, "cant_angle")]
    outs = [s.push(*(float(c[i]) for c in cols)) for i in range(len(sig))]
    np.testing.assert_array_equal([o.H for o in outs], e.H)
    np.testing.assert_array_equal([o.Q_L for o in outs], e.Q_L)
    np.testing.assert_array_equal(np.array([o.offsets for o in outs]), e.offsets)
    assert s.offset_estimate[0] == pytest.approx(5e-5, abs=1e-6)
