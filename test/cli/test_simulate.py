"""``wr-force-monitor simulate``: a short one-bogie run to MCAP, read back."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from wr_force_monitor.cli.main import main

ROOT = Path(__file__).resolve().parents[2]
VEHICLE = ROOT / "config" / "ita_tram_reference_model.yaml"


def short_scenario(tmp_path: Path, **changes: object) -> Path:
    data = yaml.safe_load((ROOT / "config" / "scenarios" / "S2.yaml").read_text())
    data["topology"] = "one_bogie"
    data["duration_s"] = 0.6
    data["start_time_s"] = 1767225600.5
    data.update(changes)
    p = tmp_path / "short.yaml"
    p.write_text(yaml.safe_dump(data, sort_keys=False))
    return p


@pytest.fixture(scope="module")
def recording(tmp_path_factory: pytest.TempPathFactory) -> Path:
    tmp = tmp_path_factory.mktemp("sim")
    out = tmp / "run.mcap"
    code = main(
        [
            "simulate",
            str(short_scenario(tmp)),
            "-o",
            str(out),
            "--vehicle",
            str(VEHICLE),
            "--no-progress",
        ]
    )
    assert code == 0
    return out


def test_recording_holds_every_topic_at_the_sensor_rate(recording: Path) -> None:
    from wr_force_monitor.bag.reader import BagReader

    with BagReader(recording) as bag:
        topics = bag.topics()
        counts = {i.topic: i.message_count for i in bag.topic_infos()}
        meta = bag.metadata()
    for i in (1, 2):
        assert topics[f"/ws{i}/axlebox/left/imu"] == "sensor_msgs/msg/Imu"
        assert topics[f"/ws{i}/primary/deflection"] == "sensor_msgs/msg/JointState"
        assert topics[f"/truth/ws{i}/right/contact_wrench"] == "geometry_msgs/msg/WrenchStamped"
        assert f"/truth/ws{i}/track" in topics and f"/truth/ws{i}/contact_detail" in topics
    assert topics["/bogie1/imu"] == "sensor_msgs/msg/Imu"
    assert topics["/speed"] == "geometry_msgs/msg/TwistStamped"
    assert set(counts.values()) == {60}  # 0.6 s at 100 Hz
    assert meta["scenario"]["name"] == "S2"
    assert "speed_kmh: 15" in meta["scenario"]["yaml"]
    assert meta["vehicle"]["path"] == str(VEHICLE)
    assert "wr_force_monitor_reference_model" in meta["vehicle"]["yaml"]
    assert "numpy" in meta["versions"]


def test_messages_carry_stamps_frames_names_and_signs(recording: Path) -> None:
    from wr_force_monitor.bag.reader import BagReader

    start = round(1767225600.5 * 1e9)
    with BagReader(recording) as bag:
        msgs = {}
        for m in bag.messages():
            msgs.setdefault(m.topic, []).append(m)
    imu = msgs["/ws1/axlebox/left/imu"]
    assert imu[0].log_time_ns == imu[0].publish_time_ns == start
    assert imu[1].log_time_ns == start + 10_000_000
    first = imu[0].msg
    assert first.header.stamp.sec == 1767225600 and first.header.stamp.nanosec == 500_000_000
    assert first.header.frame_id == "ws1_left_axlebox"
    assert first.linear_acceleration.z == pytest.approx(9.81, abs=1e-3)  # REP-145 at rest
    assert first.orientation_covariance[0] == -1.0
    track = msgs["/truth/ws2/track"][-1].msg
    assert list(track.name) == [
        "chainage_m",
        "curvature_1_per_m",
        "cant_angle_rad",
        "cant_m",
        "section",
        "speed_m_s",
    ]
    assert track.position[0] == pytest.approx(0.59 * 15 / 3.6 - 1.8)  # ws2 is 1.8 m behind
    assert track.position[5] == pytest.approx(15 / 3.6)
    defl = msgs["/ws1/primary/deflection"][0].msg
    assert list(defl.name) == ["left_vertical", "right_vertical", "left_lateral", "right_lateral"]
    assert max(abs(x) for x in defl.position) < 1e-7  # zero at the static equilibrium
    wrench = msgs["/truth/ws1/left/contact_wrench"][0].msg
    # force of the rail on the wheel: +z carries the wheel load, ~24.3 kN
    assert wrench.wrench.force.z == pytest.approx(18946 + 1100 * 9.81 / 2, rel=1e-3)
    detail = msgs["/truth/ws1/contact_detail"][0].msg
    assert list(detail.name)[:2] == ["left_tread_normal_n", "left_flange_normal_n"]
    assert msgs["/speed"][0].msg.twist.linear.x == pytest.approx(15 / 3.6)
    q = msgs["/bogie1/imu"][0].msg.orientation
    assert (q.x, q.y, q.z, q.w) == pytest.approx((0.0, 0.0, 0.0, 1.0), abs=1e-6)


def test_template_bytes_equal_rclpy_serialization(recording: Path) -> None:
    from rclpy.serialization import serialize_message

    from wr_force_monitor.bag.reader import BagReader
    from wr_force_monitor.cdr.size import trim_serialization

    with BagReader(recording) as bag:
        for k, m in enumerate(bag.messages()):
            if k % 97 == 0:
                assert trim_serialization(serialize_message(m.msg), m.msg) == m.data, m.topic


def test_bad_scenario_is_reported_without_traceback(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    bad = short_scenario(
        tmp_path,
        track={
            "lead_in_m": 10,
            "transition_m": 5,
            "arc_m": 10,
            "radius_m": -5,
            "hand": "left",
            "run_out_m": 5,
        },
    )
    code = main(["simulate", str(bad), "-o", str(tmp_path / "x.mcap"), "--no-progress"])
    err = capsys.readouterr().err
    assert code == 2
    assert f"{bad}: track.radius_m = -5 must be > 0" in err
    assert "Traceback" not in err
    code = main(["simulate", str(bad), "-o", str(tmp_path / "x.mcap"), "--duration", "-1"])
    assert code == 2
    assert "--duration = -1.0 must be > 0" in capsys.readouterr().err
