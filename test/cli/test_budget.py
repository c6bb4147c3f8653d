"""``wr-force-monitor budget``: table on stdout, CSV and figure, clear errors."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from wr_force_monitor.cli.main import main

ROOT = Path(__file__).resolve().parents[2]
VEHICLE = ROOT / "config" / "ita_tram_reference_model.yaml"


def scenario(tmp_path: Path) -> Path:
    data = yaml.safe_load((ROOT / "config" / "scenarios" / "S2.yaml").read_text())
    data["topology"] = "one_bogie"
    p = tmp_path / "short.yaml"
    p.write_text(yaml.safe_dump(data, sort_keys=False))
    return p


def test_budget_prints_the_table_and_writes_csv_and_figure(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    args = ["budget", str(scenario(tmp_path)), "--vehicle", str(VEHICLE), "--duration", "0.5"]
    out_csv, out_png = tmp_path / "b.csv", tmp_path / "b.png"
    code = main([*args, "--wheelset", "ws2", "--csv", str(out_csv), "--plot", str(out_png)])
    text = capsys.readouterr().out
    assert code == 0
    assert "ws2 [N]" in text and "ws1 [N]" not in text and "contact_shift" in text
    assert out_csv.stat().st_size > 0 and out_png.read_bytes()[:4] == b"\x89PNG"
    assert main([*args, "--summary", "--section", "curve"]) == 0
    rows = [r for r in capsys.readouterr().out.splitlines() if r.startswith("| ws")]
    assert [r.split(" | ")[1] for r in rows] == ["H", "Q_left", "Q_right"] * 2


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["--duration", "-1"], "--duration = -1.0 must be > 0"),
        (["--duration", "0.1", "--wheelset", "ws7"], "wheelset 'ws7': not in this run"),
    ],
)
def test_budget_errors_name_the_input(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], extra: list[str], message: str
) -> None:
    code = main(["budget", str(scenario(tmp_path)), "--vehicle", str(VEHICLE), *extra])
    err = capsys.readouterr().err
    assert code == 2 and message in err and "Traceback" not in err
