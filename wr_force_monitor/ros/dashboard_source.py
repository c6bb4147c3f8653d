"""The dashboard's DDS side: an ordinary rclpy node subscribing to the monitors' outputs.

It subscribes like any dashboard would, serialized (raw CDR, no rclpy message
objects), and hands each message with its receive time to a
:class:`~wr_force_monitor.dashboard.state.LiveState`:

- ``<monitor>/alarms``: reliable, transient local, depth 5 (the node's QoS: a
  dashboard started late gets the current statuses at once);
- ``<monitor>/<ws>/safety``, found on the graph (every ``discovery_period_s``):
  **best effort**, depth 10. A best-effort reader never makes the node's
  reliable writer wait or resend, so a slow dashboard cannot slow the node;
- ``/diagnostics``: reliable, volatile, depth 10.

It has no publisher, service client or parameter client: read-only. Every
``discovery_period_s`` it also counts the publishers of each alarm topic and
names their nodes (more than one is warned about on the page).
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping
from typing import Any

from rclpy.node import Node

from wr_force_monitor.dashboard.state import LiveState, PublisherInfo
from wr_force_monitor.dashboard.topics import (
    DIAGNOSTICS_TOPIC,
    SAFETY_TYPE,
    alarms_topic_of,
    parse_safety_topic,
)
from wr_force_monitor.ros.dashboard_qos import ALARMS_QOS, DIAGNOSTICS_QOS, SAFETY_QOS


class DashboardSource(Node):
    """Feeds ``state`` from the DDS graph."""

    def __init__(
        self,
        state: LiveState,
        *,
        context: Any = None,
        node_name: str = "wr_force_monitor_dashboard",
        discovery_period_s: float = 1.0,
        clock_ns: Callable[[], int] = time.time_ns,
    ) -> None:
        super().__init__(node_name, context=context, start_parameter_services=False)
        from diagnostic_msgs.msg import DiagnosticArray
        from sensor_msgs.msg import JointState

        self.state = state
        self._clock_ns = clock_ns
        self._joint_state = JointState
        self._subs: dict[str, Any] = {}
        for monitor in state.monitors:
            topic = alarms_topic_of(monitor)
            self._subs[topic] = self.create_subscription(
                DiagnosticArray, topic, self._callback(topic), ALARMS_QOS, raw=True
            )
        self._subs[DIAGNOSTICS_TOPIC] = self.create_subscription(
            DiagnosticArray,
            DIAGNOSTICS_TOPIC,
            self._callback(DIAGNOSTICS_TOPIC),
            DIAGNOSTICS_QOS,
            raw=True,
        )
        self._discover()
        self._timer = self.create_timer(discovery_period_s, self._discover)

    def _callback(self, topic: str) -> Callable[[bytes], None]:
        on_message = self.state.on_message
        clock = self._clock_ns

        def on_data(data: bytes) -> None:
            on_message(topic, data, clock())

        return on_data

    def _discover(self) -> None:
        for topic, types in self.get_topic_names_and_types():
            if topic in self._subs or SAFETY_TYPE not in types:
                continue
            if parse_safety_topic(topic, self.state.monitors) is None:
                continue
            self._subs[topic] = self.create_subscription(
                self._joint_state, topic, self._callback(topic), SAFETY_QOS, raw=True
            )
        for monitor in self.state.monitors:
            topic = alarms_topic_of(monitor)
            infos = self.get_publishers_info_by_topic(topic)
            nodes = tuple(sorted((i.node_namespace.rstrip("/") + "/" + i.node_name) for i in infos))
            self.state.set_publishers(monitor, PublisherInfo(len(infos), nodes))

    @property
    def subscribed_topics(self) -> list[str]:
        return sorted(self._subs)


def spin(state: LiveState, *, foxglove: Mapping[str, Any] | None = None) -> int:
    """Init rclpy, feed ``state`` (and a Foxglove bridge with these keyword arguments, if
    given) until SIGINT/SIGTERM, shut down. The dashboard command's DDS side."""
    import rclpy
    from rclpy._rclpy_pybind11 import RCLError
    from rclpy.executors import ExternalShutdownException
    from rclpy.task import Future
    from rclpy.utilities import ok, try_shutdown

    from wr_force_monitor.ros.node import make_executor

    rclpy.init(args=["wr_force_monitor_dashboard"])
    bridge: Any = None
    source: DashboardSource | None = None
    try:
        source = DashboardSource(state)
        # the node's executor (EventsExecutor): about half the CPU per callback of the
        # classic one, at 600 safety vectors a second from six wheelsets at 100 Hz
        ex = make_executor("events")
        ex.add_node(source)
        if foxglove is not None:
            from wr_force_monitor.ros.foxglove_bridge import FoxgloveBridge

            bridge = FoxgloveBridge(state.monitors, **foxglove)
            ex.add_node(bridge.node)
            print(f"wr-force-monitor dashboard: Foxglove WebSocket on {bridge.url}", flush=True)
        while ok():  # slices of 0.2 s, back here soon after SIGINT/SIGTERM
            ex.spin_until_future_complete(Future(), timeout_sec=0.2)  # type: ignore[no-untyped-call]
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except RCLError:
        # SIGTERM's shutdown landing while the executor builds its wait set: a clean stop
        if ok():
            raise
    finally:
        if bridge is not None:
            bridge.close()
        if source is not None:
            source.destroy_node()  # type: ignore[no-untyped-call]
        try_shutdown()
    return 0
