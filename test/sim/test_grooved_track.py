"""Grooved rail (Ri60N as built here) and the tram wheel: geometry by hand, the check face."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from wr_force_monitor.sim import contact_geometry as cg
from wr_force_monitor.sim.contact import CHECK, ContactInput, WheelRailContact
from wr_force_monitor.sim.profiles import rail_profile, wheel_profile
from wr_force_monitor.sim.runner import RunResult, run_in_memory
from wr_force_monitor.sim.scenario import load_scenario, parse_scenario

ROOT = Path(__file__).resolve().parents[2]
VEHICLE = ROOT / "config" / "ita_tram_reference_model.yaml"
GROOVED = {
    "wheel_profile": "tram",
    "rail_profile": "Ri60N",
    "rail_inclination": 0.0,
    "flange_back_m": 1.380,
}


@pytest.fixture(scope="module")
def tram() -> WheelRailContact:
    return WheelRailContact.build(
        wheel_profile="tram", rail_profile="Ri60N", rail_inclination=0.0, flange_back_m=1.380
    )


def test_ri60n_groove_width_depth_and_check_face_by_hand() -> None:
    rail = rail_profile("Ri60N")
    y, z = rail.y, rail.z
    # groove bottom 47 mm below the crown
    assert float(np.min(z)) == pytest.approx(-0.047, abs=1e-9)
    # at the gauge-measuring depth (14 mm) the groove is 36 mm wide: the running head's
    # gauge face and the check face, walking out from the groove bottom
    bottom = np.nonzero(z <= -0.047 + 1e-9)[0]
    run_side = y[bottom[-1] :][np.argmax(z[bottom[-1] :] >= -0.014)]
    lip = y[: bottom[0] + 1][::-1]
    lip_z = z[: bottom[0] + 1][::-1]
    check_side = lip[np.argmax(lip_z >= -0.014)]
    assert (run_side - check_side) * 1e3 == pytest.approx(36.0, abs=0.05)
    # check face 1:4: 10 mm higher, 2.5 mm further from the groove
    i = np.argmax(lip_z >= -0.024)
    j = np.argmax(lip_z >= -0.014)
    assert (lip[j] - lip[i]) / (lip_z[j] - lip_z[i]) == pytest.approx(-0.25, abs=0.01)
    # the check lip's top 2 mm below the running crown
    assert float(np.max(z[: bottom[0]])) == pytest.approx(-0.002, abs=1e-9)


def test_tram_wheel_flange_by_hand() -> None:
    wheel = wheel_profile("tram")
    f = cg.flange_geometry(wheel, -0.018)
    assert f.h_tip_m == pytest.approx(0.020, abs=1e-9)  # flange height 20 mm
    assert f.s_tip_m == pytest.approx(-0.035, abs=2e-5)  # tip R10 centred 35 mm in
    assert math.degrees(f.max_angle_rad) == pytest.approx(70.0, abs=0.05)
    # flange thickness 10 mm above the taping line: back at -45 mm; flank through the
    # tip arc's 70 deg tangent point (-35 + 10 cos 20, 10 + 10 sin 20) down to h = 10 mm
    s_tan, h_tan = -35.0 + 10 * math.cos(math.radians(20)), 10 + 10 * math.sin(math.radians(20))
    s10 = s_tan + (h_tan - 10.0) / math.tan(math.radians(70))
    s = np.linspace(-0.030, -0.020, 100001)
    flank = s[np.argmin(np.abs(wheel.height(s) - 0.010))]
    assert flank * 1e3 == pytest.approx(s10, abs=0.01)
    assert (flank - wheel.y_min) * 1e3 == pytest.approx(s10 + 45.0, abs=0.06)  # 20.64 mm
    # 1:40 tread
    assert float(wheel.height(np.array([0.040]))[0]) == pytest.approx(-0.001, abs=1e-9)


def test_tram_wheel_on_ri60n_tables(tram: WheelRailContact) -> None:
    g = tram.geometry
    assert g.check is not None and tram.n_zones == 3
    assert tram.equivalent_conicity(0.003) == pytest.approx(0.025, abs=0.002)  # the 1:40 cone
    # check face: the back's R10 tip arc where it is parallel to the 1:4 face, contact
    # angle atan2(-1, 0.25) = -76 deg; clearance at the centred wheelset: the back at
    # FB / 2 = 690 mm, the face 36 mm inside the gauge point (717.5 mm) at -14 mm, i.e.
    # at 681.5 mm; the arc's tangent point lies 0.75 mm further out and 1.3 mm lower
    centred = g.check[np.argmin(np.abs(g.roll)), np.argmin(np.abs(g.u))]
    assert math.degrees(centred[cg.GAMMA]) == pytest.approx(-75.96, abs=0.05)
    assert centred[cg.CURV_WHEEL] == pytest.approx(100.0, rel=0.01)
    lateral = centred[cg.GAP] / abs(math.sin(centred[cg.GAMMA]))
    assert lateral * 1e3 == pytest.approx(9.06, abs=0.05)
    # ... and the outer flange at 7.68 mm: at the nominal gauge the flange guides first
    assert tram.flange_contact_y_m * 1e3 == pytest.approx(7.68, abs=0.05)
    wide = WheelRailContact.build(
        wheel_profile="tram",
        rail_profile="Ri60N",
        rail_inclination=0.0,
        flange_back_m=1.380,
        gauge_m=1.440,
    )  # 5 mm wider: the flange 2.5 mm later, the check face 2.5 mm earlier
    wide_check = wide.geometry.check
    assert wide_check is not None
    c = wide_check[np.argmin(np.abs(g.roll)), np.argmin(np.abs(g.u))]
    assert c[cg.GAP] / abs(math.sin(c[cg.GAMMA])) * 1e3 == pytest.approx(9.06 - 2.5, abs=0.05)
    assert wide.flange_contact_y_m * 1e3 == pytest.approx(7.68 + 2.5, abs=0.05)


def test_check_face_force_on_the_wheel_pushes_it_outwards(tram: WheelRailContact) -> None:
    inp = ContactInput.at_rest(3, speed=5.0)
    inp.y[:] = [0.0, -0.0095, 0.0095]  # towards the right rail / the left rail
    inp.z[:] = -5e-5
    out = tram.evaluate(inp)
    np.testing.assert_array_equal(out.check_normal_force[0], [0.0, 0.0])
    assert out.check_normal_force[1, 0] > 0.0 and out.check_normal_force[1, 1] == 0.0
    assert out.check_normal_force[2, 1] > 0.0 and out.check_normal_force[2, 0] == 0.0
    # the left wheel's back pushes the left rail's lip towards the track centre (-y),
    # and mirrored; the 1:4 face also pushes the wheel up: it carries part of Q
    assert out.check_Y[1, 0] < 0.0 and out.check_Y[2, 1] == pytest.approx(-out.check_Y[1, 0])
    assert 0.0 < out.check_Q[1, 0] < out.check_normal_force[1, 0]
    numpy = tram.evaluate_numpy(inp)
    np.testing.assert_allclose(numpy.check_normal_force, out.check_normal_force, atol=1e-6)
    np.testing.assert_allclose(numpy.force_on_wheelset, out.force_on_wheelset, atol=1e-6)
    assert CHECK == 2


def test_plain_rail_has_no_check_patch() -> None:
    plain = WheelRailContact.build()
    assert plain.geometry.check is None and plain.n_zones == 2
    inp = ContactInput.at_rest(2, speed=5.0)
    inp.y[:] = [-0.0065, 0.0065]
    out = plain.evaluate(inp)
    np.testing.assert_array_equal(out.check_normal_force, np.zeros((2, 2)))


def test_grooved_scenarios_load_with_their_contact_block() -> None:
    for name in ("G1", "G2", "G3", "G4", "G5_R50"):
        sc = load_scenario(ROOT / "config" / "scenarios" / f"{name}.yaml")
        assert sc.contact.rail_profile == "Ri60N" and sc.contact.wheel_profile == "tram"


def _run(radius_m: float, cant_mm: float, gauge_mm: float) -> RunResult:
    data: dict[str, object] = {
        "name": "g",
        "speed_kmh": 15.0,
        "track": {
            "lead_in_m": 5.0,
            "transition_m": 10.0,
            "arc_m": 20.0,
            "radius_m": radius_m,
            "hand": "left",
            "cant_mm": cant_mm,
            "run_out_m": 5.0,
            "structure": "embedded",
        },
        "topology": "one_bogie",
        "duration_s": 6.0,
    }
    data["contact"] = {**GROOVED, "gauge_mm": gauge_mm}
    return run_in_memory(parse_scenario(data, "g", yaml.safe_dump(data)), VEHICLE)


@pytest.mark.slow
def test_check_face_bears_only_in_tight_curves_on_the_grooved_rail() -> None:
    # G5_R50's set-up: R 50 m, the gauge widened to 1440 mm; G1's: R 300 m at 1435 mm
    tight = _run(50.0, 0.0, 1440.0)
    wide = _run(300.0, 52.0, 1435.0)
    # R 50 m: the leading wheelset's inner (left) wheel and the trailing wheelset's outer
    # (right) wheel bear on their check faces in the arc
    for name in ("ws1.left_check_normal_n", "ws2.right_check_normal_n"):
        check = tight.truth_of(name)
        assert float(np.mean(check[-100:])) > 5000.0
    for w in ("ws1", "ws2"):
        for side in ("left", "right"):
            check = wide.truth_of(f"{w}.{side}_check_normal_n")
            assert float(np.max(np.abs(check))) < 1.0
