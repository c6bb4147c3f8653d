"""diagnostic_msgs/DiagnosticArray written straight to CDR bytes.

The node publishes every wheelset's status on ``~/alarms`` and ``/diagnostics``
once per ``alarm_period_s`` and on every level change: six statuses of 20 to 50
KeyValues. Building those as rclpy messages and serializing them takes about
2 ms of the node's single thread, enough to delay the samples behind it past
the latency goal. Written here directly (XCDR1 little endian, what rmw
produces and rclpy's ``serialize_message`` returns byte for byte, tested), it
takes a fraction of that; the keys' encodings are cached as they repeat.

A status is ``(level, name, message, hardware_id, [(key, value), ...])``.
"""

from __future__ import annotations

import struct
from collections.abc import Sequence
from typing import Final

from wr_force_monitor.cdr.cursor import CdrError, Reader, Writer, encoded_string

#: The type these bytes are (for recording them).
DIAGNOSTIC_ARRAY: Final = "diagnostic_msgs/msg/DiagnosticArray"
_STAMP: Final = struct.Struct("<iI")
_U32: Final = struct.Struct("<I")

Status = tuple[int, str, str, str, Sequence[tuple[str, str]]]


class DiagnosticArrayEncoder:
    """Encodes DiagnosticArray messages; keeps the encodings of strings that repeat."""

    def __init__(self, frame_id: str = "") -> None:
        self.frame_id = frame_id
        self._cache: dict[str, bytes] = {}

    def _string(self, text: str, cache: bool) -> bytes:
        """The CDR string of ``text`` (the length must start 4-aligned)."""
        if cache:
            got = self._cache.get(text)
            if got is not None:
                return got
        out = encoded_string(text)
        if cache and len(self._cache) < 4096:
            self._cache[text] = out
        return out

    def encode(self, stamp_ns: int, statuses: Sequence[Status]) -> bytes:
        """The serialized message, zero-padded to 4 bytes as on the wire.

        Every string length and sequence count is 4-aligned, the level octet is
        not (the shared :class:`~wr_force_monitor.cdr.cursor.Writer`).
        """
        w = Writer()
        put, string = w.put, self._string
        sec, nanosec = divmod(stamp_ns, 1_000_000_000)
        w.buf += _STAMP.pack(sec, nanosec)
        put(string(self.frame_id, True), 4)
        put(_U32.pack(len(statuses)), 4)
        for level, name, message, hardware_id, values in statuses:
            w.octet(level)
            put(string(name, True), 4)
            put(string(message, False), 4)
            put(string(hardware_id, True), 4)
            put(_U32.pack(len(values)), 4)
            for key, value in values:
                put(string(key, True), 4)
                put(string(value, False), 4)
        return w.message(pad_to=4)


class DiagnosticArrayDecodeError(CdrError):
    """Bytes that are not a little-endian CDR DiagnosticArray (what it breaks in the text)."""


class _Reader(Reader):
    error = DiagnosticArrayDecodeError
    empty_string_ok = True  # read leniently: the dashboard shows any writer's statuses
    __slots__ = ()


def decode(data: bytes) -> tuple[int, str, list[Status]]:
    """(stamp_ns, frame_id, statuses) of a serialized DiagnosticArray: the inverse of
    :meth:`DiagnosticArrayEncoder.encode` for any writer's bytes (XCDR1 little endian,
    plain CDR: a parameter list is refused, as every decoder here does).

    Raises :class:`DiagnosticArrayDecodeError` naming the offset where the bytes stop
    making sense (truncated, big endian, a count beyond the message's length).
    """
    r = _Reader(data)
    r.need(8)
    sec, nanosec = _STAMP.unpack_from(data, r.at)
    r.pos = 8
    frame_id = r.string()
    statuses: list[Status] = []
    for _ in range(r.u32()):
        level = r.octet()
        name = r.string()
        message = r.string()
        hardware_id = r.string()
        count = r.u32()
        if count * 8 > r.size - r.pos:
            raise DiagnosticArrayDecodeError(f"{count} key values cannot fit at byte {r.at}")
        values = [(r.string(), r.string()) for _ in range(count)]
        statuses.append((level, name, message, hardware_id, values))
    return sec * 1_000_000_000 + nanosec, frame_id, statuses
