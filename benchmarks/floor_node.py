"""A do-nothing stand-in for the monitor node: what rclpy and FastDDS cost by themselves.

Same node name, input topics, input QoS, executor and output topics as
``wr-force-monitor node``; each wheelset's deflection message is answered at
once with its three outputs (two WrenchStamped, one JointState) carrying the
input's stamp, built by splicing the stamp into fixed serialized templates. No
parsing, matching or estimation: ``bench_node.py --node floor`` runs this in
place of the real node, so the difference between the two runs is the
monitor's own Python.

    .venv/bin/python benchmarks/floor_node.py --params config/ita_tram.yaml
"""

from __future__ import annotations

import argparse
import os
import sys
import threading
from collections.abc import Callable
from pathlib import Path

os.environ.setdefault("AMENT_PREFIX_PATH", sys.prefix)

import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.serialization import serialize_message

from wr_force_monitor.config.params import load_params, wheelset_topics
from wr_force_monitor.interface import NODE_NAME, contact_frame, resolve
from wr_force_monitor.outputs import SAFETY_FIELDS
from wr_force_monitor.ros.node import EXECUTORS, INPUT_QOS_PROFILE, OUTPUT_DEPTH, make_executor
from wr_force_monitor.ros.spinner import InputSpinner, input_callback_group

STAMP_END = 12  # encapsulation (4) + stamp sec (4) + nanosec (4): same place in every output


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--params", type=Path, required=True)
    ap.add_argument("--executor", choices=EXECUTORS, default=EXECUTORS[0])
    args = ap.parse_args()
    from geometry_msgs.msg import TwistStamped, WrenchStamped
    from sensor_msgs.msg import Imu, JointState

    params = load_params(args.params)
    rclpy.init()
    node = Node(NODE_NAME)
    subs = []
    loop = args.executor == "waitset"
    group = input_callback_group() if loop else None

    def subscribe(ty: type, topic: str, cb: Callable[[bytes], None]) -> None:
        subs.append(
            node.create_subscription(
                ty, topic, cb, INPUT_QOS_PROFILE, raw=True, callback_group=group
            )
        )

    def ignore(data: bytes) -> None:
        return None

    def answer(wid: str) -> Callable[[bytes], None]:
        outs = []
        for side in ("left", "right"):
            w = WrenchStamped()
            w.header.frame_id = contact_frame(wid, side)
            pub = node.create_publisher(
                WrenchStamped, f"~/{wid}/{side}/contact_wrench", OUTPUT_DEPTH
            )
            outs.append((pub, serialize_message(w)[STAMP_END:]))
        js = JointState(name=list(SAFETY_FIELDS), position=[0.0] * len(SAFETY_FIELDS))
        js.header.frame_id = wid
        pub = node.create_publisher(JointState, f"~/{wid}/safety", OUTPUT_DEPTH)
        outs.append((pub, serialize_message(js)[STAMP_END:]))

        def cb(data: bytes) -> None:
            stamp = data[:STAMP_END]
            for p, tail in outs:
                p.publish(stamp + tail)

        return cb

    bogies = set()
    for ws in params.vehicle.wheelsets:
        wt = wheelset_topics(params, ws.id)
        for topic in (wt.left_imu, wt.right_imu):
            subscribe(Imu, topic, ignore)
        subscribe(JointState, wt.deflection, answer(ws.id))
        bogies.add(wt.bogie_imu)
    for topic in sorted(bogies):
        subscribe(Imu, topic, ignore)
    subscribe(TwistStamped, resolve(params.inputs.speed_topic, "/"), ignore)
    spinner = None
    if loop:
        spinner = InputSpinner(node, subs, lock=threading.Lock(), on_dropped=lambda t, n: None)
    else:
        ex = make_executor(args.executor)
        ex.add_node(node)
    try:
        while rclpy.ok():
            if spinner is not None:
                spinner.spin_once(0.2)
            else:
                ex.spin_once(timeout_sec=0.2)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        if spinner is not None:
            spinner.shutdown()
        node.destroy_node()  # type: ignore[no-untyped-call]
        rclpy.try_shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main())
