"""The shipped demo recording: current, small, physically right, readable by rosbags."""

from __future__ import annotations

import math
import os
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from rosbags.highlevel import AnyReader

from wr_force_monitor.bag.reader import BagReader
from wr_force_monitor.bag.series import ImuArrays, JointStateArrays, read_bag_series

REPO = Path(__file__).resolve().parents[2]
DEMO = REPO / "wr_force_monitor" / "data" / "demo_curve.mcap"
SPEED = 20 / 3.6
IN_ARC_M = (55.0, 85.0)  # chainage window well inside the 50..90 m arc


@pytest.fixture(scope="module")
def series() -> dict[str, object]:
    return dict(read_bag_series(DEMO).topics)


def test_shipped_and_small() -> None:
    assert DEMO.is_file()
    assert DEMO.stat().st_size < 3_000_000


def test_regenerated_file_has_same_messages(tmp_path: Path) -> None:
    out = tmp_path / "demo.mcap"
    env = dict(os.environ, AMENT_PREFIX_PATH=os.environ.get("AMENT_PREFIX_PATH", sys.prefix))
    subprocess.run(
        [sys.executable, str(REPO / "scripts" / "make_demo_recording.py"), "--output", str(out)],
        check=True,
        env=env,
        capture_output=True,
        cwd=REPO,
    )
    with BagReader(DEMO) as shipped, BagReader(out) as fresh:
        assert shipped.metadata()["scenario"] == fresh.metadata()["scenario"]
        a = [(m.topic, m.log_time_ns, m.data) for m in shipped.messages(deserialize=False)]
        b = [(m.topic, m.log_time_ns, m.data) for m in fresh.messages(deserialize=False)]
    assert a == b, (
        "wr_force_monitor/data/demo_curve.mcap is stale: run scripts/make_demo_recording.py"
    )


def test_topics_rate_and_metadata() -> None:
    with BagReader(DEMO) as reader:
        topics = reader.topics()
        scenario = reader.metadata()["scenario"]
        infos = reader.topic_infos()
    assert len(topics) == 6 * 3 + 3 + 1
    assert topics["/ws6/primary/deflection"] == "sensor_msgs/msg/JointState"
    assert topics["/bogie3/imu"] == "sensor_msgs/msg/Imu"
    assert topics["/speed"] == "geometry_msgs/msg/TwistStamped"
    assert scenario["radius_m"] == "150"
    assert scenario["vehicle_file"] == "config/ita_tram_paper.yaml"
    # first wheelset 0 -> 140 m + 19 m (last wheelset behind it) at 20 km/h, 100 Hz
    expected = math.floor(159.0 / SPEED * 100) + 1
    assert {i.message_count for i in infos} == {expected}


def _arc(stamp_s: np.ndarray, offset_m: float = 0.0) -> np.ndarray:
    s = (stamp_s - stamp_s[0]) * SPEED - offset_m
    inside: np.ndarray = (s > IN_ARC_M[0]) & (s < IN_ARC_M[1])
    return inside


def test_quasi_static_values_in_the_arc(series: dict[str, object]) -> None:
    # Hand-worked: V = 5.556 m/s, R = 150 m, sin(phi) = -0.05 / 1.5 (right rail raised)
    # f_y = V^2/R cos(phi) + g sin(phi) = 0.20565 - 0.32700 = -0.12135 m/s^2 (cant excess)
    imu = series["/ws1/axlebox/right/imu"]
    assert isinstance(imu, ImuArrays)
    arc = _arc(imu.stamp_s)
    assert abs(imu.linear_acceleration[arc, 1].mean() - (-0.12135)) < 0.004
    # f_z = -V^2/R sin(phi) + g cos(phi) = 0.00686 + 9.80455 = 9.81141
    assert abs(imu.linear_acceleration[arc, 2].mean() - 9.81141) < 0.004
    # lateral springs: dy = -m_s f_y / (2 Kpy), m_s = 2 * 18946 / 9.81 = 3862.6 kg -> 46.9 um
    js = series["/ws1/primary/deflection"]
    assert isinstance(js, JointStateArrays)
    arc = _arc(js.stamp_s)
    dy = js.position[arc, js.column("left_lateral")].mean()
    assert abs(dy - 4.687e-5) < 2e-6
    # body leans to the low (left, inner) side: left spring more compressed
    assert js.position[arc, js.column("left_vertical")].mean() > 1.5e-4
    assert js.position[arc, js.column("right_vertical")].mean() < -1.5e-4
    # bogie 1 yaw rate V / R = 0.03704 rad/s (bogie centre 0.9 m behind the front)
    bogie = series["/bogie1/imu"]
    assert isinstance(bogie, ImuArrays)
    arc = _arc(bogie.stamp_s, 0.9)
    assert abs(bogie.angular_velocity[arc, 2].mean() - 0.03704) < 2e-4
    # tangent before the curve: nothing but noise
    tangent = (bogie.stamp_s - bogie.stamp_s[0]) * SPEED < 25.0
    assert abs(bogie.angular_velocity[tangent, 2].mean()) < 2e-4


def _any(msg: object) -> Any:
    return msg


def test_rosbags_reads_every_imu_value(series: dict[str, object]) -> None:
    topic = "/ws3/axlebox/left/imu"
    with AnyReader([DEMO]) as reader:
        conns = [c for c in reader.connections if c.topic == topic]
        got = np.array(
            [
                [m.linear_acceleration.x, m.linear_acceleration.y, m.linear_acceleration.z]
                for m in (
                    _any(reader.deserialize(raw, c.msgtype)) for c, _, raw in reader.messages(conns)
                )
            ]
        )
    imu = series[topic]
    assert isinstance(imu, ImuArrays)
    np.testing.assert_array_equal(got, imu.linear_acceleration)
