"""Sensor readings in the frames of docs/physics.md, and the sampling chain."""

from __future__ import annotations

import math

import numpy as np
import pytest

from wr_force_monitor.constants import GRAVITY
from wr_force_monitor.sim.sensors import (
    IdealSensors,
    SampleChain,
    SensorError,
    SensorSettings,
    StepRecord,
)

B = 1.0  # axle-box half spacing used below


def sensors() -> IdealSensors:
    return IdealSensors(
        1, 1, np.array([0]), np.array([1]), np.array([[0, 1]]), box_half_spacing_m=B
    )


def record(speed: float = 0.0, kappa: float = 0.0, phi: float = 0.0, **state: float) -> StepRecord:
    q = np.zeros((1, 2, 6))
    v = np.zeros((1, 2, 6))
    for key, value in state.items():
        kind, body, dof = key.split("_")
        {"q": q, "v": v}[kind][0, int(body), int(dof)] = value
    return StepRecord(
        q=q,
        v=v,
        acc=np.zeros((1, 2, 6)),
        kappa=np.full((1, 2), kappa),
        kappa_rate=np.zeros((1, 2)),
        phi=np.full((1, 2), phi),
        phi_rate=np.zeros((1, 2)),
        deflection=np.zeros((1, 1, 2, 3)),
        deflection_rate=np.zeros((1, 1, 2, 3)),
        speed=np.array([speed]),
        accel_long=np.zeros(1),
    )


def reading(s: IdealSensors, rec: StepRecord) -> dict[str, float]:
    return dict(zip(s.names(), s.read(rec)[0], strict=True))


def test_at_rest_on_tangent_accelerometers_read_plus_g() -> None:
    s = sensors()
    r = reading(s, record())
    for side in ("left", "right"):
        assert [r[f"ws1.{side}.f{a}"] for a in "xyz"] == pytest.approx([0, 0, GRAVITY])
    assert [r[f"bogie1.f{a}"] for a in "xyz"] == pytest.approx([0, 0, GRAVITY])
    assert [r[f"bogie1.w{a}"] for a in "xyz"] == pytest.approx([0, 0, 0])
    assert r["ws1.defl.left_vertical"] == 0.0


def test_steady_canted_curve_specific_force_and_yaw_rate() -> None:
    V, kappa = 25 / 3.6, 1 / 300
    phi = math.asin(-0.052 / 1.5)  # left curve, outer (right) rail raised 52 mm
    s = sensors()
    r = reading(s, record(V, kappa, phi))
    fy = V**2 * kappa * math.cos(phi) + GRAVITY * math.sin(phi)
    fz = -(V**2) * kappa * math.sin(phi) + GRAVITY * math.cos(phi)
    assert r["bogie1.fy"] == pytest.approx(fy)
    assert r["bogie1.fz"] == pytest.approx(fz)
    # the bogie gyro sees the track's yaw rate about the vertical, in the canted frame
    assert r["bogie1.wz"] == pytest.approx(V * kappa * math.cos(phi))
    assert r["bogie1.wy"] == pytest.approx(V * kappa * math.sin(phi))
    # axle box at y = +-B: plus the centripetal term of the yaw rate, -w^2 r (perpendicular)
    w = V * kappa
    assert r["ws1.left.fy"] == pytest.approx(fy - w**2 * B * math.cos(phi) ** 2, rel=1e-12)
    assert r["ws1.right.fy"] == pytest.approx(fy + w**2 * B * math.cos(phi) ** 2, rel=1e-12)


def test_axle_box_frame_rolls_with_the_wheelset_not_with_its_spin() -> None:
    s = sensors()
    roll = 0.01
    r = reading(s, record(q_0_3=roll, q_0_4=0.7, v_0_4=3.0))
    # gravity seen in a frame rolled by +roll: (0, g sin roll, g cos roll)
    assert r["ws1.left.fy"] == pytest.approx(GRAVITY * math.sin(roll))
    assert r["ws1.left.fz"] == pytest.approx(GRAVITY * math.cos(roll))
    assert r["ws1.wy"] == 0.0  # spin perturbation rate is not seen by the axle box


def test_displacement_sensor_signs_and_zero() -> None:
    s = sensors()
    rec = record()
    # bogie point 2 mm below the left axle box (compressed), 1 mm left of the right box
    rec.deflection[0, 0, 0, 2] = -0.002
    rec.deflection[0, 0, 1, 1] = 0.001
    rec.deflection_rate[0, 0, 0, 2] = -0.05
    r = reading(s, rec)
    assert r["ws1.defl.left_vertical"] == pytest.approx(0.002)
    assert r["ws1.defl.right_lateral"] == pytest.approx(0.001)
    assert r["ws1.defl_rate.left_vertical"] == pytest.approx(0.05)
    zero = np.zeros((1, 2, 3))
    zero[0, 0, 2] = -0.002
    s.set_zero(zero)
    assert reading(s, rec)["ws1.defl.left_vertical"] == pytest.approx(0.0)


def test_sample_chain_decimates_and_blocks_do_not_matter() -> None:
    dt = 1 / 1000
    settings = SensorSettings(rate_hz=100.0, anti_alias=True)
    t = np.arange(4000) * dt
    rows = np.stack([np.sin(2 * np.pi * 2 * t), np.sin(2 * np.pi * 45 * t)], -1)
    one = SampleChain(settings, dt, ["accelerometer", "gyroscope"], 0)
    s1, _ = one.process(rows)
    two = SampleChain(settings, dt, ["accelerometer", "gyroscope"], 0)
    a, _ = two.process(rows[:1500])
    b, _ = two.process(rows[1500:])
    np.testing.assert_allclose(np.concatenate([a, b]), s1, atol=1e-12)
    assert s1.shape == (400, 2) and one.factor == 10
    # 2 Hz passes (delay of a few ms), 45 Hz (above the 40 Hz cut-off, would alias) is cut
    assert np.max(np.abs(s1[100:, 0])) == pytest.approx(1.0, abs=0.01)
    assert np.max(np.abs(s1[100:, 1])) < 0.6
    raw = SampleChain(SensorSettings(rate_hz=100.0, anti_alias=False), dt, ["speed"], 0)
    picked, _ = raw.process(rows[:, :1])
    np.testing.assert_array_equal(picked[:, 0], rows[::10, 0])


def test_noise_bias_and_quantisation_are_seeded() -> None:
    errors = {"accelerometer": SensorError(noise_std=0.1, bias=0.5, quantum=0.01)}
    settings = SensorSettings(rate_hz=100.0, anti_alias=False, noise=True, seed=5, errors=errors)
    rows = np.zeros((100000, 2))
    out1, _ = SampleChain(settings, 0.01, ["accelerometer", "speed"], 0).process(rows)
    out2, _ = SampleChain(settings, 0.01, ["accelerometer", "speed"], 0).process(rows)
    np.testing.assert_array_equal(out1, out2)
    acc = out1[:, 0]
    assert np.mean(acc) == pytest.approx(0.5, abs=0.003)
    assert np.std(acc) == pytest.approx(np.sqrt(0.1**2 + 0.01**2 / 12), rel=0.02)
    np.testing.assert_allclose(acc / 0.01, np.round(acc / 0.01), atol=1e-9)
    assert np.all(out1[:, 1] == 0.0)  # speed has no error model here


def test_sensor_readings_satisfy_the_wheelset_balance_of_method_md() -> None:
    """In steady curving, docs/physics.md's balance holds on the simulated sensors:
    H = Fsy - m_w f_y and Q_L + Q_R = Fz_L + Fz_R + m_w f_z (section 4), with the
    primary forces from the displacement sensors (section 3). A sign or frame error
    in any sensor breaks it by kN."""
    from pathlib import Path

    from wr_force_monitor.sim.runner import run_in_memory
    from wr_force_monitor.sim.scenario import parse_scenario

    vehicle = Path(__file__).resolve().parents[2] / "config" / "ita_tram_reference_model.yaml"
    data = {
        "name": "balance",
        "speed_kmh": 25.0,
        "track": {
            "lead_in_m": 10.0,
            "transition_m": 15.0,
            "arc_m": 80.0,
            "radius_m": 89.0,
            "hand": "left",
            "cant_mm": 0.0,
            "run_out_m": 5.0,
        },
        "duration_s": 12.0,
        "topology": "one_bogie",
    }
    run = run_in_memory(parse_scenario(data, "balance", ""), vehicle)
    veh = run.sim.vehicle
    p = veh.primary
    m_w = veh.wheelset.mass_kg
    steady = (run.t > 8.0) & np.all(run.track[:, :, 4] == 2.0, axis=1)
    for w in veh.wheelsets:
        i = w.wid

        def mean(values: np.ndarray) -> float:
            return float(values[steady].mean())

        f_y = 0.5 * (run.sensor(f"{i}.left.fy") + run.sensor(f"{i}.right.fy"))
        f_z = 0.5 * (run.sensor(f"{i}.left.fz") + run.sensor(f"{i}.right.fz"))
        fsy = p.ky_n_per_m * (
            run.sensor(f"{i}.defl.left_lateral") + run.sensor(f"{i}.defl.right_lateral")
        )
        fsy += p.cy_n_s_per_m * (
            run.sensor(f"{i}.defl_rate.left_lateral") + run.sensor(f"{i}.defl_rate.right_lateral")
        )
        fz = w.static_spring_load_left_n + w.static_spring_load_right_n
        fz = fz + p.kz_n_per_m * (
            run.sensor(f"{i}.defl.left_vertical") + run.sensor(f"{i}.defl.right_vertical")
        )
        H = run.truth_of(f"{i}.Y_left") + run.truth_of(f"{i}.Y_right")
        Q = run.truth_of(f"{i}.Q_left") + run.truth_of(f"{i}.Q_right")
        print(
            f"\n{i}: H {mean(H):.0f} N vs Fsy - m f_y {mean(fsy - m_w * f_y):.0f} N; "
            f"Q_L + Q_R {mean(Q):.0f} N vs Fz + m f_z {mean(fz + m_w * f_z):.0f} N",
            end="",
        )
        assert mean(fsy - m_w * f_y) == pytest.approx(mean(H), abs=0.01 * 5000.0)
        assert mean(fz + m_w * f_z) == pytest.approx(mean(Q), rel=2e-3)
