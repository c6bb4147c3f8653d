"""Safety quantities: hand-worked limits, distance windows, hysteresis, duration rule."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from wr_force_monitor.core.safety import (
    CRITERIA,
    ERROR,
    OK,
    WARN,
    FiveSlidingMeans,
    SafetyInputs,
    SafetyParams,
    SafetyStream,
    assess,
    derailment_quotients,
    duration_true_s,
    hysteresis_state,
    nadal_limit,
    prudhomme_limit_n,
    sliding_mean_distance,
    wheelset_limits,
    yq_limit,
)


def test_nadal_70_deg_and_0_32_is_1_29() -> None:
    assert nadal_limit(math.radians(70.0), 0.32) == pytest.approx(1.29, abs=0.005)
    assert nadal_limit(math.radians(70.0), 0.32) == pytest.approx(1.291766, abs=1e-6)


def test_prudhomme_by_hand() -> None:
    # P = 60 kN static axle load: 10 kN + 20 kN = 30 kN; freight alpha 0.85
    assert prudhomme_limit_n(60_000.0) == pytest.approx(30_000.0)
    assert prudhomme_limit_n(60_000.0, 0.85) == pytest.approx(25_500.0)


def test_en14363_limit_by_radius() -> None:
    p = SafetyParams()
    lim = yq_limit(np.array([0.0, 1 / 300, 1 / 250, 1 / 249, -1 / 89]), p)
    np.testing.assert_array_equal(lim, [0.8, 0.8, 0.8, 1.2, 1.2])


def test_field_side_sign() -> None:
    # right wheel pushing its rail outwards (-y) in a left curve: positive Y/Q
    yl, yr = derailment_quotients(
        np.array([1000.0]), np.array([-2000.0]), np.array([20000.0]), np.array([40000.0])
    )
    assert yl[0] == pytest.approx(0.05) and yr[0] == pytest.approx(0.05)


def test_sliding_mean_is_a_window_in_distance() -> None:
    # 1 m steps: the 2 m window (s-2, s] holds two samples
    s = np.array([0.0, 1.0, 2.0, 3.0, 3.5, 4.0])
    v = np.array([1.0, 3.0, 5.0, 7.0, 8.0, 9.0])
    m = sliding_mean_distance(v, s, 2.0)
    np.testing.assert_allclose(m, [1.0, 2.0, 4.0, 6.0, 20 / 3, 8.0])
    # standstill: repeated distance keeps every sample of that place in the window
    m2 = sliding_mean_distance(np.array([1.0, 2.0, 3.0]), np.array([0.0, 0.0, 0.0]), 2.0)
    np.testing.assert_allclose(m2, [1.0, 1.5, 2.0])
    # NaN samples are skipped, an all-NaN window is NaN
    m3 = sliding_mean_distance(
        np.array([np.nan, 2.0, np.nan, np.nan, np.nan]), np.array([0, 1, 2, 3, 4.0]), 2.0
    )
    np.testing.assert_allclose(m3, [np.nan, 2.0, 2.0, np.nan, np.nan])


@settings(max_examples=60, deadline=None)
@given(
    st.lists(
        st.tuples(st.floats(-5, 5, allow_nan=False), st.floats(0, 0.5), st.booleans()),
        min_size=1,
        max_size=300,
    )
)
def test_sliding_mean_stream_equals_batch_bitwise(rows) -> None:  # type: ignore[no-untyped-def]
    vals = np.array([np.nan if bad else v for v, _, bad in rows])
    dist = np.cumsum([d for _, d, _ in rows])
    batch = sliding_mean_distance(vals, dist, 2.0)
    # each channel on its own signal: the values, negated, halved, shifted, squared
    signals = (vals, -vals, 0.5 * vals, vals + 1.0, vals * vals)
    sm = FiveSlidingMeans(2.0)
    stream = np.array(
        [sm.push(float(s), *(float(x[i]) for x in signals)) for i, s in enumerate(dist)]
    )
    np.testing.assert_array_equal(stream[:, 0], batch)
    for k, x in enumerate(signals):
        np.testing.assert_array_equal(stream[:, k], sliding_mean_distance(x, dist, 2.0))


def test_hysteresis_latch() -> None:
    r = np.array([0.0, 0.9, 0.85, 0.79, 0.76, 0.74, 0.9])
    on = hysteresis_state(r >= 0.8, r < 0.75)
    np.testing.assert_array_equal(on, [False, True, True, True, True, False, True])


def test_duration_rule() -> None:
    t = np.arange(10) * 0.01
    c = np.array([0, 1, 1, 1, 1, 1, 1, 0, 1, 1], dtype=bool)
    np.testing.assert_allclose(
        duration_true_s(c, t), [0, 0, 0.01, 0.02, 0.03, 0.04, 0.05, 0, 0, 0.01], atol=1e-12
    )


def _inputs(yq_right: np.ndarray, dt: float = 0.01, v: float = 5.0) -> SafetyInputs:
    n = len(yq_right)
    t = np.arange(n) * dt
    Q = np.full(n, 30000.0)
    return SafetyInputs(
        t_s=t,
        distance_m=t * v,
        speed_m_s=np.full(n, v),
        curvature=np.full(n, 1 / 100),
        H=-yq_right * Q,
        Y_L=np.zeros(n),
        Y_R=-yq_right * Q,
        Q_L=Q,
        Q_R=Q,
        valid=np.ones(n, dtype=bool),
    )


def test_flange_climb_raises_after_duration_and_clears_with_hysteresis() -> None:
    p = SafetyParams(flange_climb_duration_s=0.05)
    lim = wheelset_limits(30000.0, 30000.0, math.radians(70), 0.32, p)
    # 1.4 > Nadal 1.29 for 0.1 s, then 1.25 (inside the hysteresis band), then 1.0
    yq = np.concatenate([np.full(20, 0.3), np.full(10, 1.4), np.full(10, 1.25), np.full(20, 1.0)])
    res = assess(_inputs(yq), lim, p)
    col = CRITERIA.index("flange_climb_right")
    lv = res.levels[:, col]
    assert (lv[:20] == OK).all()
    assert (lv[20:25] == WARN).all()  # above Nadal, not yet 50 ms
    assert (lv[25:30] == ERROR).all()  # 50 ms and more
    assert (lv[30:40] == ERROR).all()  # 1.25 is within 5 % of Nadal: holds
    assert (lv[40:] < ERROR).all()  # 1.0 < 0.95 * 1.29: clears
    assert res.level[27] == ERROR and CRITERIA[res.worst[27]] in (
        "flange_climb_right",
        "yq_right",
        "track_shift",
    )
    # stream gives the identical levels
    inp = _inputs(yq)
    ss = SafetyStream(lim, p)
    levels = [
        ss.push(
            float(inp.t_s[i]),
            float(inp.distance_m[i]),
            5.0,
            0.01,
            float(inp.H[i]),
            0.0,
            float(inp.Y_R[i]),
            30000.0,
            30000.0,
            True,
        ).levels
        for i in range(len(yq))
    ]
    np.testing.assert_array_equal(np.array(levels), res.levels)


def test_standstill_does_not_alarm_on_yq() -> None:
    p = SafetyParams()
    lim = wheelset_limits(30000.0, 30000.0, math.radians(70), 0.32, p)
    res = assess(_inputs(np.full(50, 1.5), v=0.0), lim, p)
    for name in ("yq_right", "flange_climb_right"):
        assert (res.levels[:, CRITERIA.index(name)] == OK).all()


def test_criteria_are_named_columns() -> None:
    """Criterion is the column of ratios/levels and the value of worst; its labels are CRITERIA."""
    from wr_force_monitor.core.safety import Criterion

    assert [c.label for c in Criterion] == list(CRITERIA)
    assert [int(c) for c in Criterion] == list(range(len(CRITERIA)))
    assert Criterion.WHEEL_LIFT.label == "wheel_lift" and Criterion(2).label == "flange_climb_left"


def test_online_nadal_limit_at_the_conservative_flange_friction() -> None:
    """limits_for takes Nadal at safety.flange_climb_friction, not the vehicle's nominal mu."""
    from dataclasses import replace

    from wr_force_monitor.core.estimator import limits_for

    from .helpers import ita_params

    p = ita_params()
    assert p.vehicle.friction_coefficient == 0.32
    # tan 70 deg = 2.747477: (2.747477 - 0.5) / (1 + 0.5 * 2.747477) = 0.946809
    lim = limits_for(p.vehicle, "ws1", p.estimator.safety)
    assert p.estimator.safety.flange_climb_friction == 0.5
    assert lim.nadal == pytest.approx(0.946809, abs=1e-6)
    # dry rail at 0.45: 2.297477 / 2.236365 = 1.027327; nominal 0.32 gives 1.291766
    dry = limits_for(p.vehicle, "ws1", replace(p.estimator.safety, flange_climb_friction=0.45))
    assert dry.nadal == pytest.approx(1.027327, abs=1e-6)
    nominal = limits_for(p.vehicle, "ws1", replace(p.estimator.safety, flange_climb_friction=0.32))
    assert nominal.nadal == pytest.approx(1.291766, abs=1e-6)


def test_one_home_of_the_onboard_flange_climb_rule() -> None:
    """Node/replay (limits_for), the alarm validation and the report's Y/Q figure take the
    onboard Nadal limit from core.estimator.flange_climb_limit, for every wheelset alike."""
    import inspect
    from dataclasses import replace

    from wr_force_monitor.core.estimator import flange_climb_limit, limits_for
    from wr_force_monitor.evaluation import alarms, plots

    from .helpers import ita_params

    p = ita_params()
    for mu in (0.3, 0.5, 0.7):
        sp = replace(p.estimator.safety, flange_climb_friction=mu)
        tan = math.tan(math.radians(p.vehicle.flange_angle_deg))
        assert flange_climb_limit(p.vehicle, sp) == pytest.approx((tan - mu) / (1 + mu * tan))
        for ws in p.vehicle.wheelsets:
            assert limits_for(p.vehicle, ws.id, sp).nadal == flange_climb_limit(p.vehicle, sp)
    for module in (alarms, plots):  # no second reading of safety.flange_climb_friction
        assert "flange_climb_friction" not in inspect.getsource(module)
