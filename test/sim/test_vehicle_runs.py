"""Short one-bogie runs: irregularities, speed profiles, reproducibility."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest

from wr_force_monitor.sim.runner import run_in_memory
from wr_force_monitor.sim.scenario import Scenario, parse_scenario

VEHICLE = Path(__file__).resolve().parents[2] / "config" / "ita_tram_reference_model.yaml"


def tangent_run(**extra: Any) -> Scenario:
    data: dict[str, Any] = {
        "name": "run",
        "speed_kmh": 20.0,
        "track": {"tangent": True, "lead_in_m": 60.0, "run_out_m": 0.0},
        "duration_s": 4.0,
        "topology": "one_bogie",
    }
    data.update(extra)
    return parse_scenario(data, "run", "")


def test_irregular_track_starts_in_equilibrium_and_is_seeded() -> None:
    sc = tangent_run(irregularities={"quality": "good", "seed": 7})
    a = run_in_memory(sc, VEHICLE)
    b = run_in_memory(sc, VEHICLE)
    q = a.truth_of("ws1.Q_left")
    static = 18946.0 + 1100 * 9.81 / 2
    early = a.t < 0.3  # the rails are on design position for the first 2 m
    print(
        f"\ngood track (EN 13848 D1 1.3 mm), 20 km/h: ws1 Q_left {q.min():.0f} .. {q.max():.0f} N, "
        f"std {q[~early].std():.0f} N"
    )
    np.testing.assert_allclose(q[early], static, rtol=1e-3)
    assert q[~early].std() > 200.0  # the irregularities do excite the wheelset
    assert 0.3 * static < q.min() and q.max() < 2.0 * static
    np.testing.assert_array_equal(a.truth, b.truth)
    other = run_in_memory(tangent_run(irregularities={"quality": "good", "seed": 8}), VEHICLE)
    assert not np.allclose(other.truth_of("ws1.Q_left"), q)


def test_speed_profile_drives_speed_sensor_and_longitudinal_specific_force() -> None:
    data = {
        "name": "run",
        "speed_profile": [[0, 10], [2, 15.0], [4, 15.0]],
        "track": {"tangent": True, "lead_in_m": 60.0, "run_out_m": 0.0},
        "duration_s": 4.0,
        "topology": "one_bogie",
    }
    r = run_in_memory(parse_scenario(data, "run", ""), VEHICLE)
    speed = r.sensor("speed")
    assert speed[0] == pytest.approx(10 / 3.6)
    assert speed[-1] == pytest.approx(15 / 3.6)
    accel = (15 - 10) / 3.6 / 2.0  # 0.694 m/s^2
    ramp = (r.t > 0.3) & (r.t < 1.9)
    box = r.sensor("ws1.left.fx")[ramp]  # the wheelsets move with the imposed speed
    bogie = r.sensor("bogie1.fx")[ramp]  # the bogie rides on its primary springs
    print(
        f"\nspeed profile: dV/dt {accel:.3f} m/s^2, axle box f_x {box.mean():.3f}, "
        f"bogie f_x {bogie.mean():.3f} m/s^2"
    )
    np.testing.assert_allclose(box, accel, rtol=1e-6)
    assert bogie.mean() == pytest.approx(accel, rel=0.05)
    late = r.t > 3.0
    assert abs(r.sensor("ws1.left.fx")[late]).max() < 1e-9
    # the track truth follows the distance travelled under the profile
    s_end = 10 / 3.6 * 2 + 0.5 * accel * 4 + 15 / 3.6 * (r.t[-1] - 2)
    assert r.track[-1, 0, 0] == pytest.approx(s_end, rel=1e-3)


def test_leaving_the_contact_tables_stops_the_run_with_a_clear_error() -> None:
    from wr_force_monitor.sim.bodies import free_wheelset_assembly
    from wr_force_monitor.sim.contact import ContactInput
    from wr_force_monitor.sim.equations import VehicleEquations
    from wr_force_monitor.sim.integrator import SemiImplicitEuler, SimulationDivergedError, State
    from wr_force_monitor.sim.runner import build_contact
    from wr_force_monitor.sim.statics import static_equilibrium
    from wr_force_monitor.sim.track import curve_layout
    from wr_force_monitor.sim.vehicle_model import load_reference_vehicle

    veh = load_reference_vehicle(VEHICLE, "one_bogie")
    asm = free_wheelset_assembly(veh, 2 * 18946.0)
    track = curve_layout(
        lead_in_m=50.0,
        transition_m=0.0,
        arc_m=1.0,
        radius_m=None,
        hand="left",
        cant_mm=0.0,
        run_out_m=0.0,
    )
    eq = VehicleEquations(asm, track, build_contact(veh, None), ContactInput, None, -1.0, 20.0)
    q0 = static_equilibrium(eq, 0.0, 5.0)
    q0[0, 1] = 0.055  # beyond the +-50 mm of the tables: the wheel is off the rail
    with pytest.raises(SimulationDivergedError, match=r"wheelset ws1 left the contact tables"):
        SemiImplicitEuler(eq, 1e-3).step(State(0.0, 0.0, q0, np.zeros_like(q0)), 5.0, 5.0)
