<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>wr_force_monitor</name>
  <version>0.1.0</version>
  <description>
    Onboard estimation of wheel-rail contact forces (per-wheel Q and Y, wheelset
    H, Y/Q, wheel unloading, track-shift force) from axle-box accelerometers,
    primary-suspension displacement sensors, a bogie gyro and speed, after
    Bulduk and Metin (Machines 2025, 13, 1105); with an open reference vehicle
    model, MCAP recording and offline replay, calibration and evaluation tools.
  </description>
  <maintainer email="maintainers@wr-force-monitor.invalid">wr_force_monitor maintainers</maintainer>
  <license>Apache-2.0</license>

  <!-- Every key below resolves with rosdep (rosdistro's rosdep/*.yaml and jazzy's
       distribution.yaml); test/ros_package/test_package_xml.py checks them against a
       pinned copy of those entries and test/data/rosdep/README.md says how to re-pin. -->
  <!-- ROS 2 (the node, its messages, its parameter service, the launch file) -->
  <exec_depend>rclpy</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>builtin_interfaces</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>ament_index_python</exec_depend>
  <exec_depend>launch</exec_depend>
  <exec_depend>launch_ros</exec_depend>

  <!-- Python libraries -->
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-tqdm</exec_depend>
  <exec_depend>python3-numba</exec_depend>
  <exec_depend>python3-filterpy-pip</exec_depend>
  <!-- The Python mcap library and its zstandard and lz4 codecs (used directly) have no
       rosdep key of their own; this pip key installs mcap, which requires both. -->
  <exec_depend>mcap-ros2-support</exec_depend>
  <!-- Optional, pip only (no rosdep key): foxglove-sdk for the dashboard's Foxglove bridge,
       dask[distributed] for the fleet analysis (wr_force_monitor/fleet/, extra [fleet]). -->

  <!-- colcon test (pytest with the options of pyproject.toml) -->
  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-pytest-timeout</test_depend>
  <test_depend>python3-pytest-benchmark</test_depend>
  <test_depend>python3-hypothesis</test_depend>
  <test_depend>python3-rosbags-pip</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
