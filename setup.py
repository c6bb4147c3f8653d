"""ament_python package set-up for wr_force_monitor.

On a real ROS 2 Jazzy install, rclpy and the message packages come from the
distribution (see package.xml) and `colcon build` uses this file. On a plain
Python machine the ROS 2 parts come from PyPI wheels through the `pypi-ros`
extra. The onboard node needs no extra beyond that; the reference model's
compiled kernel is ``[sim]`` (numba), the report's figures ``[report]``
(matplotlib), many recordings on Dask ``[fleet]``: ``pip install -e
'.[pypi-ros,sim,report,dev,dashboard,fleet]'`` (what ``make`` does).
"""

from glob import glob

from setuptools import find_packages, setup

PACKAGE = "wr_force_monitor"

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=find_packages(exclude=["test", "test.*"]),
    package_data={PACKAGE: ["sim/data/*", "data/*", "dashboard/static/*", "dashboard/share/*"]},
    data_files=[
        ("share/ament_index/resource_index/packages", [f"resource/{PACKAGE}"]),
        (f"share/{PACKAGE}", ["package.xml"]),
        (f"share/{PACKAGE}/config", glob("config/*.yaml")),
        (f"share/{PACKAGE}/config/scenarios", glob("config/scenarios/*.yaml")),
        (f"share/{PACKAGE}/config/campaign", glob("config/campaign/*.yaml")),
        (f"share/{PACKAGE}/launch", glob("launch/*.py")),
        # diagnostic_aggregator analyzers and the Foxglove layout (docs/dashboard.md)
        (f"share/{PACKAGE}/dashboard", glob(f"{PACKAGE}/dashboard/share/*")),
    ],
    python_requires=">=3.11",
    install_requires=[
        "numpy>=1.26",
        "scipy>=1.11",
        "filterpy>=1.4.5",
        "mcap>=1.2",
        "zstandard>=0.22",
        "lz4>=4.3",
        "PyYAML>=6.0",
        "tqdm>=4.66",
    ],
    extras_require={
        # The onboard node, replay, calibrate and assess need none of these.
        # The reference model's compiled wheel-rail contact kernel (sim/contact.py); without
        # it the reference model runs its numpy path (same numbers, several times slower).
        "sim": ["numba>=0.60"],
        # The figures of `evaluate --plots` and of the demo's report.
        "report": ["matplotlib>=3.8"],
        # ROS 2 Jazzy from PyPI wheels, for machines without a ROS install.
        "pypi-ros": [
            "ros-jazzy-rclpy[fastrtps]",
            "ros-jazzy-common-interfaces",
        ],
        # The dashboard's optional Foxglove WebSocket server (wr-force-monitor dashboard --foxglove).
        "dashboard": ["foxglove-sdk>=0.30"],
        # `wr-force-monitor fleet`: many recordings on a Dask cluster (LocalCluster by default),
        # its report's figures with matplotlib.
        "fleet": [
            "dask[distributed]>=2024.1",
            "matplotlib>=3.8",
        ],
        "dev": [
            "pytest>=8",
            "pytest-timeout>=2.3",
            "pytest-xdist>=3.5",  # make test-fast runs the tests on every core
            "hypothesis>=6.100",
            "pytest-benchmark>=4",
            "mypy>=1.10",
            "ruff>=0.5",
            "rosbags>=0.10",
            "mcap-ros2-support>=0.5",  # a second independent decoder of the schemas in tests
            "types-PyYAML",
            "types-tqdm",
            "selenium>=4.20",  # the dashboard's tests in headless Chromium (Debian's chromium-driver)
            "foxglove-sdk>=0.30",
            "websocket-client>=1.6",  # a Foxglove WebSocket client in the bridge's test
            "rosdep>=0.25",  # test/packaging: package.xml's keys resolve (pinned rosdistro)
            "colcon-common-extensions>=0.3",  # .ci/run: colcon build && colcon test
        ],
    },
    zip_safe=True,
    maintainer="wr_force_monitor maintainers",
    maintainer_email="maintainers@wr-force-monitor.invalid",
    description="Onboard wheel-rail contact force estimation (ROS 2 Jazzy).",
    license="Apache-2.0",
    # colcon test runs pytest (not unittest) when pytest is listed here
    tests_require=["pytest", "pytest-timeout", "pytest-benchmark", "hypothesis", "rosbags"],
    entry_points={
        "console_scripts": [
            "wr-force-monitor = wr_force_monitor.cli.main:main",
            # Names for `ros2 run wr_force_monitor <name>` on a real ROS install.
            "monitor = wr_force_monitor.ros.node:main",
            "play = wr_force_monitor.cli.main:play_main",
            "replay = wr_force_monitor.cli.main:replay_main",
        ],
    },
)
