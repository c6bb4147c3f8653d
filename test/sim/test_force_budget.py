"""Force budget (sim/force_budget.py): hand-worked terms, and closure on a short run."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from wr_force_monitor.constants import GRAVITY
from wr_force_monitor.sim.errors import SimError
from wr_force_monitor.sim.force_budget import (
    NEGLECTED,
    ONBOARD,
    TERMS,
    NominalGeometry,
    StepInputs,
    StepRecorder,
    WheelsetConstants,
    budget_blocks,
    budget_terms,
    generalised_closure,
    onboard_part,
)
from wr_force_monitor.sim.runner import prepare, run_blocks
from wr_force_monitor.sim.scenario import parse_scenario

ROOT = Path(__file__).resolve().parents[2]
VEHICLE = ROOT / "config" / "ita_tram_reference_model.yaml"

# hand case: one wheelset, springs at y = +-1 m on the axle line
M, IXX, I_SPIN, R_MODEL = 1000.0, 500.0, 100.0, 0.5
KY, KZ, CY, CZ, LOAD = 1.0e6, 1.0e6, 1.0e4, 1.0e4, 20000.0
LC, R0 = 1.5, 0.35
V, KAPPA, PHI = 10.0, 0.01, 0.05
# contact: tread patches only, at y = +-0.76 m (0.01 m outside Lc/2), 0.36 m below the axle
RHO_Y, RHO_Z = 0.76, -0.36
Q_L, Q_R, Y_L, Y_R = 17000.0, 22000.0, 3000.0, -1000.0


def hand_constants(applied_z: float = 0.0) -> WheelsetConstants:
    arm = np.array([[[0.0, 1.0, 0.0], [0.0, -1.0, 0.0]]])
    return WheelsetConstants(
        mass_kg=np.array([M]),
        roll_inertia=np.array([IXX]),
        spin_inertia=I_SPIN,
        model_radius_m=R_MODEL,
        arm_m=arm,
        stiffness=np.broadcast_to([0.0, KY, KZ], (1, 2, 3)).copy(),
        damping=np.broadcast_to([0.0, CY, CZ], (1, 2, 3)).copy(),
        preload=np.broadcast_to([0.0, 0.0, -LOAD], (1, 2, 3)).copy(),
        applied=np.array([[0.0, applied_z, 0.0]]),
    )


def hand_inputs(applied_z: float = 0.0) -> tuple[StepInputs, dict[str, float]]:
    """A wheelset in a canted curve; its accelerations from Newton-Euler written out by hand."""
    y_w, roll, yaw_rate, spin_rate = 0.002, 0.001, 0.0, 0.0
    d_left = np.array([0.0, 0.001, 0.002])  # bogie point minus axle box, wheelset frame
    d_right = np.array([0.0, 0.001, -0.001])
    rate = np.array([0.0, 0.01, 0.0])
    # springs and dampers on the wheelset
    fy = KY * (0.001 + 0.001) + CY * (0.01 + 0.01)  # 2200 N
    fz_l = KZ * 0.002 - LOAD  # -18000 N (pushes the wheelset down)
    fz_r = KZ * -0.001 - LOAD  # -21000 N
    mx_springs = 1.0 * fz_l - 1.0 * fz_r  # r_y F_z: +3000 N m
    mx_arm = -roll * 1.0 * (KY * 0.001 + CY * 0.01) + roll * 1.0 * (KY * 0.001 + CY * 0.01)
    omega = V / R_MODEL + spin_rate
    wz = yaw_rate + V * KAPPA * math.cos(PHI)
    gyro = I_SPIN * omega * wz  # 100 * 20 * 0.09988 = 199.75 N m
    # contact of the rails on the wheelset: F_y = -H, F_z = Q_L + Q_R, M_x about the centre
    c_y = -(Y_L + Y_R)
    c_z = Q_L + Q_R
    c_x = RHO_Y * Q_L - RHO_Y * Q_R + RHO_Z * (Y_L + Y_R)
    f_y = fy + c_y - M * (V * V * KAPPA * math.cos(PHI) + GRAVITY * math.sin(PHI))
    f_z = fz_l + fz_r + c_z + applied_z
    f_z -= M * (GRAVITY * math.cos(PHI) - V * V * KAPPA * math.sin(PHI))
    m_x = mx_springs + mx_arm + gyro + c_x
    q = np.zeros((1, 1, 6))
    q[0, 0, 1], q[0, 0, 3] = y_w, roll
    v = np.zeros((1, 1, 6))
    v[0, 0, 4], v[0, 0, 5] = spin_rate, yaw_rate
    acc = np.zeros((1, 1, 6))
    acc[0, 0, 1:4] = (f_y / M, f_z / M, m_x / IXX)
    gen = np.zeros((1, 1, 6))
    gen[0, 0, 1:4] = (f_y, f_z, m_x)
    inp = StepInputs(
        q=q,
        v=v,
        acc=acc,
        gen=gen,
        contact_gen=np.array([[[c_y, c_z, c_x, 0.0, 0.0]]]),
        wheels=np.array([[[Q_L, Q_R, Y_L, Y_R]]]),
        patch_q=np.array([[[[Q_L, 0.0], [Q_R, 0.0]]]]),
        contact_y=np.array([[[[y_w + RHO_Y, 0.0], [y_w - RHO_Y, 0.0]]]]),
        deflection=np.array([[[d_left, d_right]]]),
        deflection_rate=np.array([[[rate, rate]]]),
        kappa=np.array([[KAPPA]]),
        phi=np.array([[PHI]]),
        speed=np.array([V]),
    )
    return inp, {"gyro": gyro, "f_y": f_y, "f_z": f_z, "m_x": m_x}


def test_hand_worked_terms() -> None:
    inp, hand = hand_inputs()
    terms, truth = budget_terms(inp, hand_constants(), NominalGeometry(LC, R0))
    t = {name: terms[0, 0, k] for k, name in enumerate(TERMS)}  # (H, Q_L, Q_R) each
    lever = R0 / LC  # H's share of Q_L - Q_R is 2 r0 / Lc, half of it on each wheel
    np.testing.assert_allclose(truth[0, 0], [Y_L + Y_R, Q_L, Q_R])
    np.testing.assert_allclose(t["spring_lateral"], [2000.0, 2000.0 * lever, -2000.0 * lever])
    np.testing.assert_allclose(t["damper_lateral"], [200.0, 200.0 * lever, -200.0 * lever])
    # compression forces 18000 N left, 21000 N right: sum 39000, difference (Ls/Lc) * -3000
    np.testing.assert_allclose(t["spring_vertical"], [0.0, 17500.0, 21500.0])
    np.testing.assert_allclose(t["damper_vertical"], [0.0, 0.0, 0.0], atol=1e-9)
    g_lat = -M * GRAVITY * math.sin(PHI)  # -490.3 N: the rails hold the wheelset up the cant
    g_vert = M * GRAVITY * math.cos(PHI)
    np.testing.assert_allclose(
        t["gravity"], [g_lat, g_vert / 2 + g_lat * lever, g_vert / 2 - g_lat * lever]
    )
    c_lat = -M * V * V * KAPPA * math.cos(PHI)
    c_vert = -M * V * V * KAPPA * math.sin(PHI)
    np.testing.assert_allclose(
        t["curve_acceleration"], [c_lat, c_vert / 2 + c_lat * lever, c_vert / 2 - c_lat * lever]
    )
    a_y, a_z = hand["f_y"] / M, hand["f_z"] / M
    np.testing.assert_allclose(t["inertia_lateral"], [-M * a_y, -M * a_y * lever, M * a_y * lever])
    np.testing.assert_allclose(t["inertia_vertical"], [0.0, M * a_z / 2, M * a_z / 2])
    # roll inertia and gyroscopic moment: +-(moment / Lc) on the wheels
    np.testing.assert_allclose(t["roll_inertia"], [0.0, hand["m_x"] / LC, -hand["m_x"] / LC])
    np.testing.assert_allclose(t["gyroscopic"], [0.0, -hand["gyro"] / LC, hand["gyro"] / LC])
    # contact 0.01 m outside Lc/2: S = 0.01 (Q_L - Q_R) = -50 N m -> Q_L +33.3 N
    shift = 0.01 * (Q_L - Q_R)
    np.testing.assert_allclose(t["contact_shift"], [0.0, -shift / LC, shift / LC])
    # contact 0.36 m below the axle instead of r0: R_h = -0.01 H = -20 N m -> Q_L +13.3 N
    height = (RHO_Z + R0) * (Y_L + Y_R)
    np.testing.assert_allclose(t["rolling_radius"], [0.0, -height / LC, height / LC])
    for name in ("spring_arm_roll", "applied_load", "integrator_step"):
        np.testing.assert_allclose(t[name], 0.0, atol=1e-9)
    np.testing.assert_allclose(terms.sum(axis=2), truth, rtol=0, atol=1e-9)
    np.testing.assert_allclose(np.abs(generalised_closure(inp, hand_constants())), 0, atol=1e-9)


def test_onboard_part_is_the_balance_of_method_md() -> None:
    """The kept terms are docs/physics.md's pair: H = Fsy - m f_y and its Q_L, Q_R."""
    inp, hand = hand_inputs()
    terms, _ = budget_terms(inp, hand_constants(), NominalGeometry(LC, R0))
    kept = onboard_part(terms)[0, 0]
    fsy = 2200.0
    f_y = hand["f_y"] / M + V * V * KAPPA * math.cos(PHI) + GRAVITY * math.sin(PHI)
    f_z = hand["f_z"] / M - V * V * KAPPA * math.sin(PHI) + GRAVITY * math.cos(PHI)
    fz_l, fz_r = 18000.0, 21000.0
    h = fsy - M * f_y
    mean = 0.5 * (M * f_z + fz_l + fz_r)
    roll = (2.0 / (2.0 * LC)) * (fz_l - fz_r) + (R0 / LC) * h
    np.testing.assert_allclose(kept, [h, mean + roll, mean - roll], rtol=1e-12)
    assert set(ONBOARD) | set(NEGLECTED) == set(TERMS)


def test_applied_load_of_the_free_wheelset_set_up() -> None:
    """A constant 5 kN pressing the wheelset down adds 2.5 kN to each wheel's Q."""
    inp, _ = hand_inputs(applied_z=-5000.0)
    const = hand_constants(applied_z=-5000.0)
    terms, truth = budget_terms(inp, const, NominalGeometry(LC, R0))
    np.testing.assert_allclose(terms[0, 0, TERMS.index("applied_load")], [0.0, 2500.0, 2500.0])
    np.testing.assert_allclose(terms.sum(axis=2), truth, atol=1e-9)
    np.testing.assert_allclose(generalised_closure(inp, const), 0.0, atol=1e-9)
    from wr_force_monitor.sim.bodies import free_wheelset_assembly
    from wr_force_monitor.sim.vehicle_model import load_reference_vehicle

    free = WheelsetConstants.of(free_wheelset_assembly(load_reference_vehicle(VEHICLE), 5000.0))
    np.testing.assert_allclose(free.applied, [[0.0, -5000.0, 0.0]])
    assert free.arm_m.shape == (1, 0, 3)  # no suspension on the free wheelset


def test_integrator_step_term_takes_up_a_gap_between_inertia_and_forces() -> None:
    inp, _ = hand_inputs()
    inp.acc[0, 0, 1] += 0.01  # the step's mean acceleration differs from gen / m
    terms, truth = budget_terms(inp, hand_constants(), NominalGeometry(LC, R0))
    step = terms[0, 0, TERMS.index("integrator_step")]
    np.testing.assert_allclose(step[0], M * 0.01)  # H gets back what the inertia took
    np.testing.assert_allclose(terms.sum(axis=2), truth, atol=1e-9)


def short_curve(**changes: object) -> object:
    data = yaml.safe_load((ROOT / "config" / "scenarios" / "S4.yaml").read_text())
    data.update(
        {
            "name": "budget_short",
            "topology": "one_bogie",
            "speed_kmh": 20,
            "track": {
                "lead_in_m": 1.0,
                "transition_m": 4.0,
                "arc_m": 20.0,
                "radius_m": 60.0,
                "hand": "right",
                "cant_mm": 30,
                "run_out_m": 5.0,
            },
            "irregularities": {"quality": "qn1", "seed": 4},
        }
    )
    data.update(changes)
    return parse_scenario(data, "test", yaml.safe_dump(data))


def test_budget_closes_on_a_short_run_through_a_tight_curve() -> None:
    """Per step and after the anti-alias filter: sum of terms = contact force to rounding."""
    sim = prepare(short_curve(), VEHICLE, duration_s=3.0)  # type: ignore[arg-type]
    const = WheelsetConstants.of(sim.asm)
    nominal = NominalGeometry(1.5, 0.35)
    recorder = StepRecorder(sim)
    worst_gap = worst_sum = 0.0
    peak = 0.0
    for _ in run_blocks(sim, on_step=recorder):
        inp = recorder.take()
        worst_gap = max(worst_gap, float(np.max(np.abs(generalised_closure(inp, const)))))
        terms, truth = budget_terms(inp, const, nominal)
        worst_sum = max(worst_sum, float(np.max(np.abs(terms.sum(axis=2) - truth))))
        peak = max(peak, float(np.max(np.abs(truth))))
    assert peak > 1e4
    assert worst_gap < 1e-9 * peak  # the budget knows every force on the wheelsets
    assert worst_sum < 1e-9 * peak

    sim = prepare(short_curve(), VEHICLE, duration_s=3.0)  # type: ignore[arg-type]
    blocks = list(budget_blocks(sim, nominal))
    terms = np.concatenate([b.terms for b in blocks])
    truth = np.concatenate([b.truth for b in blocks])
    sampled_truth = np.concatenate([b.samples.truth for b in blocks])
    assert terms.shape[0] == 300
    np.testing.assert_allclose(terms.sum(axis=2), truth, rtol=0, atol=1e-8 * peak)
    # the budget's truth is the run's truth topic (same filter and decimation)
    for i, wid in enumerate(("ws1", "ws2")):
        for j, name in ((1, "Q_left"), (2, "Q_right")):
            col = sim.truth_names.index(f"{wid}.{name}")
            np.testing.assert_allclose(truth[:, i, j], sampled_truth[:, col], rtol=1e-9, atol=1e-6)
        h = sampled_truth[:, sim.truth_names.index(f"{wid}.Y_left")]
        h = h + sampled_truth[:, sim.truth_names.index(f"{wid}.Y_right")]
        np.testing.assert_allclose(truth[:, i, 0], h, rtol=1e-9, atol=1e-6)
    # in R 60 m the leading wheelset runs in flange contact: the neglected terms are not nil
    lead = terms[:, 0]
    shift = lead[:, TERMS.index("contact_shift"), 1]
    assert np.max(np.abs(shift)) > 100.0
    # the truth is the contact force each step applied: the accelerations and the forces
    # agree but for the sub-steps' own spring forces (3-15 N rms, 112 N at most, here);
    # with the contact output at the start of the step as the truth (966b7b5) this term
    # was 106-2566 N rms (16 kN at most) on this run
    step = terms[:, :, TERMS.index("integrator_step"), :]
    rms = np.sqrt(np.mean(step**2, axis=0))
    assert np.all(rms < 50.0), rms
    assert np.max(np.abs(step)) < 500.0


def test_constants_refuse_an_assembly_the_budget_does_not_know() -> None:
    sim = prepare(short_curve(), VEHICLE, duration_s=0.1)  # type: ignore[arg-type]
    asm = sim.asm
    bad_b = asm.elem_b.copy()
    secondary = int(np.flatnonzero(asm.elem_a >= asm.n_wheelsets)[0])
    bad_b[secondary] = 0  # a secondary element ending on wheelset 1
    from dataclasses import replace

    with pytest.raises(SimError, match="other than its primaries"):
        WheelsetConstants.of(replace(asm, elem_b=bad_b))
