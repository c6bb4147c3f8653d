"""``wr-force-monitor node [--params FILE] [--ros-args ...]``: run the onboard node.

The file is validated first (a clear message and exit code 2, no traceback);
the node then starts with it as its ROS parameter file, exactly as
``ros2 run wr_force_monitor monitor --ros-args --params-file FILE`` does.
"""

from __future__ import annotations

import argparse
from typing import Any

from wr_force_monitor.cli.params_option import add_params_argument, load_checked, params_path


def register(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "node",
        help="run the onboard ROS 2 node",
        description=(
            "Run the wr_force_monitor node with a parameter file. Arguments after "
            "--ros-args go to ROS (remappings, -p name:=value, --log-level ...)."
        ),
    )
    add_params_argument(p)
    p.add_argument(
        "--executor",
        choices=("waitset", "events", "single"),
        default="waitset",
        help="how the node is spun: waitset (its own loop over the inputs, memory bounded "
        "under overload; the default), events (rclpy's EventsExecutor, unbounded handler "
        "queue under overload) or single (SingleThreadedExecutor)",
    )
    p.add_argument(
        "--ros-args",
        nargs=argparse.REMAINDER,
        default=[],
        metavar="ARG",
        help="ROS arguments (everything after --ros-args)",
    )
    p.set_defaults(func=run)


def ros_arguments(params_file: str, extra: list[str]) -> list[str]:
    """argv for rclpy: the parameter file first, then the user's own ROS arguments."""
    return ["wr_force_monitor", "--ros-args", "--params-file", params_file, *extra]


def run(args: argparse.Namespace) -> int:
    params_file = params_path(args)
    load_checked(params_file, "node")  # refuses a bad file with every problem named
    from wr_force_monitor.ros.node import run as run_node

    return run_node(ros_arguments(str(params_file), list(args.ros_args)), executor=args.executor)
