"""The worked example of docs/worked-example.md, every intermediate number checked.

The expected values were computed by hand (plain arithmetic, written out in
the doc), not by the project's code.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from wr_force_monitor.core.balance import wheelset_balance
from wr_force_monitor.core.estimator import StreamingEstimator, WheelsetSignals, estimate_wheelset
from wr_force_monitor.core.suspension import primary_forces
from wr_force_monitor.core.track import cant_deficiency_mm

from .helpers import ita_params

# inputs of the example (ws1 of config/ita_tram_paper.yaml, left curve R = 150 m, cant 20 mm)
F_Y, F_Z = 0.6, 9.9
DZ_L, DZ_R, DY_L, DY_R = -0.002, 0.003, -0.0008, -0.0008
RATES = (0.01, -0.005, 0.002, 0.002)
V = 20.0 / 3.6
KAPPA = 1.0 / 150.0
PHI = math.asin(-0.02 / 1.5)


def test_primary_forces_and_balance_by_hand() -> None:
    p = ita_params().estimator
    ws = p.vehicle.wheelset("ws1")
    a = np.array
    f = primary_forces(
        p.vehicle.primary,
        ws.static_spring_load_left_n,
        ws.static_spring_load_right_n,
        a([DZ_L]),
        a([DZ_R]),
        a([DY_L]),
        a([DY_R]),
        *(a([r]) for r in RATES),
    )
    assert f.Fz_L[0] == pytest.approx(16626.0)
    assert f.Fz_R[0] == pytest.approx(22506.0)
    assert f.Fy_L[0] == pytest.approx(-3992.0)
    assert f.Fsy[0] == pytest.approx(-7984.0)
    b = wheelset_balance(f, a([F_Y]), a([F_Z]), 1100.0, 0.35, 1.5, 2.0)
    assert b.H[0] == pytest.approx(-8644.0)
    assert b.Q_L[0] == pytest.approx(19074.066667, abs=1e-5)
    assert b.Q_R[0] == pytest.approx(30947.933333, abs=1e-5)


def test_cant_deficiency_by_hand() -> None:
    d = cant_deficiency_mm(np.array([V]), np.array([KAPPA]), np.array([PHI]), 1.5)
    assert d[0] == pytest.approx(11.461975, abs=1e-5)


def _signals() -> WheelsetSignals:
    a = np.array
    return WheelsetSignals(
        a([0.0]),
        a([F_Y]),
        a([F_Z]),
        a([DZ_L]),
        a([DZ_R]),
        a([DY_L]),
        a([DY_R]),
        a([V]),
        a([KAPPA]),
        a([PHI]),
        dz_L_rate=a([RATES[0]]),
        dz_R_rate=a([RATES[1]]),
        dy_L_rate=a([RATES[2]]),
        dy_R_rate=a([RATES[3]]),
    )


EXPECTED = {
    "H_unc": -8644.0,
    "Q_L_unc": 19074.066667,
    "Q_R_unc": 30947.933333,
    "Y_L_unc": -3296.074373,
    "Y_R_unc": -5347.925627,
    "H": -8639.449891,
    "Q_L": 17857.503590,
    "Q_R": 32164.496410,
    "Y_L": -3086.398116,
    "Y_R": -5566.803362,
    "deficiency_mm": 11.461975,
    "weight": 1.0,
    "radius_m": 150.0,
}


def test_batch_estimate_by_hand() -> None:
    e = estimate_wheelset(ita_params().estimator, "ws1", _signals())
    for key, value in EXPECTED.items():
        assert getattr(e, key)[0] == pytest.approx(value, abs=1e-5), key
    assert bool(e.outer_is_right[0])
    assert e.safety.yq_L[0] == pytest.approx(-0.172835, abs=1e-6)
    assert e.safety.yq_R[0] == pytest.approx(0.173073, abs=1e-6)
    assert e.safety.unloading_L[0] == pytest.approx(0.266376, abs=1e-6)
    assert e.safety.unloading_R[0] == pytest.approx(-0.321385, abs=1e-6)


def test_streaming_estimate_by_hand() -> None:
    s = StreamingEstimator(ita_params().estimator, "ws1")
    out = s.push(0.0, F_Y, F_Z, DZ_L, DZ_R, DY_L, DY_R, V, KAPPA, PHI, rates=RATES)
    for key, value in EXPECTED.items():
        assert getattr(out, key) == pytest.approx(value, abs=1e-5), key
    assert out.safety.yq_R == pytest.approx(0.173073, abs=1e-6)
