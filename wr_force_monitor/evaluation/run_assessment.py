"""The EN 14363 / UIC 518 assessment of a test run, of the estimate and of the truth.

Both go through :func:`wr_force_monitor.core.en14363.assess_run` (20 Hz
low-pass, 2 m means every 0.5 m, percentiles per section;
docs/safety-assessment.md) with the same curvature and section codes (the truth's track)
and the same limits (the parameter file's safety section, the wheelset's
static loads). Per wheelset the table gives the largest ratio value / limit
over the sections of Y/Q (either wheel), the track-shift force H
(Prud'homme) and the unloading (either wheel), estimate beside truth, and
whether each passes every check.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from wr_force_monitor.config.params import MonitorParams
from wr_force_monitor.core.en14363 import (
    RunForces,
    WheelsetAssessment,
    assess_run,
    run_limits,
)
from wr_force_monitor.evaluation.compare import RunEvaluation

#: Report columns: label -> quantities of core.en14363.QUANTITIES.
CHECKS: tuple[tuple[str, tuple[str, ...]], ...] = (
    ("Y/Q", ("yq_L", "yq_R")),
    ("H (Prud'homme)", ("H",)),
    ("unloading", ("unloading_L", "unloading_R")),
)


@dataclass(frozen=True)
class WheelsetPair:
    wheelset_id: str
    estimate: WheelsetAssessment
    truth: WheelsetAssessment


def worst_ratio(a: WheelsetAssessment, names: Sequence[str]) -> float:
    vals = [
        q.ratio
        for s in a.sections
        for q in s.quantities
        if q.name in names and q.ratio is not None and math.isfinite(q.ratio)
    ]
    return max(vals) if vals else math.nan


def assess_evaluation(ev: RunEvaluation, params: MonitorParams) -> list[WheelsetPair]:
    """Estimate and truth of every wheelset of an evaluated run, assessed alike."""
    safety = params.estimator.safety
    out = []
    for wid, c in ev.wheelsets.items():
        ws = params.vehicle.wheelset(wid)
        limits = run_limits(ws.static_wheel_load_left_n, ws.static_wheel_load_right_n, safety)
        e, tr = c.raw, c.truth
        kappa = np.where(np.isfinite(tr.curvature), tr.curvature, 0.0)
        codes = np.where(np.isfinite(tr.section), tr.section, 0.0)
        valid = np.asarray(e.valid, dtype=bool)

        def masked(x: np.ndarray, ok: np.ndarray = valid) -> np.ndarray:
            return np.where(ok, x, np.nan)

        est_run = RunForces(
            e.t_s, e.distance_m, kappa, masked(e.H), masked(e.Y_L), masked(e.Y_R),
            masked(e.Q_L), masked(e.Q_R),
        )  # fmt: skip
        true_run = RunForces(e.t_s, e.distance_m, kappa, tr.H, tr.Y_L, tr.Y_R, tr.Q_L, tr.Q_R)
        out.append(
            WheelsetPair(
                wid,
                assess_run(wid, est_run, limits, safety, section_codes=codes),
                assess_run(wid, true_run, limits, safety, section_codes=codes),
            )
        )
    return out


def _pf(a: WheelsetAssessment) -> str:
    return "pass" if a.passed else "FAIL"


def assessment_table(pairs: Sequence[WheelsetPair]) -> str:
    head = "".join(f"{label:>18}" for label, _ in CHECKS)
    lines = [
        "EN 14363: 20 Hz low-pass, 2 m means every 0.5 m, 99.85 % per section; "
        "largest ratio value / limit, estimate | truth",
        f"  {'ws':<5}{head}   verdict estimate | truth",
    ]
    for p in pairs:
        cells = "".join(
            f"{worst_ratio(p.estimate, names):>8.3f} | {worst_ratio(p.truth, names):<7.3f}"
            for _, names in CHECKS
        )
        lines.append(f"  {p.wheelset_id:<5}{cells}   {_pf(p.estimate)} | {_pf(p.truth)}")
    return "\n".join(lines)
