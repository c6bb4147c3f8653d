"""Scenario files: the paper's Table 2, the schema's refusals, the calibration grid."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from wr_force_monitor.errors import ConfigError
from wr_force_monitor.sim.scenario import (
    DEFAULT_START_TIME_S,
    expand_grid,
    load_scenario,
    parse_scenario,
)

SCENARIOS = Path(__file__).resolve().parents[2] / "config" / "scenarios"

MINIMAL = {
    "name": "t",
    "speed_kmh": 18.0,
    "track": {
        "lead_in_m": 10.0,
        "transition_m": 5.0,
        "arc_m": 10.0,
        "radius_m": 100.0,
        "hand": "right",
        "cant_mm": 30.0,
        "run_out_m": 10.0,
    },
}


@pytest.mark.parametrize(
    ("name", "speed_kmh", "radius_m", "cant_mm"),
    [("S1", 15, 300, 52), ("S2", 15, 89, 0), ("S3", 25, 300, 52), ("S4", 25, 89, 0)],
)
def test_table2_scenarios(name: str, speed_kmh: float, radius_m: float, cant_mm: float) -> None:
    sc = load_scenario(SCENARIOS / f"{name}.yaml")
    assert sc.name == name
    assert sc.speed_at(3.0) == pytest.approx(speed_kmh / 3.6)
    assert sc.track.radius_m == radius_m
    assert sc.track.cant_mm == cant_mm
    assert sc.track.lead_in_m > 0 and sc.track.run_out_m >= 19.0  # whole tram back on tangent
    assert sc.start_time_s == DEFAULT_START_TIME_S
    assert sc.sensors.rate_hz == 100.0
    assert "name:" in sc.text
    # the default run ends when the first wheelset reaches the end of the layout
    assert sc.default_duration_s() == pytest.approx(sc.track.length_m / (speed_kmh / 3.6), abs=0.06)


def test_errors_name_the_file_the_key_and_the_rule(tmp_path: Path) -> None:
    data = yaml.safe_load((SCENARIOS / "S1.yaml").read_text())
    data["track"]["radius_m"] = -5
    data["sensors"]["rate_hz"] = 5000
    data["speed_kmh"] = "fast"
    data["colour"] = "red"
    p = tmp_path / "S1.yaml"
    p.write_text(yaml.safe_dump(data))
    with pytest.raises(ConfigError) as info:
        load_scenario(p)
    text = str(info.value)
    assert f"{p}: track.radius_m = -5 must be > 0" in text
    assert f"{p}: sensors.rate_hz = 5000 must be <= 1000" in text
    assert f"{p}: speed_kmh = 'fast' must be a number" in text
    assert f"{p}: colour is not a known parameter" in text


def test_track_structure_and_quality_class_are_chosen_by_name(tmp_path: Path) -> None:
    data = yaml.safe_load((SCENARIOS / "S1.yaml").read_text())
    assert load_scenario(SCENARIOS / "S1.yaml").track.structure == "ballasted"
    data["track"]["structure"] = "embedded"
    data["irregularities"] = {"quality": "poor", "seed": 2, "sigma_level_mm": 3.0}
    p = tmp_path / "S1.yaml"
    p.write_text(yaml.safe_dump(data))
    sc = load_scenario(p)
    assert sc.track.structure == "embedded"
    assert (sc.irregularities.quality, sc.irregularities.sigma_level_mm) == ("poor", 3.0)
    data["track"]["structure"] = "granite"
    data["irregularities"] = {"level": "low", "quality": "medium"}
    p.write_text(yaml.safe_dump(data))
    with pytest.raises(ConfigError) as info:
        load_scenario(p)
    text = str(info.value)
    assert f"{p}: track.structure = 'granite' must be one of ballasted, embedded, rigid" in text
    assert f"{p}: irregularities.level was replaced by irregularities.quality" in text
    assert f"{p}: irregularities.quality = 'medium' must be one of" in text


def test_missing_required_keys_are_reported() -> None:
    with pytest.raises(ConfigError, match=r"x.yaml: track.hand is missing \(required\)"):
        parse_scenario(
            {
                "name": "a",
                "speed_kmh": 10,
                "track": {"lead_in_m": 1, "arc_m": 5, "radius_m": 100, "run_out_m": 1},
            },
            "x.yaml",
            "",
        )


def test_speed_profile_is_piecewise_linear() -> None:
    data = dict(MINIMAL)
    del data["speed_kmh"]
    data["speed_profile"] = [[0, 36], [10, 18], [20, 18]]
    sc = parse_scenario(data, "p.yaml", "")
    assert sc.speed_at(0.0) == pytest.approx(10.0)
    assert sc.speed_at(5.0) == pytest.approx(7.5)
    assert sc.speed_at(30.0) == pytest.approx(5.0)
    # distance: 10 s at a mean of 7.5 m/s, then 5 m/s
    assert sc.distance_at(12.0) == pytest.approx(75.0 + 10.0, rel=1e-6)
    bad = dict(data, speed_profile=[[0, 10], [0, 12]])
    with pytest.raises(ConfigError, match=r"speed_profile\[1\] t = 0.0 must be after 0.0"):
        parse_scenario(bad, "p.yaml", "")


def test_tangent_track_and_integrator_step() -> None:
    data = {
        "name": "tan",
        "speed_kmh": 20,
        "track": {"tangent": True, "lead_in_m": 50, "run_out_m": 10},
        "integrator": {"step_s": 5e-4, "jacobian_interval": 2},
    }
    sc = parse_scenario(data, "t.yaml", "")
    assert sc.track.radius_m is None
    assert sc.step_s == 5e-4 and sc.jacobian_interval == 2
    track = sc.track.build()
    assert track.length_m == 60.0


def test_grid_expansion() -> None:
    runs = expand_grid(SCENARIOS / "grid.yaml")
    names = [r.name for r in runs]
    assert len(runs) == 55  # 60 curves - 10 with d < -75 mm + 5 tangent
    assert len(set(names)) == len(names)
    assert "grid_R300_V15_h52" in names and "grid_T_V20" in names
    assert "grid_R300_V10_h100" not in names  # d = 11.8 * 100 / 300 - 100 < -75 mm
    r = runs[names.index("grid_R89_V25_h0")]
    assert r.track.radius_m == 89.0 and r.track.cant_mm == 0.0
    assert r.speed_at(0.0) == pytest.approx(25 / 3.6)
    assert r.tags == {"radius_m": 89.0, "speed_kmh": 25.0, "cant_mm": 0.0}
    t = runs[names.index("grid_T_V20")]
    assert t.track.radius_m is None
    assert "name: grid_T_V20" in t.text  # each run carries its own scenario text
    for run in runs:
        assert run.default_duration_s() < 60.0


def test_grid_errors(tmp_path: Path) -> None:
    p = tmp_path / "g.yaml"
    p.write_text(
        yaml.safe_dump(
            {
                "name": "g",
                "grid": {"radii_m": [89, "big"], "speeds_kmh": [], "cant_mm": [0]},
                "base": {},
            }
        )
    )
    with pytest.raises(ConfigError) as info:
        expand_grid(p)
    assert "grid.radii_m[1] = 'big' must be a number >= 0 or 'tangent'" in str(info.value)
    assert "grid.speeds_kmh must be a non-empty list" in str(info.value)
