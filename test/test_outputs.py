"""Output messages: CDR fast path = rclpy, scalar safety vector = batch columns, sentences."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from rclpy.serialization import deserialize_message

from test.live.synthetic import Episode, sensor_messages, write_bag
from wr_force_monitor.cdr.fixed_layout import joint_state_layout, wrench_stamped_layout
from wr_force_monitor.config.params import MonitorParams
from wr_force_monitor.core.estimator import limits_for
from wr_force_monitor.core.safety import ERROR, OK, WARN, SafetyParams
from wr_force_monitor.live.monitor import MonitorCore
from wr_force_monitor.offline.run import estimate_file
from wr_force_monitor.outputs import (
    FIELD_INDEX,
    OFFSET_FIELDS,
    SAFETY_FIELDS,
    alarm_sentence,
    safety_columns,
    wrench_values,
)


# -- rclpy message builders: the oracle the CDR fast path is compared with ------------
def set_stamp(header: Any, stamp_ns: int) -> None:
    header.stamp.sec = stamp_ns // 1_000_000_000
    header.stamp.nanosec = stamp_ns % 1_000_000_000


def wrench_msg(stamp_ns: int, frame_id: str, Q: float, Y: float) -> Any:
    from geometry_msgs.msg import WrenchStamped

    m = WrenchStamped()
    set_stamp(m.header, stamp_ns)
    m.header.frame_id = frame_id
    fx, fy, fz, _, _, _ = wrench_values(Q, Y)
    m.wrench.force.x, m.wrench.force.y, m.wrench.force.z = fx, fy, fz
    return m


def safety_msg(stamp_ns: int, wheelset_id: str, values: tuple[float, ...]) -> Any:
    from sensor_msgs.msg import JointState

    m = JointState()
    set_stamp(m.header, stamp_ns)
    m.header.frame_id = wheelset_id
    m.name = list(SAFETY_FIELDS)
    m.position = list(values)
    return m


def test_wrench_is_the_force_of_the_rail_on_the_wheel() -> None:
    # wheel on rail: Q = 40 kN down, Y = 12 kN along +y -> rail on wheel: z = +Q, y = -Y
    assert wrench_values(40e3, 12e3) == (0.0, -12e3, 40e3, 0.0, 0.0, 0.0)
    m = wrench_msg(1_500_000_000, "ws1_left_contact", 40e3, 12e3)
    assert (m.wrench.force.y, m.wrench.force.z) == (-12e3, 40e3)
    assert (m.header.stamp.sec, m.header.stamp.nanosec) == (1, 500_000_000)


@pytest.mark.parametrize("frame", ["", "a", "ws1_left_contact", "ws12_right_contact"])
def test_wrench_cdr_layout_deserializes_like_rclpy(frame: str) -> None:
    from geometry_msgs.msg import WrenchStamped

    layout = wrench_stamped_layout(frame)
    stamps = np.array([0, 1_700_000_000_123_456_789, 5], dtype=np.int64)
    vals = np.arange(18, dtype=np.float64).reshape(3, 6) * 1.5 - 3.0
    for i, data in enumerate(layout.split(layout.encode(stamps, vals))):
        m = deserialize_message(data, WrenchStamped)
        assert m.header.frame_id == frame
        assert m.header.stamp.sec * 10**9 + m.header.stamp.nanosec == stamps[i]
        f, t = m.wrench.force, m.wrench.torque
        assert [f.x, f.y, f.z, t.x, t.y, t.z] == vals[i].tolist()


def test_single_message_encoding_equals_the_vectorised_one() -> None:
    layout = joint_state_layout("ws1", SAFETY_FIELDS)
    vals = np.linspace(0, 1, len(SAFETY_FIELDS))
    stamp = 1_700_000_000_999_999_999
    assert layout.encode_one(stamp, tuple(vals)) == layout.encode(np.array([stamp]), vals[None, :])
    w = wrench_stamped_layout("ws2_right_contact")
    assert w.encode_one(5, wrench_values(3.0, 4.0)) == w.encode(
        np.array([5]), np.array([wrench_values(3.0, 4.0)])
    )


@settings(max_examples=100, deadline=None)
@given(
    st.integers(0, 2**31 * 10**9 - 1),
    st.text(alphabet="abcdefghij_/0123456789", max_size=21),
    st.lists(st.floats(width=64), min_size=6, max_size=6),
    st.lists(st.text(alphabet="abc_xyz", max_size=9), max_size=7),
)
def test_single_message_encoding_reads_back_with_rclpy(
    stamp: int, frame: str, wrench: list[float], names: list[str]
) -> None:
    """encode_one (one Struct.pack) for any frame and name lengths: rclpy reads it back,
    and it is the vectorised encoding's bytes (rclpy's own bytes differ in the padding,
    which it leaves uninitialised)."""
    from geometry_msgs.msg import WrenchStamped
    from sensor_msgs.msg import JointState

    layout = wrench_stamped_layout(frame)
    data = layout.encode_one(stamp, wrench)
    assert data == layout.encode(np.array([stamp]), np.array([wrench]))
    w = deserialize_message(data, WrenchStamped)
    assert (w.header.stamp.sec * 10**9 + w.header.stamp.nanosec, w.header.frame_id) == (
        stamp,
        frame,
    )
    f, t = w.wrench.force, w.wrench.torque
    np.testing.assert_array_equal([f.x, f.y, f.z, t.x, t.y, t.z], wrench)  # NaN = NaN
    position = [float(i) - 0.5 for i in range(len(names))]
    js_layout = joint_state_layout(frame, names)
    data = js_layout.encode_one(stamp, position)
    assert data == js_layout.encode(np.array([stamp]), np.array(position).reshape(1, -1))
    js = deserialize_message(data, JointState)
    assert js.header.stamp.sec * 10**9 + js.header.stamp.nanosec == stamp
    assert (list(js.name), list(js.position), list(js.velocity)) == (names, position, [])


def test_safety_cdr_layout_deserializes_like_rclpy() -> None:
    from sensor_msgs.msg import JointState

    layout = joint_state_layout("ws3", SAFETY_FIELDS)
    vals = np.linspace(-1, 1, 2 * len(SAFETY_FIELDS)).reshape(2, -1)
    vals[1, 3] = math.nan
    stamps = np.array([7, 10**18 + 3], dtype=np.int64)
    ref = safety_msg(7, "ws3", tuple(vals[0]))
    for i, data in enumerate(layout.split(layout.encode(stamps, vals))):
        m = deserialize_message(data, JointState)
        assert list(m.name) == list(ref.name) and m.header.frame_id == "ws3"
        np.testing.assert_array_equal(np.array(m.position), vals[i])
        assert list(m.velocity) == [] and list(m.effort) == []


def test_scalar_safety_vector_equals_batch_columns(params: MonitorParams, tmp_path: Path) -> None:
    messages = sensor_messages(params, 200, episode=Episode("ws2", 1.0, 1.3), seed=9)
    rec, batch = estimate_file(write_bag(tmp_path / "in.mcap", messages), params)
    core = MonitorCore(params, started_ns=messages[0][0])
    live = []
    for t, tp, m in messages:
        live += core.on_message(tp, m, t)
    for wid in ("ws2", "ws5"):
        e, sig = batch[wid], rec.signals[wid]
        cols = safety_columns(
            e,
            sig.curvature,
            sig.cant_angle,
            limits_for(params.vehicle, wid, params.estimator.safety),
            params.estimator.safety,
            params,
        )[e.valid]
        rows = np.array([r.values for r in live if r.wheelset_id == wid])
        np.testing.assert_allclose(rows, cols, rtol=1e-9, atol=1e-9)
        assert np.array_equal(np.isnan(rows), np.isnan(cols))
    assert set(np.unique(rows[:, FIELD_INDEX["curve"]])) <= {0.0, 1.0}  # R = 300 m: a curve


def values(**kw: float) -> dict[str, float]:
    v = dict.fromkeys(SAFETY_FIELDS, 0.0)
    v.update(kw)
    return v


SP = SafetyParams()


def test_sentences_hand_worked() -> None:
    v = values(worst=1, yq_mean_R=0.93, yq_limit=0.8)
    assert alarm_sentence("ws1", v, SP, ERROR) == "ws1 right Y/Q 0.93 > 0.80 over 2 m"
    v = values(worst=0, yq_mean_L=0.70, yq_limit=0.8)
    assert alarm_sentence("ws2", v, SP, WARN) == "ws2 left Y/Q 0.70 >= 0.64 (limit 0.80) over 2 m"
    v = values(worst=2, yq_L=1.40, nadal_limit=1.29, flange_climb_s_L=0.06)
    assert (
        alarm_sentence("ws1", v, SP, ERROR)
        == "ws1 left flange climb Y/Q 1.40 > 1.29 (Nadal) for 0.060 s"
    )
    v = values(worst=6, H_mean=-30e3, prudhomme_limit_n=26.23e3)
    assert alarm_sentence("ws4", v, SP, ERROR) == "ws4 H 30.00 > 26.23 kN (Prud'homme) over 2 m"
    v = values(worst=4, dq_q_mean_L=0.12, unloading_limit=0.6)
    assert alarm_sentence("ws3", v, SP, OK) == "ws3 OK: worst left dQ/Q 0.12, 20 % of 0.60 over 2 m"
    v = values(worst=7, Q_L=-1200.0, Q_R=30e3)
    assert alarm_sentence("ws6", v, SP, ERROR) == "ws6 left wheel lifted: Q -1.2 kN <= 0"


def test_safety_table_is_one_list_of_unique_names() -> None:
    from wr_force_monitor.outputs import SAFETY_TABLE

    assert len(SAFETY_FIELDS) == len(set(SAFETY_FIELDS)) == len(SAFETY_TABLE) == 52
    assert FIELD_INDEX["yq_R_unc"] == 39 and SAFETY_FIELDS[:5] == ("Q_L", "Q_R", "Y_L", "Y_R", "H")
    assert SAFETY_FIELDS[40:44] == OFFSET_FIELDS and SAFETY_FIELDS[44] == "u_Q_L"
    assert SAFETY_FIELDS[51] == "track_roughness_m_s2"


@given(st.floats(-1e6, 1e6), st.floats(-1e6, 1e6))
def test_wrench_values_is_the_interface_sign_rule(Q: float, Y: float) -> None:
    from wr_force_monitor.interface import rail_on_wheel_force, wheel_on_rail_force

    fx, fy, fz, *torque = wrench_values(Q, Y)
    assert (fx, fy, fz) == (0.0, *rail_on_wheel_force(Q, Y, 0.0)[1:])
    assert wheel_on_rail_force(fx, fy, fz)[:2] == (Q, Y) and torque == [0.0, 0.0, 0.0]
