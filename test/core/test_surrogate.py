"""Basis terms, least-squares fits and their refusals."""

from __future__ import annotations

import numpy as np
import pytest

from wr_force_monitor.core.surrogate import LinearModel, capped_radius_m, fit_linear_model
from wr_force_monitor.core.track import curve_weight
from wr_force_monitor.errors import InputDataError


def test_linear_model_by_hand() -> None:
    m = LinearModel(("V2", "V2_over_R", "d"), (0.1525, 3.4749e-4, -5.7190))
    # V = 20 km/h, R = 150 m, d = 10 mm: 61 + 0.00092664 - 57.19
    assert m.evaluate(np.array([20.0]), np.array([150.0]), np.array([10.0]))[0] == pytest.approx(
        3.81092664
    )
    assert m.evaluate_scalar(20.0, 150.0, 10.0) == pytest.approx(3.81092664)


def test_unknown_basis_term_is_refused() -> None:
    with pytest.raises(ValueError, match="unknown basis term"):
        LinearModel(("V3",), (1.0,))


def test_weight_and_capped_radius_vanish_smoothly_on_tangent() -> None:
    k = np.array([0.0, 1e-4, 5e-4, 1e-3, 1 / 300])
    w = curve_weight(k, 1000.0)
    np.testing.assert_allclose(w, [0.0, 0.1, 0.5, 1.0, 1.0])
    r = capped_radius_m(k, 1000.0)
    np.testing.assert_allclose(r, [1000.0, 1000.0, 1000.0, 1000.0, 300.0])
    assert np.all(np.isfinite(w * r))


def test_fit_recovers_known_coefficients() -> None:
    rng = np.random.default_rng(7)
    n = 3000
    V = rng.uniform(10, 30, n)
    R = rng.choice([89.0, 150.0, 240.0, 300.0], n)
    d = rng.uniform(-20, 80, n)
    w = rng.uniform(0.0, 1.0, n)
    truth = LinearModel(("V2", "V2_over_R", "d"), (0.2, 30.0, -4.0))
    b = w * truth.evaluate(V, R, d) + rng.normal(0, 0.1, n)
    fit = fit_linear_model(truth.basis, V, R, d, b, column_scale=w)
    np.testing.assert_allclose(fit.model.coefficients, truth.coefficients, rtol=2e-2)
    assert fit.rmse_after < 0.12 < fit.rmse_before
    assert fit.condition_number < 1e3


def test_fit_refuses_one_speed_one_radius() -> None:
    n = 500
    V = np.full(n, 20.0)
    R = np.full(n, 150.0)
    d = np.full(n, 11.0)
    with pytest.raises(InputDataError, match="ill-posed fit"):
        fit_linear_model(("V", "V_over_R", "d"), V, R, d, np.ones(n), what="vertical_outer")


def test_fit_refuses_unexcited_term() -> None:
    n = 500
    rng = np.random.default_rng(1)
    with pytest.raises(InputDataError, match=r"\['d'\] are zero in every sample"):
        fit_linear_model(
            ("V", "d"), rng.uniform(10, 30, n), np.full(n, 100.0), np.zeros(n), np.ones(n)
        )


def test_fit_refuses_tangent_only_runs() -> None:
    n = 500
    with pytest.raises(InputDataError, match="usable samples"):
        fit_linear_model(
            ("V",),
            np.full(n, 20.0),
            np.full(n, 1000.0),
            np.zeros(n),
            np.ones(n),
            column_scale=np.zeros(n),
            what="lateral",
        )


def test_hinge_terms_by_hand() -> None:
    m = LinearModel(("hinge_R150", "hinge_R150_d"), (1000.0, 10.0))
    # R 100 m: 1/100 - 1/150 = 1/300 per m; d 30 mm
    assert m.evaluate_scalar(20.0, 100.0, 30.0) == pytest.approx(1000 / 300 + 10 * 30 / 300)
    # R 200 m: beyond the knot, 0 (also on arrays)
    assert m.evaluate_scalar(20.0, 200.0, 30.0) == 0.0
    out = m.evaluate(np.array([20.0, 20.0]), np.array([100.0, 200.0]), np.array([30.0, 30.0]))
    assert out[0] == m.evaluate_scalar(20.0, 100.0, 30.0) and out[1] == 0.0
    assert LinearModel(("hinge_R89.5",), (1.0,)).evaluate_scalar(0.0, 50.0, 0.0) == pytest.approx(
        1 / 50 - 1 / 89.5
    )


@pytest.mark.parametrize("name", ["hinge_R0", "hinge_R", "hinge_Rx", "hinge_R150_v", "hinge_R-5"])
def test_malformed_hinge_terms_are_refused(name: str) -> None:
    with pytest.raises(ValueError, match="unknown basis term"):
        LinearModel((name,), (1.0,))


def test_hinges_fit_a_kinked_load_shift_the_smooth_basis_cannot() -> None:
    """A load shift flat above R 240 m and growing with curvature below it (a contact-state
    change): the piecewise basis fits it exactly, 1/R and R alone cannot."""
    r = np.repeat([89.0, 120.0, 150.0, 200.0, 240.0, 300.0, 500.0], 50)
    v = np.tile(np.linspace(10.0, 30.0, 50), 7)
    d = np.zeros_like(r)
    target = 150.0 + 60_000.0 * np.maximum(0.0, 1.0 / r - 1.0 / 240.0)
    smooth = fit_linear_model(("1", "inv_R", "R"), v, r, d, target)
    kinked = fit_linear_model(("1", "inv_R", "hinge_R240"), v, r, d, target)
    assert smooth.rmse_after > 5.0
    assert kinked.rmse_after < 1e-6
