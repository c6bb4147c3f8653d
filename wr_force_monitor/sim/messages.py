"""Sample blocks of a reference run -> ROS 2 messages in a recording.

Topics (docs/interface.md, names from :mod:`wr_force_monitor.interface`):

* ``/ws<i>/axlebox/left/imu``, ``/ws<i>/axlebox/right/imu`` (sensor_msgs/Imu,
  frame ``ws<i>_left_axlebox``; orientation not measured: covariance[0] = -1);
* ``/ws<i>/primary/deflection`` (sensor_msgs/JointState);
* ``/bogie<j>/imu`` (sensor_msgs/Imu, orientation = roll-pitch-yaw relative to
  the track);
* ``/speed`` (geometry_msgs/TwistStamped);
* ``/truth/ws<i>/left/contact_wrench`` ... (geometry_msgs/WrenchStamped, force
  of the rail on the wheel, track frame: force.z = Q, force.y = -Y,
  force.x = -X);
* ``/truth/ws<i>/track``, ``/truth/ws<i>/contact_detail`` and
  ``/truth/<body>/state`` (sensor_msgs/JointState as named vectors).

Stamps: scenario start_time_s + simulated time; log time = publish time = stamp.

Speed: every message of one topic has the same CDR layout (fixed frame id,
names and array lengths), so each topic's message is serialized once by
rclpy with sentinel values, the byte offsets of its stamp and numbers are
located, and a whole block is then written by patching copies of that
template with numpy (the bytes are identical to rclpy's for the same values;
test_simulate checks it).
"""

from __future__ import annotations

import math
import os
import struct
import sys
from collections.abc import Callable
from typing import TYPE_CHECKING, Any, Final

import numpy as np
from numpy.typing import NDArray

from wr_force_monitor.interface import (
    BODY_STATE_NAMES,
    DEFLECTION_NAMES,
    TRACK_NAMES,
    axlebox_imu_topic,
    bogie_imu_topic,
    deflection_topic,
    rail_on_wheel_force,
    speed_topic,
    truth_detail_topic,
    truth_state_topic,
    truth_track_topic,
    truth_wrench_topic,
)
from wr_force_monitor.sim.truth import BODY_FIELDS, DETAIL_FIELDS

if TYPE_CHECKING:
    from wr_force_monitor.sim.runner import SampleBlock, Simulation

FloatArray = NDArray[np.float64]

DETAIL_NAMES: Final = tuple(DETAIL_FIELDS)

_SEC_SENTINEL: Final = 0x5A3C_1F2E
_NSEC_SENTINEL: Final = 0x1B2D_3E4F


def quaternion_rpy(
    roll: FloatArray, pitch: FloatArray, yaw: FloatArray
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """(x, y, z, w) of R = Rz(yaw) Ry(pitch) Rx(roll), vectorised."""
    cr, sr = np.cos(roll / 2), np.sin(roll / 2)
    cp, sp = np.cos(pitch / 2), np.sin(pitch / 2)
    cy, sy = np.cos(yaw / 2), np.sin(yaw / 2)
    return (
        sr * cp * cy - cr * sp * sy,
        cr * sp * cy + sr * cp * sy,
        cr * cp * sy - sr * sp * cy,
        cr * cp * cy + sr * sp * sy,
    )


def _sentinel(i: int) -> float:
    return 7.0e12 + 1.0e6 * math.pi * (i + 1)


class MessageTemplate:
    """Serialized bytes of one topic's message with the offsets of its variable parts."""

    def __init__(self, build: Callable[[list[float]], Any], n_values: int) -> None:
        from rclpy.serialization import serialize_message

        from wr_force_monitor.bag.definitions import type_name_of
        from wr_force_monitor.cdr.size import trim_serialization

        msg = build([_sentinel(i) for i in range(n_values)])
        msg.header.stamp.sec = _SEC_SENTINEL
        msg.header.stamp.nanosec = _NSEC_SENTINEL
        data = trim_serialization(serialize_message(msg), msg)
        self.type_name = type_name_of(msg)
        self.template = np.frombuffer(data, dtype=np.uint8).copy()
        self.sec_offset = data.index(struct.pack("<i", _SEC_SENTINEL))
        self.nsec_offset = data.index(struct.pack("<I", _NSEC_SENTINEL))
        self.offsets = [data.index(struct.pack("<d", _sentinel(i))) for i in range(n_values)]
        for i, off in enumerate(self.offsets):
            if data.count(struct.pack("<d", _sentinel(i))) != 1:
                raise RuntimeError(f"ambiguous template offset {off} in {self.type_name}")

    def render(self, stamps_ns: NDArray[np.int64], values: FloatArray) -> NDArray[np.uint8]:
        """(k, len) bytes for k messages with these stamps and values (k, n_values)."""
        k = stamps_ns.shape[0]
        rows = np.tile(self.template, (k, 1))
        sec = (stamps_ns // 1_000_000_000).astype("<i4")
        nsec = (stamps_ns % 1_000_000_000).astype("<u4")
        rows[:, self.sec_offset : self.sec_offset + 4] = sec.view(np.uint8).reshape(k, 4)
        rows[:, self.nsec_offset : self.nsec_offset + 4] = nsec.view(np.uint8).reshape(k, 4)
        vals = np.ascontiguousarray(values, dtype="<f8")
        for i, off in enumerate(self.offsets):
            rows[:, off : off + 8] = np.ascontiguousarray(vals[:, i]).view(np.uint8).reshape(k, 8)
        return rows


class MessageWriter:
    """Writes every sample of a block as messages of the topics above."""

    def __init__(self, bag: Any, sim: Simulation) -> None:
        os.environ.setdefault("AMENT_PREFIX_PATH", sys.prefix)
        from geometry_msgs.msg import TwistStamped, WrenchStamped
        from sensor_msgs.msg import Imu, JointState

        self.bag = bag
        self.count = 0
        self.start_ns = round(sim.scenario.start_time_s * 1e9)
        sn = {n: i for i, n in enumerate(sim.sensor_names)}
        tn = {n: i for i, n in enumerate(sim.truth_names)}

        def imu(frame: str, with_orientation: bool) -> Callable[[list[float]], Any]:
            def build(v: list[float]) -> Any:
                m = Imu()
                m.header.frame_id = frame
                a, w = m.linear_acceleration, m.angular_velocity
                a.x, a.y, a.z, w.x, w.y, w.z = v[:6]
                if with_orientation:
                    o = m.orientation
                    o.x, o.y, o.z, o.w = v[6:10]
                else:
                    m.orientation_covariance[0] = -1.0
                return m

            return build

        def joint(frame: str, names: tuple[str, ...], with_velocity: bool) -> Callable[..., Any]:
            n = len(names)

            def build(v: list[float]) -> Any:
                m = JointState()
                m.header.frame_id = frame
                m.name = list(names)
                m.position = list(v[:n])
                if with_velocity:
                    m.velocity = list(v[n : 2 * n])
                return m

            return build

        def wrench(frame: str) -> Callable[[list[float]], Any]:
            def build(v: list[float]) -> Any:
                m = WrenchStamped()
                m.header.frame_id = frame
                f = m.wrench.force
                f.x, f.y, f.z = v
                return m

            return build

        def twist(v: list[float]) -> Any:
            m = TwistStamped()
            m.header.frame_id = "base_link"
            m.twist.linear.x = v[0]
            return m

        # (topic, template, source, columns); source "s" sensors, "t" truth, "k" track, "q"
        self.topics: list[tuple[str, MessageTemplate, str, Any]] = []
        for i, w in enumerate(sim.vehicle.wheelsets):
            wid = w.wid
            for side in ("left", "right"):
                cols = [sn[f"{wid}.{side}.f{a}"] for a in "xyz"] + [
                    sn[f"{wid}.w{a}"] for a in "xyz"
                ]
                self.topics.append(
                    (
                        axlebox_imu_topic(wid, side),
                        MessageTemplate(imu(f"{wid}_{side}_axlebox", False), 6),
                        "s",
                        cols,
                    )
                )
            cols = [sn[f"{wid}.defl.{n}"] for n in DEFLECTION_NAMES]
            cols += [sn[f"{wid}.defl_rate.{n}"] for n in DEFLECTION_NAMES]
            self.topics.append(
                (
                    deflection_topic(wid),
                    MessageTemplate(joint(f"{wid}_primary", DEFLECTION_NAMES, True), 8),
                    "s",
                    cols,
                )
            )
            for side, (q, y, x) in (
                ("left", ("Q_left", "Y_left", "X_left")),
                ("right", ("Q_right", "Y_right", "X_right")),
            ):
                cols = [tn[f"{wid}.{x}"], tn[f"{wid}.{y}"], tn[f"{wid}.{q}"]]
                self.topics.append(
                    (
                        truth_wrench_topic(wid, side),
                        MessageTemplate(wrench(f"{wid}_{side}_contact"), 3),
                        "wrench",
                        cols,
                    )
                )
            self.topics.append(
                (
                    truth_track_topic(wid),
                    MessageTemplate(joint(f"{wid}_track", TRACK_NAMES, False), 6),
                    "k",
                    i,
                )
            )
            cols = [tn[f"{wid}.{n}"] for n in DETAIL_NAMES]
            self.topics.append(
                (
                    truth_detail_topic(wid),
                    MessageTemplate(joint(f"{wid}_track", DETAIL_NAMES, False), len(DETAIL_NAMES)),
                    "t",
                    cols,
                )
            )
        for j in range(sim.vehicle.n_bogies):
            cols = [sn[f"bogie{j + 1}.f{a}"] for a in "xyz"] + [
                sn[f"bogie{j + 1}.w{a}"] for a in "xyz"
            ]
            cols += [sn[f"bogie{j + 1}.{a}"] for a in ("roll", "pitch", "yaw")]
            self.topics.append(
                (
                    bogie_imu_topic(f"bogie{j + 1}"),
                    MessageTemplate(imu(f"bogie{j + 1}", True), 10),
                    "bogie",
                    cols,
                )
            )
        self.topics.append((speed_topic(), MessageTemplate(twist, 1), "s", [sn["speed"]]))
        for name in sim.asm.names:
            cols = [tn[f"{name}.{f}"] for f in BODY_FIELDS]
            self.topics.append(
                (
                    truth_state_topic(name),
                    MessageTemplate(joint(f"{name}_track", BODY_STATE_NAMES, True), 12),
                    "t",
                    cols,
                )
            )

        self._topic_names = [topic for topic, _, _, _ in self.topics]
        self._type_names = [tpl.type_name for _, tpl, _, _ in self.topics]

    def _values(self, block: SampleBlock, source: str, cols: Any) -> FloatArray:
        if source == "s":
            return block.sensors[:, cols]
        if source == "t":
            return block.truth[:, cols]
        if source == "k":
            return block.track[:, cols, :]
        if source == "wrench":  # force of the rail on the wheel: (-X, -Y, Q)
            v = block.truth[:, cols]
            return np.stack(rail_on_wheel_force(Q=v[:, 2], Y=v[:, 1], X=v[:, 0]), -1)
        # bogie: specific force, rate, then the orientation quaternion from roll-pitch-yaw
        v = block.sensors[:, cols]
        quat = quaternion_rpy(v[:, 6], v[:, 7], v[:, 8])
        return np.concatenate([v[:, :6], np.stack(quat, -1)], -1)

    def write_block(self, block: SampleBlock) -> None:
        """All messages of a block in one batch, sample by sample, topics in a fixed order."""
        stamps = self.start_ns + np.round(block.t * 1e9).astype(np.int64)
        k = stamps.shape[0]
        if k == 0:
            return
        rows = [
            tpl.render(stamps, self._values(block, src, cols)) for _, tpl, src, cols in self.topics
        ]
        # one contiguous buffer, sample-major: message j = (sample j // T, topic j % T)
        flat = np.concatenate(rows, axis=1).tobytes()
        widths = np.array([r.shape[1] for r in rows], dtype=np.int64)
        ends = np.cumsum(np.tile(widths, k))
        starts = ends - np.tile(widths, k)
        datas = [flat[a:b] for a, b in zip(starts.tolist(), ends.tolist(), strict=True)]
        n_topics = len(self.topics)
        self.bag.write_serialized_batch(
            self._topic_names,
            self._type_names,
            np.tile(np.arange(n_topics, dtype=np.int64), k),
            datas,
            np.repeat(stamps, n_topics),
        )
        self.count += k * n_topics
