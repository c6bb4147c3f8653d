"""The QoS a dashboard subscribes with: one home for the DDS reader and the Foxglove bridge.

Both ``dashboard_source`` (the web dashboard's subscriber) and ``foxglove_bridge``
read the monitors' outputs with these profiles; keeping them apart from both
lets the source start the bridge without the two modules importing each other.
"""

from __future__ import annotations

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from wr_force_monitor.ros.node import ALARM_QOS_PROFILE

#: The node's own alarm QoS (reliable, transient local): a late dashboard gets the statuses.
ALARMS_QOS = ALARM_QOS_PROFILE
SAFETY_QOS = QoSProfile(  # type: ignore[no-untyped-call]
    history=HistoryPolicy.KEEP_LAST,
    depth=10,
    reliability=ReliabilityPolicy.BEST_EFFORT,
    durability=DurabilityPolicy.VOLATILE,
)
DIAGNOSTICS_QOS = QoSProfile(  # type: ignore[no-untyped-call]
    history=HistoryPolicy.KEEP_LAST,
    depth=10,
    reliability=ReliabilityPolicy.RELIABLE,
    durability=DurabilityPolicy.VOLATILE,
)
