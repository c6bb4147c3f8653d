"""Flange up to its tip, contact loss, the climb stop and the derailment-risk scenarios."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from wr_force_monitor.sim import contact_geometry as cg
from wr_force_monitor.sim.contact import ContactInput, WheelRailContact
from wr_force_monitor.sim.profiles import rail_profile, wheel_profile
from wr_force_monitor.sim.scenario import load_scenario, parse_scenario

ROOT = Path(__file__).resolve().parents[2]
VEHICLE = ROOT / "config" / "ita_tram_reference_model.yaml"
SCENARIOS = ROOT / "config" / "scenarios"
DERAILMENT_SCENARIOS = (
    "derail_R50_dry",
    "derail_R60_twist_entry",
    "unloading_twisted_track",
    "derail_nadal_R50",
    "derail_climb_R50",
)


@pytest.fixture(scope="module")
def contact() -> WheelRailContact:
    return WheelRailContact.build(friction=0.5)


def test_s1002_flange_steepest_point_tip_and_climb_threshold() -> None:
    f = cg.flange_geometry(wheel_profile("S1002"), -0.024)
    # EN 13715 section E: straight flank at atan(2.747477) = 70.0 deg, its top at
    # S = -39.76 mm: h = -93.576667 + 2.747477 * 39.76 = 15.663 mm
    assert math.degrees(f.max_angle_rad) == pytest.approx(70.0, abs=0.02)
    assert f.s_steep_m * 1e3 == pytest.approx(-39.76, abs=0.01)
    assert f.h_steep_m * 1e3 == pytest.approx(15.663, abs=0.005)
    # section G: R12 about (S, h) = (-55, 16): the tip is h = 28 mm at S = -55 mm and
    # 1 mm below it at S = -55 + sqrt(12^2 - 11^2) = -50.204 mm
    assert f.s_tip_m * 1e3 == pytest.approx(-55.0, abs=0.01)
    assert f.h_tip_m * 1e3 == pytest.approx(28.0, abs=1e-3)
    assert f.s_climb_m * 1e3 == pytest.approx(-55.0 + math.sqrt(23.0), abs=0.02)
    assert f.tip_lift_m * 1e3 == pytest.approx(28.0 - 15.663, abs=0.005)
    lift = f.lift(np.array([-0.030, -0.045, -0.055]), np.array([True, True, False]))
    assert lift[0] == 0.0  # on the root: below the steepest point
    # S = -45 mm is on section F, R20 about (-58.558, 8.835): h = 23.535 mm
    h_f = 8.834924 + math.sqrt(20.0**2 - (58.558326 - 45.0) ** 2)
    assert lift[1] * 1e3 == pytest.approx(h_f - 15.663, abs=0.01)
    assert lift[2] == 0.0  # not touching


def test_rigid_contact_follows_the_flange_to_its_tip() -> None:
    table = cg.build_geometry_table(wheel_profile("S1002"), rail_profile("60E1"))
    y = np.array([0.010, 0.020, 0.044])
    rc = cg.rigid_contact(table, y)
    n = np.arange(y.size)
    s = rc.left[n, rc.active_left, cg.S_WHEEL]
    assert np.all(rc.active_left == cg.FLANGE)
    # the contact runs up the flange towards the tip (S = -55 mm) and the angle falls
    assert s[0] > s[1] > s[2] > -0.0551
    gamma = rc.left[n, rc.active_left, cg.GAMMA]
    assert math.degrees(gamma[0]) > 45 > math.degrees(gamma[1]) > math.degrees(gamma[2]) > 0
    # with the contact at the tip the left wheel stands a flange height (28 mm) higher
    # than centred, less the rail's fall from its crown to the contact point (y_rail
    # -6 mm: R300 and the 1:40 tilt, 0.2 mm) and the right wheel's drop on its tread
    left_rise = rc.rise[2] + table.layout.gauge_m / 2 * rc.roll[2]
    assert left_rise * 1e3 == pytest.approx(28.5, abs=0.6)


def test_a_lifted_wheel_carries_nothing_and_gives_no_error(contact: WheelRailContact) -> None:
    inp = ContactInput.at_rest(3, speed=4.0)
    # loaded; the whole wheelset 1 mm up; rolled 2 mrad (left up by 1.5 mm at the
    # wheel) and raised 1.45 mm: the right wheel pressed in by 0.05 mm, the left 2.95 mm up
    inp.z[:] = [-5e-5, 1e-3, 1.5e-3 - 5e-5]
    inp.roll[:] = [0.0, 0.0, 2e-3]
    inp.validate()
    out = contact.evaluate(inp)
    assert out.Q_left[0] > 0.0 and out.Q_right[0] > 0.0
    for field in ("Q_left", "Q_right", "Y_left", "Y_right"):
        assert getattr(out, field)[1] == 0.0
    assert np.all(out.force_on_wheelset[1] == 0.0) and np.all(out.moment_on_wheelset[1] == 0.0)
    assert out.Q_left[2] == 0.0 and out.Y_left[2] == 0.0 and out.Q_right[2] > 0.0
    assert out.n_patches_left[2] == 0
    assert np.all(np.isfinite(out.force_on_wheelset)) and not np.any(out.outside_table)
    np.testing.assert_array_equal(contact.wheel_lift(out), np.zeros((3, 2)))


def test_every_derailment_scenario_file_loads() -> None:
    for name in DERAILMENT_SCENARIOS:
        sc = load_scenario(SCENARIOS / f"{name}.yaml")
        assert sc.name == name


@pytest.mark.slow
def test_nadal_scenario_exceeds_the_limit_longer_than_the_duration_rule() -> None:
    from wr_force_monitor.core.safety import SafetyParams, duration_true_s, nadal_limit
    from wr_force_monitor.sim.runner import run_in_memory

    sc = load_scenario(SCENARIOS / "derail_nadal_R50.yaml")
    run = run_in_memory(sc, VEHICLE, duration_s=4.6)
    assert run.sim.stop is None  # the wheel rises on its flange but does not climb
    q = run.truth_of("ws1.Q_right")
    yq = -run.truth_of("ws1.Y_right") / q  # field side of the right (outer) wheel
    limit = nadal_limit(math.radians(70.0), sc.friction or 0.0)  # 0.947
    assert limit == pytest.approx(0.947, abs=1e-3)
    longest = float(np.max(duration_true_s(yq > limit, run.t)))
    assert longest > 2 * SafetyParams().flange_climb_duration_s  # > 0.1 s against 0.05 s
    lift = run.truth_of("ws1.right_wheel_lift_m")
    assert 0.0 < float(np.max(lift)) < 5e-3  # below EN 14363's 5 mm


@pytest.mark.slow
def test_climbing_run_stops_cleanly_and_says_so(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from mcap.reader import make_reader

    from wr_force_monitor.cli.main import main

    out = tmp_path / "climb.mcap"
    code = main(
        [
            "simulate",
            str(SCENARIOS / "derail_climb_R50.yaml"),
            "-o",
            str(out),
            "--vehicle",
            str(VEHICLE),
            "--no-progress",
        ]
    )
    printed = capsys.readouterr()
    assert code == 0 and "Traceback" not in printed.err
    line = printed.out.strip().splitlines()[-1]
    assert line.startswith("derail_climb_R50: run stopped at t = ")
    assert "flange climb of the ws1 right wheel at chainage" in line
    t_stop = float(line.split("t = ")[1].split(" s")[0])
    assert 3.5 < t_stop < 5.0
    with out.open("rb") as f:  # an independent reader: the file is finished and indexed
        reader = make_reader(f)
        meta = {m.name: m.metadata for m in reader.iter_metadata()}
        last = max(m.log_time for _, _, m in reader.iter_messages(topics=["/speed"]))
    assert meta["run_end"]["status"] == "stopped"
    assert meta["run_end"]["wheelset"] == "ws1" and meta["run_end"]["side"] == "right"
    assert float(meta["run_end"]["time_s"]) == pytest.approx(t_stop, abs=1e-3)
    start_ns = round(load_scenario(SCENARIOS / "derail_climb_R50.yaml").start_time_s * 1e9)
    assert (last - start_ns) * 1e-9 == pytest.approx(t_stop, abs=0.02)


@pytest.mark.slow
def test_slow_dip_moves_the_wheel_loads_by_its_inertia_only() -> None:
    """A 3 mm dip over 6 m at 10 km/h: vertical accelerations ~0.01 m/s^2, so the wheel
    loads stay within 1 %. (Before the rails' motion entered the implicit step, the
    one-step lag acted as a 3 MN s/m damper and unloaded the wheels by 23 %.)"""
    from wr_force_monitor.sim.runner import run_in_memory

    data = {
        "name": "dip",
        "speed_kmh": 10.0,
        "track": {"tangent": True, "lead_in_m": 14.0, "run_out_m": 0.0},
        "track_features": [
            {"type": "dipped_weld", "chainage_m": 6.0, "length_m": 6.0, "depth_mm": 3.0}
        ],
        "topology": "one_bogie",
        "duration_s": 3.4,
    }
    run = run_in_memory(parse_scenario(data, "dip", yaml.safe_dump(data)), VEHICLE)
    q0 = run.truth_of("ws1.Q_left")[0]
    for w in ("ws1", "ws2"):
        q = run.truth_of(f"{w}.Q_left")
        assert float(np.max(np.abs(q / q0 - 1.0))) < 0.01


@pytest.mark.slow
def test_twist_unloads_the_wheels_diagonally() -> None:
    from wr_force_monitor.sim.runner import run_in_memory

    data = {
        "name": "twist",
        "speed_kmh": 10.0,
        "track": {"tangent": True, "lead_in_m": 14.0, "run_out_m": 0.0},
        "track_features": [
            {
                "type": "twist",
                "chainage_m": 3.0,
                "length_m": 3.0,
                "gradient": "1:150",
                "hold_m": 10.0,
                "rail": "left",
            }
        ],
        "topology": "one_bogie",
        "duration_s": 2.6,
    }
    run = run_in_memory(parse_scenario(data, "twist", yaml.safe_dump(data)), VEHICLE)
    q0 = run.truth_of("ws1.Q_left")[0]
    # the left rail drops under the leading wheelset first: leading left and trailing
    # right wheels unload, the other diagonal takes the load
    front_left = run.truth_of("ws1.Q_left") / q0 - 1.0
    rear_right = run.truth_of("ws2.Q_right") / q0 - 1.0
    front_right = run.truth_of("ws1.Q_right") / q0 - 1.0
    assert float(np.min(front_left)) < -0.2 and float(np.min(rear_right)) < -0.2
    assert float(np.max(front_right)) > 0.2


@pytest.mark.slow
def test_a_flange_closing_inside_a_step_on_rigid_track_gives_no_spike() -> None:
    # derail_R50_dry on rigid track: ws2's inner (left) flange closes at t ~ 5.1 s. Without
    # the sub-steps on rigid track that 1.25 ms step gave the wheel 667 kN (its load is
    # 30 kN there); with them the step is redone in parts and Q stays a contact force
    from wr_force_monitor.sim.equations import Evaluation
    from wr_force_monitor.sim.integrator import State
    from wr_force_monitor.sim.runner import prepare, run_blocks

    data = yaml.safe_load((SCENARIOS / "derail_R50_dry.yaml").read_text())
    data["track"]["structure"] = "rigid"
    data["duration_s"] = 5.4
    sim = prepare(parse_scenario(data, "rigid_R50", yaml.safe_dump(data)), VEHICLE)
    peak = 0.0

    def largest_q(st: State, ev: Evaluation, acc: np.ndarray, speed: float) -> None:
        nonlocal peak
        c = ev.contact
        peak = max(peak, float(np.max(c.Q_left)), float(np.max(c.Q_right)))

    for _ in run_blocks(sim, on_step=largest_q):
        pass
    assert sim.integrator.substepped > 0
    assert peak < 100e3, f"largest per-step Q {peak / 1e3:.0f} kN"
