"""Byte layout of one CDR message of the types the vectorised reader decodes.

CDR (XCDR1) as rclpy/Fast-CDR writes it, walked with the shared
:class:`~wr_force_monitor.cdr.cursor.Reader` (the alignment rule lives there).

:func:`layout_of` walks one message and returns where its float64 fields start
(absolute offsets in the message) and which byte ranges fix that layout (string
lengths, sequence counts, joint names, the header). Every message of equal
length whose structural bytes equal those of the walked one has exactly the
same layout, so its fields can be read at the same offsets.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Final

from wr_force_monitor.cdr.cursor import CdrError, Reader
from wr_force_monitor.cdr.encapsulation import HEADER_SIZE

ENCAPSULATION_HEADER: Final = HEADER_SIZE


class LayoutMismatchError(CdrError):
    """The bytes do not walk as the type (big-endian, malformed, not this type)."""


@dataclass(frozen=True)
class Layout:
    """Offsets of the numeric fields of one message and the bytes that fix them."""

    length: int
    #: field name -> (absolute offset of the first float64, number of float64)
    fields: dict[str, tuple[int, int]]
    #: absolute [start, stop) byte ranges that must be equal for the layout to hold
    structure: tuple[tuple[int, int], ...]
    #: JointState names / MultiArray labels (decoded from structural bytes)
    names: tuple[str, ...] = ()
    has_header: bool = True


class _Cursor(Reader):
    """The shared reader, noting the byte ranges (counts, lengths, names) that fix the layout."""

    error = LayoutMismatchError
    __slots__ = ("structure",)

    def __init__(self, data: bytes) -> None:
        super().__init__(data)
        self.structure: list[tuple[int, int]] = [(0, ENCAPSULATION_HEADER)]

    def count(self, structural: bool = True) -> int:
        value = self.u32()
        if structural:
            self.structure.append((self.at - 4, self.at))
        return value

    def text(self, content_structural: bool) -> str:
        start, n = self.string_span()
        self.structure.append((start - 4, start))  # its length
        if content_structural:
            self.structure.append((start, start + n))
        return bytes(self.data[start : start + n - 1]).decode(errors="replace")

    def sequence(self) -> tuple[int, int]:
        count = self.count()
        return self.float64s(count), count


def _start(data: bytes) -> _Cursor:
    return _Cursor(data)


def _header(c: _Cursor) -> None:
    c.count(structural=False)  # stamp.sec
    c.count(structural=False)  # stamp.nanosec
    c.text(content_structural=False)  # frame_id: its length fixes the layout


def _fixed(data: bytes, blocks: tuple[tuple[str, int], ...]) -> Layout:
    """Header, then float64 blocks back to back (unnamed blocks are skipped)."""
    c = _start(data)
    _header(c)
    fields: dict[str, tuple[int, int]] = {}
    for name, count in blocks:
        if name:
            fields[name] = (c.float64s(count), count)
        else:
            c.float64s(count)
    return Layout(len(data), fields, tuple(c.structure))


def imu_layout(data: bytes) -> Layout:
    return _fixed(
        data,
        (
            ("orientation", 4),
            ("", 9),
            ("angular_velocity", 3),
            ("", 9),
            ("linear_acceleration", 3),
            ("", 9),
        ),
    )


def twist_stamped_layout(data: bytes) -> Layout:
    return _fixed(data, (("linear", 3), ("angular", 3)))


def wrench_stamped_layout(data: bytes) -> Layout:
    return _fixed(data, (("force", 3), ("torque", 3)))


def point_stamped_layout(data: bytes) -> Layout:
    return _fixed(data, (("point", 3),))


def joint_state_layout(data: bytes) -> Layout:
    c = _start(data)
    _header(c)
    names = tuple(c.text(content_structural=True) for _ in range(c.count()))
    fields: dict[str, tuple[int, int]] = {}
    for name in ("position", "velocity", "effort"):
        fields[name] = c.sequence()
    return Layout(len(data), fields, tuple(c.structure), names=names)


def float64_multi_array_layout(data: bytes) -> Layout:
    c = _start(data)
    labels: list[str] = []
    for _ in range(c.count()):
        labels.append(c.text(content_structural=True))
        c.count()  # size
        c.count()  # stride
    c.count()  # data_offset
    fields = {"data": c.sequence()}
    return Layout(len(data), fields, tuple(c.structure), names=tuple(labels), has_header=False)


LAYOUTS: Final[dict[str, Callable[[bytes], Layout]]] = {
    "sensor_msgs/msg/Imu": imu_layout,
    "sensor_msgs/msg/JointState": joint_state_layout,
    "geometry_msgs/msg/TwistStamped": twist_stamped_layout,
    "geometry_msgs/msg/WrenchStamped": wrench_stamped_layout,
    "geometry_msgs/msg/PointStamped": point_stamped_layout,
    "std_msgs/msg/Float64MultiArray": float64_multi_array_layout,
}
