"""Fixed-layout encoders: rclpy's bytes for the same message (padding zeroed), every layout.

The oracle is rclpy's own serialization of a message built field by field,
cut at its real end and with its alignment gaps zeroed
(:func:`~wr_force_monitor.cdr.size.trim_serialization`: what a recording holds).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from rclpy.serialization import serialize_message

from wr_force_monitor.cdr.fixed_layout import (
    FixedLayout,
    imu_layout,
    joint_state_layout,
    twist_stamped_layout,
    wrench_stamped_layout,
)
from wr_force_monitor.cdr.size import trim_serialization

STAMPS = np.array([0, 1_767_225_600_010_000_000, 2**31 * 10**9 - 1], dtype=np.int64)


def rclpy_bytes(msg: Any) -> bytes:
    data: bytes = trim_serialization(serialize_message(msg), msg)
    return data


def stamped(msg: Any, stamp_ns: int, frame: str) -> Any:
    msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(stamp_ns, 1_000_000_000)
    msg.header.frame_id = frame
    return msg


def imu(stamp_ns: int, frame: str, v: Sequence[float], orientation: bool) -> Any:
    from sensor_msgs.msg import Imu

    m = stamped(Imu(), stamp_ns, frame)
    if orientation:
        o = m.orientation
        o.x, o.y, o.z, o.w = v[:4]
        v = v[4:]
    else:
        m.orientation_covariance[0] = -1.0
    w, a = m.angular_velocity, m.linear_acceleration
    w.x, w.y, w.z, a.x, a.y, a.z = v
    return m


def joint_state(stamp_ns: int, frame: str, v: Sequence[float], names: Sequence[str]) -> Any:
    from sensor_msgs.msg import JointState

    m = stamped(JointState(), stamp_ns, frame)
    m.name = list(names)
    m.position = list(v[: len(names)])
    m.velocity = list(v[len(names) :])
    return m


def twist(stamp_ns: int, frame: str, v: Sequence[float]) -> Any:
    from geometry_msgs.msg import TwistStamped

    m = stamped(TwistStamped(), stamp_ns, frame)
    lin, ang = m.twist.linear, m.twist.angular
    lin.x, lin.y, lin.z, ang.x, ang.y, ang.z = v
    return m


def wrench(stamp_ns: int, frame: str, v: Sequence[float]) -> Any:
    from geometry_msgs.msg import WrenchStamped

    m = stamped(WrenchStamped(), stamp_ns, frame)
    f, t = m.wrench.force, m.wrench.torque
    f.x, f.y, f.z, t.x, t.y, t.z = v
    return m


def values(n: int) -> np.ndarray:
    """Three rows of distinct values, with a NaN, an infinity and a negative zero."""
    out = np.arange(3 * n, dtype=np.float64).reshape(3, n) * 1.25 - 7.0
    out[1, 0], out[2, -1], out[0, -1] = math.nan, -math.inf, -0.0
    return out


def check(layout: FixedLayout, build: Callable[[int, Sequence[float]], Any]) -> None:
    vals = values(layout.value_count)
    encoded = layout.split(layout.encode(STAMPS, vals))
    assert len(encoded) == len(STAMPS)
    for stamp, row, data in zip(STAMPS.tolist(), vals, encoded, strict=True):
        expected = rclpy_bytes(build(stamp, row.tolist()))
        assert data == expected
        assert layout.encode_one(stamp, row.tolist()) == expected


FRAMES = ["", "a", "ws1_left_axlebox", "bogie12_"]


@pytest.mark.parametrize("frame", FRAMES)
@pytest.mark.parametrize("orientation", [False, True])
def test_imu_is_rclpys_bytes(frame: str, orientation: bool) -> None:
    layout = imu_layout(frame, orientation=orientation)
    assert layout.type_name == "sensor_msgs/msg/Imu"
    assert layout.value_count == (10 if orientation else 6)
    check(layout, lambda stamp, v: imu(stamp, frame, v, orientation))


@pytest.mark.parametrize("frame", FRAMES)
@pytest.mark.parametrize(
    "names", [(), ("x",), ("left_vertical", "right_vertical", "ab"), tuple("abcdefg")]
)
@pytest.mark.parametrize("velocity", [False, True])
def test_joint_state_is_rclpys_bytes(frame: str, names: tuple[str, ...], velocity: bool) -> None:
    layout = joint_state_layout(frame, names, velocity=velocity)
    assert layout.value_count == len(names) * (2 if velocity else 1)
    if not names:  # no values at all: the template is the message
        assert layout.encode_one(5, ()) == rclpy_bytes(joint_state(5, frame, (), names))
        return
    check(layout, lambda stamp, v: joint_state(stamp, frame, v, names))


@pytest.mark.parametrize("frame", FRAMES)
def test_twist_and_wrench_are_rclpys_bytes(frame: str) -> None:
    check(twist_stamped_layout(frame), lambda stamp, v: twist(stamp, frame, v))
    check(wrench_stamped_layout(frame), lambda stamp, v: wrench(stamp, frame, v))


def test_runs_must_follow_the_stamp_and_each_other() -> None:
    template = bytes(64)
    assert FixedLayout("t", template, 4, ((16, 2), (32, 4))).value_count == 6
    for runs in (((8, 1),), ((16, 2), (24, 1)), ((16, 0),), ((16, 7),)):
        with pytest.raises(ValueError, match="t: "):
            FixedLayout("t", template, 4, runs)


@settings(max_examples=60, deadline=None)
@given(st.data())
def test_scatter_into_puts_the_bytes_of_encode_into(data: st.DataObject) -> None:
    """scatter_into writes row i of encode_into at dest[i], nothing else, for every layout
    kind, destinations spaced irregularly, NaN and extreme values."""
    layouts = [
        wrench_stamped_layout("ws1_left_contact"),
        twist_stamped_layout(""),
        joint_state_layout("ws2", ("a", "bb", "ccc"), velocity=True),
        joint_state_layout("ws2", ("a",)),
        imu_layout("ws1_axlebox_left", orientation=True),
        imu_layout("x", orientation=False),
    ]
    layout = layouts[data.draw(st.integers(0, len(layouts) - 1))]
    n = data.draw(st.integers(0, 9))
    stamps = np.array(
        data.draw(st.lists(st.integers(0, 2**31 * 10**9 - 1), min_size=n, max_size=n)),
        dtype=np.int64,
    )
    values = np.array(
        data.draw(
            st.lists(
                st.lists(
                    st.floats(width=64), min_size=layout.value_count, max_size=layout.value_count
                ),
                min_size=n,
                max_size=n,
            )
        ),
        dtype=np.float64,
    ).reshape(n, layout.value_count)
    h = data.draw(st.sampled_from([0, 1, 31]))  # bytes of a head before each message
    head = np.array(
        data.draw(st.lists(st.integers(0, 255), min_size=n * h, max_size=n * h)), dtype=np.uint8
    ).reshape(n, h)
    size_h = layout.size + h
    gaps = data.draw(st.lists(st.integers(size_h, size_h + 40), min_size=n, max_size=n))
    dest = (h + data.draw(st.integers(0, 9)) + np.cumsum([0, *gaps[:-1]])).astype(np.int64)[:n]
    size = (int(dest[-1]) if n else 0) + layout.size + data.draw(st.integers(0, 9))
    got = np.full(size, 0xA5, dtype=np.uint8)
    want = got.copy()
    rows = layout.rows(stamps, values)
    for i in range(n):
        want[dest[i] - h : dest[i]] = head[i]
        want[dest[i] : dest[i] + layout.size] = rows[i]
    layout.scatter_into(got, dest, stamps, values, head if h else None)
    np.testing.assert_array_equal(got, want)


def test_scatter_into_refuses_bad_destinations() -> None:
    layout = wrench_stamped_layout("f")
    stamps, values = np.zeros(2, dtype=np.int64), np.zeros((2, 6))
    buffer = np.zeros(4 * layout.size, dtype=np.uint8)
    with pytest.raises(ValueError, match="outside the buffer"):
        layout.scatter_into(buffer, np.array([0, 3 * layout.size + 1]), stamps, values)
    with pytest.raises(ValueError, match="closer than the size"):
        layout.scatter_into(buffer, np.array([0, layout.size - 1]), stamps, values)
    with pytest.raises(ValueError, match="1 destinations for 2 messages"):
        layout.scatter_into(buffer, np.array([0]), stamps, values)
    head = np.zeros((2, 31), dtype=np.uint8)
    with pytest.raises(ValueError, match="outside the buffer"):
        layout.scatter_into(buffer, np.array([30, 2 * layout.size]), stamps, values, head)
    with pytest.raises(ValueError, match=r"closer than the size .* head 31"):
        layout.scatter_into(buffer, np.array([31, 31 + layout.size]), stamps, values, head)
