"""Synthetic runs with truth whose relation to the estimator is known exactly.

Sensor signals follow a tangent - clothoid - arc - clothoid - tangent track
for two wheelsets of one bogie. The *truth* is a known distortion of what the
uncorrected estimator computes from those signals: known surrogate
corrections on H_out, Q_out, Q_in and a known creep-model split of H into
Y_out and Y_in (sum exact). A calibration must therefore recover the known
coefficients to rounding, and the calibrated estimate must agree 100 %.
Everything is seeded; nothing here depends on the reference model.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import yaml
from geometry_msgs.msg import TwistStamped, WrenchStamped
from sensor_msgs.msg import Imu, JointState

from wr_force_monitor.bag.writer import BagWriter
from wr_force_monitor.config.params import MonitorParams, load_params, original_mapping
from wr_force_monitor.core.surrogate import LinearModel
from wr_force_monitor.interface import NODE_NAME, TRACK_NAMES
from wr_force_monitor.offline.inputs import load_recording
from wr_force_monitor.offline.run import estimate_recording

REPO = Path(__file__).resolve().parents[2]
BASE_YAML = REPO / "config" / "ita_tram_paper.yaml"
G = 9.81
S0 = 1.5
RATE_HZ = 50.0
WHEELSETS = ("ws1", "ws2")

TRUE_LATERAL = LinearModel(("V2", "V2_over_R", "d"), (0.8, 30.0, -15.0))
TRUE_VERTICAL_OUTER = LinearModel(("V", "V_over_R", "d"), (20.0, 150.0, 8.0))
TRUE_VERTICAL_INNER = LinearModel(("V", "V_over_R", "d"), (-15.0, -100.0, -6.0))
TRUE_CREEP = LinearModel(
    ("1", "inv_R", "inv_R2", "R", "d", "V_d"), (-0.05, -8.0, 200.0, 1e-5, 0.001, 1e-5)
)


@dataclass(frozen=True)
class Scenario:
    name: str
    speed_kmh: float
    radius_m: float
    cant_mm: float
    left: bool = True  # curve to the left (kappa > 0)
    tangent_m: float = 15.0
    transition_m: float = 15.0
    arc_m: float = 20.0


#: V, R, cant vary so every basis term of the base file can be fitted.
GRID = (
    Scenario("g15_300", 15.0, 300.0, 52.0),
    Scenario("g15_89", 15.0, 89.0, 0.0),
    Scenario("g25_300", 25.0, 300.0, 52.0, left=False),
    Scenario("g25_89", 25.0, 89.0, 0.0),
    Scenario("g20_240", 20.0, 240.0, 30.0),
)


def write_params(path: Path, *, wheelsets: Sequence[str] = WHEELSETS, **changes: Any) -> Path:
    """A copy of the base file (50 Hz) listing ``wheelsets`` of its tram (default: the two
    of one bogie), with ``changes`` merged at the top."""
    m = original_mapping(BASE_YAML)
    veh = m["vehicle"]
    veh["wheelset_ids"] = list(wheelsets)
    veh["wheelsets"] = {w: veh["wheelsets"][w] for w in wheelsets}
    m["inputs"]["nominal_rate_hz"] = RATE_HZ
    for key, value in changes.items():
        m[key] = {**m.get(key, {}), **value}
    path.write_text(yaml.safe_dump({NODE_NAME: {"ros__parameters": m}}, sort_keys=False))
    return path


def track_at(sc: Scenario, s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(curvature, cant_m on the outer rail, section code) at chainage s."""
    a = sc.tangent_m
    b = a + sc.transition_m
    c = b + sc.arc_m
    d = c + sc.transition_m
    ramp = np.clip((s - a) / sc.transition_m, 0.0, 1.0) - np.clip(
        (s - c) / sc.transition_m, 0.0, 1.0
    )
    sign = 1.0 if sc.left else -1.0
    kappa = sign * ramp / sc.radius_m
    cant = ramp * sc.cant_mm / 1000.0
    section = np.where((s < a) | (s >= d), 0.0, np.where((s >= b) & (s < c), 2.0, 1.0))
    return kappa, cant, section


def _stamp(msg: Any, t_ns: int, frame: str) -> None:
    msg.header.stamp.sec = t_ns // 1_000_000_000
    msg.header.stamp.nanosec = t_ns % 1_000_000_000
    msg.header.frame_id = frame


def _imu(t_ns: int, frame: str, acc: tuple[float, float, float], yaw: float = 0.0) -> Imu:
    m = Imu()
    _stamp(m, t_ns, frame)
    m.linear_acceleration.x, m.linear_acceleration.y, m.linear_acceleration.z = acc
    m.angular_velocity.z = yaw
    return m


def _wrench(t_ns: int, frame: str, fy: float, fz: float) -> WrenchStamped:
    m = WrenchStamped()
    _stamp(m, t_ns, frame)
    m.wrench.force.y, m.wrench.force.z = fy, fz
    return m


def _joint(t_ns: int, frame: str, names: list[str], values: list[float]) -> JointState:
    m = JointState()
    _stamp(m, t_ns, frame)
    m.name = names
    m.position = values
    return m


T0_NS = 1_000_000_000_000


def sensor_messages(
    sc: Scenario, params: MonitorParams, seed: int = 0
) -> tuple[list[tuple[str, Any, int]], dict[str, dict[str, np.ndarray]]]:
    """Sensor messages of a run and the true track per wheelset (chainage, kappa, cant, section)."""
    rng = np.random.default_rng(seed)
    v = sc.speed_kmh / 3.6
    length = 2 * sc.tangent_m + 2 * sc.transition_m + sc.arc_m
    n = int((length - 3.0) / v * RATE_HZ)
    t = np.arange(n) / RATE_HZ
    msgs: list[tuple[str, Any, int]] = []
    track: dict[str, dict[str, np.ndarray]] = {}
    veh = params.vehicle
    per_ws = {}
    for wid in WHEELSETS:
        ws = veh.wheelset(wid)
        s = 3.0 + v * t - ws.position_m + 1.8
        kappa, cant, section = track_at(sc, s)
        phi = -np.sign(kappa) * np.arcsin(cant / S0)  # outer rail raised
        a_unc = v**2 * np.abs(kappa) - G * cant / S0
        wobble = 0.05 * np.sin(2 * np.pi * 1.3 * t + rng.uniform(0, 6))
        f_y = v**2 * kappa * np.cos(phi) + G * np.sin(phi) + wobble
        f_z = -(v**2) * kappa * np.sin(phi) + G * np.cos(phi) + 0.1 * np.sin(2 * np.pi * 3.1 * t)
        out = -np.sign(kappa)  # outwards along y
        dy = out * 4000.0 * a_unc / 5.0e6 + 1e-5 * np.sin(2 * np.pi * 0.7 * t)
        dz_out = 3000.0 * a_unc / 1.2e6
        dz_L = np.where(kappa < 0, dz_out, -dz_out) + 2e-5 * np.sin(2 * np.pi * 2.0 * t)
        dz_R = -dz_L + 1e-5 * np.cos(2 * np.pi * 1.1 * t)
        per_ws[wid] = (f_y, f_z, dz_L, dz_R, dy, dy * 1.05)
        track[wid] = {
            "chainage_m": s,
            "curvature": kappa,
            "cant_m": cant,
            "cant_angle": phi,
            "section": section,
        }
    names = ["left_vertical", "right_vertical", "left_lateral", "right_lateral"]
    kappa_bogie = 0.5 * (track["ws1"]["curvature"] + track["ws2"]["curvature"])
    for i in range(n):
        t_ns = T0_NS + round(t[i] * 1e9)
        for wid in WHEELSETS:
            f_y, f_z, dz_L, dz_R, dy_L, dy_R = per_ws[wid]
            acc = (0.0, float(f_y[i]), float(f_z[i]))
            msgs.append((f"/{wid}/axlebox/left/imu", _imu(t_ns, f"{wid}_axlebox_left", acc), t_ns))
            msgs.append(
                (f"/{wid}/axlebox/right/imu", _imu(t_ns, f"{wid}_axlebox_right", acc), t_ns)
            )
            vals = [float(dz_L[i]), float(dz_R[i]), float(dy_L[i]), float(dy_R[i])]
            msgs.append((f"/{wid}/primary/deflection", _joint(t_ns, wid, names, vals), t_ns))
        msgs.append(
            ("/bogie1/imu", _imu(t_ns, "bogie1", (0.0, 0.0, G), v * float(kappa_bogie[i])), t_ns)
        )
        sp = TwistStamped()
        _stamp(sp, t_ns, "base_link")
        sp.twist.linear.x = v
        msgs.append(("/speed", sp, t_ns))
    return msgs, track


def _write(
    path: Path, msgs: list[tuple[str, Any, int]], metadata: dict[str, str] | None = None
) -> None:
    with BagWriter(path, compression="none", metadata={"scenario": metadata or {}}) as w:
        for topic, msg, t_ns in msgs:
            w.write(topic, msg, t_ns)


def make_run(
    sc: Scenario, params: MonitorParams, directory: Path, *, with_truth: bool = True, seed: int = 0
) -> Path:
    """Write ``<directory>/<name>.mcap`` with sensor topics and (optionally) the known truth."""
    return write_run(sc, params, directory / f"{sc.name}.mcap", with_truth=with_truth, seed=seed)


def write_run(
    sc: Scenario, params: MonitorParams, path: Path, *, with_truth: bool = True, seed: int = 0
) -> Path:
    """Write the run to ``path`` (any name)."""
    msgs, track = sensor_messages(sc, params, seed)
    _write(path, msgs)
    if not with_truth:
        return path
    rec = load_recording(path, params)
    est = estimate_recording(params, rec)
    truth_msgs: list[tuple[str, Any, int]] = []
    for wid in WHEELSETS:
        e = est[wid]
        right = np.asarray(e.outer_is_right)
        sgn = np.where(right, -1.0, 1.0)
        args = (e.speed_kmh, e.radius_m, e.deficiency_mm)
        w = e.weight
        H_out = sgn * e.H_unc + w * TRUE_LATERAL.evaluate(*args)
        Q_out = np.where(right, e.Q_R_unc, e.Q_L_unc) + w * TRUE_VERTICAL_OUTER.evaluate(*args)
        Q_in = np.where(right, e.Q_L_unc, e.Q_R_unc) + w * TRUE_VERTICAL_INNER.evaluate(*args)
        share_in = Q_in / (Q_out + Q_in)
        Y_in = w * w * Q_in * TRUE_CREEP.evaluate(*args) + (1.0 - w) * H_out * share_in
        Y_out = H_out - Y_in
        Q_L, Q_R = np.where(right, Q_in, Q_out), np.where(right, Q_out, Q_in)
        Y_L = sgn * np.where(right, Y_in, Y_out)
        Y_R = sgn * np.where(right, Y_out, Y_in)
        tr = track[wid]
        stamps = rec.stamp_ns[wid]
        fields = list(TRACK_NAMES)
        for i, t_ns in enumerate(stamps.tolist()):
            truth_msgs.append(
                (
                    f"/truth/{wid}/left/contact_wrench",
                    _wrench(t_ns, f"{wid}_left", -float(Y_L[i]), float(Q_L[i])),
                    t_ns,
                )
            )
            truth_msgs.append(
                (
                    f"/truth/{wid}/right/contact_wrench",
                    _wrench(t_ns, f"{wid}_right", -float(Y_R[i]), float(Q_R[i])),
                    t_ns,
                )
            )
            vals = [
                float(tr["chainage_m"][i]),
                float(tr["curvature"][i]),
                float(tr["cant_angle"][i]),
                float(-np.sign(tr["curvature"][i]) * tr["cant_m"][i]),
                float(tr["section"][i]),
                sc.speed_kmh / 3.6,
            ]
            truth_msgs.append((f"/truth/{wid}/track", _joint(t_ns, wid, fields, vals), t_ns))
    meta = {
        "name": sc.name,
        "speed_kmh": str(sc.speed_kmh),
        "radius_m": str(sc.radius_m),
        "cant_mm": str(sc.cant_mm),
    }
    _write(path, msgs + truth_msgs, meta)
    return path


def make_grid(
    directory: Path, params_path: Path, scenarios: tuple[Scenario, ...] = GRID
) -> list[Path]:
    params = load_params(params_path)
    return [make_run(sc, params, directory) for sc in scenarios]


def rel_close(a: float, b: float, tol: float = 1e-6) -> bool:
    return math.isclose(a, b, rel_tol=tol, abs_tol=tol)
