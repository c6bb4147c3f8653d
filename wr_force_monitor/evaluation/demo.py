"""The demo: simulate, calibrate on the grid, evaluate S1-S4 and held-out runs, report.

:func:`run_campaign` does the work on any list of :class:`~.campaign.RunSpec`
(the reference model's, or fakes in tests); :func:`recording_demo` is what the
demo does without the reference model: the estimator over the bundled
recording ``wr_force_monitor/data/demo_curve.mcap``.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from wr_force_monitor.config.params import (
    MonitorParams,
    load_params,
    original_mapping,
    params_to_yaml,
)
from wr_force_monitor.errors import InputDataError
from wr_force_monitor.evaluation.calibration import (
    EXTENDED_LATERAL_BASIS,
    EXTENDED_VERTICAL_BASIS,
    CalibrationResult,
    calibrate,
    calibrated_for,
    fit_table,
    global_only,
    with_correction_basis,
    with_distribution_model,
)
from wr_force_monitor.evaluation.campaign import RunSpec, ensure_runs
from wr_force_monitor.evaluation.compare import RunEvaluation, evaluate_run, write_json
from wr_force_monitor.evaluation.report import ReportSection, write_report
from wr_force_monitor.evaluation.runs import RunData, load_mcap_run
from wr_force_monitor.evaluation.summary import (
    candidate_table,
    goals_table,
    recording_summary,
    robustness_table,
    score,
    worst,
)
from wr_force_monitor.evaluation.tables import format_tables
from wr_force_monitor.progress import progress_iter

PACKAGE_DIR = Path(__file__).resolve().parents[1]
DEMO_RECORDING = PACKAGE_DIR / "data" / "demo_curve.mcap"

#: The paper's approach; another candidate replaces it only if it scores higher on held-out runs.
BASELINE = "paper, global"
#: EN 14363 / UIC 518 evaluation low-pass [Hz] for the second view of the noisy runs.
LOWPASS_HZ = 20.0
#: Name suffix of the candidates with the extended correction bases.
EXTENDED_SUFFIX = ", rich bases"


@dataclass(frozen=True)
class DemoOutcome:
    calibrated: Path
    evaluation_json: Path
    report: Path
    chosen: str
    text: str  # everything printed


def _progress(items: Sequence[Any], desc: str, enabled: bool) -> Any:
    return progress_iter(items, desc, "run", enabled=enabled)


def candidates(result: CalibrationResult, suffix: str = "") -> dict[str, MonitorParams]:
    """Paper / creep x global / per-wheelset (creep only when its regression was fitted)."""
    creep_ok = "creep" in result.fitted_models
    p = result.params
    out = {f"paper, global{suffix}": with_distribution_model(global_only(p), "paper")}
    if creep_ok:
        out[f"creep, global{suffix}"] = with_distribution_model(global_only(p), "creep")
    if p.estimator.corrections.per_wheelset:
        out[f"paper, per-wheelset{suffix}"] = with_distribution_model(p, "paper")
        if creep_ok:
            out[f"creep, per-wheelset{suffix}"] = with_distribution_model(p, "creep")
    return out


def run_campaign(
    specs: Sequence[RunSpec],
    params_path: Path,
    out_dir: Path,
    *,
    fresh: bool = False,
    progress: bool = True,
    log: Callable[[str], None] = print,
    jobs: int = 1,
) -> DemoOutcome:
    """Simulate (or reuse), calibrate on the grid runs, choose, evaluate the others, write files."""
    grid = [s for s in specs if s.role == "grid"]
    others = [s for s in specs if s.role != "grid"]
    held = [s for s in specs if s.role == "held_out"]
    if not grid:
        raise InputDataError("the demo campaign has no calibration (grid) runs")
    if not held:
        raise InputDataError("the demo campaign has no held-out runs to judge the calibration on")
    paths = ensure_runs(specs, out_dir / "runs", fresh=fresh, progress=progress, log=log, jobs=jobs)
    base = load_params(params_path)
    runs: dict[str, RunData] = {}
    for spec in _progress(specs, "load", progress):
        runs[spec.name] = load_mcap_run(paths[spec.name], base)
    text: list[str] = []

    def say(s: str = "") -> None:
        text.append(s)
        log(s)

    grid_runs = [runs[s.name] for s in grid]
    result = calibrate(grid_runs, base, per_wheelset=True, distribution_model="paper")
    say(f"calibrated on {len(grid)} grid run(s) (correction bases of {params_path.name})")
    say(fit_table(result))
    say()
    extended = calibrate(
        grid_runs,
        with_correction_basis(base, EXTENDED_LATERAL_BASIS, EXTENDED_VERTICAL_BASIS),
        per_wheelset=True,
        distribution_model="paper",
    )
    pool = {**candidates(result), **candidates(extended, EXTENDED_SUFFIX)}
    held_runs = [runs[s.name] for s in held]
    scores: dict[str, tuple[float, float, float]] = {}
    held_evals: dict[str, list[RunEvaluation]] = {}
    for name, p in _progress(list(pool.items()), "compare", progress):
        evs = [evaluate_run(r, p) for r in held_runs]
        held_evals[name] = evs
        scores[name] = (
            score(evs),
            min(worst(e, ("Y_outer", "Y_inner"), "curve") for e in evs),
            min(worst(e, ("H",), "total") for e in evs),
        )
    chosen = BASELINE
    for name, (s, _, _) in scores.items():
        if math.isfinite(s) and s > scores[chosen][0]:
            chosen = name
    params = calibrated_for(
        pool[chosen],
        [s.name for s in grid],
        f"demo ({chosen}; chosen on held-out runs {', '.join(s.name for s in held)})",
    )
    say(candidate_table(scores, chosen))
    say()
    calibrated = out_dir / "calibrated.yaml"
    header = "\n".join(
        [
            "# Written by `wr-force-monitor demo` (docs/evaluation.md); `make calibrated-config`",
            "# copies it to config/ita_tram.yaml. Comments on every key: the base file and",
            "# docs/parameters.md.",
            f"# Base parameters: {params_path.name}",
            f"# Calibrated on: {', '.join(s.name for s in grid)}",
            f"# Chosen on held-out runs ({', '.join(s.name for s in held)}): {chosen}",
        ]
    )
    calibrated.write_text(params_to_yaml(params, original_mapping(params_path), header=header))
    final = load_params(calibrated)  # what the node and replay will read
    evals: list[RunEvaluation] = []
    for spec in _progress(others, "evaluate", progress):
        evals.append(evaluate_run(runs[spec.name], final))
    say(format_tables(evals))
    say()
    categories = {s.name: s.category for s in specs}
    held_names = {s.name for s in held}
    noisy_names = {s.name for s in held if s.noisy}
    baseline_run = next((s.name for s in held if not s.noisy and "inside" in s.category), None)
    held_evals_final = [e for e in evals if e.name in held_names]
    # the same noisy runs once more, reference and estimate low-passed at 20 Hz (EN 14363)
    filtered = [
        replace(evaluate_run(runs[e.name], final, lowpass_hz=LOWPASS_HZ), name=f"{e.name}@20Hz")
        for e in held_evals_final
        if e.name in noisy_names
    ]
    for e in filtered:
        categories[e.name] = categories[e.name.split("@")[0]] + ", 20 Hz low-pass"
    robust = robustness_table(held_evals_final + filtered, categories, baseline_run)
    say("Robustness (held-out runs, never used for calibration):")
    say(robust)
    say()
    noisy = [e for e in evals if e.name in noisy_names]
    goals_text, met, total = goals_table(noisy)
    goals_lp, met_lp, total_lp = goals_table(filtered)
    goals_text += f"\n  {met} of {total} goal checks met on the raw signals (paper Eq. 37 as is)"
    goals_text += "\n\n  the same after a 20 Hz low-pass of reference and estimate (EN 14363):\n"
    goals_text += goals_lp + f"\n  {met_lp} of {total_lp} goal checks met"
    say("Goals (corrected, held-out runs with sensor noise on, worst wheelset):")
    say(goals_text)
    say()
    json_path = out_dir / "evaluation.json"
    write_json(evals, json_path)
    sections = [
        ReportSection("Calibration fits (correction bases of the base file)", fit_table(result)),
        ReportSection("Calibration fits (rich correction bases)", fit_table(extended)),
        ReportSection(
            "Paper family vs. creep model, global vs. per-wheelset, paper vs. rich bases",
            candidate_table(scores, chosen),
        ),
        ReportSection("Robustness", robust),
        ReportSection("Goals", goals_text),
    ]
    report = write_report(
        out_dir,
        evals,
        final,
        title="wr-force-monitor demo: estimated vs. reference contact forces",
        sections=sections,
        intro=(
            f"Calibrated on {len(grid)} grid runs of the reference model; evaluated on the paper's "
            f"scenarios and {len(held)} held-out runs. Coefficients chosen: {chosen}."
        ),
    )
    say(f"wrote {calibrated}")
    say(f"wrote {json_path}")
    say(f"wrote {report}")
    return DemoOutcome(calibrated, json_path, report, chosen, "\n".join(text))


def recording_demo(params_path: Path, recording: Path = DEMO_RECORDING) -> str:
    """The estimator over a recording without truth: a per-wheelset summary table."""
    from wr_force_monitor.offline.run import estimate_file

    if not recording.exists():
        raise InputDataError(
            f"the demo recording {recording} is missing and the reference model "
            "(wr_force_monitor.sim) is not available: nothing to run the estimator on"
        )
    params = load_params(params_path)
    _, estimates = estimate_file(recording, params)
    return (
        f"Estimator over {recording} with {params_path} (no reference forces in this file):\n"
        + recording_summary(estimates)
    )
