"""Optional Foxglove WebSocket server (``foxglove-sdk``): the node's messages as they are.

Every output topic of the monitors (contact wrenches, safety vectors, alarms)
and ``/diagnostics`` becomes a Foxglove channel with message encoding ``cdr``
and a ``ros2msg`` schema (the full definition with its dependencies, as
rosbag2 writes it: :func:`~wr_force_monitor.bag.definitions.full_message_definition`).
The serialized bytes received from DDS are logged unchanged, with the receive
time as log time; Foxglove (or Lichtblick) decodes them itself. The layout
``dashboard/foxglove_layout.json`` shows the same picture as the web page.

The Foxglove protocol has no authentication: the server listens on
127.0.0.1 only (reach it from elsewhere through an SSH tunnel), optionally
with TLS. It advertises no services or parameters: read-only.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from rclpy.node import Node

from wr_force_monitor.bag.definitions import full_message_definition, message_class
from wr_force_monitor.dashboard.topics import DIAGNOSTICS_TOPIC, alarms_topic_of
from wr_force_monitor.errors import ConfigError
from wr_force_monitor.ros.dashboard_qos import ALARMS_QOS, DIAGNOSTICS_QOS, SAFETY_QOS

FOXGLOVE_HOST = "127.0.0.1"


def _forwarded(topic: str, monitors: list[str]) -> bool:
    return topic == DIAGNOSTICS_TOPIC or any(topic.startswith(m + "/") for m in monitors)


class FoxgloveBridge:
    """A Foxglove WebSocket server fed by an rclpy node (added to the caller's executor)."""

    def __init__(
        self,
        monitors: list[str],
        *,
        port: int = 8765,
        context: Any = None,
        tls_cert: Path | None = None,
        tls_key: Path | None = None,
        discovery_period_s: float = 1.0,
        clock_ns: Callable[[], int] = time.time_ns,
    ) -> None:
        try:
            import foxglove
        except ImportError as exc:
            raise ConfigError(
                "--foxglove needs the foxglove-sdk package: pip install 'wr_force_monitor[dashboard]'"
            ) from exc
        self._foxglove = foxglove
        self.monitors = list(monitors)
        self._clock_ns = clock_ns
        self._fctx = foxglove.Context()
        tls = tls_cert is not None and tls_key is not None
        cert = tls_cert.read_bytes() if tls_cert is not None and tls else None
        key = tls_key.read_bytes() if tls_key is not None and tls else None
        try:
            self.server = foxglove.start_server(
                name="wr_force_monitor",
                host=FOXGLOVE_HOST,
                port=port,
                context=self._fctx,
                tls_cert=cert,
                tls_key=key,
            )
        except Exception as exc:  # the SDK raises its own error types for a taken port
            raise ConfigError(f"cannot start the Foxglove server on port {port}: {exc}") from exc
        self.scheme = "wss" if tls else "ws"
        self.node = Node(
            "wr_force_monitor_foxglove", context=context, start_parameter_services=False
        )
        self._subs: dict[str, Any] = {}
        self._channels: dict[str, Any] = {}
        self.forwarded = 0
        self._discover()
        self._timer = self.node.create_timer(discovery_period_s, self._discover)

    @property
    def port(self) -> int:
        return int(self.server.port)

    @property
    def url(self) -> str:
        return f"{self.scheme}://{FOXGLOVE_HOST}:{self.port}"

    def _qos(self, topic: str) -> Any:
        if topic == DIAGNOSTICS_TOPIC:
            return DIAGNOSTICS_QOS
        if any(topic == alarms_topic_of(m) for m in self.monitors):
            return ALARMS_QOS
        return SAFETY_QOS  # samples: best effort, never slows the node

    def _discover(self) -> None:
        for topic, types in self.node.get_topic_names_and_types():
            if topic in self._subs or len(types) != 1 or not _forwarded(topic, self.monitors):
                continue
            type_name = types[0]
            try:
                schema_text = full_message_definition(type_name)
                msg_type = message_class(type_name)
            except Exception:  # a type whose definition is not installed: not forwarded
                continue
            schema = self._foxglove.Schema(
                name=type_name.replace("/msg/", "/"),
                encoding="ros2msg",
                data=schema_text.encode(),
            )
            channel = self._foxglove.Channel(
                topic, schema=schema, message_encoding="cdr", context=self._fctx
            )
            self._channels[topic] = channel
            self._subs[topic] = self.node.create_subscription(
                msg_type, topic, self._callback(channel), self._qos(topic), raw=True
            )

    def _callback(self, channel: Any) -> Callable[[bytes], None]:
        clock = self._clock_ns

        def forward(data: bytes) -> None:
            channel.log(data, log_time=clock())
            self.forwarded += 1

        return forward

    @property
    def channels(self) -> list[str]:
        return sorted(self._channels)

    def close(self) -> None:
        self.server.stop()
        self.node.destroy_node()  # type: ignore[no-untyped-call]
