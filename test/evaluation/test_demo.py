"""The demo campaign on synthetic runs: cache, calibration, model choice, outputs."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from test.evaluation import synthetic as syn
from wr_force_monitor.config.params import MonitorParams, load_params
from wr_force_monitor.core.uncertainty import UncertaintyParams
from wr_force_monitor.errors import InputDataError
from wr_force_monitor.evaluation.calibration import calibrate, fit_uncertainty
from wr_force_monitor.evaluation.campaign import RunSpec, ensure_runs, fingerprint
from wr_force_monitor.evaluation.compare import validate_json
from wr_force_monitor.evaluation.demo import run_campaign
from wr_force_monitor.evaluation.runs import load_mcap_run


class Counting:
    def __init__(self, sc: syn.Scenario, params_path: Path) -> None:
        self.sc, self.params_path, self.calls = sc, params_path, 0

    def __call__(self, path: Path) -> None:
        self.calls += 1
        syn.write_run(self.sc, load_params(self.params_path), path)


VALIDATION = (syn.Scenario("va", 18.0, 150.0, 30.0),)
TEST = (syn.Scenario("ta", 20.0, 180.0, 20.0), syn.Scenario("tb", 22.0, 200.0, 10.0, left=False))


def _specs(params_path: Path, tag: str = "v1") -> tuple[list[RunSpec], list[Counting]]:
    makers = []
    specs = []
    for role, scs in (("calibration", syn.GRID), ("validation", VALIDATION), ("test", TEST)):
        for sc in scs:
            m = Counting(sc, params_path)
            makers.append(m)
            specs.append(
                RunSpec(
                    sc.name,
                    role,
                    "calibration_grid" if role == "calibration" else "smooth",
                    fingerprint(repr(sc), tag),
                    m,
                )
            )
    return specs, makers


def _u(params: MonitorParams) -> list[float]:
    """Every model-part value of the uncertainty block [N], default then per wheelset."""
    return _u_of(params.estimator.uncertainty)


def _u_of(u: UncertaintyParams) -> list[float]:
    blocks = [u.default, *(u.per_wheelset[w] for w in sorted(u.per_wheelset))]
    return [x for m in blocks for five in m.by_class() for x in five]


def test_campaign_writes_files_and_reuses_runs(tmp_path: Path) -> None:
    params_path = syn.write_params(tmp_path / "params.yaml")
    out = tmp_path / "demo"
    lines: list[str] = []
    specs, makers = _specs(params_path)
    outcome = run_campaign(specs, params_path, out, progress=False, log=lines.append)
    assert all(m.calls == 1 for m in makers)
    # the synthetic truth splits H like the creep model: it must win on the validation run
    assert outcome.chosen.startswith("creep")
    cal = load_params(outcome.calibrated)
    assert cal.estimator.distribution.model == "creep"
    header = [h for h in outcome.calibrated.read_text().splitlines() if h.startswith("#")]
    assert any("Chosen on validation runs (va)" in h for h in header)
    doc = json.loads(outcome.evaluation_json.read_text())
    validate_json(doc)
    # only the test runs are evaluated for the figures
    assert [r["name"] for r in doc["runs"]] == ["ta", "tb"]
    y = doc["runs"][1]["variants"]["corrected"]["ws1"]["Y_inner"]["curve"]["agreement_pct"]
    assert y == pytest.approx(100.0, abs=1e-4)
    assert outcome.report.exists() and outcome.report.stat().st_size > 100_000
    text = outcome.text
    assert "Table 6" in text and "Test runs" in text and "Goals" in text
    assert "va" in text.split("Validation runs")[1].split("Table 4")[0]
    # two smooth test runs -> 2 x 4 checks of the smooth goal set
    assert "8 of 8 goal checks met" in text
    # the file carries the uncertainty fitted for the chosen (creep) coefficients, the step
    # calibrate ends with (cross-validated on the calibration runs, the validation component
    # on the validation run of a class with accuracy goals), not the one calibrate fitted
    # for its own paper coefficients
    base = load_params(params_path)
    cal_runs = [load_mcap_run(out / "runs" / f"{sc.name}.mcap", base) for sc in syn.GRID]
    val_runs = [load_mcap_run(out / "runs" / f"{sc.name}.mcap", base) for sc in VALIDATION]
    refit = fit_uncertainty(
        cal_runs,
        cal,
        per_wheelset=bool(cal.estimator.corrections.per_wheelset),
        validation=val_runs,
    )
    assert refit.folds == len(syn.GRID) and refit.validation_runs == ("va",)
    assert _u(cal) == pytest.approx(list(_u_of(refit.params)), rel=1e-9, abs=1e-6)
    paper = calibrate(cal_runs, base, per_wheelset=True, distribution_model="paper").params
    assert _u(cal) != pytest.approx(_u(paper), rel=1e-3)
    written = outcome.calibrated.read_text()
    assert "fit_uncertainty" in written and "validation\n# component on va." in written
    assert "cross-validated (5 folds)" in text and "validation component (1 runs)" in text
    # the test runs' coverage: its table, and the verdict's uncertainty line judges it
    assert "Coverage of the 95 % band (test runs" in text and "all test runs" in text
    verdict = text.split("Verdict (")[1].split("Alarm validation")[0]
    assert "not measured" not in verdict
    assert "uncertainty: the 95 % band covers the truth 93-97 %" in verdict
    assert "(1 of 1 classes)" in verdict or "(0 of 1 classes)" in verdict
    # second time: nothing is simulated again
    specs2, makers2 = _specs(params_path)
    lines.clear()
    run_campaign(specs2, params_path, out, progress=False, log=lines.append)
    assert all(m.calls == 0 for m in makers2)
    assert any("reusing 8 simulated run(s)" in ln for ln in lines)


def test_changed_scenario_is_simulated_again(tmp_path: Path) -> None:
    params_path = syn.write_params(tmp_path / "params.yaml")
    specs, _ = _specs(params_path)
    small = [specs[0], specs[-1]]
    ensure_runs(small, tmp_path / "runs", progress=False, log=lambda s: None)
    again, makers = _specs(params_path, tag="v2")
    ensure_runs([again[0], again[-1]], tmp_path / "runs", progress=False, log=lambda s: None)
    assert makers[0].calls == 1 and makers[-1].calls == 1
    same, makers = _specs(params_path, tag="v2")
    ensure_runs([same[0]], tmp_path / "runs", fresh=True, progress=False, log=lambda s: None)
    assert makers[0].calls == 1  # --fresh


@pytest.mark.parametrize(
    ("left_out", "message"),
    [("calibration", "no calibration runs"), ("validation", "no validation"), ("test", "no test")],
)
def test_campaign_needs_all_three_roles(tmp_path: Path, left_out: str, message: str) -> None:
    params_path = syn.write_params(tmp_path / "params.yaml")
    specs, makers = _specs(params_path)
    with pytest.raises(InputDataError, match=message):
        run_campaign([s for s in specs if s.role != left_out], params_path, tmp_path)
    assert all(m.calls == 0 for m in makers)  # refused before simulating anything


def test_reference_fingerprint_ignores_estimator_settings(tmp_path: Path) -> None:
    import yaml

    from wr_force_monitor.evaluation.campaign import reference_vehicle_text

    model = yaml.safe_load((syn.REPO / "config" / "ita_tram_reference_model.yaml").read_text())

    def vehicle_file(params: Path) -> Path:
        model["wr_force_monitor_reference_model"]["ros__parameters"]["vehicle_file"] = params.name
        out = params.with_suffix(".model.yaml")
        out.write_text(yaml.safe_dump(model).replace("60E1", "'60E1'"))
        return out

    a = vehicle_file(syn.write_params(tmp_path / "a.yaml"))
    b = vehicle_file(syn.write_params(tmp_path / "b.yaml", safety={"warn_fraction": 0.7}))
    c = vehicle_file(syn.write_params(tmp_path / "c.yaml", vehicle={"total_mass_kg": 36000.0}))
    assert reference_vehicle_text(a) == reference_vehicle_text(b)
    assert reference_vehicle_text(a) != reference_vehicle_text(c)


def _write_marker(text: str, path: Path) -> None:
    path.write_text(text)


def test_runs_can_be_simulated_by_two_workers(tmp_path: Path) -> None:
    import functools

    specs = [
        RunSpec(
            f"r{i}",
            "calibration",
            "c",
            fingerprint(str(i)),
            functools.partial(_write_marker, str(i)),
        )
        for i in range(3)
    ]
    paths = ensure_runs(specs, tmp_path, progress=False, log=lambda s: None, jobs=2)
    assert [paths[f"r{i}"].read_text() for i in range(3)] == ["0", "1", "2"]
    assert (tmp_path / "r2.sha256").read_text().strip() == fingerprint("2")
    assert not list(tmp_path.glob("*.part"))


def _refuse(path: Path) -> None:
    raise InputDataError(f"cannot simulate {path.name}")


def test_a_failing_run_is_not_recorded_as_simulated(tmp_path: Path) -> None:
    import functools

    specs = [
        RunSpec("ok", "calibration", "c", fingerprint("ok"), functools.partial(_write_marker, "x")),
        RunSpec("bad", "calibration", "c", fingerprint("bad"), _refuse),
    ]
    with pytest.raises(InputDataError, match=r"cannot simulate bad\.mcap\.part"):
        ensure_runs(specs, tmp_path, progress=False, log=lambda s: None, jobs=2)
    assert not (tmp_path / "bad.sha256").exists() and not (tmp_path / "bad.mcap").exists()
