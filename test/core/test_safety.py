"""Safety quantities: hand-worked limits, distance windows, hysteresis, duration rule."""

from __future__ import annotations

import math
from dataclasses import replace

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
    WheelsetLimits,
    assess,
    climb_quotients,
    derailment_quotients,
    duration_true_s,
    hysteresis_state,
    nadal_limit,
    prudhomme_limit_n,
    sliding_mean_distance,
    split_scale,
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


# -- the Nadal check's split bound (docs/distribution.md, "The Nadal check's bound") -------


def _split_limits(mu_t: float = 0.5) -> WheelsetLimits:
    lim = wheelset_limits(25000.0, 25000.0, math.radians(70), 0.5, SafetyParams())
    return replace(lim, nominal_friction=0.32, split_friction=mu_t)


def _quotients(
    kappa: float, Y_L: float, Y_R: float, Q_L: float, Q_R: float, lim: WheelsetLimits
) -> tuple[float, float]:
    a = np.array
    cl, cr = climb_quotients(
        a([kappa]), a([Y_L + Y_R]), a([Y_L]), a([Y_R]), a([Q_L]), a([Q_R]), lim
    )
    return float(cl[0]), float(cr[0])


def test_split_bound_by_hand() -> None:
    """Left-hand curve (kappa > 0: right wheel outer). mu_t / mu_0 - 1 = 0.5 / 0.32 - 1
    = 0.5625. Inner wheel inwards Yf_L = Y_L = 6 kN on Q_L = 20 kN (mu_0 Q_L = 6.4 kN),
    outer Yf_R = -Y_R = 15 kN on 30 kN, H_out = 9 kN: the inner force is the smallest of
    the three, 15 + 0.5625 * 6 = 18.375 kN, 18.375 / 30 = 0.6125 (plain 0.5)."""
    lim = _split_limits()
    assert split_scale(lim) == pytest.approx(0.5625)
    cl, cr = _quotients(1 / 50, 6000.0, -15000.0, 20000.0, 30000.0, lim)
    assert cr == pytest.approx(0.6125)
    assert cl == pytest.approx(0.3)  # the inner wheel keeps its own quotient
    # the friction-limited part caps it: Yf_L 8 kN > mu_0 Q_L = 6.4 kN (H_out 7 kN):
    # 15 + 0.5625 * 6.4 = 18.6 kN -> 0.62
    assert _quotients(1 / 50, 8000.0, -15000.0, 20000.0, 30000.0, lim)[1] == pytest.approx(0.62)
    # H_out caps it: Yf_R 7 kN, Yf_L 6 kN, H_out 1 kN: 7 + 0.5625 * 1 = 7.5625 kN -> 0.252083
    assert _quotients(1 / 50, 6000.0, -7000.0, 20000.0, 30000.0, lim)[1] == pytest.approx(
        7.5625 / 30.0
    )
    # mirrored: right-hand curve, left wheel outer
    cl, cr = _quotients(-1 / 50, 15000.0, -6000.0, 30000.0, 20000.0, lim)
    assert (cl, cr) == (pytest.approx(0.6125), pytest.approx(0.3))
    # tangent track, an outward inner force, or mu_t <= mu_0: the plain quotients
    assert _quotients(0.0, 6000.0, -15000.0, 20000.0, 30000.0, lim) == (0.3, 0.5)
    assert _quotients(1 / 50, -2000.0, -15000.0, 20000.0, 30000.0, lim)[1] == 0.5
    off = _split_limits(0.32)
    assert split_scale(off) == 0.0
    assert _quotients(1 / 50, 6000.0, -15000.0, 20000.0, 30000.0, off)[1] == 0.5


def test_split_bound_catches_the_tight_curve_climb_of_a_validation_run() -> None:
    """The estimate of ws1 (leading, outer = right) in V_derail_climb_R52 (R 52 m, mu 0.5)
    at its truth ERROR, with the demo's split calibrated at mu 0.32: H -8.5 kN, Q_L 27.3,
    Q_R 21.6, Y_L +9.4, Y_R -17.9 kN. Plain Yf/Q 17.9 / 21.6 = 0.829 < Nadal(0.5) 0.947:
    missed. Bound: min(9.4, 0.32 * 27.3 = 8.736, 8.5) = 8.5 kN, 17.9 + 0.5625 * 8.5 =
    22.68 kN, 22.68 / 21.6 = 1.050 > 0.947: raised. Fails if the bound regresses."""
    lim = _split_limits()
    _, plain = _quotients(0.0, 9400.0, -17900.0, 27300.0, 21600.0, lim)
    _, bound = _quotients(1 / 52, 9400.0, -17900.0, 27300.0, 21600.0, lim)
    assert plain == pytest.approx(0.8287, abs=1e-4) and plain < lim.nadal
    assert bound == pytest.approx(22.68125 / 21.6) and bound > lim.nadal


@settings(max_examples=200, deadline=None)
@given(
    st.sampled_from([1 / 50, -1 / 50, 1 / 300, 0.0]),
    st.floats(-3e4, 3e4),
    st.floats(-3e4, 3e4),
    st.floats(100.0, 6e4),
    st.floats(100.0, 6e4),
    st.floats(0.0, 1.0),
)
def test_split_bound_properties(
    kappa: float, Y_L: float, Y_R: float, Q_L: float, Q_R: float, mu_t: float
) -> None:
    """The bound never lowers a quotient, raises only the outer wheel's of a curve, and by
    at most (mu_t - mu_0) Q_in / Q_out (the inner force moved within friction, the sum
    Y_out + Y_in = H of the pair kept)."""
    lim = _split_limits(mu_t)
    plain_l, plain_r = derailment_quotients(
        np.array([Y_L]), np.array([Y_R]), np.array([Q_L]), np.array([Q_R])
    )
    cl, cr = _quotients(kappa, Y_L, Y_R, Q_L, Q_R, lim)
    room = max(mu_t - 0.32, 0.0)
    out, inner = ("r", "l") if kappa > 0 else ("l", "r")
    got = {"l": cl, "r": cr}
    plain = {"l": float(plain_l[0]), "r": float(plain_r[0])}
    q = {"l": Q_L, "r": Q_R}
    if kappa == 0.0:
        assert got == plain
        return
    assert got[inner] == plain[inner]
    assert got[out] >= plain[out] - 1e-12
    assert got[out] - plain[out] <= room * q[inner] / q[out] * (1 + 1e-9) + 1e-12


def test_split_bound_stream_equals_batch() -> None:
    """SafetyStream judges the same bound (the property test of test_streaming covers it
    at random; here one climb in each hand)."""
    lim = _split_limits()
    p = SafetyParams()
    n = 40
    t = np.arange(n) * 0.01
    Y_in = np.full(n, 6000.0)
    Yf_out = np.where((np.arange(n) >= 10) & (np.arange(n) < 30), 22000.0, 15000.0)
    for kappa in (1 / 50, -1 / 50):
        if kappa > 0:
            Y_L, Y_R, Q_L, Q_R = Y_in, -Yf_out, np.full(n, 20000.0), np.full(n, 30000.0)
        else:
            Y_L, Y_R, Q_L, Q_R = Yf_out, -Y_in, np.full(n, 30000.0), np.full(n, 20000.0)
        inp = SafetyInputs(
            t, t * 5.0, np.full(n, 5.0), np.full(n, kappa), Y_L + Y_R, Y_L, Y_R, Q_L, Q_R,
            np.ones(n, dtype=bool),
        )  # fmt: skip
        res = assess(inp, lim, p)
        ss = SafetyStream(lim, p)
        stream = [
            ss.push(
                float(t[i]), float(t[i] * 5.0), 5.0, kappa, float(Y_L[i] + Y_R[i]),
                float(Y_L[i]), float(Y_R[i]), float(Q_L[i]), float(Q_R[i]), True,
            )
            for i in range(n)
        ]  # fmt: skip
        np.testing.assert_array_equal(np.array([s.ratios for s in stream]), res.ratios)
        np.testing.assert_array_equal(np.array([s.levels for s in stream]), res.levels)
        col = CRITERIA.index("flange_climb_right" if kappa > 0 else "flange_climb_left")
        # the bound lifts the outer wheel's plain 22 / 30 = 0.733 to (22 + 0.5625 * 6) / 30
        assert res.ratios[15, col] == pytest.approx(
            (22000.0 + 0.5625 * 6000.0) / 30000.0 / lim.nadal
        )
