"""Schema text exactly as rosbag2 builds it, and the channel metadata."""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest
import yaml

from wr_force_monitor.bag.definitions import (
    DELIMITER,
    full_message_definition,
    normalize_type_name,
    type_description_hash,
)
from wr_force_monitor.bag.errors import UnknownMessageTypeError
from wr_force_monitor.bag.qos import SENSOR_DATA_QOS, offered_qos_profiles_yaml


def _sections(text: str) -> list[str]:
    return [line[len("MSG: ") :] for line in text.split("\n") if line.startswith("MSG: ")]


def test_imu_definition_order_matches_rosbag2() -> None:
    text = full_message_definition("sensor_msgs/msg/Imu")
    # Depth first, sorted: Quaternion, Vector3, Header, then Header's own Time.
    assert _sections(text) == [
        "geometry_msgs/Quaternion",
        "geometry_msgs/Vector3",
        "std_msgs/Header",
        "builtin_interfaces/Time",
    ]
    assert text.startswith("# This is a message to hold data from an IMU")
    assert f"\n{DELIMITER}\nMSG: std_msgs/Header\n" in text
    assert len(DELIMITER) == 80


def test_diagnostic_array_qualifies_bare_names_with_package() -> None:
    # DiagnosticStatus.msg declares "KeyValue[] values" without a package.
    text = full_message_definition("diagnostic_msgs/msg/DiagnosticArray")
    assert _sections(text) == [
        "diagnostic_msgs/DiagnosticStatus",
        "diagnostic_msgs/KeyValue",
        "std_msgs/Header",
        "builtin_interfaces/Time",
    ]


def test_each_dependency_appears_once() -> None:
    text = full_message_definition("geometry_msgs/msg/WrenchStamped")
    assert _sections(text) == [
        "geometry_msgs/Wrench",
        "geometry_msgs/Vector3",
        "std_msgs/Header",
        "builtin_interfaces/Time",
    ]


def test_mcap_ros2_decoder_parses_schema() -> None:
    # An independent parser of ros2msg text (foxglove's mcap_ros2) decodes with it.
    from mcap.records import Schema
    from mcap_ros2.decoder import DecoderFactory
    from rclpy.serialization import serialize_message
    from sensor_msgs.msg import Imu

    text = full_message_definition("sensor_msgs/msg/Imu")
    schema = Schema(id=1, name="sensor_msgs/msg/Imu", encoding="ros2msg", data=text.encode())
    decoder = DecoderFactory().decoder_for("cdr", schema)
    assert decoder is not None
    msg = Imu()
    msg.header.frame_id = "abc"
    msg.angular_velocity.z = 0.25
    decoded = decoder(serialize_message(msg))
    assert decoded.header.frame_id == "abc"
    assert decoded.angular_velocity.z == 0.25


def test_type_hash_from_share_json() -> None:
    digest = type_description_hash("sensor_msgs/msg/Imu")
    assert digest.startswith("RIHS01_")
    assert len(digest) == len("RIHS01_") + 64


def test_unknown_type_is_refused_with_its_name() -> None:
    with pytest.raises(UnknownMessageTypeError, match="no_such_msgs/msg/Thing"):
        full_message_definition("no_such_msgs/msg/Thing")
    with pytest.raises(UnknownMessageTypeError, match="'Imu' is not of the form"):
        normalize_type_name("Imu")


def test_qos_yaml_is_rosbag2_shape() -> None:
    text = offered_qos_profiles_yaml((SENSOR_DATA_QOS,))
    parsed = yaml.safe_load(text)
    assert parsed == [
        {
            "history": "keep_last",
            "depth": 5,
            "reliability": "best_effort",
            "durability": "volatile",
            "deadline": {"sec": 9223372036, "nsec": 854775807},
            "lifespan": {"sec": 9223372036, "nsec": 854775807},
            "liveliness": "automatic",
            "liveliness_lease_duration": {"sec": 9223372036, "nsec": 854775807},
            "avoid_ros_namespace_conventions": False,
        }
    ]
    assert not text.endswith("\n")  # yaml-cpp's YAML::Dump has no final newline


def test_definitions_fall_back_to_the_interpreters_prefix(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A sourced colcon workspace sets AMENT_PREFIX_PATH to a prefix without the message
    definitions; pip-installed ROS keeps them under sys.prefix, which is searched next."""
    from wr_force_monitor.bag import definitions

    monkeypatch.setenv("AMENT_PREFIX_PATH", str(tmp_path))
    definitions._msg_text.cache_clear()
    definitions.full_message_definition.cache_clear()
    try:
        text = definitions.full_message_definition("sensor_msgs/msg/Imu")
        assert text.startswith("# This is a message to hold data from an IMU")
        monkeypatch.setattr(definitions.sys, "prefix", str(tmp_path / "nowhere"))
        definitions._msg_text.cache_clear()
        with pytest.raises(UnknownMessageTypeError) as info:
            definitions._msg_text("sensor_msgs", "Imu")
        assert f"under AMENT_PREFIX_PATH ({tmp_path})" in str(info.value)
        assert f"nor under the interpreter's prefix {tmp_path / 'nowhere'}" in str(info.value)
    finally:
        definitions._msg_text.cache_clear()
        definitions.full_message_definition.cache_clear()


def test_a_recording_round_trips_without_ament_prefix_path(tmp_path: Path) -> None:
    """In a venv, nothing needs AMENT_PREFIX_PATH: definitions are found under sys.prefix
    (config.files.prefixes), message classes are imported as Python modules; and the
    package leaves the process environment as it found it."""
    code = textwrap.dedent(
        """
        import os, sys
        from sensor_msgs.msg import Imu
        from wr_force_monitor.bag.reader import BagReader
        from wr_force_monitor.bag.writer import BagWriter
        m = Imu()
        m.linear_acceleration.z = 9.81
        with BagWriter(sys.argv[1]) as w:
            w.write("/imu", m, 1_000)
        with BagReader(sys.argv[1]) as r:
            assert r.schema_text("sensor_msgs/msg/Imu").startswith("# This is a message")
            (got,) = [x.msg.linear_acceleration.z for x in r.messages()]
        assert got == 9.81, got
        assert "AMENT_PREFIX_PATH" not in os.environ
        print("ok")
        """
    )
    env = {k: v for k, v in os.environ.items() if k != "AMENT_PREFIX_PATH"}
    out = subprocess.run(
        [sys.executable, "-c", code, str(tmp_path / "imu.mcap")],
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert out.returncode == 0 and out.stdout.strip() == "ok", out.stderr
