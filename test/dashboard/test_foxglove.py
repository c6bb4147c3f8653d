"""The Foxglove bridge (the node's bytes over the Foxglove WebSocket protocol), the layout
and the diagnostic aggregator's analyzers."""

from __future__ import annotations

import json
import re
import struct
import threading
from importlib import resources
from pathlib import Path
from typing import Any

import pytest
import yaml

from test.conftest import write_params
from test.live.synthetic import sensor_messages
from test.ros.conftest import RosSession, wait_for
from test.ros.test_node_dds import Collector, Feeder, start_node, topic_types
from wr_force_monitor.bag.definitions import full_message_definition
from wr_force_monitor.cli.main import main
from wr_force_monitor.config.params import MonitorParams
from wr_force_monitor.dashboard.foxglove_layout import SHIPPED, layout_json
from wr_force_monitor.live.recorder import STATUS_NAME
from wr_force_monitor.outputs import SAFETY_FIELDS, status_name

SHARE = resources.files("wr_force_monitor.dashboard") / "share"


class FoxgloveClient:
    """A minimal client of the Foxglove WebSocket protocol (JSON ops, binary messages)."""

    def __init__(self, url: str) -> None:
        import websocket

        self.ws = websocket.create_connection(url, subprotocols=["foxglove.sdk.v1"], timeout=20)
        self.channels: dict[str, dict[str, Any]] = {}
        self.messages: dict[int, list[bytes]] = {}
        self.server_info: dict[str, Any] = {}
        self._stop = False
        self.thread = threading.Thread(target=self._read, daemon=True)
        self.thread.start()

    def _read(self) -> None:
        import websocket

        while not self._stop:
            try:
                op, data = self.ws.recv_data()
            except (websocket.WebSocketException, OSError):
                return
            if op == websocket.ABNF.OPCODE_TEXT:
                msg = json.loads(data)
                if msg["op"] == "serverInfo":
                    self.server_info = msg
                elif msg["op"] == "advertise":
                    for ch in msg["channels"]:
                        self.channels[ch["topic"]] = ch
            elif op == websocket.ABNF.OPCODE_BINARY and data[0] == 1:  # message data
                (sub,) = struct.unpack_from("<I", data, 1)
                self.messages.setdefault(sub, []).append(bytes(data[13:]))

    def subscribe(self, sub_id: int, topic: str) -> None:
        ch = self.channels[topic]
        self.ws.send(
            json.dumps(
                {"op": "subscribe", "subscriptions": [{"id": sub_id, "channelId": ch["id"]}]}
            )
        )

    def close(self) -> None:
        self._stop = True
        self.ws.close()


@pytest.mark.dds
def test_the_bridge_forwards_the_node_bytes_with_ros2msg_schemas(
    ros: RosSession, tmp_path: Path, params: MonitorParams
) -> None:
    from rclpy.serialization import deserialize_message
    from sensor_msgs.msg import JointState

    from wr_force_monitor.ros.foxglove_bridge import FoxgloveBridge

    node = start_node(ros, write_params(tmp_path / "p.yaml"))
    bridge = FoxgloveBridge(["/wr_force_monitor"], port=0, context=ros.context)
    ros.add(bridge.node)
    messages = sensor_messages(params, 200, seed=2)
    out = Collector(ros, list(node.core.wheelsets))
    feeder = Feeder(ros, topic_types(messages))
    ros.start()
    client = None
    try:
        feeder.wait_connected()
        out.wait_connected()
        safety = "/wr_force_monitor/ws1/safety"
        wait_for(lambda: safety in bridge.channels, 20.0, "the bridge's channel of ws1/safety")
        client = FoxgloveClient(bridge.url)
        wait_for(lambda: safety in client.channels, 20.0, "the advertised channels")
        ch = client.channels[safety]
        assert ch["encoding"] == "cdr" and ch["schemaEncoding"] == "ros2msg"
        assert ch["schemaName"] == "sensor_msgs/JointState"
        assert ch["schema"] == full_message_definition("sensor_msgs/msg/JointState")
        assert "/diagnostics" in client.channels and "/wr_force_monitor/alarms" in client.channels
        client.subscribe(7, safety)
        feeder.publish(messages)
        wait_for(
            lambda: len(out.safety["ws1"]) >= 150,
            20.0,
            "the node's safety vectors",
            progress=lambda: len(out.safety["ws1"]),
        )
        wait_for(
            lambda: len(client.messages.get(7, [])) >= 100,
            20.0,
            "forwarded messages",
            progress=lambda: len(client.messages.get(7, [])),
        )
        # what Foxglove gets is what DDS carried: rclpy reads it as the node's message
        got = [deserialize_message(d, JointState) for d in client.messages[7]]
        assert all(list(m.name) == list(SAFETY_FIELDS) for m in got)
        by_stamp = {
            (m.header.stamp.sec, m.header.stamp.nanosec): list(m.position)
            for m in out.safety["ws1"]
        }
        matched = [
            by_stamp[(m.header.stamp.sec, m.header.stamp.nanosec)] == list(m.position)
            for m in got
            if (m.header.stamp.sec, m.header.stamp.nanosec) in by_stamp
        ]
        assert len(matched) >= 90 and all(matched)
        assert (
            not client.server_info.get("capabilities")
            or "parameters" not in client.server_info["capabilities"]
        )
    finally:
        if client is not None:
            client.close()
        bridge.server.stop()


def test_the_shipped_layout_is_the_generated_one_and_names_real_fields(tmp_path: Path) -> None:
    shipped = (SHARE / SHIPPED).read_text()
    assert shipped == layout_json(["/wr_force_monitor"])
    data = json.loads(shipped)
    paths = [p["value"] for cfg in data["configById"].values() for p in cfg.get("paths", [])]
    assert len(paths) == 6 * 11
    for value in paths:
        m = re.fullmatch(r"/wr_force_monitor/(ws[1-6])/safety\.position\[(\d+)\]", value)
        assert m is not None, value
        assert int(m.group(2)) < len(SAFETY_FIELDS)
    labels = {
        p["label"]: p["value"] for p in data["configById"]["Plot!yq_wr_force_monitor_ws1"]["paths"]
    }
    assert labels["Nadal limit"].endswith(f"[{SAFETY_FIELDS.index('nadal_limit')}]")
    # every panel id in the mosaic tree has its configuration, and none is left out
    ids: list[str] = []

    def walk(node: Any) -> None:
        if isinstance(node, str):
            ids.append(node)
        else:
            walk(node["first"])
            walk(node["second"])

    walk(data["layout"])
    assert sorted(ids) == sorted(data["configById"])
    # the command writes one for another namespace and wheelsets
    out = tmp_path / "tram7.json"
    assert (
        main(
            [
                "dashboard",
                "--namespace",
                "/tram7",
                "--wheelsets",
                "ws1",
                "ws2",
                "--write-foxglove-layout",
                str(out),
            ]
        )
        == 0
    )
    assert out.read_text() == layout_json(["/tram7/wr_force_monitor"], ("ws1", "ws2"))


def _matches(analyzer: dict[str, Any], name: str) -> bool:
    return any(re.search(r, name) for r in analyzer.get("regex", [])) or any(
        name.startswith(s) for s in analyzer.get("startswith", [])
    )


def test_every_status_of_the_node_lands_in_exactly_one_analyzer(params: MonitorParams) -> None:
    data = yaml.safe_load((SHARE / "diagnostic_analyzers.yaml").read_text())
    group = data["analyzers"]["ros__parameters"]["wr_force_monitor"]
    assert group["type"] == "diagnostic_aggregator/AnalyzerGroup"
    analyzers = group["analyzers"]
    names = [status_name(w.id) for w in params.vehicle.wheelsets]
    names += [STATUS_NAME, "wr_force_monitor: inputs", "wr_force_monitor: overload"]
    for name in names:
        hits = [k for k, a in analyzers.items() if _matches(a, name)]
        assert len(hits) == 1, (name, hits)
    assert [k for k, a in analyzers.items() if _matches(a, "wr_force_monitor: ws3")] == [
        "wheelsets"
    ]
    assert not any(_matches(a, "other_node: ws1") for a in analyzers.values())
