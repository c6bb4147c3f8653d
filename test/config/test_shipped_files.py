"""The shipped parameter files: keyed /**, the calibrated default belongs to its vehicle,
the paper's coefficients are marked as published, and both describe the same tram."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from wr_force_monitor.config.params import load_params, original_mapping, params_to_yaml
from wr_force_monitor.config.provenance import CALIBRATED, PUBLISHED, vehicle_sha256

ROOT = Path(__file__).resolve().parents[2]
SHIPPED = ROOT / "config" / "ita_tram.yaml"
PAPER = ROOT / "config" / "ita_tram_paper.yaml"
MODEL = ROOT / "config" / "ita_tram_reference_model.yaml"


@pytest.mark.parametrize("path", [SHIPPED, PAPER])
def test_parameter_files_match_any_namespace(path: Path) -> None:
    assert list(yaml.safe_load(path.read_text())) == ["/**"]


def test_the_default_is_calibrated_for_its_own_vehicle() -> None:
    p = load_params(SHIPPED)
    assert p.provenance is not None and p.provenance.coefficients == CALIBRATED
    assert p.provenance.vehicle_sha256 == vehicle_sha256(p.vehicle)
    from wr_force_monitor.evaluation.campaign import campaign_scenarios

    runs = campaign_scenarios(ROOT / "config" / "campaign", ROOT / "config" / "scenarios")
    calibration = {sc.name for sc, role, _ in runs if role == "calibration"}
    # the demo's calibration runs and no other (no validation or test run among them)
    assert set(p.provenance.calibrated_on) == calibration
    assert len(p.provenance.calibrated_on) == len(calibration) == 62
    assert p.coefficient_warning() is None


def test_the_papers_coefficients_say_they_are_published() -> None:
    p = load_params(PAPER)
    assert p.provenance is not None and p.provenance.coefficients == PUBLISHED
    warning = p.coefficient_warning()
    assert warning is not None
    assert warning.startswith(
        f"{PAPER}: the correction and distribution coefficients are published"
    )
    assert "not calibrated for ITA articulated tram" in warning


def test_both_files_describe_the_same_tram() -> None:
    """Run `make calibrated-config` after changing ita_tram_paper.yaml or the model."""
    a, b = load_params(SHIPPED), load_params(PAPER)
    assert a.vehicle == b.vehicle
    assert (a.inputs, a.track, a.recorder, a.node) == (b.inputs, b.track, b.recorder, b.node)
    assert a.estimator.safety == b.estimator.safety
    model = yaml.safe_load(MODEL.read_text())["wr_force_monitor_reference_model"]
    assert model["ros__parameters"]["vehicle_file"] == PAPER.name


def test_a_vehicle_changed_after_calibration_is_named(tmp_path: Path) -> None:
    data = yaml.safe_load(SHIPPED.read_text())
    data["/**"]["ros__parameters"]["vehicle"]["primary"]["kz_n_per_m"] = 1.5e6
    changed = tmp_path / "changed.yaml"
    changed.write_text(yaml.safe_dump(data))
    warning = load_params(changed).coefficient_warning()
    assert warning is not None and "calibrated with another vehicle block" in warning
    del data["/**"]["ros__parameters"]["provenance"]
    changed.write_text(yaml.safe_dump(data))
    warning = load_params(changed).coefficient_warning()
    assert warning is not None and "have no provenance block" in warning


def test_provenance_survives_writing_and_bad_values_are_refused(tmp_path: Path) -> None:
    from wr_force_monitor.errors import ConfigError

    p = load_params(SHIPPED)
    again = tmp_path / "again.yaml"
    again.write_text(params_to_yaml(p, original_mapping(SHIPPED)))
    assert load_params(again).provenance == p.provenance
    data = yaml.safe_load(PAPER.read_text())
    data["/**"]["ros__parameters"]["provenance"]["coefficients"] = "guessed"
    data["/**"]["ros__parameters"]["provenance"]["author"] = "me"
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump(data))
    with pytest.raises(ConfigError) as info:
        load_params(bad)
    text = str(info.value)
    assert "provenance.coefficients = 'guessed' must be one of calibrated, published" in text
    assert "provenance.author is not a known parameter" in text
