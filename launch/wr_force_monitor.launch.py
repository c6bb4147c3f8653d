"""Launch the onboard node on a real ROS 2 install (``ros2 launch wr_force_monitor ...``).

Arguments: ``params_file`` (default: the package's config/ita_tram.yaml,
calibrated for the reference tram and keyed ``/**`` so it matches the node in
any namespace), ``namespace`` (the vehicle's namespace; input topics resolve in
it, outputs go to ``<namespace>/wr_force_monitor/...``) and ``log_level``.
Needs the ``launch`` and ``launch_ros`` packages of a ROS distribution (not on
PyPI); test/ros/test_node_namespaces.py reads this file with stand-ins for them
and starts the node with the command line it describes.
"""

from __future__ import annotations

import os

from ament_index_python.packages import get_package_share_directory
from launch.actions import DeclareLaunchArgument
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node

from launch import LaunchDescription


def generate_launch_description() -> LaunchDescription:
    share = get_package_share_directory("wr_force_monitor")
    default_params = os.path.join(share, "config", "ita_tram.yaml")
    return LaunchDescription(
        [
            DeclareLaunchArgument(
                "params_file", default_value=default_params, description="parameter file"
            ),
            DeclareLaunchArgument("namespace", default_value="", description="vehicle namespace"),
            DeclareLaunchArgument("log_level", default_value="info", description="log level"),
            Node(
                package="wr_force_monitor",
                executable="monitor",
                name="wr_force_monitor",
                namespace=LaunchConfiguration("namespace"),
                parameters=[LaunchConfiguration("params_file")],
                arguments=["--ros-args", "--log-level", LaunchConfiguration("log_level")],
                output="screen",
                emulate_tty=True,
            ),
        ]
    )
