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
names and array lengths), so each topic's bytes come from the shared
fixed-layout encoder (:mod:`wr_force_monitor.cdr.fixed_layout`): the layout is
built once and a whole block is written with numpy. No rclpy: the bytes are
rclpy's for the same values (test/cdr/test_fixed_layout.py), and a recording is
the one the rclpy-serialized templates used to write (test/sim/test_recording.py).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, Final

import numpy as np
from numpy.typing import NDArray

from wr_force_monitor.cdr.fixed_layout import (
    FixedLayout,
    imu_layout,
    joint_state_layout,
    twist_stamped_layout,
    wrench_stamped_layout,
)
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
from wr_force_monitor.sim.runner import SampleBlock, Simulation
from wr_force_monitor.sim.truth import BODY_FIELDS, DETAIL_FIELDS

FloatArray = NDArray[np.float64]

DETAIL_NAMES: Final = tuple(DETAIL_FIELDS)

#: A topic's values of a block: (k, layout.value_count) in the layout's value order.
Values = Callable[[SampleBlock], FloatArray]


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


def _sensors(cols: list[int]) -> Values:
    return lambda block: block.sensors[:, cols]


def _truth(cols: list[int]) -> Values:
    return lambda block: block.truth[:, cols]


def _track(wheelset: int) -> Values:
    return lambda block: block.track[:, wheelset, :]


def _wrench(cols: list[int]) -> Values:
    """Force of the rail on the wheel ``(-X, -Y, Q)`` from truth columns (X, Y, Q); no torque."""

    def values(block: SampleBlock) -> FloatArray:
        v = block.truth[:, cols]
        force = rail_on_wheel_force(Q=v[:, 2], Y=v[:, 1], X=v[:, 0])
        return np.concatenate([np.stack(force, -1), np.zeros((v.shape[0], 3))], -1)

    return values


def _bogie(cols: list[int]) -> Values:
    """Sensor columns (rate x, y, z, specific force x, y, z, roll, pitch, yaw) -> the Imu's
    values: the quaternion of roll-pitch-yaw, then rate and specific force."""

    def values(block: SampleBlock) -> FloatArray:
        v = block.sensors[:, cols]
        quat = quaternion_rpy(v[:, 6], v[:, 7], v[:, 8])
        return np.concatenate([np.stack(quat, -1), v[:, :6]], -1)

    return values


def _speed(col: int) -> Values:
    """Sensor column of the speed -> twist.linear.x (the other five zero)."""

    def values(block: SampleBlock) -> FloatArray:
        out = np.zeros((block.sensors.shape[0], 6))
        out[:, 0] = block.sensors[:, col]
        return out

    return values


class MessageWriter:
    """Writes every sample of a block as messages of the topics above."""

    def __init__(self, bag: Any, sim: Simulation) -> None:
        self.bag = bag
        self.count = 0
        self.start_ns = round(sim.scenario.start_time_s * 1e9)
        sn = {n: i for i, n in enumerate(sim.sensor_names)}
        tn = {n: i for i, n in enumerate(sim.truth_names)}

        # (topic, layout, values of a block), in the order messages of one sample are written
        self.topics: list[tuple[str, FixedLayout, Values]] = []
        add = self.topics.append
        for i, w in enumerate(sim.vehicle.wheelsets):
            wid = w.wid
            for side in ("left", "right"):
                # the Imu's value order: angular velocity, then linear acceleration
                cols = [sn[f"{wid}.w{a}"] for a in "xyz"] + [
                    sn[f"{wid}.{side}.f{a}"] for a in "xyz"
                ]
                layout = imu_layout(f"{wid}_{side}_axlebox", orientation=False)
                add((axlebox_imu_topic(wid, side), layout, _sensors(cols)))
            cols = [sn[f"{wid}.defl.{n}"] for n in DEFLECTION_NAMES]
            cols += [sn[f"{wid}.defl_rate.{n}"] for n in DEFLECTION_NAMES]
            layout = joint_state_layout(f"{wid}_primary", DEFLECTION_NAMES, velocity=True)
            add((deflection_topic(wid), layout, _sensors(cols)))
            for side, (q, y, x) in (
                ("left", ("Q_left", "Y_left", "X_left")),
                ("right", ("Q_right", "Y_right", "X_right")),
            ):
                cols = [tn[f"{wid}.{x}"], tn[f"{wid}.{y}"], tn[f"{wid}.{q}"]]
                layout = wrench_stamped_layout(f"{wid}_{side}_contact")
                add((truth_wrench_topic(wid, side), layout, _wrench(cols)))
            layout = joint_state_layout(f"{wid}_track", TRACK_NAMES)
            add((truth_track_topic(wid), layout, _track(i)))
            cols = [tn[f"{wid}.{n}"] for n in DETAIL_NAMES]
            layout = joint_state_layout(f"{wid}_track", DETAIL_NAMES)
            add((truth_detail_topic(wid), layout, _truth(cols)))
        for j in range(sim.vehicle.n_bogies):
            bogie = f"bogie{j + 1}"
            cols = [sn[f"{bogie}.w{a}"] for a in "xyz"] + [sn[f"{bogie}.f{a}"] for a in "xyz"]
            cols += [sn[f"{bogie}.{a}"] for a in ("roll", "pitch", "yaw")]
            layout = imu_layout(bogie, orientation=True)
            add((bogie_imu_topic(bogie), layout, _bogie(cols)))
        add((speed_topic(), twist_stamped_layout("base_link"), _speed(sn["speed"])))
        for name in sim.asm.names:
            cols = [tn[f"{name}.{f}"] for f in BODY_FIELDS]
            layout = joint_state_layout(f"{name}_track", BODY_STATE_NAMES, velocity=True)
            add((truth_state_topic(name), layout, _truth(cols)))

        self._topic_names = [topic for topic, _, _ in self.topics]
        self._type_names = [layout.type_name for _, layout, _ in self.topics]

    def write_block(self, block: SampleBlock) -> None:
        """All messages of a block in one batch, sample by sample, topics in a fixed order."""
        stamps = self.start_ns + np.round(block.t * 1e9).astype(np.int64)
        k = stamps.shape[0]
        if k == 0:
            return
        rows = [layout.rows(stamps, values(block)) for _, layout, values in self.topics]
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
