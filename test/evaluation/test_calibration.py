"""Calibration recovers the coefficients the synthetic truth was made with."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from test.evaluation import synthetic as syn
from test.evaluation.conftest import Grid
from wr_force_monitor.core.distribution import PaperDistribution
from wr_force_monitor.core.surrogate import LinearModel
from wr_force_monitor.errors import InputDataError
from wr_force_monitor.evaluation.calibration import (
    Corrected,
    Samples,
    calibrate,
    fit_paper_set,
    fit_table,
)
from wr_force_monitor.evaluation.runs import RunData, load_mcap_run


@pytest.fixture(scope="module")
def runs(grid: Grid) -> list[RunData]:
    return [load_mcap_run(p, grid.params) for p in grid.runs]


def _close(model: LinearModel, truth: LinearModel) -> None:
    assert model.basis == truth.basis
    np.testing.assert_allclose(model.coefficients, truth.coefficients, rtol=1e-6, atol=1e-9)


def test_recovers_known_corrections_and_creep_split(grid: Grid, runs: list[RunData]) -> None:
    res = calibrate(runs, grid.params, distribution_model="creep")
    cs = res.params.estimator.corrections.default
    _close(cs.lateral, syn.TRUE_LATERAL)
    _close(cs.vertical_outer, syn.TRUE_VERTICAL_OUTER)
    _close(cs.vertical_inner, syn.TRUE_VERTICAL_INNER)
    _close(res.params.estimator.distribution.default.creep_inner, syn.TRUE_CREEP)
    assert res.params.estimator.distribution.model == "creep"
    assert set(res.fitted_models) == {"paper", "creep"}
    by_name = {f.name: f.result for f in res.fits}
    lat = by_name["corrections.lateral"]
    assert lat.rmse_before > 100.0 and lat.rmse_after < 1e-6
    assert lat.condition_number < 100.0
    text = fit_table(res)
    assert "corrections.lateral" in text and "distribution.canted.outer" in text


def test_per_wheelset_fits(grid: Grid, runs: list[RunData]) -> None:
    res = calibrate(runs, grid.params, per_wheelset=True)
    per = res.params.estimator.corrections.per_wheelset
    assert set(per) == {"ws1", "ws2"}
    for cs in per.values():
        _close(cs.lateral, syn.TRUE_LATERAL)
    assert set(res.params.estimator.distribution.per_wheelset) == {"ws1", "ws2"}
    assert any(f.name.startswith("ws2: distribution.creep") for f in res.fits)


def test_all_runs_at_one_speed_is_ill_posed(grid: Grid, runs: list[RunData]) -> None:
    same_speed = [r for r in runs if r.name.startswith("g15")]
    with pytest.raises(
        InputDataError, match=r"corrections.lateral: every curved sample is at 15.0 km/h"
    ):
        calibrate(same_speed, grid.params)


def test_runs_without_curves_are_refused(grid: Grid, tmp_path: Path) -> None:
    sc = syn.Scenario("straight", 20.0, math.inf, 0.0)
    run = load_mcap_run(syn.make_run(sc, grid.params, tmp_path), grid.params)
    with pytest.raises(InputDataError, match=r"corrections\.lateral: no curved samples"):
        calibrate([run], grid.params)


def test_no_runs_is_refused(grid: Grid) -> None:
    with pytest.raises(InputDataError, match="at least one run"):
        calibrate([], grid.params)


def test_paper_family_recovers_known_coefficients() -> None:
    rng = np.random.default_rng(4)
    n = 400
    v = rng.uniform(10, 30, n)
    r = rng.uniform(80, 600, n)
    d = rng.uniform(-20, 90, n)
    w = rng.uniform(0.2, 1.0, n)
    H = rng.uniform(2e3, 1.5e4, n)
    qo, qi = rng.uniform(2.5e4, 4e4, n), rng.uniform(1.5e4, 2.5e4, n)
    outer = LinearModel(("V", "R", "d"), (12.0, 1.5, 30.0))
    inner = LinearModel(("V", "R", "d"), (-40.0, -2.0, -15.0))
    so, si = qo / (qo + qi), qi / (qo + qi)
    y_out = (H + w * outer.evaluate(v, r, d)) * so
    y_in = (H + w * inner.evaluate(v, r, d)) * si
    z = np.zeros(n)
    s = Samples(v, r, d, w, z > 0, z, z, z, H, qo, qi, y_out, y_in)
    pd, fits = fit_paper_set(
        PaperDistribution(LinearModel.zero(outer.basis), LinearModel.zero(inner.basis)),
        s,
        Corrected(H, qo, qi),
        "distribution.canted",
    )
    _close(pd.outer, outer)
    _close(pd.inner, inner)
    assert [f.name for f in fits] == ["distribution.canted.outer", "distribution.canted.inner"]


def test_hinge_knots_are_the_runs_radii_but_the_smallest(runs: list[RunData]) -> None:
    from dataclasses import replace

    from wr_force_monitor.evaluation.calibration import hinge_knots_m, piecewise_vertical_basis

    def with_radius(run: RunData, yaml_text: str) -> RunData:
        return replace(run, scenario={**run.scenario, "yaml": yaml_text})

    base = runs[0]
    made = [
        with_radius(base, "track: {radius_m: 89}"),
        with_radius(base, "track: {radius_m: 300}\nspeed_kmh: 20"),
        with_radius(base, "track: {radius_m: 150.5}"),
        with_radius(base, "track: {radius_m: 300}"),
        with_radius(base, "track: {lead_in_m: 20}"),  # tangent: no radius
        with_radius(base, ""),
    ]
    assert hinge_knots_m(made) == (300.0, 150.5)
    basis = piecewise_vertical_basis((300.0, 150.5))
    assert basis[-4:] == ("hinge_R300", "hinge_R150.5", "hinge_R300_d", "hinge_R150.5_d")
    assert LinearModel(basis, tuple(0.0 for _ in basis)).basis == basis  # every name known
