"""The reference model's honesty checks (docs/reference-model.md, checks 1-4 and 6).

Check 5 (linear creep) belongs to the contact tests; check 7 needs the
estimator and is done by the evaluation. Every check prints its figures.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from wr_force_monitor.constants import GRAVITY
from wr_force_monitor.sim.bodies import free_wheelset_assembly
from wr_force_monitor.sim.equations import VehicleEquations
from wr_force_monitor.sim.integrator import SemiImplicitEuler, State
from wr_force_monitor.sim.runner import RunResult, build_contact, run_in_memory
from wr_force_monitor.sim.scenario import Scenario, parse_scenario
from wr_force_monitor.sim.statics import static_equilibrium
from wr_force_monitor.sim.track import curve_layout
from wr_force_monitor.sim.vehicle_model import load_reference_vehicle

VEHICLE = Path(__file__).resolve().parents[2] / "config" / "ita_tram_reference_model.yaml"


def scenario(
    *,
    radius: float | None,
    speed_kmh: float,
    cant_mm: float = 0.0,
    hand: str = "left",
    duration: float,
    topology: str = "one_bogie",
    step_s: float | None = None,
    arc_m: float = 80.0,
) -> Scenario:
    track: dict[str, Any] = {
        "lead_in_m": 10.0,
        "transition_m": 15.0,
        "arc_m": arc_m,
        "run_out_m": 10.0,
    }
    if radius is None:
        track["tangent"] = True
    else:
        track.update({"radius_m": radius, "hand": hand, "cant_mm": cant_mm})
    data: dict[str, Any] = {
        "name": "check",
        "speed_kmh": speed_kmh,
        "track": track,
        "duration_s": duration,
        "topology": topology,
        "sensors": {"rate_hz": 100, "anti_alias": True},
    }
    if step_s is not None:
        data["integrator"] = {"step_s": step_s}
    return parse_scenario(data, "check", "")


def wheel_forces(run: RunResult, name: str) -> np.ndarray:
    ids = [w.wid for w in run.sim.vehicle.wheelsets]
    return np.stack([run.truth_of(f"{w}.{name}") for w in ids], -1)


@pytest.mark.parametrize("topology", ["one_bogie", "tram"])
def test_check1_static_equilibrium_on_tangent(topology: str) -> None:
    run = run_in_memory(
        scenario(radius=None, speed_kmh=15, duration=1.0, topology=topology), VEHICLE
    )
    veh = run.sim.vehicle
    mass = float(np.sum(run.sim.asm.mass6[:, 0]))
    Q = np.concatenate([wheel_forces(run, "Q_left"), wheel_forces(run, "Q_right")], 1)[-1]
    share = np.array(
        [w.static_spring_load_left_n + veh.wheelset.mass_kg * GRAVITY / 2 for w in veh.wheelsets]
        * 2
    )
    print(
        f"\ncheck 1 ({topology}): sum Q = {Q.sum():.1f} N, M g = {mass * GRAVITY:.1f} N; "
        f"largest wheel deviation from its share {np.max(np.abs(Q / share - 1)) * 100:.4f} %"
    )
    assert Q.sum() == pytest.approx(mass * GRAVITY, rel=1e-4)
    np.testing.assert_allclose(Q, share, rtol=1e-3)
    # the displacement sensors read zero at the static equilibrium
    defl = [n for n in run.sim.sensor_names if ".defl." in n]
    assert max(abs(run.sensor(n)[-1]) for n in defl) < 1e-7


def steady_sums(run: RunResult, window: tuple[float, float]) -> tuple[float, float, float, float]:
    sel = (run.t >= window[0]) & (run.t <= window[1])
    H = (wheel_forces(run, "Y_left") + wheel_forces(run, "Y_right"))[sel].sum(1).mean()
    Q = (wheel_forces(run, "Q_left") + wheel_forces(run, "Q_right"))[sel].sum(1).mean()
    return H, Q, float(np.min(run.track[sel, :, 4])), float(np.max(run.track[sel, :, 4]))


@pytest.mark.parametrize(
    ("radius", "speed_kmh", "cant_mm", "duration", "window", "topology"),
    [
        (89.0, 25.0, 0.0, 13.0, (9.0, 13.0), "one_bogie"),
        (300.0, 25.0, 52.0, 16.0, (10.0, 16.0), "one_bogie"),
        pytest.param(300.0, 25.0, 52.0, 20.0, (16.0, 20.0), "tram", marks=pytest.mark.slow),
        pytest.param(89.0, 25.0, 0.0, 20.0, (16.0, 20.0), "tram", marks=pytest.mark.slow),
    ],
)
def test_check2_steady_curving_balance(
    radius: float,
    speed_kmh: float,
    cant_mm: float,
    duration: float,
    window: tuple[float, float],
    topology: str,
) -> None:
    arc = 160.0
    run = run_in_memory(
        scenario(
            radius=radius,
            speed_kmh=speed_kmh,
            cant_mm=cant_mm,
            duration=duration,
            topology=topology,
            arc_m=arc,
        ),
        VEHICLE,
    )
    H, Q, sec_lo, sec_hi = steady_sums(run, window)
    assert sec_lo == sec_hi == 2.0  # every wheelset in the arc
    V = speed_kmh / 3.6
    phi = math.asin(cant_mm * 1e-3 / 1.5)  # counted positive with the outer rail higher
    mass = float(np.sum(run.sim.asm.mass6[:, 0]))
    a_unc = V**2 / radius * math.cos(phi) - GRAVITY * math.sin(phi)
    H_out = -H  # left curve: outwards is -y
    q_expected = mass * (GRAVITY * math.cos(phi) + V**2 / radius * math.sin(phi))
    print(
        f"\ncheck 2 ({topology}, R {radius:g} m, {speed_kmh:g} km/h, cant {cant_mm:g} mm): "
        f"sum H_out = {H_out:.1f} N vs M a_unc = {mass * a_unc:.1f} N "
        f"({(H_out / (mass * a_unc) - 1) * 100:+.2f} %); sum Q = {Q:.1f} N vs "
        f"{q_expected:.1f} N ({(Q / q_expected - 1) * 100:+.4f} %)"
    )
    assert H_out == pytest.approx(mass * a_unc, rel=0.01)
    assert pytest.approx(q_expected, rel=0.01) == Q


def test_check3_left_and_right_curves_mirror() -> None:
    runs = {
        hand: run_in_memory(
            scenario(radius=150.0, speed_kmh=20.0, cant_mm=40.0, hand=hand, duration=9.0), VEHICLE
        )
        for hand in ("left", "right")
    }
    left, right = runs["left"], runs["right"]
    scale = float(np.max(np.abs(wheel_forces(left, "Q_left"))))
    diffs = np.concatenate(
        [
            wheel_forces(left, "Q_left") - wheel_forces(right, "Q_right"),
            wheel_forces(left, "Q_right") - wheel_forces(right, "Q_left"),
            wheel_forces(left, "Y_left") + wheel_forces(right, "Y_right"),
            wheel_forces(left, "Y_right") + wheel_forces(right, "Y_left"),
        ],
        axis=1,
    )
    y_peak = float(np.max(np.abs(wheel_forces(left, "Y_right"))))
    worst = float(np.max(np.abs(diffs)))
    rms = float(np.sqrt(np.mean(diffs**2)))
    print(
        f"\ncheck 3: mirrored Q and Y differ by at most {worst:.3g} N, rms {rms:.3g} N "
        f"(peak Q {scale:.0f} N, peak Y {y_peak:.0f} N); the largest differences sit on "
        "contact-point jumps, where round-off shifts the instant of the jump"
    )
    assert y_peak > 1000.0  # the curve does load the wheels laterally
    assert worst < 5e-3 * scale
    assert rms < 1e-4 * scale


def test_check4_free_wheelset_kinematic_wavelength() -> None:
    veh = load_reference_vehicle(VEHICLE, "one_bogie")
    contact = build_contact(veh, None)
    from wr_force_monitor.sim.contact import ContactInput

    asm = free_wheelset_assembly(veh, 2 * veh.wheelsets[0].static_spring_load_left_n)
    track = curve_layout(
        lead_in_m=100.0,
        transition_m=0.0,
        arc_m=1.0,
        radius_m=None,
        hand="left",
        cant_mm=0.0,
        run_out_m=0.0,
    )
    eq = VehicleEquations(asm, track, contact, ContactInput, None, -1.0, 60.0)
    V = 5.0
    q0 = static_equilibrium(eq, 0.0, V)
    q0[0, 1] = 0.003
    integ = SemiImplicitEuler(eq, 1e-3)
    st = State(0.0, 0.0, q0, np.zeros_like(q0))
    ys, ss = [], []
    while st.s_ref < 45.0:
        st = integ.step(st, V, V)
        ys.append(st.q[0, 1])
        ss.append(st.s_ref)
    y, s = np.array(ys), np.array(ss)
    up = np.flatnonzero((y[:-1] < 0) & (y[1:] >= 0))
    crossings = s[up] - y[up] * (s[up + 1] - s[up]) / (y[up + 1] - y[up])
    assert crossings.size >= 4
    r0, b = contact.nominal_radius_m, contact.contact_half_spacing_m
    errors = []
    for k in range(crossings.size - 1):
        cycle = (s >= crossings[k]) & (s < crossings[k + 1])
        amplitude = 0.5 * float(np.ptp(y[cycle]))
        lam = contact.equivalent_conicity(round(amplitude, 5))
        klingel = 2 * math.pi * math.sqrt(r0 * b / lam)
        wavelength = crossings[k + 1] - crossings[k]
        errors.append(wavelength / klingel - 1)
        print(
            f"\ncheck 4: amplitude {amplitude * 1e3:.2f} mm, conicity {lam:.4f}: "
            f"wavelength {wavelength:.3f} m vs Klingel {klingel:.3f} m "
            f"({errors[-1] * 100:+.2f} %)",
            end="",
        )
    assert max(abs(e) for e in errors) < 0.05


def test_check6_halving_the_step_changes_peak_forces_little() -> None:
    base = scenario(radius=89.0, speed_kmh=15.0, duration=10.0)
    coarse = run_in_memory(base, VEHICLE)
    dt = coarse.sim.integrator.dt
    fine = run_in_memory(base, VEHICLE, step_s=dt / 2)
    assert fine.sim.integrator.dt == pytest.approx(dt / 2)
    worst = 0.0
    for kind in ("Q", "Y"):
        a = np.concatenate(
            [np.max(np.abs(wheel_forces(coarse, f"{kind}_{s}")), axis=0) for s in ("left", "right")]
        )
        b = np.concatenate(
            [np.max(np.abs(wheel_forces(fine, f"{kind}_{s}")), axis=0) for s in ("left", "right")]
        )
        # change of each wheel's peak, relative to the run's peak of that force
        change = np.abs(a - b) / np.max(b)
        worst = max(worst, float(np.max(change)))
        print(
            f"\ncheck 6: peak |{kind}| per wheel {np.round(a)} N (dt {dt * 1e3:.3f} ms) vs "
            f"{np.round(b)} N (dt {dt * 5e2:.3f} ms): largest change {np.max(change) * 100:.3f}"
            f" % of the peak {kind}, {np.max(np.abs(a / b - 1)) * 100:.2f} % of that wheel's"
            " own peak",
            end="",
        )
    assert worst < 0.005
