"""ROS 2 message definitions as rosbag2 stores them in MCAP schemas.

rosbag2 (``rosbag2_cpp::LocalMessageDefinitionSource``) builds the ``ros2msg``
schema text from the ``.msg`` files of the ament index: the root definition,
then each dependency, depth first in sorted order of its name, each preceded by
a newline, a line of 80 ``=`` and a line ``MSG: pkg/Type``. A dependency's name
is written as it appears in the field declaration (``geometry_msgs/Vector3``),
a bare name is qualified with the package of the file it appears in.
"""

from __future__ import annotations

import importlib
import json
import os
import re
import sys
from functools import cache
from pathlib import Path
from typing import Any

from wr_force_monitor.bag.errors import UnknownMessageTypeError
from wr_force_monitor.config.files import prefixes

#: The ``ros2msg`` delimiter line (80 '=').
DELIMITER = "=" * 80

_PRIMITIVES = frozenset(
    {
        "bool",
        "byte",
        "char",
        "float32",
        "float64",
        "int8",
        "uint8",
        "int16",
        "uint16",
        "int32",
        "uint32",
        "int64",
        "uint64",
        "string",
        "wstring",
    }
)
# First token of each declaration line, as rosbag2's MSG_FIELD_TYPE_REGEX reads it.
_FIELD_TYPE = re.compile(r"(?:^|\n)\s*([a-zA-Z0-9_/]+)(?:\[[^\]]*\])?\s+")
_TYPE_NAME = re.compile(r"^([a-zA-Z][a-zA-Z0-9_]*)/(?:(msg)/)?([a-zA-Z][a-zA-Z0-9_]*)$")


def split_type_name(type_name: str) -> tuple[str, str]:
    """``"sensor_msgs/msg/Imu"`` or ``"sensor_msgs/Imu"`` -> ``("sensor_msgs", "Imu")``."""
    match = _TYPE_NAME.match(type_name)
    if match is None:
        raise UnknownMessageTypeError(
            f"message type {type_name!r} is not of the form 'package/msg/Type'"
        )
    return match.group(1), match.group(3)


def normalize_type_name(type_name: str) -> str:
    """Canonical ROS 2 type name ``pkg/msg/Type``."""
    package, name = split_type_name(type_name)
    return f"{package}/msg/{name}"


_TYPE_NAMES: dict[type, str] = {}


def type_name_of(msg: Any) -> str:
    """``pkg/msg/Type`` of an rclpy message instance (from its generated module)."""
    cls = type(msg)
    known = _TYPE_NAMES.get(cls)
    if known is not None:
        return known
    parts = cls.__module__.split(".")
    if len(parts) < 2 or parts[1] != "msg" or not hasattr(cls, "_TYPE_SUPPORT"):
        raise UnknownMessageTypeError(
            f"{cls.__module__}.{cls.__name__} is not a generated ROS 2 message class"
        )
    name = _TYPE_NAMES[cls] = f"{parts[0]}/msg/{cls.__name__}"
    return name


def _share_file(package: str, name: str, suffix: str) -> Path:
    """``<prefix>/share/<package>/msg/<name><suffix>`` in the first prefix holding it.

    The prefixes are AMENT_PREFIX_PATH's, then the interpreter's (pip-installed ROS
    wheels put the definitions there; a sourced colcon workspace of this package
    alone sets AMENT_PREFIX_PATH to a prefix without them).
    """
    searched = prefixes()
    for prefix in searched:
        candidate = prefix / "share" / package / "msg" / f"{name}{suffix}"
        if candidate.is_file():
            return candidate
    raise UnknownMessageTypeError(
        f"no definition {package}/msg/{name}{suffix} under AMENT_PREFIX_PATH "
        f"({os.environ.get('AMENT_PREFIX_PATH', 'unset')}) nor under the interpreter's "
        f"prefix {sys.prefix}: searched {os.pathsep.join(map(str, searched))}"
    )


@cache
def _msg_text(package: str, name: str) -> str:
    return _share_file(package, name, ".msg").read_text(encoding="utf-8")


def _dependencies(text: str, package: str) -> list[str]:
    found: set[str] = set()
    for match in _FIELD_TYPE.finditer(text):
        field_type = match.group(1)
        if field_type in _PRIMITIVES:
            continue
        found.add(field_type if "/" in field_type else f"{package}/{field_type}")
    return sorted(found)


@cache
def full_message_definition(type_name: str) -> str:
    """The complete ``ros2msg`` text of a type, byte for byte as rosbag2 writes it."""
    seen: set[str] = set()

    def append(dep_name: str, depth: int) -> str:
        if depth <= 0:
            raise UnknownMessageTypeError(f"definition of {type_name!r} nests too deeply")
        package, name = split_type_name(dep_name)
        text = _msg_text(package, name)
        result = text
        for dep in _dependencies(text, package):
            if dep not in seen:
                seen.add(dep)
                result += f"\n{DELIMITER}\nMSG: {dep}\n" + append(dep, depth - 1)
        return result

    return append(type_name, 50)


@cache
def type_description_hash(type_name: str) -> str:
    """REP-2011 type hash (``RIHS01_...``) from the package's ``.json``; "" when absent."""
    package, name = split_type_name(type_name)
    try:
        path = _share_file(package, name, ".json")
    except UnknownMessageTypeError:
        return ""
    data = json.loads(path.read_text(encoding="utf-8"))
    wanted = normalize_type_name(type_name)
    for entry in data.get("type_hashes", []):
        if entry.get("type_name") == wanted:
            return str(entry.get("hash_string", ""))
    return ""


@cache
def message_class(type_name: str) -> Any:
    """The rclpy message class of ``pkg/msg/Type``.

    The generated module is imported as any Python module (sys.path): it needs no
    AMENT_PREFIX_PATH, and this package never sets it (test/bag/test_definitions.py).
    """
    package, name = split_type_name(type_name)
    try:
        module = importlib.import_module(f"{package}.msg")
        return getattr(module, name)
    except (ImportError, AttributeError) as exc:
        raise UnknownMessageTypeError(
            f"message type {type_name!r} is not installed (no Python module {package}.msg.{name})"
        ) from exc
