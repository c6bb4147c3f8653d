"""``wr-force-monitor play``: a recording's sensor topics back onto the ROS graph."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

from test.conftest import PARAMS_FILE, ROOT
from test.live.synthetic import sensor_messages, write_bag
from test.ros.conftest import RosSession, wait_for
from test.ros.conftest import ros as ros
from wr_force_monitor.bag.qos import OfferedQos, offered_qos_profiles_yaml
from wr_force_monitor.config.params import load_params
from wr_force_monitor.ros.play import (
    RecordedQos,
    Schedule,
    default_topics,
    qos_profile,
    recorded_qos,
)


def test_schedule_scales_the_recorded_spacing() -> None:
    s = Schedule(rate=2.0, first_log_ns=1_000, start_wall_ns=50)
    assert s.due(1_000) == 50
    assert s.due(1_000 + 10_000_000) == 50 + 5_000_000  # 10 ms recorded -> 5 ms at rate 2
    assert s.due(1_000, offset_ns=20_000_000) == 50 + 10_000_000  # second loop


def test_recorded_qos_is_read_from_the_channel_metadata() -> None:
    text = offered_qos_profiles_yaml((OfferedQos(depth=5, reliability="best_effort"),))
    assert recorded_qos({"offered_qos_profiles": text}) == RecordedQos(
        depth=5, reliability="best_effort"
    )
    assert recorded_qos({}) is None
    assert recorded_qos({"offered_qos_profiles": "[]"}) is None
    assert recorded_qos({"offered_qos_profiles": ": : not yaml ["}) is None


def test_default_topics_are_the_sensors() -> None:
    types = {
        "/speed": "geometry_msgs/msg/TwistStamped",
        "/ws1/axlebox/left/imu": "sensor_msgs/msg/Imu",
        "/wr_force_monitor/ws1/safety": "sensor_msgs/msg/JointState",
        "/wr_force_monitor/alarms": "diagnostic_msgs/msg/DiagnosticArray",
        "/truth/ws1": "geometry_msgs/msg/WrenchStamped",
    }
    assert default_topics(types) == ["/speed", "/ws1/axlebox/left/imu"]


def test_unknown_topic_is_refused(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from wr_force_monitor.cli.main import main

    bag = write_bag(tmp_path / "in.mcap", sensor_messages(load_params(PARAMS_FILE), 3))
    assert main(["play", str(bag), "--topics", "/nope", "--no-progress"]) == 2
    assert "has no topic /nope" in capsys.readouterr().err


@pytest.mark.dds
def test_play_publishes_every_message_in_order_with_the_recorded_qos(
    ros: RosSession, tmp_path: Path
) -> None:
    from geometry_msgs.msg import TwistStamped
    from rclpy.node import Node
    from sensor_msgs.msg import JointState

    params = load_params(PARAMS_FILE)
    msgs = sensor_messages(params, 60)
    # recorded as reliable: play must offer reliable, or these reliable readers get nothing
    bag = write_bag(tmp_path / "in.mcap", msgs, qos=OfferedQos(depth=100))
    node = ros.add(Node("listener", context=ros.context))
    got: dict[str, list[Any]] = {"/speed": [], "/ws2/primary/deflection": []}
    node.create_subscription(TwistStamped, "/speed", got["/speed"].append, 100)
    node.create_subscription(
        JointState, "/ws2/primary/deflection", got["/ws2/primary/deflection"].append, 100
    )
    ros.start()
    env = dict(
        os.environ,
        ROS_DOMAIN_ID=str(ros.domain_id),
        AMENT_PREFIX_PATH=os.environ.get("AMENT_PREFIX_PATH", sys.prefix),
    )
    cmd = [sys.executable, "-m", "wr_force_monitor.cli.main", "play", str(bag), "--rate", "5"]
    cmd += ["--topics", "/speed", "/ws2/primary/deflection", "--wait-for-subscribers", "20"]
    child = subprocess.run(cmd, env=env, cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert child.returncode == 0, child.stderr
    assert "play: 120 messages published" in child.stdout
    wait_for(lambda: len(got["/speed"]) >= 60, 10.0, "the played speed messages")
    sent = [m.twist.linear.x for _, t, m in msgs if t == "/speed"]
    assert [m.twist.linear.x for m in got["/speed"]] == sent
    wait_for(lambda: len(got["/ws2/primary/deflection"]) >= 60, 10.0, "the deflections")
    assert [m.header.stamp.nanosec for m in got["/ws2/primary/deflection"]] == [
        m.header.stamp.nanosec for _, t, m in msgs if t == "/ws2/primary/deflection"
    ]


def test_recorded_qos_becomes_the_offered_profile() -> None:
    from rclpy.qos import DurabilityPolicy, ReliabilityPolicy

    p = qos_profile(RecordedQos(depth=7, reliability="best_effort", durability="transient_local"))
    assert p.depth == 7
    assert p.reliability == ReliabilityPolicy.BEST_EFFORT
    assert p.durability == DurabilityPolicy.TRANSIENT_LOCAL
    assert qos_profile(None).reliability == ReliabilityPolicy.RELIABLE


def test_rate_shortfall_hand_worked() -> None:
    from wr_force_monitor.ros.play import PlayResult, rate_shortfall

    # 10 s of recording in 4 s: 2.5 x real time; at --rate 2 that is reached
    kept = PlayResult(1000, 10.0, 4.0, 0.003)
    assert kept.achieved_rate == 2.5
    assert rate_shortfall(kept, 2.0) is None
    assert rate_shortfall(kept, 2.6) is None  # within 5 % (2.47 <= 2.5)
    text = rate_shortfall(kept, 4.0)
    assert text == (
        "the requested rate 4 x real time was not reached: 10.00 s of recording took "
        "4.00 s (2.50 x real time); messages were published up to 0.00 s after their due time"
    )
    assert rate_shortfall(PlayResult(1, 0.0, 0.0, 0.0), 100.0) is None  # one message: no rate


@pytest.mark.dds
def test_play_measures_the_rate_it_kept(ros: RosSession, tmp_path: Path) -> None:
    """A clock that advances 5 ms per publication, recorded spacing 10 ms, --rate 4 (2.5 ms
    due): the player falls behind, and its result says by how much."""
    from wr_force_monitor.ros.play import play, rate_shortfall

    params = load_params(PARAMS_FILE)
    bag = write_bag(tmp_path / "in.mcap", sensor_messages(params, 21))
    now = [0]

    def clock() -> int:
        now[0] += 5_000_000 if calls[0] % 2 else 0  # every second call is after a publish
        calls[0] += 1
        return now[0]

    calls = [0]

    def sleep(s: float) -> None:
        now[0] += round(s * 1e9)

    result = play(
        str(bag), rate=4.0, topics=["/speed"], context=ros.context, clock=clock, sleep=sleep
    )
    assert result.published == 21
    assert result.recorded_s == pytest.approx(0.2)
    assert result.achieved_rate < 3.0
    text = rate_shortfall(result, 4.0)
    assert text is not None and "was not reached" in text
    assert result.max_lag_s > 0.04
