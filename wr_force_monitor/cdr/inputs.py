"""The few fields the node needs, read straight from serialized input messages.

rclpy's deserialization builds a full Python message (an Imu takes tens of
microseconds); the node needs a stamp and a handful of float64 values. These
readers take the CDR bytes a raw subscription delivers (XCDR1 little-endian
plain CDR, what rmw writes; :func:`~wr_force_monitor.cdr.encapsulation.is_plain_little_endian`
is the rule, so a parameter list ``PL_CDR_LE`` is not read at plain offsets) and
return plain values, or None for anything unexpected (big endian, parameter
list, truncated, odd layout), in which case the caller deserializes with rclpy.
Offsets follow the alignment rule of :mod:`wr_force_monitor.cdr.cursor`.
Tests compare them with rclpy on many messages.

:class:`JointStateReader` is the deflection topic's reader for the live node: a
topic's frame_id and joint names repeat in every message, so their bytes are
compared with the last message's (one C call) instead of decoded each time.
"""

from __future__ import annotations

import struct
from typing import Final

from wr_force_monitor.cdr.cursor import align as _align
from wr_force_monitor.cdr.encapsulation import HEADER_SIZE, XCDR1_IDS, is_plain_little_endian

_HEAD: Final = struct.Struct("<iII")  # stamp sec, nanosec, frame_id length
_STAMP: Final = struct.Struct("<iI")
_U32: Final = struct.Struct("<I")
_FLOAT64S: dict[int, struct.Struct] = {}  # "<{n}d" by n, compiled once
#: angular_velocity.z, its covariance (skipped), linear_acceleration x, y, z: one read
_YAW_ACCEL: Final = struct.Struct("<d72x3d")
_D1: Final = struct.Struct("<d")
BODY: Final = HEADER_SIZE  # the body starts after the encapsulation header


def _header(data: bytes) -> tuple[int, int] | None:
    """(stamp_ns, body offset after the header) or None."""
    if len(data) < BODY + 12 or not is_plain_little_endian(data):
        return None
    sec, nsec, n = _HEAD.unpack_from(data, BODY)
    pos = 12 + n  # relative to the body
    if n == 0 or BODY + pos > len(data) or nsec >= 1_000_000_000:
        return None
    return sec * 1_000_000_000 + nsec, pos


def raw_stamp_ns(data: bytes) -> int:
    """The header stamp of a serialized stamped message (0 if unreadable)."""
    h = _header(data)
    return 0 if h is None else h[0]


def imu_values(data: bytes) -> tuple[int, float, float, float, float] | None:
    """(stamp_ns, linear_acceleration x, y, z, angular_velocity z) of a sensor_msgs/Imu."""
    h = _header(data)
    if h is None:
        return None
    stamp, pos = h
    p = _align(pos, 8)  # orientation (4), covariance (9), angular velocity (3), cov (9), accel
    end = BODY + p + 8 * (4 + 9 + 3 + 9 + 3 + 9)
    if end > len(data):  # a serializer may leave slack after the last field
        return None
    yaw, ax, ay, az = _YAW_ACCEL.unpack_from(data, BODY + p + 8 * (4 + 9 + 2))
    return stamp, ax, ay, az, yaw


def twist_speed(data: bytes) -> tuple[int, float] | None:
    """(stamp_ns, twist.linear.x) of a geometry_msgs/TwistStamped."""
    h = _header(data)
    if h is None:
        return None
    stamp, pos = h
    p = _align(pos, 8)
    if BODY + p + 48 > len(data):
        return None
    (v,) = _D1.unpack_from(data, BODY + p)
    return stamp, v


def _float64s(count: int) -> struct.Struct:
    got = _FLOAT64S.get(count)
    if got is None:
        got = _FLOAT64S[count] = struct.Struct(f"<{count}d")
    return got


def _doubles(data: bytes, pos: int) -> tuple[tuple[float, ...], int] | None:
    pos = _align(pos, 4)
    if BODY + pos + 4 > len(data):
        return None
    (count,) = _U32.unpack_from(data, BODY + pos)
    pos += 4
    if count == 0:
        return (), pos
    pos = _align(pos, 8)
    if BODY + pos + 8 * count > len(data):
        return None
    return _float64s(count).unpack_from(data, BODY + pos), pos + 8 * count


def _names(data: bytes, pos: int) -> tuple[list[str], int] | None:
    """The name list at body offset ``pos`` and the body offset after it."""
    pos = _align(pos, 4)
    if BODY + pos + 4 > len(data):
        return None
    (count,) = _U32.unpack_from(data, BODY + pos)
    pos += 4
    if count > 64:
        return None
    names = []
    for _ in range(count):
        pos = _align(pos, 4)
        if BODY + pos + 4 > len(data):
            return None
        (n,) = _U32.unpack_from(data, BODY + pos)
        start = BODY + pos + 4
        if n == 0 or start + n > len(data):
            return None
        try:
            names.append(data[start : start + n - 1].decode())
        except UnicodeDecodeError:
            return None
        pos += 4 + n
    return names, pos


def _joint_state(
    data: bytes,
) -> tuple[int, list[str], int, tuple[tuple[float, ...], tuple[float, ...], int]] | None:
    """(stamp_ns, names, body offset after the names, (positions, velocities, n_efforts))."""
    h = _header(data)
    if h is None:
        return None
    stamp, pos = h
    got = _names(data, pos)
    if got is None:
        return None
    names, after = got
    values = _effort_too(data, after)
    if values is None:
        return None
    return stamp, names, after, values


def joint_state_values(
    data: bytes,
) -> tuple[int, list[str], list[float], list[float]] | None:
    """(stamp_ns, names, positions, velocities) of a sensor_msgs/JointState."""
    got = _joint_state(data)
    if got is None:
        return None
    stamp, names, _, values = got
    return stamp, names, list(values[0]), list(values[1])


def _values_layout(after: int, counts: tuple[int, int, int]) -> tuple[struct.Struct, int, int]:
    """One Struct for the position, velocity and effort sequences starting at body offset
    ``after`` with these lengths (counts included), and the indexes of the position and
    velocity counts in its values (the effort count is the last)."""
    fmt, pos, at, where = "<", after, 0, []
    for n in counts:
        start = _align(pos, 4)
        fmt += f"{start - pos}xI"
        pos = start + 4
        where.append(at)
        at += 1
        if n:
            start = _align(pos, 8)
            fmt += f"{start - pos}x{n}d"
            pos = start + 8 * n
            at += n
    return struct.Struct(fmt), where[0], where[1]


class JointStateReader:
    """:func:`joint_state_values` for one topic, its frame_id and names read once.

    The bytes from the frame_id's length to the end of the name list are kept from
    the last fully parsed message; a message that starts with the same bytes after
    its stamp has the same frame_id and names, so only the stamp and the values are
    read (the check is one ``bytes.startswith``), with one Struct for the three value
    sequences when their lengths are the last message's (the counts are checked).
    Names come back as the same tuple object each time, so callers can cache what
    they derive from them.
    """

    def __init__(self) -> None:
        self._layout = b""  # frame_id length .. end of the names, of the last message
        self._names: tuple[str, ...] = ()
        self._after_names = 0  # body offset after the names
        self._counts = (-1, -1, -1)  # position, velocity, effort lengths of the last message
        self._values = struct.Struct("")
        self._i_pos = self._i_vel = 0

    def read(
        self, data: bytes
    ) -> tuple[int, tuple[str, ...], tuple[float, ...], tuple[float, ...]] | None:
        """(stamp_ns, names, positions, velocities), or None as :func:`joint_state_values`."""
        # Hot path (every deflection message): the names' bytes compared, not decoded.
        if (
            self._layout
            and data.startswith(self._layout, BODY + 8)
            and is_plain_little_endian(data)
        ):
            sec, nsec = _STAMP.unpack_from(data, BODY)
            if nsec >= 1_000_000_000:
                return None
            stamp = sec * 1_000_000_000 + nsec
            at = BODY + self._after_names
            if at + self._values.size <= len(data):
                v = self._values.unpack_from(data, at)
                n_pos, n_vel, n_eff = self._counts
                i, j = self._i_pos, self._i_vel
                if v[i] == n_pos and v[j] == n_vel and v[-1] == n_eff:
                    return stamp, self._names, v[i + 1 : i + 1 + n_pos], v[j + 1 : j + 1 + n_vel]
            values = self._read_values(data, self._after_names)
            if values is None:
                return None
            return stamp, self._names, values[0], values[1]
        parsed = _joint_state(data)
        if parsed is None:
            return None
        stamp, names, after, got = parsed
        self._keep_values_layout(after, got)
        self._layout = data[BODY + 8 : BODY + after]
        self._names, self._after_names = tuple(names), after
        return stamp, self._names, got[0], got[1]

    def _read_values(
        self, data: bytes, after: int
    ) -> tuple[tuple[float, ...], tuple[float, ...]] | None:
        """The general reading of the values; keeps their layout for the next message."""
        got = _effort_too(data, after)
        if got is None:
            return None
        self._keep_values_layout(after, got)
        return got[0], got[1]

    def _keep_values_layout(
        self, after: int, got: tuple[tuple[float, ...], tuple[float, ...], int]
    ) -> None:
        position, velocity, n_effort = got
        counts = (len(position), len(velocity), n_effort)
        if counts != self._counts or after != self._after_names:
            self._values, self._i_pos, self._i_vel = _values_layout(after, counts)
            self._counts = counts


def _effort_too(data: bytes, pos: int) -> tuple[tuple[float, ...], tuple[float, ...], int] | None:
    """Positions, velocities and the number of efforts from body offset ``pos``."""
    parts = []
    for _ in range(3):  # position, velocity, effort
        got = _doubles(data, pos)
        if got is None:
            return None
        values, pos = got
        parts.append(values)
    if BODY + pos > len(data):
        return None
    return parts[0], parts[1], len(parts[2])


def frame_id_of(data: bytes) -> str:
    """The header frame_id of a serialized stamped message ("" if unreadable)."""
    if len(data) < BODY + 12:
        return ""
    (n,) = _U32.unpack_from(data, BODY + 8)
    if n == 0 or BODY + 12 + n > len(data):
        return ""
    return data[BODY + 12 : BODY + 11 + n].decode(errors="replace")


#: Serialized size of the fixed part after the header of each input kind (body bytes).
_FIXED_AFTER_HEADER = {
    "axlebox_imu": 8 * (4 + 9 + 3 + 9 + 3 + 9),
    "bogie_imu": 8 * (4 + 9 + 3 + 9 + 3 + 9),
    "speed": 48,
}


def malformed_reason(kind: str, data: bytes) -> str | None:
    """Why ``data`` is not a message of the input ``kind`` (a TopicKind value), if it can be
    told from the bytes: what a diagnostic says instead of rclpy's "failed to deserialize".
    None when the layout looks sound, or is not plain little-endian CDR (big endian or a
    parameter list: rclpy reads those), or the fault is one only rclpy finds."""
    size = len(data)
    if size < BODY:
        return f"{size} bytes, shorter than the encapsulation header"
    if data[:2] not in XCDR1_IDS:
        return f"unknown encapsulation {data[:2].hex()} ({size} bytes)"
    if not is_plain_little_endian(data):
        return None
    if size == BODY:
        return "an encapsulation header alone (no message)"
    if size < BODY + 12:
        return f"{size} bytes, truncated in the header"
    (n,) = _U32.unpack_from(data, BODY + 8)
    if n == 0 or BODY + 12 + n > size:
        return f"frame_id length {n} in a message of {size} bytes"
    pos = 12 + n
    if kind == "deflection":
        names = _names(data, pos)
        if names is None:
            at = _align(pos, 4)
            count = _U32.unpack_from(data, BODY + at)[0] if BODY + at + 4 <= size else None
            return f"joint names unreadable (count {count}) in a message of {size} bytes"
        if _effort_too(data, names[1]) is None:
            return f"position/velocity/effort truncated ({size} bytes, {len(names[0])} names)"
        return None
    need = BODY + _align(pos, 8) + _FIXED_AFTER_HEADER[kind]
    if need > size:
        return f"{size} bytes, truncated: a {_TYPE_OF[kind]} with this header needs {need}"
    return None


_TYPE_OF = {
    "axlebox_imu": "sensor_msgs/Imu",
    "bogie_imu": "sensor_msgs/Imu",
    "speed": "TwistStamped",
}
