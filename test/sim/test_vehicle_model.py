"""Reference vehicle parameters: masses, topology, static loads, refusals."""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
import yaml

from wr_force_monitor.constants import GRAVITY
from wr_force_monitor.errors import ConfigError
from wr_force_monitor.sim.bodies import (
    ELEMENT_PRIMARY,
    ELEMENT_SECONDARY,
    build_assembly,
)
from wr_force_monitor.sim.vehicle_model import (
    load_reference_vehicle,
    reference_blocks,
    static_box_loads_n,
)

VEHICLE = Path(__file__).resolve().parents[2] / "config" / "ita_tram_reference_model.yaml"


def test_tram_masses_and_static_loads() -> None:
    veh = load_reference_vehicle(VEHICLE, "tram")
    assert veh.n_wheelsets == 6 and veh.n_bogies == 3 and veh.n_bodies == 2
    assert veh.model_mass_kg == pytest.approx(35000.0)
    loads = static_box_loads_n(veh)
    # end bogies: (2500 + 10450 / 2) g / 4; centre: (2500 + 10450) g / 4
    np.testing.assert_allclose(
        loads, [18945.56, 18945.56, 31759.875, 31759.875, 18945.56, 18945.56], rtol=1e-6
    )
    for w, load in zip(veh.wheelsets, loads, strict=True):
        assert w.static_spring_load_left_n == pytest.approx(load, rel=5e-4)
    assert veh.bogie_positions_m == (0.9, 9.5, 18.1)
    assert veh.body_support_m == ((0.9, 9.5), (9.5, 18.1))


def test_one_bogie_set_up_carries_half_a_body() -> None:
    veh = load_reference_vehicle(VEHICLE, "one_bogie")
    assert veh.n_wheelsets == 2 and veh.n_bogies == 1 and veh.n_bodies == 1
    assert veh.body.mass_kg == pytest.approx(10450.0 / 2)
    assert static_box_loads_n(veh)[0] == pytest.approx(18945.56, rel=1e-6)
    assert veh.articulation is None


@pytest.mark.parametrize("topology", ["tram", "one_bogie"])
def test_assembly_preloads_carry_the_weight(topology: str) -> None:
    asm = build_assembly(load_reference_vehicle(VEHICLE, topology))
    prim = asm.elem_kind == ELEMENT_PRIMARY
    sec = asm.elem_kind == ELEMENT_SECONDARY
    above_wheelsets = float(np.sum(asm.mass6[asm.n_wheelsets :, 0])) * GRAVITY
    assert -asm.preload_on_a[prim, 2].sum() == pytest.approx(above_wheelsets)
    bodies = float(np.sum(asm.mass6[asm.body_index, 0])) * GRAVITY
    assert -asm.preload_on_a[sec, 2].sum() == pytest.approx(bodies)
    # the two ends of every element coincide at nominal position on tangent track
    pa = asm.r_a + np.c_[
        asm.position_m[asm.elem_a], np.zeros(len(asm.elem_a)), asm.com_height_m[asm.elem_a]
    ] * [-1, 0, 1]
    pb = asm.r_b + np.c_[
        asm.position_m[asm.elem_b], np.zeros(len(asm.elem_b)), asm.com_height_m[asm.elem_b]
    ] * [-1, 0, 1]
    np.testing.assert_allclose(pa, pb, atol=1e-12)


def _write_modified(tmp_path: Path, edit: dict[str, object]) -> Path:
    data = yaml.safe_load(VEHICLE.read_text())
    model = data["wr_force_monitor_reference_model"]["ros__parameters"]
    model["vehicle_file"] = str(VEHICLE.parent / model["vehicle_file"])
    for dotted, value in edit.items():
        node = model
        *path, last = dotted.split(".")
        for key in path:
            node = node[key]
        node[last] = value
    p = tmp_path / "vehicle.yaml"
    # PyYAML dumps the string 60E1 unquoted and reads it back as a float
    p.write_text(yaml.safe_dump(data).replace("rail_profile: 60E1", "rail_profile: '60E1'"))
    return p


def test_masses_that_do_not_reproduce_the_loads_are_refused(tmp_path: Path) -> None:
    p = _write_modified(tmp_path, {"car_body.mass_kg": 11000.0})
    with pytest.raises(ConfigError, match=r"masses add to 36100.0 kg, must equal"):
        load_reference_vehicle(p, "tram")


def test_bad_model_values_are_refused_with_their_path(tmp_path: Path) -> None:
    p = _write_modified(tmp_path, {"secondary.kz_n_per_m": -1.0, "contact.poisson": 0.7})
    with pytest.raises(ConfigError) as info:
        load_reference_vehicle(p, "tram")
    assert f"{p}: secondary.kz_n_per_m = -1.0 must be > 0" in str(info.value)
    assert f"{p}: contact.poisson = 0.7 must be < 0.5" in str(info.value)


def test_unknown_speed_held_bogie_is_refused(tmp_path: Path) -> None:
    p = _write_modified(tmp_path, {"speed_held_bogie": "bogie9"})
    with pytest.raises(ConfigError, match=r"speed_held_bogie = 'bogie9' must be one of bogie1"):
        load_reference_vehicle(p, "tram")


def test_only_the_held_bogies_wheelsets_are_fixed_in_x() -> None:
    asm = build_assembly(load_reference_vehicle(VEHICLE, "tram"))
    held = asm.dof_mask[asm.wheelset_index, 0]
    assert held.tolist() == [0.0, 0.0, 1.0, 1.0, 1.0, 1.0]  # bogie1's wheelsets held


def test_missing_model_block_is_refused(tmp_path: Path) -> None:
    data = yaml.safe_load(VEHICLE.read_text())
    del data["wr_force_monitor_reference_model"]
    p = tmp_path / "v.yaml"
    p.write_text(yaml.safe_dump(data).replace("rail_profile: 60E1", "rail_profile: '60E1'"))
    with pytest.raises(ConfigError, match="has no 'wr_force_monitor_reference_model"):
        load_reference_vehicle(p)
    with pytest.raises(ConfigError, match=r"topology = 'train' must be one of tram, one_bogie"):
        load_reference_vehicle(VEHICLE, "train")


def test_vehicle_file_names_the_estimators_vehicle_block(tmp_path: Path) -> None:
    """The model file's vehicle_file (relative to it) holds the shared vehicle block; one
    file holding both blocks reads the same, and so hashes the same for the demo's cache."""
    blocks = reference_blocks(VEHICLE)
    assert [p.name for p in blocks.paths] == [VEHICLE.name, "ita_tram_paper.yaml"]
    assert "vehicle_file" not in blocks.model
    data = yaml.safe_load(VEHICLE.read_text())
    data["wr_force_monitor_reference_model"]["ros__parameters"].pop("vehicle_file")
    paper = yaml.safe_load((VEHICLE.parent / "ita_tram_paper.yaml").read_text())
    one = tmp_path / "one.yaml"
    one.write_text(
        yaml.safe_dump({**paper, **data}).replace("rail_profile: 60E1", "rail_profile: '60E1'")
    )
    assert reference_blocks(one).canonical_text() == blocks.canonical_text()
    assert load_reference_vehicle(one) == replace(load_reference_vehicle(VEHICLE), source=str(one))


def test_a_missing_vehicle_file_is_refused_with_its_name(tmp_path: Path) -> None:
    data = yaml.safe_load(VEHICLE.read_text())
    data["wr_force_monitor_reference_model"]["ros__parameters"]["vehicle_file"] = "nope.yaml"
    p = tmp_path / "v.yaml"
    p.write_text(yaml.safe_dump(data).replace("rail_profile: 60E1", "rail_profile: '60E1'"))
    with pytest.raises(
        ConfigError, match=r"v.yaml: vehicle_file = 'nope.yaml': .*nope.yaml is not a file"
    ):
        load_reference_vehicle(p)


def test_curve_geometry_between_bodies_is_the_chord_versine() -> None:
    """In an arc the car body's ends, at zero displacement in the body's own track frame,
    stand outside the bogie centres by the versine L^2 / (2 R) of the 4.3 m half chord."""
    from wr_force_monitor.sim.bodies import ELEMENT_LATERAL_DAMPER
    from wr_force_monitor.sim.equations import PathTable
    from wr_force_monitor.sim.track import curve_layout

    asm = build_assembly(load_reference_vehicle(VEHICLE, "tram"))
    R = 89.0
    track = curve_layout(
        lead_in_m=0.0,
        transition_m=0.0,
        arc_m=200.0,
        radius_m=R,
        hand="left",
        cant_mm=0.0,
        run_out_m=0.0,
    )
    table = PathTable(asm, track, 60.0, 70.0)
    G = table.get(table.row(65.0), "G")
    centre = np.flatnonzero(asm.elem_kind == ELEMENT_LATERAL_DAMPER)
    half = 4.3
    versine = R - math.sqrt(R**2 - half**2)  # exact for a point on the tangent at 4.3 m
    # element frame = bogie's track frame; the body point lies outwards (-y in a left curve)
    np.testing.assert_allclose(G[centre, 1], -versine, rtol=2e-3)
    np.testing.assert_allclose(G[centre, 2], 0.0, atol=1e-6)
