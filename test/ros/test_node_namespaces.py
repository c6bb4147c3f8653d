"""One node per vehicle namespace with the shipped parameter file, and with the launch file's
arguments: a fleet's set-up (the file is keyed ``/**``, so it matches any namespace)."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

from test.conftest import ROOT
from test.live.synthetic import sensor_messages
from test.ros.conftest import RosSession, wait_for
from test.ros.launch_stub import load_launch_description, node_command
from test.ros.test_node_dds import Feeder, topic_types
from wr_force_monitor.config.params import load_params

pytestmark = pytest.mark.dds

SHIPPED = ROOT / "config" / "ita_tram.yaml"
LAUNCH_FILE = ROOT / "launch" / "wr_force_monitor.launch.py"


def _env(domain: int) -> dict[str, str]:
    return dict(
        os.environ,
        AMENT_PREFIX_PATH=os.environ.get("AMENT_PREFIX_PATH", sys.prefix),
        ROS_DOMAIN_ID=str(domain),
        ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST",
    )


def _start(cmd: list[str], domain: int, log: Path) -> subprocess.Popen[bytes]:
    with log.open("wb") as out:
        return subprocess.Popen(cmd, env=_env(domain), cwd=ROOT, stdout=out, stderr=out)


class SafetyCollector:
    """The ws1 safety vectors of the node in each namespace."""

    def __init__(self, session: RosSession, namespaces: list[str]) -> None:
        from rclpy.node import Node
        from sensor_msgs.msg import JointState

        self.node = session.add(Node("fleet_collector", context=session.context))
        self.received: dict[str, list[Any]] = {ns: [] for ns in namespaces}
        self._subs = [
            self.node.create_subscription(
                JointState, f"{ns}/wr_force_monitor/ws1/safety", self.received[ns].append, 100
            )
            for ns in namespaces
        ]


def test_launch_file_passes_the_shipped_file_namespace_and_log_level() -> None:
    description = load_launch_description(LAUNCH_FILE, ROOT)
    exe, argv = node_command(description, namespace="tram9")
    assert exe == "monitor"
    assert argv == [
        "--ros-args",
        "--log-level",
        "info",
        "--ros-args",
        "-r",
        "__node:=wr_force_monitor",
        "-r",
        "__ns:=/tram9",
        "--params-file",
        str(ROOT / "config" / "ita_tram.yaml"),
    ]
    with pytest.raises(AssertionError, match="declares no argument"):
        node_command(description, vehicle="x")


def test_two_namespaces_at_once_with_the_shipped_file(tmp_path: Path, ros: RosSession) -> None:
    """/tram7 as `wr-force-monitor node` is started by hand (the docs' example), /tram8 as the
    launch file starts it (its `monitor` entry point and arguments): both take the shipped
    file, read their inputs in their namespace and publish there."""
    params = load_params(SHIPPED)
    _, launch_argv = node_command(load_launch_description(LAUNCH_FILE, ROOT), namespace="/tram8")
    cli = [sys.executable, "-m", "wr_force_monitor.cli.main", "node", "--params", str(SHIPPED)]
    children = {
        "/tram7": _start([*cli, "--ros-args", "-r", "__ns:=/tram7"], ros.domain_id, tmp_path / "7"),
        "/tram8": _start(
            [sys.executable, "-m", "wr_force_monitor.ros.node", *launch_argv],
            ros.domain_id,
            tmp_path / "8",
        ),
    }
    messages = {
        ns: sensor_messages(params, 120, seed=i, namespace=ns)
        for i, ns in enumerate(children, start=3)
    }
    feeder = Feeder(ros, {t: ty for m in messages.values() for t, ty in topic_types(m).items()})
    out = SafetyCollector(ros, list(children))
    ros.start()

    def logs() -> str:
        return "\n".join(f"{ns}: {(tmp_path / ns[-1]).read_text()}" for ns in children)

    try:
        wait_for(
            lambda: all(p.get_subscription_count() > 0 for p in feeder.pubs.values()),
            60.0,
            lambda: f"both nodes' subscriptions; logs:\n{logs()}",
        )
        merged = sorted(
            (t, i, topic, msg) for i, m in enumerate(messages.values()) for t, topic, msg in m
        )
        feeder.publish([(t, topic, msg) for t, _, topic, msg in merged])
        wait_for(
            lambda: all(len(v) >= 60 for v in out.received.values()),  # best effort inputs
            60.0,
            lambda: f"safety vectors {[len(v) for v in out.received.values()]}; logs:\n{logs()}",
        )
    finally:
        for child in children.values():
            child.send_signal(signal.SIGINT)
        for child in children.values():
            child.wait(timeout=30)
    for ns, child in children.items():
        assert child.returncode == 0, logs()
        text = (tmp_path / ns[-1]).read_text()
        assert "monitoring 6 wheelsets on 22 input topics" in text
        assert "warning" not in text.lower(), text  # calibrated for the vehicle in the file
    # each node computed its own vehicle's inputs: stamps differ by seed only through values
    first = {ns: v[0].header.frame_id for ns, v in out.received.items()}
    assert first == {"/tram7": "ws1", "/tram8": "ws1"}
