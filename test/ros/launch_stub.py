"""The launch file read without ROS's ``launch`` (not on PyPI): what it would start.

Stand-ins for the few ``launch`` / ``launch_ros`` classes the launch file uses
record their arguments; :func:`node_command` turns the recorded description
into the command line ``ros2 launch`` runs for a ``launch_ros.actions.Node``
(executable, its ``arguments``, then ``--ros-args -r __node:=NAME -r __ns:=NS
--params-file FILE`` for each parameter file), with ``name:=value``
launch arguments applied over the declared defaults.
"""

from __future__ import annotations

import runpy
import sys
import types
from pathlib import Path
from typing import Any


class _Recorded:
    def __init__(self, *args: Any, **kwargs: Any) -> None:
        self.args, self.kwargs = args, kwargs


class DeclareLaunchArgument(_Recorded):
    pass


class LaunchConfiguration(_Recorded):
    pass


class Node(_Recorded):
    pass


class LaunchDescription(_Recorded):
    pass


def load_launch_description(path: Path, share_dir: Path) -> LaunchDescription:
    """Run the launch file's ``generate_launch_description`` with the stand-ins."""
    modules = {
        "launch": types.ModuleType("launch"),
        "launch.actions": types.ModuleType("launch.actions"),
        "launch.substitutions": types.ModuleType("launch.substitutions"),
        "launch_ros": types.ModuleType("launch_ros"),
        "launch_ros.actions": types.ModuleType("launch_ros.actions"),
        "ament_index_python": types.ModuleType("ament_index_python"),
        "ament_index_python.packages": types.ModuleType("ament_index_python.packages"),
    }
    modules["launch"].LaunchDescription = LaunchDescription  # type: ignore[attr-defined]
    modules["launch.actions"].DeclareLaunchArgument = DeclareLaunchArgument  # type: ignore[attr-defined]
    modules["launch.substitutions"].LaunchConfiguration = LaunchConfiguration  # type: ignore[attr-defined]
    modules["launch_ros.actions"].Node = Node  # type: ignore[attr-defined]

    def share(package: str) -> str:
        assert package == "wr_force_monitor"
        return str(share_dir)

    modules["ament_index_python.packages"].get_package_share_directory = share  # type: ignore[attr-defined]
    saved = {name: sys.modules.get(name) for name in modules}
    sys.modules.update(modules)
    try:
        description = runpy.run_path(str(path))["generate_launch_description"]()
    finally:
        for name, module in saved.items():
            if module is None:
                sys.modules.pop(name, None)
            else:
                sys.modules[name] = module
    assert isinstance(description, LaunchDescription)
    return description


def node_command(description: LaunchDescription, **launch_args: str) -> tuple[str, list[str]]:
    """(executable, argv after it) of the description's one Node, as ros2 launch builds it."""
    actions = description.args[0]
    values: dict[str, str] = {}
    for a in actions:
        if isinstance(a, DeclareLaunchArgument):
            values[a.args[0]] = a.kwargs["default_value"]
    unknown = set(launch_args) - set(values)
    assert not unknown, f"the launch file declares no argument {sorted(unknown)}"
    values.update(launch_args)

    def resolve(x: Any) -> str:
        return values[x.args[0]] if isinstance(x, LaunchConfiguration) else str(x)

    (node,) = [a for a in actions if isinstance(a, Node)]
    kw = node.kwargs
    argv = [resolve(x) for x in kw.get("arguments", [])]
    argv += ["--ros-args", "-r", f"__node:={kw['name']}"]
    namespace = resolve(kw.get("namespace", ""))
    if namespace:
        argv += ["-r", f"__ns:={namespace if namespace.startswith('/') else '/' + namespace}"]
    for p in kw.get("parameters", []):
        argv += ["--params-file", resolve(p)]
    return str(kw["executable"]), argv
