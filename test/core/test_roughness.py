"""The track-roughness indicator and the uncertainty classes it selects (core.conditioning,
core.uncertainty, core.estimator; docs/estimator.md, "Track roughness")."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from wr_force_monitor.config.params import load_params
from wr_force_monitor.core.conditioning import ROUGHNESS_HIGHPASS_S, RoughnessFilter
from wr_force_monitor.core.estimator import (
    StreamingEstimator,
    WheelsetSignals,
    estimate_wheelset,
    wheelset_uncertainty,
)
from wr_force_monitor.core.uncertainty import (
    CONDITION_CLASSES,
    CURVE_CLASS_MIN_WEIGHT,
    ROUGH_THRESHOLD_M_S2,
    ModelUncertainty,
    UncertaintyParams,
    class_indices,
)
from wr_force_monitor.evaluation.calibration import (
    ROUGH_THRESHOLD_CANDIDATES,
    separating_threshold,
)

from .helpers import ROOT, ita_params
from .test_validity import FIELDS, _run


def test_indicator_by_hand() -> None:
    # dt = T_hp ln 2: c = exp(-dt / T_hp) = 1/2; e = 1 - exp(-dt / 1 s) = 1 - 2^(-T_hp / 1 s)
    dt = ROUGHNESS_HIGHPASS_S * math.log(2.0)
    e = 1.0 - 2.0 ** (-ROUGHNESS_HIGHPASS_S)
    # x = 0, 1, 1: h1 = 0, c, c^2 = 0, .5, .25; h2 = 0, c^2, c (c^2 - c) + c c^2 = 0, .25, 0
    # m = 0, e h2^2, (1 - e) m_1 = 0, e / 16, (1 - e) e / 16
    r = RoughnessFilter(dt).run(np.array([0.0, 1.0, 1.0]))
    expect = [0.0, math.sqrt(e) / 4.0, math.sqrt((1.0 - e) * e) / 4.0]
    np.testing.assert_allclose(r, expect, rtol=1e-14, atol=0.0)
    assert expect[1] == pytest.approx(0.1353, abs=1e-4)  # e = 0.2929 with T_hp 0.5 s


def test_a_constant_and_a_ramp_leave_nothing_a_vibration_its_rms() -> None:
    f = RoughnessFilter(0.01)
    t = np.arange(3000) * 0.01
    assert np.all(f.run(np.full(3000, 7.3)) == 0.0)  # as if constant forever
    # a transition's ramp of the quasi-static acceleration, 0.5 m/s^3 for 10 s: the two
    # high-passes leave no steady output (one alone would leave 0.5 * T_hp = 0.25 m/s^2)
    ramp = f.run(0.5 * np.clip(t - 5.0, 0.0, 10.0))
    assert ramp[1400] < 0.01 and ramp[2900] < 5e-4  # 9 s into the ramp, 14 s after it
    # 3 Hz, amplitude 0.1 m/s^2, far above the 0.32 Hz cut-off (gain of the two
    # high-passes 9 / (9 + 0.32^2) = 0.989): rms 0.1 / sqrt 2, less the ripple of the mean
    r = f.run(0.1 * np.sin(2.0 * math.pi * 3.0 * t))
    assert np.mean(r[1000:]) == pytest.approx(0.989 * 0.1 / math.sqrt(2.0), rel=0.03)


def test_filter_step_equals_run_bitwise() -> None:
    rng = np.random.default_rng(3)
    x = np.cumsum(rng.standard_normal(2000)) * 0.01 + 0.05 * rng.standard_normal(2000)
    for dt in (0.01, 0.1, 0.04):
        f = RoughnessFilter(dt)
        state = f.initial_state(float(x[0]))
        stream = [f.step(float(v), state) for v in x]
        np.testing.assert_array_equal(stream, f.run(x))


def test_a_bad_sample_period_is_refused() -> None:
    with pytest.raises(ValueError, match=r"roughness filter: sample period 0.0 s must be > 0"):
        RoughnessFilter(0.0)


def test_class_indices_by_hand() -> None:
    lim = CURVE_CLASS_MIN_WEIGHT
    w = np.array([0.0, lim, lim, 0.5, 0.5, 1.0, 0.0])
    r = np.array([0.01, 0.03, 0.024, 0.01, 0.03, math.nan, 0.0241])
    idx = class_indices(w, r, 0.024)
    assert [CONDITION_CLASSES[i] for i in idx] == [
        "tangent",
        "tangent_rough",  # w = 0.1 is still tangent
        "tangent",  # at the threshold is still smooth
        "curve",
        "curve_rough",
        "curve",  # no roughness: smooth
        "tangent_rough",
    ]


def _mixed(n: int = 1600) -> WheelsetSignals:
    """Tangent (to sample 333), clothoid and arc (test_validity._run) whose lateral specific
    force is rough in samples 150-299 (tangent) and 700-1199 (arc) and quiet elsewhere,
    with two invalid samples."""
    sig = _run(n, 7)
    rng = np.random.default_rng(11)
    i = np.arange(n)
    amp = np.where(((i >= 150) & (i < 300)) | ((i >= 700) & (i < 1200)), 0.2, 0.005)
    f_y = np.asarray(sig.speed_m_s) ** 2 * np.asarray(sig.curvature) * 0.3
    f_y = f_y + amp * rng.standard_normal(n)
    f_y[[300, 1000]] = math.nan
    return replace(sig, f_y=f_y)


def _four_classes(k: float = 0.0):  # type: ignore[no-untyped-def]
    p = ita_params().estimator
    mu = ModelUncertainty(
        tangent=(1.0, 2.0, 3.0, 4.0, 5.0),
        curve=(10.0, 20.0, 30.0, 40.0, 50.0),
        tangent_rough=(100.0, 200.0, 300.0, 400.0, 500.0),
        curve_rough=(1000.0, 2000.0, 3000.0, 4000.0, 5000.0),
    )
    return replace(
        p,
        uncertainty=UncertaintyParams(default=mu, rough_threshold_m_s2=0.05),
        safety=replace(p.safety, alarm_coverage_factor=k),
    )


@pytest.mark.parametrize("k", [0.0, 1.645])
def test_stream_equals_batch_with_four_classes(k: float) -> None:
    p = _four_classes(k)
    sig = _mixed()
    e = estimate_wheelset(p, "ws2", sig)
    s = StreamingEstimator(p, "ws2")
    cols = [np.asarray(getattr(sig, f)) for f in FIELDS]
    outs = [s.push(*(float(c[i]) for c in cols)) for i in range(len(sig))]
    for f in ("roughness", "u_H", "u_Q_L", "u_Q_R", "u_Y_L", "u_Y_R", "u_yq_L", "u_yq_R"):
        np.testing.assert_array_equal([getattr(o, f) for o in outs], getattr(e, f), err_msg=f)
    np.testing.assert_array_equal([o.safety.levels for o in outs], e.safety.levels)
    assert np.isnan(e.roughness[[300, 1000]]).all()


def test_each_sample_gets_the_uncertainty_of_its_class() -> None:
    p = _four_classes()
    e = estimate_wheelset(p, "ws2", _mixed())
    wu = wheelset_uncertainty(p, "ws2")
    ok = e.valid
    idx = class_indices(e.weight, e.roughness, 0.05)
    seen = set(idx[ok].tolist())
    assert seen == {0, 1, 2, 3}, seen  # every class occurs in this run
    table = np.asarray(wu.classes)
    np.testing.assert_array_equal(e.u_H[ok], table[idx[ok], 0])
    right = ok & e.outer_is_right
    np.testing.assert_array_equal(e.u_Q_R[right], table[idx[right], 1])
    # the quiet stretches smooth, the rough ones rough (away from their edges)
    assert np.all(idx[:150] == 0) and np.all(idx[170:300] == 2)
    assert np.all(idx[720:1000] == 3) and np.all(idx[1002:1200] == 3)
    assert np.all(idx[1500:] == 1)


def test_a_file_without_rough_classes_keeps_its_smooth_values() -> None:
    mu = ModelUncertainty(tangent=(1.0, 2.0, 3.0, 4.0, 5.0), curve=(6.0, 7.0, 8.0, 9.0, 10.0))
    assert mu.of("tangent_rough") == mu.tangent and mu.of("curve_rough") == mu.curve


def test_the_shipped_threshold_is_the_one_chosen_and_in_the_file() -> None:
    """The default is the demo's choice, rounded; the calibrated file carries the choice
    itself (a candidate of the grid); the base file none, so the default."""
    t = load_params(ROOT / "config" / "ita_tram.yaml").estimator.uncertainty.rough_threshold_m_s2
    assert t == pytest.approx(ROUGH_THRESHOLD_M_S2, abs=5e-5)
    assert np.min(np.abs(ROUGH_THRESHOLD_CANDIDATES - t)) < 1e-15
    assert ita_params().estimator.uncertainty.rough_threshold_m_s2 == ROUGH_THRESHOLD_M_S2


def test_separating_threshold_by_hand() -> None:
    smooth = np.array([0.010, 0.012, 0.015, 0.016, 0.040])
    rough = np.array([0.020, 0.030, 0.050, 0.060])
    t, below, above = separating_threshold(smooth, rough)
    # best split: between 0.016 and 0.020 (4/5 smooth below, 4/4 rough above)
    assert 0.016 <= t < 0.020
    assert (below, above) == (0.8, 1.0)
