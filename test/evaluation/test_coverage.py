"""Coverage of the published 95 % band: counted by hand on a known truth, and the CLI."""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
import pytest

from test.core.helpers import ita_params
from test.core.test_validity import _run
from test.evaluation import synthetic as syn
from wr_force_monitor.cli.main import main
from wr_force_monitor.config.params import with_estimator
from wr_force_monitor.core.estimator import WheelsetEstimate, estimate_wheelset
from wr_force_monitor.core.uncertainty import (
    COVERAGE_FACTOR_95,
    CURVE_CLASS_MIN_WEIGHT,
)
from wr_force_monitor.evaluation.calibration import validation_component
from wr_force_monitor.evaluation.coverage import Coverage, coverage_table, pooled, run_coverage
from wr_force_monitor.evaluation.truth import WheelsetTruth


@dataclass
class _Run:
    est: WheelsetEstimate
    truth: dict[str, WheelsetTruth]
    name: str = "known"

    def estimate(self, params: object) -> dict[str, WheelsetEstimate]:
        return {"ws1": self.est}


def test_coverage_counts_the_samples_inside_the_band() -> None:
    p = ita_params()
    e = estimate_wheelset(p.estimator, "ws1", _run(400, 3))
    n = len(e.t_s)
    # every other sample 0.5 band-widths off, the others 2: Q and Y covered half the time
    off = np.where(np.arange(n) % 2 == 0, 0.5, 2.0) * COVERAGE_FACTOR_95
    truth = WheelsetTruth(
        Q_L=e.Q_L + off * e.u_Q_L,
        Q_R=e.Q_R - off * e.u_Q_R,
        Y_L=e.Y_L,  # H, Y exact: covered everywhere
        Y_R=e.Y_R,
        chainage_m=np.zeros(n),
        curvature=np.zeros(n),
        cant_angle=np.zeros(n),
        section=np.full(n, 2.0),  # arc
        speed_m_s=np.full(n, 5.0),
    )
    cov = run_coverage(_Run(e, {"ws1": truth}), p, skip_start_s=0.0)  # type: ignore[arg-type]
    ok = e.valid
    assert cov["ws1"]["H"]["curve"] == Coverage(int(ok.sum()), int(ok.sum()))
    q = cov["ws1"]["Q_outer"]["total"]
    assert q.samples == ok.sum() and q.pct == pytest.approx(50.0, abs=1.0)
    assert cov["ws1"]["Q_inner"]["tangent"].samples == 0
    assert cov["ws1"]["Y_outer"]["curve"].pct == 100.0
    total = pooled([cov, cov])
    assert total["Q_inner"]["total"].samples == 2 * q.samples
    table = coverage_table([("known", total)])
    assert "goal 93-97 %" in table and "100.0*" in table and "nan" not in table


def test_coverage_cli(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    p = syn.write_params(tmp_path / "base.yaml")
    runs = syn.make_grid(tmp_path, p)[:2]
    assert main(["coverage", *map(str, runs), "--params", str(p)]) == 0
    out = capsys.readouterr().out
    assert "coverage of the 95 % band" in out and "all runs" in out
    stem = runs[0].stem
    assert main(["coverage", str(runs[0]), "--params", str(p), "--group", f"g={stem}"]) == 0
    assert "\ng " in capsys.readouterr().out
    assert main(["coverage", str(runs[0]), "--params", str(p), "--group", "g=nope"]) == 2
    assert "--group g: nope not among the runs" in capsys.readouterr().err


@dataclass
class _Estimated(_Run):
    """The estimator itself over the known signals, with the parameters given."""

    def estimate(self, params: object) -> dict[str, WheelsetEstimate]:
        return {"ws1": estimate_wheelset(params.estimator, "ws1", _run(3000, 3))}  # type: ignore[attr-defined]


def _erroneous_run(seed: int) -> _Run:
    """The estimator over known signals; the 'truth' is the estimate plus a known model
    error: heavy-tailed (Laplace), 5 x larger in the curve than on tangent track."""
    p = ita_params()
    e = estimate_wheelset(p.estimator, "ws1", _run(3000, 3))
    n = len(e.t_s)
    rng = np.random.default_rng(seed)
    scale = np.where(e.weight > CURVE_CLASS_MIN_WEIGHT, 1.0, 0.2)

    def err(s_n: float) -> np.ndarray:
        return s_n * scale * rng.laplace(0.0, 1.0, n)

    curved = e.weight > CURVE_CLASS_MIN_WEIGHT
    truth = WheelsetTruth(
        Q_L=e.Q_L + err(300.0),
        Q_R=e.Q_R + err(300.0),
        Y_L=e.Y_L + err(500.0),
        Y_R=e.Y_R + err(500.0),
        chainage_m=np.zeros(n),
        curvature=np.zeros(n),
        cant_angle=np.zeros(n),
        section=np.where(curved, 2.0, 0.0),
        speed_m_s=np.full(n, 6.0),
    )
    return _Estimated(e, {"ws1": truth}, f"seed{seed}")


def test_coverage_of_the_validated_band_stays_nominal() -> None:
    """The validation component taken on four runs gives 95 % (+-1.5) on four others;
    the noise-only band before it covers far less. Fails if the fit or the count drifts.
    (The signals' lateral noise of 0.2 m/s^2 is rough track: the rough threshold is
    raised out of reach, so the two smooth classes are the ones fitted.)"""
    p0 = ita_params()
    unc = replace(p0.estimator.uncertainty, rough_threshold_m_s2=1.0e9)
    p = with_estimator(p0, uncertainty=unc)
    validation = [_erroneous_run(s) for s in (1, 2, 3, 4)]
    component = validation_component(validation, p)  # type: ignore[arg-type]
    assert component.curve[3] > 4.0 * component.tangent[3] > 0.0
    fitted = with_estimator(p, uncertainty=replace(unc, default=component))
    test_runs = [_erroneous_run(s) for s in (11, 12, 13, 14)]
    before = pooled(run_coverage(r, p) for r in test_runs)  # type: ignore[arg-type]
    after = pooled(run_coverage(r, fitted) for r in test_runs)  # type: ignore[arg-type]
    for q in ("H", "Q_outer", "Q_inner", "Y_outer", "Y_inner"):
        assert before[q]["total"].pct < 80.0, q
        assert after[q]["total"].pct == pytest.approx(95.0, abs=1.5), q
