"""The node's output messages, shared by the live node and replay (topics: interface.py).

- contact wrench (geometry_msgs/WrenchStamped), frame ``<ws>_<side>_contact``:
  the force of the rail on the wheel, force.z = Q, force.y = -Y (the estimator
  gives the forces of the wheel on the rail);
- safety vector (sensor_msgs/JointState used as a stamped named vector):
  ``name`` = :data:`SAFETY_FIELDS`, ``position`` = their values, no velocity or
  effort. A numeric type keeps an hour of it cheap to record and to read back
  vectorised (:func:`wr_force_monitor.bag.series.read_bag_series`);
- alarm status (diagnostic_msgs/DiagnosticStatus) with a human sentence and
  the numbers as KeyValues, one per wheelset.

Each value exists twice, once per sample (:func:`safety_values`, the node) and
per array (:func:`safety_columns`, replay); tests hold them equal.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from typing import NamedTuple

import numpy as np
import numpy.typing as npt

from wr_force_monitor.config.params import MonitorParams
from wr_force_monitor.core.estimator import SampleEstimate, WheelsetEstimate
from wr_force_monitor.core.offsets import (
    OFFSET_CHANNELS,
    OFFSET_UNITS,
    ZeroingParams,
    beyond_limits,
)
from wr_force_monitor.core.safety import (
    ERROR,
    OK,
    STALE,
    WARN,
    Criterion,
    SafetyParams,
    WheelsetLimits,
)
from wr_force_monitor.core.track import is_canted, is_canted_scalar

FloatArray = npt.NDArray[np.float64]
ArrayLike = npt.ArrayLike

LEVEL_NAMES = ("OK", "WARN", "ERROR", "STALE")
#: A DiagnosticStatus before its name and hardware id: (level, message, key values).
StatusFields = tuple[int, str, list[tuple[str, str]]]

#: Curve classification of the safety vector's ``curve`` entry.
CURVE_TANGENT = 0  # |kappa| below 1 / corrections.full_weight_radius_m (incl. very large radii)
CURVE_LARGE_RADIUS = 1  # a curve with R >= safety.yq_radius_boundary_m
CURVE_SMALL_RADIUS = 2  # R < safety.yq_radius_boundary_m (the higher Y/Q limit)


class SafetyField(NamedTuple):
    """One entry of the safety vector: its name, its value per sample and per array.

    ``sample`` is an expression over the names of :func:`safety_values` (``e``
    the :class:`SampleEstimate`, ``s`` its safety sample, ``limits``,
    ``safety``, ``curvature``, ``cant_angle``, ``curve``, ``canted``,
    ``h_out``, ``q_l_unc``, ``q_r_unc``, ``nan``); the expressions of all fields
    are compiled into that one function (the node's hot path: one tuple, no call
    per value). ``array`` takes the :class:`Batch` of :func:`safety_columns`.
    """

    name: str
    sample: str
    array: Callable[[Batch], ArrayLike]


class Batch(NamedTuple):
    """What the per-array getters of :data:`SAFETY_TABLE` read."""

    e: WheelsetEstimate
    curvature: FloatArray
    cant_angle: FloatArray
    curve: npt.NDArray[np.int64]
    canted: npt.NDArray[np.bool_]
    limits: WheelsetLimits
    safety: SafetyParams


def _yq_unc(y: FloatArray, q: FloatArray) -> FloatArray:
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(q > 0.0, y / q, np.nan)


#: The safety vector (docs/ros-node.md, "The safety vector"): one row per field.
SAFETY_TABLE: tuple[SafetyField, ...] = (
    SafetyField("Q_L", "e.Q_L", lambda b: b.e.Q_L),
    SafetyField("Q_R", "e.Q_R", lambda b: b.e.Q_R),
    SafetyField("Y_L", "e.Y_L", lambda b: b.e.Y_L),
    SafetyField("Y_R", "e.Y_R", lambda b: b.e.Y_R),
    SafetyField("H", "e.H", lambda b: b.e.H),
    SafetyField("H_out", "h_out", lambda b: b.e.H_out),
    SafetyField("yq_L", "s.yq_L", lambda b: b.e.safety.yq_L),
    SafetyField("yq_R", "s.yq_R", lambda b: b.e.safety.yq_R),
    SafetyField("yq_mean_L", "s.yq_mean_L", lambda b: b.e.safety.yq_mean_L),
    SafetyField("yq_mean_R", "s.yq_mean_R", lambda b: b.e.safety.yq_mean_R),
    SafetyField("yq_limit", "s.yq_limit", lambda b: b.e.safety.yq_limit),
    SafetyField("nadal_limit", "limits.nadal", lambda b: b.limits.nadal),
    SafetyField("dq_q_L", "s.unloading_L", lambda b: b.e.safety.unloading_L),
    SafetyField("dq_q_R", "s.unloading_R", lambda b: b.e.safety.unloading_R),
    SafetyField("dq_q_mean_L", "s.unloading_mean_L", lambda b: b.e.safety.unloading_mean_L),
    SafetyField("dq_q_mean_R", "s.unloading_mean_R", lambda b: b.e.safety.unloading_mean_R),
    SafetyField("unloading_limit", "safety.unloading_limit", lambda b: b.safety.unloading_limit),
    SafetyField("H_mean", "s.H_mean", lambda b: b.e.safety.H_mean),
    SafetyField("prudhomme_limit_n", "limits.prudhomme_n", lambda b: b.limits.prudhomme_n),
    SafetyField("flange_climb_s_L", "s.flange_climb_s_L", lambda b: b.e.safety.flange_climb_s_L),
    SafetyField("flange_climb_s_R", "s.flange_climb_s_R", lambda b: b.e.safety.flange_climb_s_R),
    SafetyField("level", "float(s.level)", lambda b: b.e.safety.level),
    SafetyField("worst", "float(s.worst)", lambda b: b.e.safety.worst),
    SafetyField("curve", "float(curve)", lambda b: b.curve),
    SafetyField("outer_is_right", "1.0 if e.outer_is_right else 0.0", lambda b: b.e.outer_is_right),
    SafetyField("canted", "1.0 if canted else 0.0", lambda b: b.canted),
    SafetyField("curvature_1_per_m", "curvature", lambda b: b.curvature),
    SafetyField("cant_angle_rad", "cant_angle", lambda b: b.cant_angle),
    SafetyField("radius_m", "e.radius_m", lambda b: b.e.radius_m),
    SafetyField("deficiency_mm", "e.deficiency_mm", lambda b: b.e.deficiency_mm),
    SafetyField("speed_kmh", "e.speed_kmh", lambda b: b.e.speed_kmh),
    SafetyField("correction_weight", "e.weight", lambda b: b.e.weight),
    SafetyField("distance_m", "e.distance_m", lambda b: b.e.distance_m),
    SafetyField("Q_L_unc", "q_l_unc", lambda b: b.e.Q_L_unc),
    SafetyField("Q_R_unc", "q_r_unc", lambda b: b.e.Q_R_unc),
    SafetyField("Y_L_unc", "e.Y_L_unc", lambda b: b.e.Y_L_unc),
    SafetyField("Y_R_unc", "e.Y_R_unc", lambda b: b.e.Y_R_unc),
    SafetyField("H_unc", "e.H_unc", lambda b: b.e.H_unc),
    SafetyField(
        "yq_L_unc",
        "e.Y_L_unc / q_l_unc if q_l_unc > 0.0 else nan",
        lambda b: _yq_unc(b.e.Y_L_unc, b.e.Q_L_unc),
    ),
    SafetyField(
        "yq_R_unc",
        "-e.Y_R_unc / q_r_unc if q_r_unc > 0.0 else nan",
        lambda b: _yq_unc(-b.e.Y_R_unc, b.e.Q_R_unc),
    ),
    # the sensor offsets subtracted (core.offsets; 0 before the zeroing has enough samples)
    SafetyField("offset_dy_L_m", "e.offsets[0]", lambda b: b.e.offsets[:, 0]),
    SafetyField("offset_dy_R_m", "e.offsets[1]", lambda b: b.e.offsets[:, 1]),
    SafetyField("offset_f_y_m_s2", "e.offsets[2]", lambda b: b.e.offsets[:, 2]),
    SafetyField("offset_f_z_m_s2", "e.offsets[3]", lambda b: b.e.offsets[:, 3]),
    # standard uncertainties (k = 1) of the corrected values above (core.uncertainty)
    SafetyField("u_Q_L", "e.u_Q_L", lambda b: b.e.u_Q_L),
    SafetyField("u_Q_R", "e.u_Q_R", lambda b: b.e.u_Q_R),
    SafetyField("u_Y_L", "e.u_Y_L", lambda b: b.e.u_Y_L),
    SafetyField("u_Y_R", "e.u_Y_R", lambda b: b.e.u_Y_R),
    SafetyField("u_H", "e.u_H", lambda b: b.e.u_H),
    SafetyField("u_yq_L", "e.u_yq_L", lambda b: b.e.u_yq_L),
    SafetyField("u_yq_R", "e.u_yq_R", lambda b: b.e.u_yq_R),
    # the track-roughness indicator that picks the uncertainty's rough classes
    SafetyField("track_roughness_m_s2", "e.roughness", lambda b: b.e.roughness),
)
#: The safety-vector fields of the offsets, in the order of core.offsets.OFFSET_CHANNELS.
OFFSET_FIELDS: tuple[str, ...] = (
    "offset_dy_L_m",
    "offset_dy_R_m",
    "offset_f_y_m_s2",
    "offset_f_z_m_s2",
)
SAFETY_FIELDS: tuple[str, ...] = tuple(f.name for f in SAFETY_TABLE)
FIELD_INDEX = {name: i for i, name in enumerate(SAFETY_FIELDS)}

_SAMPLE_ARGS = "e, s, limits, safety, curvature, cant_angle, curve, canted, h_out, q_l_unc, q_r_unc"
#: Every field's per-sample expression, compiled once into one function returning the tuple.
_sample_vector: Callable[..., tuple[float, ...]] = eval(
    compile(
        f"lambda {_SAMPLE_ARGS}: ({', '.join(f.sample for f in SAFETY_TABLE)},)",
        "<wr_force_monitor.outputs.SAFETY_TABLE>",
        "eval",
    ),
    {"nan": math.nan, "float": float},
)


# -- classification ------------------------------------------------------------
def curve_class(curvature: float, full_weight_radius_m: float, safety: SafetyParams) -> int:
    k = abs(curvature)
    if k > 1.0 / safety.yq_radius_boundary_m:
        return CURVE_SMALL_RADIUS
    return CURVE_LARGE_RADIUS if k >= 1.0 / full_weight_radius_m else CURVE_TANGENT


def curve_classes(
    curvature: FloatArray, full_weight_radius_m: float, safety: SafetyParams
) -> npt.NDArray[np.int64]:
    """:func:`curve_class` of an array."""
    k = np.abs(np.asarray(curvature, dtype=np.float64))
    return np.where(
        k > 1.0 / safety.yq_radius_boundary_m,
        CURVE_SMALL_RADIUS,
        np.where(k >= 1.0 / full_weight_radius_m, CURVE_LARGE_RADIUS, CURVE_TANGENT),
    )


def safety_values(
    e: SampleEstimate,
    curvature: float,
    cant_angle: float,
    limits: WheelsetLimits,
    safety: SafetyParams,
    params: MonitorParams,
) -> tuple[float, ...]:
    """The safety vector of one sample, in the order of :data:`SAFETY_FIELDS`."""
    curve = curve_class(curvature, params.estimator.corrections.full_weight_radius_m, safety)
    canted = is_canted_scalar(
        cant_angle,
        params.vehicle.rail_centre_distance_m,
        params.estimator.distribution.canted_threshold_mm,
    )
    return _sample_vector(
        e,
        e.safety,
        limits,
        safety,
        curvature,
        cant_angle,
        curve,
        canted,
        -e.H if e.outer_is_right else e.H,
        e.Q_L_unc,
        e.Q_R_unc,
    )


def safety_columns(
    e: WheelsetEstimate,
    curvature: FloatArray,
    cant_angle: FloatArray,
    limits: WheelsetLimits,
    safety: SafetyParams,
    params: MonitorParams,
) -> FloatArray:
    """(n, len(SAFETY_FIELDS)) safety vectors of a batch estimate."""
    kappa = np.asarray(curvature, dtype=np.float64)
    phi = np.asarray(cant_angle, dtype=np.float64)
    b = Batch(
        e,
        kappa,
        phi,
        curve_classes(kappa, params.estimator.corrections.full_weight_radius_m, safety),
        is_canted(
            phi,
            params.vehicle.rail_centre_distance_m,
            params.estimator.distribution.canted_threshold_mm,
        ),
        limits,
        safety,
    )
    n = e.t_s.shape[0]
    out = np.empty((n, len(SAFETY_TABLE)), dtype=np.float64)
    for j, f in enumerate(SAFETY_TABLE):
        out[:, j] = f.array(b)  # scalars (limits) broadcast down the column
    return out


def wrench_values(Q: float, Y: float) -> tuple[float, float, float, float, float, float]:
    """Force of the rail on the wheel (x, y, z) and torque: force.y = -Y, force.z = Q.

    :func:`~wr_force_monitor.interface.rail_on_wheel_force` written out for the live
    node's hot path (two per sample; tested equal); X is not estimated: 0.
    """
    return (0.0, -Y, Q, 0.0, 0.0, 0.0)


# -- alarm sentences -------------------------------------------------------------
def _f(x: float, digits: int = 2) -> str:
    return f"{x:.{digits}f}" if math.isfinite(x) else "n/a"


def alarm_sentence(
    wheelset_id: str, v: Mapping[str, float], safety: SafetyParams, level: int
) -> str:
    """One human sentence for the worst criterion, e.g. ``ws1 right Y/Q 0.93 > 0.80 over 2 m``."""
    worst = Criterion(int(v["worst"])).label
    over = f" over {safety.window_length_m:g} m"
    wf = safety.warn_fraction
    side = "left" if worst.endswith("_left") else "right"
    sfx = "L" if side == "left" else "R"
    if worst.startswith("yq_"):
        what, value, limit, tail = f"{side} Y/Q", v[f"yq_mean_{sfx}"], v["yq_limit"], over
    elif worst.startswith("flange_climb_"):
        what, value, limit = f"{side} flange climb Y/Q", v[f"yq_{sfx}"], v["nadal_limit"]
        tail = f" (Nadal) for {_f(v[f'flange_climb_s_{sfx}'], 3)} s"
    elif worst.startswith("unloading_"):
        what, value, limit, tail = f"{side} dQ/Q", v[f"dq_q_mean_{sfx}"], v["unloading_limit"], over
    elif worst == "track_shift":
        what, value, limit = "H", abs(v["H_mean"]) / 1000.0, v["prudhomme_limit_n"] / 1000.0
        tail = f" kN (Prud'homme){over}"
    else:  # wheel_lift
        q = min(v["Q_L"], v["Q_R"])
        lifted = "left" if v["Q_L"] <= v["Q_R"] else "right"
        if level == ERROR:
            return f"{wheelset_id} {lifted} wheel lifted: Q {_f(q / 1000.0, 1)} kN <= 0"
        return f"{wheelset_id} OK: lowest wheel load {_f(q / 1000.0, 1)} kN"
    if level == ERROR:
        cmp = ">" if value > limit else "clearing, <"
        return f"{wheelset_id} {what} {_f(value)} {cmp} {_f(limit)}{tail}"
    if level == WARN:
        thr = limit if worst.startswith("flange_climb_") else wf * limit
        cmp = ">=" if value >= thr else "clearing, <"
        return f"{wheelset_id} {what} {_f(value)} {cmp} {_f(thr)} (limit {_f(limit)}){tail}"
    share = value / limit * 100.0 if limit else math.nan
    return f"{wheelset_id} OK: worst {what} {_f(value)}, {_f(share, 0)} % of {_f(limit)}{tail}"


ALARM_KEYS = (
    "yq_mean_L",
    "yq_mean_R",
    "yq_limit",
    "yq_L",
    "yq_R",
    "nadal_limit",
    "flange_climb_s_L",
    "flange_climb_s_R",
    "dq_q_mean_L",
    "dq_q_mean_R",
    "unloading_limit",
    "H_mean",
    "prudhomme_limit_n",
    "Q_L",
    "Q_R",
    "speed_kmh",
    "radius_m",
    "distance_m",
)


def status_fields(
    wheelset_id: str, values: Mapping[str, float], safety: SafetyParams, stamp_ns: int
) -> StatusFields:
    """(level, message, key values) of a wheelset's alarm status."""
    level = int(values["level"])
    keys: list[tuple[str, str]] = [
        ("level", LEVEL_NAMES[level]),
        ("worst", Criterion(int(values["worst"])).label),
        ("stamp_ns", str(stamp_ns)),
    ]
    keys += [(k, f"{values[k]:.6g}") for k in ALARM_KEYS]
    return level, alarm_sentence(wheelset_id, values, safety, level), keys


def stale_fields(
    wheelset_id: str,
    age_s: float | None,
    missing: tuple[str, ...],
    refused: tuple[str, ...] = (),
) -> tuple[int, str, list[tuple[str, str]]]:
    """The STALE status; ``refused``: the inputs' recent refusals (``label reason``)."""
    since = "since start" if age_s is None else f"for {age_s:.2f} s"
    what = f" (missing: {', '.join(missing)})" if missing else ""
    why = f"; refused: {'; '.join(refused)}" if refused else ""
    msg = f"{wheelset_id} STALE: no complete input sample {since}{what}{why}"
    keys = [("level", "STALE"), ("missing", ",".join(missing))]
    if age_s is not None:
        keys.append(("age_s", f"{age_s:.3f}"))
    return STALE, msg, keys


def status_name(wheelset_id: str) -> str:
    return f"wr_force_monitor: {wheelset_id}"


def offset_status_name(wheelset_id: str) -> str:
    return f"wr_force_monitor: {wheelset_id} sensor offsets"


def _offset_text(channel: int, value: float) -> str:
    """``dy_L 0.80 mm`` / ``f_y 0.050 m/s^2``: deflections in mm, accelerations in m/s^2."""
    if OFFSET_UNITS[channel] == "m":
        return f"{OFFSET_CHANNELS[channel]} {_f(value * 1000.0)} mm"
    return f"{OFFSET_CHANNELS[channel]} {_f(value, 3)} {OFFSET_UNITS[channel]}"


def offset_fields(estimate: tuple[float, ...], zeroing: ZeroingParams) -> StatusFields:
    """The /diagnostics status of a wheelset's sensor-offset estimates (core.offsets).

    WARN when an estimate is beyond its limit (``zeroing.max_*``): a sensor or mounting
    fault, not a zero drift; the estimator then holds the applied offset at the limit.
    OK otherwise, also before the zeroing has had enough tangent track (NaN estimates).
    """
    est = tuple(float(e) for e in estimate)
    keys = [(k, f"{v:.6g}") for k, v in zip(OFFSET_FIELDS, est, strict=True)]
    if not zeroing.enabled:
        return OK, "sensor-offset zeroing off", keys
    beyond = beyond_limits(est, zeroing)
    if any(beyond):
        limits = zeroing.limits()
        bad = [
            f"{_offset_text(i, est[i])} beyond +-{_offset_text(i, limits[i]).split(' ', 1)[1]}"
            for i in range(len(OFFSET_CHANNELS))
            if beyond[i]
        ]
        return WARN, f"sensor offset beyond its limit (held there): {'; '.join(bad)}", keys
    if not any(math.isfinite(e) for e in est):
        return OK, "sensor offsets not yet zeroed (no tangent track at speed yet)", keys
    shown = ", ".join(_offset_text(i, est[i]) for i in range(len(OFFSET_CHANNELS)))
    return OK, f"sensor offsets within limits: {shown}", keys


def status_record(
    wheelset_id: str, fields: StatusFields, name: str | None = None
) -> tuple[int, str, str, str, list[tuple[str, str]]]:
    """A DiagnosticStatus as :class:`~wr_force_monitor.cdr.diagnostics.DiagnosticArrayEncoder`
    takes it: (level, name - ``wr_force_monitor: <ws>`` unless given -, message,
    hardware_id = the wheelset, key values)."""
    level, message, keys = fields
    return level, name or status_name(wheelset_id), message, wheelset_id, keys


__all__ = [
    "ALARM_KEYS",
    "ERROR",
    "LEVEL_NAMES",
    "OK",
    "SAFETY_FIELDS",
    "STALE",
    "WARN",
]
