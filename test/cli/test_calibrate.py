"""``wr-force-monitor calibrate`` end to end on synthetic runs with known truth."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from test.evaluation import synthetic as syn
from wr_force_monitor.cli.main import main
from wr_force_monitor.config.params import load_params
from wr_force_monitor.evaluation.csv_import import write_csv_run
from wr_force_monitor.evaluation.runs import load_mcap_run


@pytest.fixture(scope="module")
def setup(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, list[Path]]:
    d = tmp_path_factory.mktemp("cal")
    p = syn.write_params(d / "base.yaml")
    return p, syn.make_grid(d, p)


def test_calibrate_writes_a_loadable_complete_file(
    setup: tuple[Path, list[Path]], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    base, runs = setup
    out = tmp_path / "calibrated.yaml"
    argv = ["calibrate", *map(str, runs), "--params", str(base), "-o", str(out)]
    assert main([*argv, "--distribution", "creep", "--per-wheelset"]) == 0
    text = capsys.readouterr().out
    assert "corrections.lateral" in text and "rms before [N]" in text and "cond" in text
    assert f"wrote {out} (distribution model: creep)" in text
    p = load_params(out)  # the file the node and replay read
    assert p.estimator.distribution.model == "creep"
    np.testing.assert_allclose(
        p.estimator.corrections.default.lateral.coefficients,
        syn.TRUE_LATERAL.coefficients,
        rtol=1e-6,
    )
    assert set(p.estimator.corrections.per_wheelset) == {"ws1", "ws2"}
    # everything else of the base file is kept
    b = load_params(base)
    assert (
        p.vehicle == b.vehicle and p.inputs == b.inputs and p.estimator.safety == b.estimator.safety
    )
    assert p.extra_blocks == b.extra_blocks
    assert out.read_text().startswith("# Written by `wr-force-monitor calibrate`")


def test_calibrate_accepts_csv_exports(
    setup: tuple[Path, list[Path]], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    base, runs = setup
    params = load_params(base)
    csvs = []
    for r in runs:
        path = tmp_path / f"{r.stem}.csv"
        write_csv_run(path, load_mcap_run(r, params))
        csvs.append(path)
    out = tmp_path / "from_csv.yaml"
    assert main(["calibrate", *map(str, csvs), "--params", str(base), "-o", str(out)]) == 0
    p = load_params(out)
    assert p.estimator.distribution.model == "paper"
    text = capsys.readouterr().out
    assert "calibrated on 5 run(s): g15_300, g15_89, g25_300, g25_89, g20_240" in text
    # the exports carry the recordings' own curvature and cant, so the same known
    # coefficients come back from the kinematic form
    for got, want in (
        (p.estimator.corrections.default.lateral, syn.TRUE_LATERAL),
        (p.estimator.corrections.default.vertical_inner, syn.TRUE_VERTICAL_INNER),
    ):
        np.testing.assert_allclose(got.coefficients, want.coefficients, rtol=1e-6)


def test_calibrate_refuses_runs_at_one_speed(
    setup: tuple[Path, list[Path]], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    base, runs = setup
    same = [r for r in runs if r.stem.startswith("g15")]
    out = tmp_path / "x.yaml"
    assert main(["calibrate", *map(str, same), "--params", str(base), "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert "calibrate: error: corrections.lateral: every curved sample is at 15.0 km/h" in err
    assert "Traceback" not in err
    assert not out.exists()


def test_calibrate_refuses_a_recording_without_truth(
    setup: tuple[Path, list[Path]], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    base, _ = setup
    bare = syn.make_run(syn.GRID[0], load_params(base), tmp_path, with_truth=False)
    rc = main(["calibrate", str(bare), "--params", str(base), "-o", str(tmp_path / "o.yaml")])
    assert rc == 2
    assert "has no truth topic /truth/ws1/left/contact_wrench" in capsys.readouterr().err


def test_calibrate_refuses_a_missing_run(
    setup: tuple[Path, list[Path]], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    base, _ = setup
    rc = main(["calibrate", "nope.mcap", "--params", str(base), "-o", str(tmp_path / "o.yaml")])
    assert rc == 2
    assert "run nope.mcap does not exist" in capsys.readouterr().err


def test_calibrate_with_validation_runs(
    setup: tuple[Path, list[Path]], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """--validation: the uncertainty's model part is cross-validated over the calibration
    runs and gets the validation runs' component; both are printed and named in the file."""
    base, runs = setup
    out = tmp_path / "calibrated.yaml"
    argv = ["calibrate", *map(str, runs[1:]), "--params", str(base), "-o", str(out)]
    assert main([*argv, "--distribution", "creep", "--validation", str(runs[0])]) == 0
    text = capsys.readouterr().out
    assert f"cross-validated ({len(runs) - 1} folds)" in text
    assert "validation component (1 runs)" in text and "in-sample (for comparison)" in text
    assert f"validation component on {runs[0].stem}" in out.read_text()
    # the synthetic truth is in the estimator's model family: out of fold it is exact too,
    # so no model part beyond a few newtons of rounding
    u = load_params(out).estimator.uncertainty.default
    assert max(u.curve) < 5.0 and max(u.tangent) < 5.0
