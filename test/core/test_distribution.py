"""The creep split (docs/distribution.md): its balance and bounds, and the shipped file in
tight curves."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from wr_force_monitor.config.params import load_params
from wr_force_monitor.core.distribution import DistributionSet, PaperDistribution, distribute
from wr_force_monitor.core.surrogate import LinearModel

SHIPPED = Path(__file__).resolve().parents[2] / "config" / "ita_tram.yaml"
_ZERO = LinearModel(("1",), (0.0,))


def _creep_set(c0: float, c_inv_r2: float) -> DistributionSet:
    paper = PaperDistribution(_ZERO, _ZERO)
    return DistributionSet(paper, paper, LinearModel(("1", "inv_R2"), (c0, c_inv_r2)))


@settings(max_examples=200, deadline=None)
@given(
    st.floats(-3e4, 3e4),  # H_out_f
    st.floats(1e3, 6e4),  # Q_out_f
    st.floats(1e3, 6e4),  # Q_in_f
    st.floats(0.0, 1.0),  # curve weight
    st.floats(-2.0, 2.0),  # constant of the inner Y/Q regression
    st.floats(-1e4, 1e4),  # its 1/R^2 coefficient
    st.floats(30.0, 3000.0),  # R [m]
    st.floats(0.1, 1.5),  # bound of |Y/Q| of the inner wheel
)
def test_creep_split_keeps_the_balance_and_the_bound(
    H: float, Qo: float, Qi: float, w: float, c0: float, c2: float, R: float, b: float
) -> None:
    """Y_out + Y_in = H_f exactly (to rounding), and in a full curve (w = 1) the inner
    wheel's |Y/Q| stays within the bound whatever the regression says."""
    a = np.array
    res = distribute(
        "creep", _creep_set(c0, c2), a([H]), a([Qo]), a([Qi]), a([w]), a([False]),
        a([15.0]), a([R]), a([0.0]), b,
    )  # fmt: skip
    y_out, y_in = float(res.Y_out[0]), float(res.Y_in[0])
    assert y_out + y_in == pytest.approx(H, abs=1e-9 * max(1.0, abs(H), Qi))
    if w == 1.0:
        assert abs(y_in / Qi) <= b * (1 + 1e-12)
    if w == 0.0:  # tangent track: the load-proportional split
        assert y_in == pytest.approx(H * Qi / (Qo + Qi), abs=1e-9 * max(1.0, abs(H)))


def test_creep_split_by_hand() -> None:
    """w = 1, yq_in = -0.2 + 2000 / 50^2 = 0.6: Y_in = 0.6 * 20 kN = 12 kN, Y_out = H - Y_in
    = 5 - 12 = -7 kN; clipped to the bound 0.5: 10 kN and -5 kN."""
    a = np.array
    args = (a([5000.0]), a([30000.0]), a([20000.0]), a([1.0]), a([False]))
    tail = (a([15.0]), a([50.0]), a([0.0]))
    res = distribute("creep", _creep_set(-0.2, 2000.0), *args, *tail, 1.29)
    assert (float(res.Y_in[0]), float(res.Y_out[0])) == (
        pytest.approx(12000.0),
        pytest.approx(-7000.0),
    )
    res = distribute("creep", _creep_set(-0.2, 2000.0), *args, *tail, 0.5)
    assert (float(res.Y_in[0]), float(res.Y_out[0])) == (
        pytest.approx(10000.0),
        pytest.approx(-5000.0),
    )


#: Median over the arc of the truth's Y_in / Q_in on the validation run V_offgrid_R55_V14_h0_L
#: (R 55 m, 14 km/h, no cant, mu 0.32; docs/distribution.md, "Tight curves and friction").
R55_TRUTH = {"ws1": -0.33, "ws2": -0.53, "ws3": -0.33, "ws4": -0.22, "ws5": -0.31, "ws6": 0.08}


def test_the_shipped_split_follows_the_reference_in_a_tight_curve() -> None:
    """The shipped file's inner-wheel Y/Q at R 55 m, 14 km/h, d = 11.8 V^2 / R = 42 mm lies
    within 0.03 of the reference's, every wheelset. The file calibrated without the R 50 m
    runs missed by up to 0.07 (ws6 +0.007, ws2 -0.589): the regression extrapolated in 1/R."""
    p = load_params(SHIPPED)
    dist = p.estimator.distribution
    assert dist.model == "creep"
    v, r = 14.0, 55.0
    d = 11.8 * v * v / r
    for ws, truth in R55_TRUTH.items():
        yq = dist.for_wheelset(ws).creep_inner.evaluate_scalar(v, r, d)
        assert yq == pytest.approx(truth, abs=0.03), ws
