"""The campaign files: the three roles kept apart, every problem reported with its path."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from wr_force_monitor.errors import ConfigError
from wr_force_monitor.evaluation.campaign_files import (
    CAMPAIGN_ROLES,
    merge,
    read_campaign,
    read_campaign_file,
)
from wr_force_monitor.evaluation.conditions import CONDITIONS, GOAL_SETS

REPO = Path(__file__).resolve().parents[2]
CAMPAIGN = REPO / "config" / "campaign"
SCENARIOS = REPO / "config" / "scenarios"


def _without_name(data: dict[str, object]) -> str:
    return yaml.safe_dump({k: v for k, v in data.items() if k != "name"}, sort_keys=True)


def test_the_shipped_campaign_keeps_the_roles_apart() -> None:
    files = read_campaign(CAMPAIGN, SCENARIOS)
    assert tuple(files) == CAMPAIGN_ROLES
    assert [g.name for g in files["calibration"].grids] == ["grid.yaml"]
    seen: dict[str, str] = {}
    for role, f in files.items():
        for run in f.runs:
            key = _without_name(run.data)
            # no run of one role is a renamed copy of a run of another
            assert seen.get(key, role) == role, (run.name, seen.get(key))
            seen[key] = role
    test = files["test"].runs
    classes = {r.condition for r in test}
    # the test runs cover every class with a goal, the derailment runs and the issue's ranges
    assert {c for c, v in CONDITIONS.items() if v.goal_set} <= classes
    assert "derailment" in classes
    frictions = [r.data.get("friction") for r in test if "friction" in r.data]
    assert min(f for f in frictions if isinstance(f, float)) <= 0.2
    assert max(f for f in frictions if isinstance(f, float)) >= 0.45
    radii = [r.data["track"].get("radius_m", 0) for r in test]
    assert min(r for r in radii if r) <= 60 and max(radii) >= 500
    assert {r.data["track"].get("hand", "left") for r in test if "radius_m" in r.data["track"]} == {
        "left",
        "right",
    }
    rates = {r.data["sensors"].get("rate_hz", 100) for r in test}
    assert min(rates) == 10 and max(rates) == 100
    # noise on wherever a goal applies
    for r in test:
        if CONDITIONS[r.condition].goal_set:
            assert r.data["sensors"]["noise"] is True, r.name


def test_goal_sets_are_the_issues() -> None:
    smooth = {g.label: g.threshold_pct for g in GOAL_SETS["smooth"]}
    irregular = {g.label: g.threshold_pct for g in GOAL_SETS["irregular"]}
    assert smooth == {"H total": 99.8, "Q total": 99.5, "Y total": 97.0, "Y curve": 95.0}
    assert irregular == {"H total": 99.0, "Q total": 97.0, "Y total": 95.0, "Y curve": 92.0}


def test_every_shipped_run_is_a_valid_scenario() -> None:
    from wr_force_monitor.evaluation.campaign import campaign_scenarios

    runs = campaign_scenarios(CAMPAIGN, SCENARIOS)
    names = [sc.name for sc, _, _ in runs]
    assert len(names) == len(set(names))
    assert sum(role == "calibration" for _, role, _ in runs) > 55  # grid + friction runs


def test_merge_is_key_by_key() -> None:
    base = {"a": 1, "s": {"x": 1, "y": {"p": 1, "q": 2}}}
    out = merge(base, {"s": {"y": {"q": 3}}, "b": [1]})
    assert out == {"a": 1, "b": [1], "s": {"x": 1, "y": {"p": 1, "q": 3}}}
    assert base["s"] == {"x": 1, "y": {"p": 1, "q": 2}}  # not changed


def _write(path: Path, data: object) -> Path:
    path.write_text(yaml.safe_dump(data))
    return path


def test_every_problem_of_a_file_is_reported_with_its_path(tmp_path: Path) -> None:
    f = _write(
        tmp_path / "validation.yaml",
        {
            "role": "test",
            "grids": ["grid.yaml"],
            "runs": [
                {"name": "a", "class": "wet", "from": "S1"},
                {"name": "b", "class": "smooth", "from": "S9"},
                {"name": "c", "class": "smooth", "from": "S1", "changes": {"name": "x"}, "seed": 1},
                "d",
            ],
            "extra": 1,
        },
    )
    with pytest.raises(ConfigError) as err:
        read_campaign_file(f, SCENARIOS, "validation")
    msg = str(err.value)
    for part in (
        "role = 'test' must be 'validation'",
        "grids[0] only calibration runs may come from a grid",
        "runs[0].class = 'wet' must be one of",
        "runs[1].from = 'S9': no scenario file",
        "runs[2].changes.name must not be set",
        "runs[2].seed is not a known parameter",
        "runs[3] = 'd' must be a mapping",
        "extra is not a known parameter",
    ):
        assert part in msg, part


def test_a_name_used_in_two_roles_is_refused(tmp_path: Path) -> None:
    for role in CAMPAIGN_ROLES:
        _write(
            tmp_path / f"{role}.yaml",
            {"role": role, "runs": [{"name": "same", "class": "smooth", "from": "S1"}]},
        )
    with pytest.raises(ConfigError, match="name 'same' is also"):
        read_campaign(tmp_path, SCENARIOS)
    (tmp_path / "test.yaml").unlink()
    with pytest.raises(ConfigError, match=r"missing test\.yaml"):
        read_campaign(tmp_path, SCENARIOS)


def test_the_calibration_reaches_the_tightest_curves_and_validation_has_a_climb() -> None:
    """The creep split's regression in 1/R may not extrapolate into the line's tight curves
    (docs/distribution.md, "Calibration down to R 50 m"): the calibration's smallest radius
    is within 5 % of the smallest radius of any validation or test run. And the validation
    runs hold flange-climb scenarios (the twist variants), so the alarm logic can be chosen
    on them, not on the test runs."""
    files = read_campaign(CAMPAIGN, SCENARIOS)

    def radii(role: str) -> list[float]:
        out = [float(r.data["track"].get("radius_m", 0.0)) for r in files[role].runs]
        for g in files[role].grids:
            out += [
                float(x) for x in yaml.safe_load(g.read_text())["grid"]["radii_m"] if x != "tangent"
            ]
        return [r for r in out if r > 0]

    tightest = min(min(radii("validation")), min(radii("test")))
    assert min(radii("calibration")) <= 1.05 * tightest
    twists = [
        r.name
        for r in files["validation"].runs
        if any(f.get("type") == "twist" for f in r.data.get("track_features", []))
        and r.data.get("friction", 0.0) >= 0.45
    ]
    assert len(twists) >= 2, twists
