"""The topic and joint-name contract between the reference model, the node, replay and evaluation.

One home for the names on the wire (docs/interface.md): the reference model
(sim/) publishes the input and truth topics named here, the live node and the
offline readers subscribe to them, and evaluation reads the truth back. The
standard library only, so that every part may import it (sim/ included, which
never imports the estimator).

Input topics are patterns relative to the node's namespace; ``{ws}`` is the
wheelset id and ``{bogie}`` the bogie id (the parameter file's ``inputs.*``
keys override them).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Final, TypeVar

#: The node's name and its output namespace.
NODE_NAME: Final = "wr_force_monitor"
NODE_NAMESPACE: Final = f"/{NODE_NAME}"
DIAGNOSTICS_TOPIC: Final = "/diagnostics"

# -- inputs ----------------------------------------------------------------------
AXLEBOX_LEFT_IMU_TOPIC: Final = "{ws}/axlebox/left/imu"
AXLEBOX_RIGHT_IMU_TOPIC: Final = "{ws}/axlebox/right/imu"
DEFLECTION_TOPIC: Final = "{ws}/primary/deflection"
BOGIE_IMU_TOPIC: Final = "{bogie}/imu"
SPEED_TOPIC: Final = "speed"

#: Joint names of the primary-suspension deflection topic (sensor_msgs/JointState), in
#: the order the estimator takes them: dz_L, dz_R, dy_L, dy_R.
DEFLECTION_NAMES: Final = ("left_vertical", "right_vertical", "left_lateral", "right_lateral")


def topic(pattern: str, wheelset: str = "", bogie: str = "") -> str:
    """A topic pattern with ``{ws}`` and ``{bogie}`` filled in."""
    return pattern.replace("{ws}", wheelset).replace("{bogie}", bogie)


def resolve(name: str, namespace: str) -> str:
    """Resolve a relative topic name in ``namespace`` (absolute names stay)."""
    if name.startswith("/"):
        return name
    ns = namespace.rstrip("/")
    return f"{ns}/{name}" if ns else f"/{name}"


@dataclass(frozen=True)
class WheelsetTopics:
    """The resolved input topics of one wheelset."""

    left_imu: str
    right_imu: str
    deflection: str
    bogie_imu: str


def axlebox_imu_topic(wheelset_id: str, side: str, namespace: str = "/") -> str:
    """The default topic of a wheelset's ``left`` or ``right`` axle-box IMU."""
    pattern = AXLEBOX_LEFT_IMU_TOPIC if side == "left" else AXLEBOX_RIGHT_IMU_TOPIC
    return resolve(topic(pattern, wheelset_id), namespace)


def deflection_topic(wheelset_id: str, namespace: str = "/") -> str:
    """The default topic of a wheelset's primary-suspension deflections."""
    return resolve(topic(DEFLECTION_TOPIC, wheelset_id), namespace)


def bogie_imu_topic(bogie: str, namespace: str = "/") -> str:
    """The default topic of a bogie's IMU (yaw rate for the onboard curvature)."""
    return resolve(topic(BOGIE_IMU_TOPIC, bogie=bogie), namespace)


def speed_topic(namespace: str = "/") -> str:
    """The default topic of the vehicle speed (geometry_msgs/TwistStamped)."""
    return resolve(SPEED_TOPIC, namespace)


# -- outputs ----------------------------------------------------------------------
def wrench_topic(wheelset_id: str, side: str, namespace: str = NODE_NAMESPACE) -> str:
    return f"{namespace}/{wheelset_id}/{side}/contact_wrench"


def safety_topic(wheelset_id: str, namespace: str = NODE_NAMESPACE) -> str:
    return f"{namespace}/{wheelset_id}/safety"


def alarms_topic(namespace: str = NODE_NAMESPACE) -> str:
    return f"{namespace}/alarms"


def contact_frame(wheelset_id: str, side: str) -> str:
    return f"{wheelset_id}_{side}_contact"


#: A float or a numpy array: the wrench rules are plain arithmetic, elementwise.
F = TypeVar("F")


def rail_on_wheel_force(Q: F, Y: F, X: F) -> tuple[F, F, F]:
    """``(force.x, force.y, force.z)`` of a contact WrenchStamped from the forces *by the
    wheel on the rail* (docs/physics.md section 1): the reaction, so ``(-X, -Y, Q)``."""
    return -X, -Y, Q  # type: ignore[operator]


def wheel_on_rail_force(fx: F, fy: F, fz: F) -> tuple[F, F, F]:
    """The inverse of :func:`rail_on_wheel_force`: ``(Q, Y, X)`` from a wrench's force."""
    return fz, -fy, -fx  # type: ignore[operator]


def output_topics(wheelset_ids: list[str], namespace: str = NODE_NAMESPACE) -> list[str]:
    out: list[str] = []
    for wid in wheelset_ids:
        out += [wrench_topic(wid, "left", namespace), wrench_topic(wid, "right", namespace)]
        out.append(safety_topic(wid, namespace))
    return [*out, alarms_topic(namespace), DIAGNOSTICS_TOPIC]


# -- recordings -----------------------------------------------------------------------
#: MCAP metadata record of a recording's vehicle and where on the line it began
#: (docs/fleet.md): the node's recorder writes it into every file, the fleet analysis
#: reads it. Keys: the vehicle's name, the chainage [m] of the vehicle's reference point
#: (wheelset positions are measured behind it) at the file's first sample, the direction
#: of travel along the line's chainage.
RUN_METADATA: Final = "run"
RUN_VEHICLE_KEY: Final = "vehicle"
RUN_START_CHAINAGE_KEY: Final = "start_chainage_m"
RUN_DIRECTION_KEY: Final = "direction"
RUN_DIRECTIONS: Final = ("increasing", "decreasing")

# -- the reference model's truth ------------------------------------------------------
TRUTH_PREFIX: Final = "/truth"

#: Names of ``/truth/<ws>/track`` (sensor_msgs/JointState used as a named vector).
TRACK_NAMES: Final = (
    "chainage_m",
    "curvature_1_per_m",
    "cant_angle_rad",
    "cant_m",
    "section",
    "speed_m_s",
)
#: Codes of the ``section`` entry of ``/truth/<ws>/track``.
SECTION_TANGENT: Final = 0
SECTION_TRANSITION: Final = 1
SECTION_ARC: Final = 2

#: Names of ``/truth/<body>/state``: position and roll-pitch-yaw relative to the track.
BODY_STATE_NAMES: Final = ("x", "y", "z", "roll", "pitch", "yaw")


def truth_wrench_topic(wheelset_id: str, side: str) -> str:
    """Force of the rail on the wheel, track frame (force.z = Q, force.y = -Y, force.x = -X)."""
    return f"{TRUTH_PREFIX}/{wheelset_id}/{side}/contact_wrench"


def truth_track_topic(wheelset_id: str) -> str:
    return f"{TRUTH_PREFIX}/{wheelset_id}/track"


def truth_detail_topic(wheelset_id: str) -> str:
    return f"{TRUTH_PREFIX}/{wheelset_id}/contact_detail"


def truth_state_topic(body: str) -> str:
    return f"{TRUTH_PREFIX}/{body}/state"
