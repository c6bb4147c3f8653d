#!/usr/bin/env python3
"""Write the shipped demo recording ``wr_force_monitor/data/demo_curve.mcap``.

A quasi-static pass of the six-wheelset ITA tram (config/ita_tram_paper.yaml) at
20 km/h through a left-hand curve: tangent 30 m, clothoid 20 m, circular arc
R = 150 m for 40 m, clothoid 20 m, tangent 30 m; cant 50 mm (outer = right rail
raised) ramped with the clothoids; sampled at 100 Hz from the moment the first
wheelset enters the route until the last one leaves it.

The physics is this script's own and deliberately simple (it does not use
``wr_force_monitor.core``, so the estimator is not checked against itself):

* every wheelset follows the track plane; its axle-box accelerometers read the
  quasi-static specific force of docs/physics.md's kinematic relation with zero
  relative acceleration: ``f_y = V^2 k cos(phi) + g sin(phi)``,
  ``f_z = -V^2 k sin(phi) + g cos(phi)``;
* the body load resting on a wheelset's primary springs (static spring loads of
  the vehicle file, mass ``m_s = (Fz0_L + Fz0_R) / g``) is carried laterally by
  the two lateral springs, ``dy = -m_s f_y / (2 Kpy)`` each, and vertically by
  the two vertical springs, whose loads scale with ``f_z / g`` and differ by the
  roll moment of the lateral load at the body's centre of gravity,
  ``dFz_L = -dFz_R = -m_s f_y h_cg / Ls``; the body rolls by
  ``(dz_R - dz_L) / Ls`` relative to the track plane;
* the bogie gyro reads the yaw rate ``V k`` at the bogie centre and the roll rate;
* seeded white noise, then quantisation to a power-of-two sensor resolution
  (which also lets the file compress well).

Usage: ``python scripts/make_demo_recording.py [--output FILE] [--vehicle YAML]``
"""

from __future__ import annotations

import argparse
import math
import os
import platform
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt
import yaml

REPO = Path(__file__).resolve().parents[1]
DEFAULT_OUTPUT = REPO / "wr_force_monitor" / "data" / "demo_curve.mcap"
DEFAULT_VEHICLE = REPO / "config" / "ita_tram_paper.yaml"

GRAVITY = 9.81  # m/s^2, as REP-145 and the project's constants
SPEED_KMH = 20.0
RATE_HZ = 100.0
RADIUS_M = 150.0
CANT_M = 0.05  # rail height difference, outer (right) rail raised
RAIL_CENTRE_DISTANCE_M = 1.5
# (kind, length): the route of the first wheelset, chainage from 0
SECTIONS: tuple[tuple[str, float], ...] = (
    ("tangent", 30.0),
    ("clothoid", 20.0),
    ("arc", 40.0),
    ("clothoid", 20.0),
    ("tangent", 30.0),
)
#: Assumed height of the sprung body's centre of gravity above the primary springs.
BODY_CG_HEIGHT_ABOVE_SPRINGS_M = 1.0
START_TIME_NS = 1_767_225_600_000_000_000  # 2026-01-01T00:00:00Z
RECEIVE_LATENCY_NS = 1_000_000  # log time = stamp + 1 ms
SEED = 20251105
# Noise (1 sigma) and resolution (power of two, so quantised values are exact doubles).
ACCEL_NOISE = 0.02  # m/s^2
ACCEL_LSB = 2.0**-8
GYRO_NOISE = 5e-4  # rad/s
GYRO_LSB = 2.0**-14
DEFLECTION_NOISE = 2e-6  # m
DEFLECTION_LSB = 2.0**-20
RATE_NOISE = 5e-5  # m/s
RATE_LSB = 2.0**-18
SPEED_NOISE = 0.01  # m/s
SPEED_LSB = 2.0**-10

F64 = npt.NDArray[np.float64]


@dataclass(frozen=True)
class Wheelset:
    id: str
    bogie: str
    position_m: float
    static_load_left_n: float
    static_load_right_n: float


@dataclass(frozen=True)
class Vehicle:
    name: str
    wheelset_mass_kg: float
    spring_spacing_m: float
    kz_n_per_m: float
    ky_n_per_m: float
    wheelsets: tuple[Wheelset, ...]


def read_vehicle(path: Path) -> Vehicle:
    """The few vehicle values this script needs, straight from the YAML file."""
    data = yaml.safe_load(path.read_text(encoding="utf-8"))
    block = data.get("/**") or data["wr_force_monitor"]
    v = block["ros__parameters"]["vehicle"]
    primary = v["primary"]
    wheelsets = tuple(
        Wheelset(
            ws_id,
            str(v["wheelsets"][ws_id]["bogie"]),
            float(v["wheelsets"][ws_id]["position_m"]),
            float(v["wheelsets"][ws_id]["static_spring_load_left_n"]),
            float(v["wheelsets"][ws_id]["static_spring_load_right_n"]),
        )
        for ws_id in v["wheelset_ids"]
    )
    return Vehicle(
        str(v["name"]),
        float(v["wheelset_mass_kg"]),
        float(primary["spring_spacing_m"]),
        float(primary["kz_n_per_m"]),
        float(primary["ky_n_per_m"]),
        wheelsets,
    )


def track_at(s: F64) -> tuple[F64, F64]:
    """Signed curvature [1/m] (left curve > 0) and signed cant angle [rad] at chainage s."""
    kappa_arc = 1.0 / RADIUS_M
    phi_arc = -math.asin(CANT_M / RAIL_CENTRE_DISTANCE_M)  # right rail raised: negative
    fraction = np.zeros_like(s)
    start = 0.0
    previous = 0.0
    for kind, length in SECTIONS:
        inside = (s >= start) & (s < start + length)
        if kind == "arc":
            fraction[inside] = 1.0
            previous = 1.0
        elif kind == "clothoid":
            ramp = (s[inside] - start) / length
            fraction[inside] = ramp if previous == 0.0 else 1.0 - ramp
            previous = 1.0 - previous
        start += length
    return kappa_arc * fraction, phi_arc * fraction


def heading_at(s: F64) -> F64:
    """Heading [rad] = integral of curvature over chainage (trapezoid on a fine grid)."""
    grid = np.linspace(min(float(s.min()), 0.0), float(s.max()), 20001)
    kappa, _ = track_at(grid)
    integral = np.concatenate([[0.0], np.cumsum(0.5 * (kappa[1:] + kappa[:-1]) * np.diff(grid))])
    heading: F64 = np.interp(s, grid, integral)
    return heading


def quantise(x: F64, lsb: float) -> F64:
    return np.round(x / lsb) * lsb


@dataclass(frozen=True)
class Signals:
    """Everything the sensors read, sampled on the common time axis."""

    time_s: F64
    speed: F64
    axlebox: dict[str, tuple[F64, F64, F64]]  # ws -> f_x, f_y, f_z (track/axle-box frame)
    deflection: dict[str, F64]  # ws -> (n, 4): dz_L, dz_R, dy_L, dy_R
    deflection_rate: dict[str, F64]
    bogie: dict[str, dict[str, F64]]  # bogie -> yaw_rate, roll_rate, roll, heading, f_y, f_z


def simulate(vehicle: Vehicle) -> Signals:
    speed = SPEED_KMH / 3.6
    route = sum(length for _, length in SECTIONS)
    last = max(ws.position_m for ws in vehicle.wheelsets)
    n = math.floor((route + last) / speed * RATE_HZ) + 1
    time_s = np.arange(n) / RATE_HZ
    s_front = speed * time_s
    axlebox: dict[str, tuple[F64, F64, F64]] = {}
    deflection: dict[str, F64] = {}
    rates: dict[str, F64] = {}
    roll_rel: dict[str, F64] = {}
    for ws in vehicle.wheelsets:
        kappa, phi = track_at(s_front - ws.position_m)
        f_y = speed**2 * kappa * np.cos(phi) + GRAVITY * np.sin(phi)
        f_z = -(speed**2) * kappa * np.sin(phi) + GRAVITY * np.cos(phi)
        axlebox[ws.id] = (np.zeros(n), f_y, f_z)
        sprung_mass = (ws.static_load_left_n + ws.static_load_right_n) / GRAVITY
        d_load_left = -sprung_mass * f_y * BODY_CG_HEIGHT_ABOVE_SPRINGS_M / vehicle.spring_spacing_m
        scale = f_z / GRAVITY - 1.0
        dz_left = (ws.static_load_left_n * scale + d_load_left) / vehicle.kz_n_per_m
        dz_right = (ws.static_load_right_n * scale - d_load_left) / vehicle.kz_n_per_m
        dy = -sprung_mass * f_y / (2.0 * vehicle.ky_n_per_m)
        values = np.column_stack([dz_left, dz_right, dy, dy])
        deflection[ws.id] = values
        rates[ws.id] = np.gradient(values, time_s, axis=0)
        roll_rel[ws.id] = (dz_right - dz_left) / vehicle.spring_spacing_m
    bogie: dict[str, dict[str, F64]] = {}
    for bogie_id in dict.fromkeys(ws.bogie for ws in vehicle.wheelsets):
        members = [ws for ws in vehicle.wheelsets if ws.bogie == bogie_id]
        centre = float(np.mean([ws.position_m for ws in members]))
        s = s_front - centre
        kappa, phi = track_at(s)
        rel = np.mean([roll_rel[ws.id] for ws in members], axis=0)
        roll = phi + rel
        f_y_track = speed**2 * kappa * np.cos(phi) + GRAVITY * np.sin(phi)
        f_z_track = -(speed**2) * kappa * np.sin(phi) + GRAVITY * np.cos(phi)
        bogie[bogie_id] = {
            "yaw_rate": speed * kappa,
            "roll_rate": np.gradient(roll, time_s),
            "roll": roll,
            "heading": heading_at(s),
            "f_y": f_y_track * np.cos(rel) + f_z_track * np.sin(rel),
            "f_z": -f_y_track * np.sin(rel) + f_z_track * np.cos(rel),
        }
    return Signals(time_s, np.full(n, speed), axlebox, deflection, rates, bogie)


def _quaternion(roll: float, yaw: float) -> tuple[float, float, float, float]:
    """x, y, z, w of yaw (about z) then roll (about the new x)."""
    cr, sr = math.cos(roll / 2), math.sin(roll / 2)
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    return (cy * sr, sy * sr, sy * cr, cy * cr)


def write_recording(vehicle: Vehicle, vehicle_file: str, output: Path) -> int:
    os.environ.setdefault("AMENT_PREFIX_PATH", sys.prefix)
    from geometry_msgs.msg import TwistStamped
    from sensor_msgs.msg import Imu, JointState

    from wr_force_monitor import __version__
    from wr_force_monitor.bag.qos import SENSOR_DATA_QOS
    from wr_force_monitor.bag.writer import BagWriter

    sig = simulate(vehicle)
    rng = np.random.default_rng(SEED)
    n = len(sig.time_s)

    def noisy(x: F64, sigma: float, lsb: float) -> list[float]:
        return [float(v) for v in quantise(x + rng.normal(0.0, sigma, size=x.shape), lsb)]

    imu_topics: dict[str, tuple[list[float], list[float], list[float]]] = {}
    for ws in vehicle.wheelsets:
        f_x, f_y, f_z = sig.axlebox[ws.id]
        for side in ("left", "right"):
            imu_topics[f"/{ws.id}/axlebox/{side}/imu"] = (
                noisy(f_x, ACCEL_NOISE, ACCEL_LSB),
                noisy(f_y, ACCEL_NOISE, ACCEL_LSB),
                noisy(f_z, ACCEL_NOISE, ACCEL_LSB),
            )
    joints = {
        ws.id: (
            np.asarray(
                quantise(
                    sig.deflection[ws.id] + rng.normal(0.0, DEFLECTION_NOISE, (n, 4)),
                    DEFLECTION_LSB,
                )
            ),
            np.asarray(
                quantise(sig.deflection_rate[ws.id] + rng.normal(0.0, RATE_NOISE, (n, 4)), RATE_LSB)
            ),
        )
        for ws in vehicle.wheelsets
    }
    bogies = {
        b: {
            "gyro": np.column_stack(
                [
                    quantise(v["roll_rate"] + rng.normal(0.0, GYRO_NOISE, n), GYRO_LSB),
                    quantise(rng.normal(0.0, GYRO_NOISE, n), GYRO_LSB),
                    quantise(v["yaw_rate"] + rng.normal(0.0, GYRO_NOISE, n), GYRO_LSB),
                ]
            ),
            "accel": np.column_stack(
                [
                    quantise(rng.normal(0.0, ACCEL_NOISE, n), ACCEL_LSB),
                    quantise(v["f_y"] + rng.normal(0.0, ACCEL_NOISE, n), ACCEL_LSB),
                    quantise(v["f_z"] + rng.normal(0.0, ACCEL_NOISE, n), ACCEL_LSB),
                ]
            ),
            "roll": v["roll"],
            "heading": v["heading"],
        }
        for b, v in sig.bogie.items()
    }
    speed = noisy(sig.speed, SPEED_NOISE, SPEED_LSB)
    route = ", ".join(f"{kind} {length:g} m" for kind, length in SECTIONS)
    metadata = {
        "scenario": {
            "name": "demo_curve",
            "description": (
                f"quasi-static pass of the six-wheelset tram at {SPEED_KMH:g} km/h through a "
                f"left-hand curve R = {RADIUS_M:g} m with {CANT_M * 1000:g} mm cant"
            ),
            "model": "quasi-static rigid body on primary springs (scripts/make_demo_recording.py)",
            "route_first_wheelset": route,
            "curve_direction": "left (curvature > 0); outer = right rail, raised by the cant",
            "speed_kmh": f"{SPEED_KMH:g}",
            "radius_m": f"{RADIUS_M:g}",
            "cant_m": f"{CANT_M:g}",
            "rate_hz": f"{RATE_HZ:g}",
            "start_chainage_m": "0.0",
            "start_time_ns": str(START_TIME_NS),
            "body_cg_height_above_springs_m": f"{BODY_CG_HEIGHT_ABOVE_SPRINGS_M:g}",
            "noise_seed": str(SEED),
            "vehicle_file": vehicle_file,
            "vehicle_name": vehicle.name,
        },
        "versions": {
            "wr_force_monitor": __version__,
            "python": platform.python_version(),
            "numpy": np.__version__,
        },
    }
    qos = {topic: SENSOR_DATA_QOS for topic in imu_topics}
    output.parent.mkdir(parents=True, exist_ok=True)
    count = 0
    with BagWriter(output, compression="zstd", metadata=metadata, qos=qos) as writer:
        for k in range(n):
            stamp_ns = START_TIME_NS + round(sig.time_s[k] * 1e9)
            sec, nanosec = divmod(stamp_ns, 1_000_000_000)
            log_ns = stamp_ns + RECEIVE_LATENCY_NS

            def header(msg: Any, frame_id: str, sec: int = sec, nanosec: int = nanosec) -> Any:
                msg.header.stamp.sec, msg.header.stamp.nanosec = sec, nanosec
                msg.header.frame_id = frame_id
                return msg

            for topic, (fx, fy, fz) in imu_topics.items():
                _, ws_id, _, side, _ = topic.split("/")
                m = header(Imu(), f"{ws_id}_axlebox_{side}")
                m.orientation_covariance[0] = -1.0  # REP-145: no orientation estimate
                m.angular_velocity_covariance[0] = -1.0  # accelerometer only
                m.linear_acceleration.x = fx[k]
                m.linear_acceleration.y = fy[k]
                m.linear_acceleration.z = fz[k]
                writer.write(topic, m, log_ns)
                count += 1
            for ws_id, (position, rate) in joints.items():
                j = header(JointState(), ws_id)
                j.name = ["left_vertical", "right_vertical", "left_lateral", "right_lateral"]
                j.position = [float(v) for v in position[k]]
                j.velocity = [float(v) for v in rate[k]]
                writer.write(f"/{ws_id}/primary/deflection", j, log_ns, None)
                count += 1
            for bogie_id, b in bogies.items():
                m = header(Imu(), bogie_id)
                qx, qy, qz, qw = _quaternion(float(b["roll"][k]), float(b["heading"][k]))
                m.orientation.x, m.orientation.y, m.orientation.z, m.orientation.w = qx, qy, qz, qw
                gyro, accel = b["gyro"][k], b["accel"][k]
                m.angular_velocity.x, m.angular_velocity.y, m.angular_velocity.z = (
                    float(gyro[0]),
                    float(gyro[1]),
                    float(gyro[2]),
                )
                m.linear_acceleration.x, m.linear_acceleration.y, m.linear_acceleration.z = (
                    float(accel[0]),
                    float(accel[1]),
                    float(accel[2]),
                )
                writer.write(f"/{bogie_id}/imu", m, log_ns)
                count += 1
            t = header(TwistStamped(), "base_link")
            t.twist.linear.x = speed[k]
            writer.write("/speed", t, log_ns)
            count += 1
    return count


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--output", type=Path, default=DEFAULT_OUTPUT)
    parser.add_argument("--vehicle", type=Path, default=DEFAULT_VEHICLE)
    args = parser.parse_args(argv)
    vehicle = read_vehicle(args.vehicle)
    try:
        shown = str(args.vehicle.resolve().relative_to(REPO))
    except ValueError:
        shown = str(args.vehicle)
    count = write_recording(vehicle, shown, args.output)
    size = args.output.stat().st_size
    print(f"wrote {args.output}: {count} messages, {size / 1e6:.2f} MB")
    return 0


if __name__ == "__main__":
    sys.exit(main())
