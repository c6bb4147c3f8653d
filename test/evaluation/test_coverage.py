"""Coverage of the published 95 % band: counted by hand on a known truth, and the CLI."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

from test.core.helpers import ita_params
from test.core.test_validity import _run
from test.evaluation import synthetic as syn
from wr_force_monitor.cli.main import main
from wr_force_monitor.core.estimator import WheelsetEstimate, estimate_wheelset
from wr_force_monitor.core.uncertainty import COVERAGE_FACTOR_95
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
