"""package.xml: valid, complete for what the code imports, and every key resolves with rosdep.

rosdep runs for real, offline, against a pinned copy of the rosdistro entries
the keys use (test/data/rosdep/, written by scripts/pin_rosdep.py with the
rosdistro commit in each file's first line). The target is Ubuntu Noble, the
platform Jazzy is released for; this machine has no ROS apt packages, so
``rosdep check`` reports every dependency as "not satisfied" here: what the
test asserts is that every key resolves to a package (no "Cannot locate rosdep
definition"), and that a key rosdistro does not have makes it fail.
"""

from __future__ import annotations

import ast
import os
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from wr_force_monitor import __version__

ROOT = Path(__file__).resolve().parents[2]
PINNED = ROOT / "test" / "data" / "rosdep"
DEPEND_TAGS = ("depend", "exec_depend", "build_depend", "buildtool_depend", "test_depend")

#: Top-level module imported by the package or its launch file -> the rosdep key providing it.
IMPORT_KEYS = {
    "rclpy": "rclpy",
    "rcl_interfaces": "rcl_interfaces",
    "builtin_interfaces": "builtin_interfaces",
    "std_msgs": "std_msgs",
    "sensor_msgs": "sensor_msgs",
    "geometry_msgs": "geometry_msgs",
    "diagnostic_msgs": "diagnostic_msgs",
    "ament_index_python": "ament_index_python",
    "launch": "launch",
    "launch_ros": "launch_ros",
    "numpy": "python3-numpy",
    "scipy": "python3-scipy",
    "yaml": "python3-yaml",
    "matplotlib": "python3-matplotlib",
    "tqdm": "python3-tqdm",
    "numba": "python3-numba",
    "filterpy": "python3-filterpy-pip",
    # no keys of their own: mcap-ros2-support's pip package requires mcap, which requires both
    "mcap": "mcap-ros2-support",
    "zstandard": "mcap-ros2-support",
    "lz4": "mcap-ros2-support",
}
#: Optional features (imported inside functions, or a package of their own behind a pip
#: extra), with no rosdep key (pip only).
OPTIONAL_IMPORTS = {
    "foxglove": "the dashboard's Foxglove bridge (pip foxglove-sdk; rosdistro has no Python key)",
    "dask": "the fleet analysis, wr_force_monitor/fleet/ (pip extra [fleet]; no rosdep key)",
    "distributed": "the fleet analysis' Dask cluster (pip extra [fleet]; no rosdep key)",
}
#: pytest plugins the test options of pyproject.toml need -> their keys.
TEST_KEYS = {
    "pytest": "python3-pytest",
    "pytest_timeout": "python3-pytest-timeout",
    "pytest_benchmark": "python3-pytest-benchmark",
    "hypothesis": "python3-hypothesis",
    "rosbags": "python3-rosbags-pip",
}


def _depends(path: Path = ROOT / "package.xml") -> dict[str, set[str]]:
    root = ET.parse(path).getroot()
    return {tag: {e.text.strip() for e in root.iter(tag) if e.text} for tag in DEPEND_TAGS}


def _third_party_imports(*folders: Path) -> set[str]:
    stdlib = set(sys.stdlib_module_names)
    found: set[str] = set()
    for folder in folders:
        for path in folder.rglob("*.py"):
            for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
                if isinstance(node, ast.Import):
                    names = [a.name for a in node.names]
                elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
                    names = [node.module]
                else:
                    continue
                found |= {n.split(".")[0] for n in names}
    return {n for n in found if n not in stdlib and n != "wr_force_monitor" and n != "__future__"}


def test_package_xml_is_valid_format_3_and_matches_setup() -> None:
    from catkin_pkg.package import parse_package

    pkg = parse_package(str(ROOT / "package.xml"))
    pkg.validate()
    assert pkg.package_format == 3
    assert pkg.name == "wr_force_monitor"
    assert pkg.version == __version__
    assert pkg.get_build_type() == "ament_python"
    setup_text = (ROOT / "setup.py").read_text()
    assert f'version="{__version__}"' in setup_text


def test_every_import_has_its_dependency_declared() -> None:
    imports = _third_party_imports(ROOT / "wr_force_monitor", ROOT / "launch")
    imports -= set(OPTIONAL_IMPORTS)
    unmapped = imports - set(IMPORT_KEYS)
    assert not unmapped, f"imports without a rosdep key in IMPORT_KEYS: {sorted(unmapped)}"
    exec_keys = _depends()["exec_depend"]
    missing = {IMPORT_KEYS[m] for m in imports} - exec_keys
    assert not missing, f"package.xml lacks <exec_depend> for {sorted(missing)}"
    test_keys = _depends()["test_depend"]
    assert set(TEST_KEYS.values()) <= test_keys
    options = (ROOT / "pyproject.toml").read_text()
    assert "--benchmark-disable" in options  # needs pytest-benchmark under colcon test too


def _rosdep_env(tmp_path: Path) -> dict[str, str]:
    sources = tmp_path / "sources.list.d"
    sources.mkdir()
    (sources / "10-pinned.list").write_text(
        f"yaml file://{PINNED / 'base.yaml'}\nyaml file://{PINNED / 'python.yaml'}\n"
    )
    env = {
        k: v for k, v in os.environ.items() if k not in ("AMENT_PREFIX_PATH", "ROS_PACKAGE_PATH")
    }
    # (without them: the venv's ROS wheels would count as packages found "from source")
    return dict(
        env,
        ROSDEP_SOURCE_PATH=str(sources),
        ROS_HOME=str(tmp_path / "ros_home"),
        ROSDISTRO_INDEX_URL=f"file://{PINNED / 'index-v4.yaml'}",
        ROS_DISTRO="jazzy",
        ROS_PYTHON_VERSION="3",
    )


def _rosdep() -> str:
    exe = Path(sys.executable).with_name("rosdep")
    found = str(exe) if exe.exists() else shutil.which("rosdep")
    assert found, "rosdep is a test dependency (pip install rosdep; setup.py's dev extra)"
    return found


def _check(package_dir: Path, env: dict[str, str]) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [
            _rosdep(),
            "check",
            "--from-paths",
            str(package_dir),
            "--ignore-src",
            "--rosdistro",
            "jazzy",
            "--os",
            "ubuntu:noble",
        ],
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
    )


@pytest.mark.slow
def test_rosdep_resolves_every_key_against_pinned_rosdistro(tmp_path: Path) -> None:
    env = _rosdep_env(tmp_path)
    update = subprocess.run(
        [_rosdep(), "update", "--rosdistro", "jazzy"],
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert update.returncode == 0, update.stdout + update.stderr
    result = _check(ROOT, env)
    out = result.stdout + result.stderr
    assert "Cannot locate rosdep definition" not in out, out
    assert "ERROR" not in out, out
    unsatisfied = {line.split("\t")[1] for line in out.splitlines() if "\t" in line}
    # (pip keys count as satisfied where pip3 on PATH has them, e.g. under colcon in the venv)
    assert {"ros-jazzy-rclpy", "ros-jazzy-launch-ros"} <= unsatisfied, out
    # every key resolves to an Ubuntu Noble package (apt) or a pip package
    keys = sorted(set().union(*_depends().values()))
    resolve = subprocess.run(
        [_rosdep(), "resolve", *keys, "--rosdistro", "jazzy", "--os", "ubuntu:noble"],
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert resolve.returncode == 0, resolve.stdout + resolve.stderr
    lines = resolve.stdout.splitlines()
    assert [ln[len("#ROSDEP[") : -1] for ln in lines if ln.startswith("#ROSDEP[")] == keys
    packages = [ln for ln in lines if not ln.startswith("#")]
    assert "ros-jazzy-rclpy" in packages and "ros-jazzy-diagnostic-msgs" in packages
    assert "python3-numpy" in packages and "mcap-ros2-support" in packages

    # the keys the old package.xml used, which rosdistro does not have, fail the same check
    bad = tmp_path / "bad" / "wr_force_monitor"
    bad.mkdir(parents=True)
    text = (ROOT / "package.xml").read_text()
    text = text.replace(
        "<exec_depend>mcap-ros2-support</exec_depend>",
        "<exec_depend>python3-zstandard</exec_depend><exec_depend>python3-lz4</exec_depend>",
    )
    (bad / "package.xml").write_text(text)
    failed = _check(bad, env)
    assert failed.returncode != 0
    assert "python3-lz4" in failed.stdout + failed.stderr


@pytest.mark.parametrize("name", ["base.yaml", "python.yaml", "jazzy/distribution.yaml"])
def test_pinned_copies_say_where_they_come_from(name: str) -> None:
    first = (PINNED / name).read_text().splitlines()[0]
    assert first.startswith("# rosdistro ") and len(first.split()[2]) == 40
