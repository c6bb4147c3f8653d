"""``wr-force-monitor demo``: without the reference model, and the quick campaign with it."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from wr_force_monitor.cli.main import main
from wr_force_monitor.config.params import load_params
from wr_force_monitor.evaluation.compare import validate_json
from wr_force_monitor.evaluation.demo import DEMO_RECORDING

REPO = Path(__file__).resolve().parents[2]


@pytest.mark.skipif(not DEMO_RECORDING.exists(), reason="bundled demo recording not present")
def test_demo_without_simulation_summarises_the_bundled_recording(
    capsys: pytest.CaptureFixture[str],
) -> None:
    assert (
        main(["demo", "--no-simulation", "--params", str(REPO / "config" / "ita_tram_paper.yaml")])
        == 0
    )
    out = capsys.readouterr().out
    assert "demo_curve.mcap" in out
    rows = [ln.split() for ln in out.splitlines() if ln.startswith("ws") and ln[2].isdigit()]
    assert [(r[0], r[1]) for r in rows[:2]] == [("ws1", "tangent"), ("ws1", "curve")]
    assert len(rows) == 12  # six wheelsets, tangent and curve
    # a left-hand curve loads the outer (right) wheel more than the inner one
    ws1_curve = rows[1]
    assert float(ws1_curve[4]) > float(ws1_curve[3])
    assert "needs the reference model" in out


@pytest.mark.slow
def test_demo_quick_runs_the_whole_pipeline(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    pytest.importorskip("wr_force_monitor.sim.runner")
    out = tmp_path / "demo"
    assert main(["demo", "--quick", "--no-progress", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "Table 4" in text and "Goals" in text and "demo finished" in text
    calibrated = load_params(out / "calibrated.yaml")
    assert calibrated.provenance is not None and calibrated.coefficient_warning() is None
    assert len(calibrated.provenance.calibrated_on) == 3
    validate_json(json.loads((out / "evaluation.json").read_text()))
    assert (out / "report.html").stat().st_size > 100_000
    assert len(list((out / "runs").glob("*.mcap"))) == 5  # 3 calibration, 1 validation, 1 test


def test_quick_and_full_demo_write_to_different_folders(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """--quick never overwrites the full demo's runs and calibrated file (out/demo)."""
    from wr_force_monitor.evaluation import campaign, demo

    seen: list[tuple[Path, Path]] = []

    def fake_campaign(specs: object, params: Path, out_dir: Path, **kwargs: object) -> object:
        seen.append((out_dir, params))
        return demo.DemoOutcome(out_dir / "c.yaml", out_dir / "e.json", out_dir / "r.html", "x", "")

    monkeypatch.setattr(campaign, "simulated_campaign", lambda *a, **k: [])
    monkeypatch.setattr(demo, "run_campaign", fake_campaign)
    monkeypatch.chdir(tmp_path)
    assert main(["demo", "--quick"]) == 0
    assert main(["demo"]) == 0
    capsys.readouterr()
    assert [d for d, _ in seen] == [Path("out/demo-quick"), Path("out/demo")]
    assert all(p == REPO / "config" / "ita_tram_paper.yaml" for _, p in seen)  # the base file
