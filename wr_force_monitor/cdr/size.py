"""Exact CDR length of an rclpy message, to drop rclpy's serialization slack.

``rclpy.serialization.serialize_message`` (Jazzy, rmw_fastrtps) returns a buffer
as long as the type support's *estimated* size; the bytes past the real end of
the message are uninitialised memory, up to a dozen of them. A message taken
from the DDS wire (what rosbag2 records) ends at the real end, padded to 4 bytes,
and strict readers (rosbags) refuse more than 3 trailing bytes. This module
walks a message with the CDR rules (:mod:`wr_force_monitor.cdr.cursor`:
alignment relative to the byte after the 4-byte encapsulation header; no
alignment for an empty sequence) to find that end.
"""

from __future__ import annotations

import re
from typing import Any, Final

from wr_force_monitor.cdr.cursor import align
from wr_force_monitor.cdr.encapsulation import HEADER_SIZE

_PRIMITIVE_SIZE: Final[dict[str, int]] = {
    "boolean": 1,
    "octet": 1,
    "char": 1,
    "int8": 1,
    "uint8": 1,
    "int16": 2,
    "uint16": 2,
    "int32": 4,
    "uint32": 4,
    "float": 4,
    "int64": 8,
    "uint64": 8,
    "double": 8,
}
_SEQUENCE = re.compile(r"^sequence<(.+?)(?:, ?\d+)?>$")
_ARRAY = re.compile(r"^(.+)\[(\d+)\]$")
_STRING = re.compile(r"^string(?:<\d+>)?$")


class UnsupportedFieldError(Exception):
    """A field type the sizer does not handle (the caller keeps rclpy's buffer)."""


class _Walk:
    """Walks a message, noting the alignment gaps (body-relative [start, stop))."""

    def __init__(self) -> None:
        self.gaps: list[tuple[int, int]] = []

    def align(self, pos: int, size: int) -> int:
        aligned = align(pos, size)
        if aligned != pos:
            self.gaps.append((pos, aligned))
        return aligned


# A compiled field: (attribute, kind, element kind, primitive size). Kinds:
_PRIM, _STR, _MSG, _SEQ, _ARR = range(5)
_Plan = tuple[tuple[str, int, int, int], ...]
_PLANS: dict[Any, _Plan] = {}


def _element_kind(field_type: str) -> tuple[int, int]:
    size = _PRIMITIVE_SIZE.get(field_type)
    if size is not None:
        return _PRIM, size
    if _STRING.match(field_type):
        return _STR, 4
    if "/" in field_type:
        return _MSG, 0
    raise UnsupportedFieldError(field_type)


def _plan(cls: Any) -> _Plan:
    plan = _PLANS.get(cls)
    if plan is None:
        entries = []
        for name, field_type in cls.get_fields_and_field_types().items():
            seq = _SEQUENCE.match(field_type)
            arr = None if seq else _ARRAY.match(field_type)
            if seq is not None:
                kind, size = _element_kind(seq.group(1))
                entries.append((name, _SEQ, kind, size))
            elif arr is not None:
                kind, size = _element_kind(arr.group(1))
                entries.append((name, _ARR, kind, size))
            else:
                kind, size = _element_kind(field_type)
                entries.append((name, kind, kind, size))
        plan = _PLANS[cls] = tuple(entries)
    return plan


def _one_end(w: _Walk, kind: int, size: int, value: Any, pos: int) -> int:
    if kind == _PRIM:
        return w.align(pos, size) + size
    if kind == _STR:
        return w.align(pos, 4) + 4 + len(value.encode()) + 1
    return _message_end(w, value, pos)


def _message_end(w: _Walk, msg: Any, pos: int) -> int:
    for name, kind, element, size in _plan(type(msg)):
        value = getattr(msg, name)
        if kind in (_SEQ, _ARR):
            if kind == _SEQ:
                pos = w.align(pos, 4) + 4
            count = len(value)
            if count == 0:
                continue
            if element == _PRIM:
                pos = w.align(pos, size) + size * count
            else:
                for item in value:
                    pos = _one_end(w, element, size, item, pos)
        else:
            pos = _one_end(w, kind, size, value, pos)
    return pos


def exact_length(msg: Any) -> int:
    """Bytes of the message's CDR serialization, encapsulation header included, no padding."""
    return HEADER_SIZE + _message_end(_Walk(), msg, 0)


def trim_serialization(data: bytes, msg: Any) -> bytes:
    """``data`` cut at the message's real end, zero-padded to a multiple of 4 bytes.

    The alignment gaps inside the message are zeroed as well: rclpy leaves
    whatever was in memory there, which would make recordings differ from run to
    run and leak process memory into files.
    """
    walk = _Walk()
    try:
        end = HEADER_SIZE + _message_end(walk, msg, 0)
    except UnsupportedFieldError:
        return data
    if end > len(data) or end < HEADER_SIZE:
        return data  # the sizer disagrees with rclpy: keep rclpy's bytes
    out = bytearray(data[:end])
    for start, stop in walk.gaps:
        out[HEADER_SIZE + start : HEADER_SIZE + stop] = bytes(stop - start)
    out += bytes(align(end, 4) - end)
    return bytes(out)
