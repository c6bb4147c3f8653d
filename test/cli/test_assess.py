"""``wr-force-monitor assess`` on the shipped demo recording."""

from __future__ import annotations

import json
from functools import lru_cache
from pathlib import Path

import pytest

from wr_force_monitor.cli.assess import assess_file, summary_line
from wr_force_monitor.cli.main import COMMANDS, main
from wr_force_monitor.config.params import load_params
from wr_force_monitor.core.en14363 import WheelsetAssessment

ROOT = Path(__file__).resolve().parents[2]
DEMO = ROOT / "wr_force_monitor" / "data" / "demo_curve.mcap"
PARAMS = ROOT / "config" / "ita_tram_paper.yaml"


@lru_cache(maxsize=1)
def _demo() -> tuple[list[WheelsetAssessment], list[str]]:
    done = assess_file(str(DEMO), str(PARAMS))
    return done.results, done.lines


def test_assess_is_a_command() -> None:
    assert "assess" in COMMANDS


def test_demo_report_text_and_json(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "assess.json"
    assert main(["assess", str(DEMO), "--params", str(PARAMS), "--json", str(out)]) == 0
    text = capsys.readouterr().out
    lines = text.splitlines()
    assert lines[0] == f"assess: {DEMO} with {PARAMS}"
    summary = next(line for line in lines if line.startswith("summary:"))
    assert summary.startswith("summary: 6 wheelsets, 18 sections, 90 limit checks: all passed")
    assert lines[-1] == f"results written to {out}"
    assert "FAIL" not in text
    data = json.loads(out.read_text())
    assert data["summary"] == summary and data["passed"] is True
    assert [w["id"] for w in data["wheelsets"]] == [f"ws{i}" for i in range(1, 7)]
    ws1 = data["wheelsets"][0]
    assert ws1["absent_sections"] == [] and ws1["filtered"] is True
    assert [s["kind"] for s in ws1["sections"]] == ["tangent", "transition", "arc"]
    # the text rounds the JSON's numbers: H of ws1 on the arc, kN with 3 decimals
    arc = ws1["sections"][2]
    h = next(q for q in arc["quantities"] if q["name"] == "H")
    row = next(
        line
        for line in lines
        if line.strip().startswith("H [kN]") and line in _ws_block(lines, "ws1", "arc")
    )
    assert row.split()[2:5] == [f"{h[k] / 1000:.3f}" for k in ("p0_15", "p50", "p99_85")]
    q_l = next(q for q in arc["quantities"] if q["name"] == "Q_L")
    assert q_l["limit"] is None and q_l["passed"] is None


def _ws_block(lines: list[str], wheelset: str, kind: str) -> list[str]:
    """The table lines of one wheelset's section in the printed report."""
    start = next(i for i, line in enumerate(lines) if line.startswith(f"{wheelset}:"))
    sec = next(i for i in range(start, len(lines)) if lines[i].startswith(f"  {kind}:"))
    return lines[sec : sec + 11]


def test_demo_sections_follow_the_route_and_limits_by_radius() -> None:
    # route of the demo: tangent 30 m, clothoid 20 m, arc R150 40 m, clothoid 20 m, tangent 30 m
    results, _ = _demo()
    p = load_params(PARAMS)
    for a in results:
        assert a.absent == ()
        arc, trans = a.section("arc"), a.section("transition")
        assert arc is not None and trans is not None
        assert arc.min_radius_m == pytest.approx(150.0, rel=0.03)
        # the arc and the 5 % band of the clothoids next to it; the rest of the clothoids
        assert 40.0 <= arc.length_m <= 44.0
        assert 34.0 <= trans.length_m <= 40.0
        assert arc.quantity("yq_R").limit == 1.2  # R150 < 250 m
        assert trans.quantity("yq_R").limit == 0.8  # runs through R >= 250 m
        tangent = a.section("tangent")
        assert tangent is not None and tangent.quantity("yq_L").limit == 0.8
        ws = p.vehicle.wheelset(a.wheelset_id)
        # Prud'homme: 10 kN + P/3, P the static axle load
        expected = 10_000.0 + ws.static_axle_load_n / 3.0
        assert arc.quantity("H").limit == pytest.approx(expected)
        # quasi-static: the outer (right) wheel carries more than the inner one on the arc
        assert arc.quantity("Q_R").p50 > arc.quantity("Q_L").p50
        assert a.passed


def test_wheelset_selection(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["assess", str(DEMO), "--params", str(PARAMS), "--wheelsets", "ws3"]) == 0
    text = capsys.readouterr().out
    assert "ws3: Q0 L/R" in text and "ws1:" not in text
    assert "summary: 1 wheelset, 3 sections, 15 limit checks: all passed" in text


def test_exceeded_limit_is_reported_with_exit_code_0(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # unloading of ws1 on the transitions reaches ~0.09 (left wheel); a limit of 0.05 fails
    strict = tmp_path / "strict.yaml"
    source = PARAMS.read_text()
    assert "unloading_limit: 0.6 " in source
    strict.write_text(source.replace("unloading_limit: 0.6 ", "unloading_limit: 0.05 "))
    assert main(["assess", str(DEMO), "--params", str(strict), "--wheelsets", "ws1"]) == 0
    lines = capsys.readouterr().out.splitlines()
    row = next(line for line in _ws_block(lines, "ws1", "transition") if "unloading_L" in line)
    assert row.split()[-1] == "FAIL" and row.split()[4] == "0.0500"
    summary = lines[-1]
    assert summary.startswith("summary: 1 wheelset, 3 sections, 15 limit checks: ")
    assert "FAILED: ws1 transition unloading_L (ratio 1." in summary


def test_summary_without_checks() -> None:
    assert summary_line([]) == (
        "summary: 0 wheelsets, 0 sections, 0 limit checks: nothing to check "
        "(run shorter than one window?)"
    )


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["absent.mcap", "--params", str(PARAMS)], "recording absent.mcap does not exist"),
        ([str(DEMO), "--params", "absent.yaml"], "absent.yaml"),
        (
            [str(DEMO), "--params", str(PARAMS), "--wheelsets", "ws9"],
            "--wheelsets: ws9 not in the vehicle of",
        ),
    ],
)
def test_bad_input_is_one_error_line(
    args: list[str], message: str, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["assess", *args]) == 2
    err = capsys.readouterr().err
    assert err.startswith("wr-force-monitor assess: error: ")
    assert message in err
    assert len(err.strip().splitlines()) == 1


def test_bad_params_value_names_the_key(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text(PARAMS.read_text().replace("kz_n_per_m:", "kz_n_per_m: -1.0 #", 1))
    assert main(["assess", str(DEMO), "--params", str(bad)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("wr-force-monitor assess: error: ")
    assert "kz_n_per_m" in err


def test_json_to_an_unwritable_place_is_an_error(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    target = tmp_path / "no" / "such" / "dir" / "out.json"
    args = ["assess", str(DEMO), "--params", str(PARAMS), "--wheelsets", "ws1", "--json"]
    assert main([*args, str(target)]) == 2
    assert "--json: cannot write" in capsys.readouterr().err
