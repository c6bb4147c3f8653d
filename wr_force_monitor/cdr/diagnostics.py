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

from wr_force_monitor.cdr.cursor import CdrError, Reader, encoded_string, padding
from wr_force_monitor.cdr.encapsulation import HEADER

#: The type these bytes are (for recording them).
DIAGNOSTIC_ARRAY: Final = "diagnostic_msgs/msg/DiagnosticArray"
_STAMP: Final = struct.Struct("<iI")
_U32: Final = struct.Struct("<I")

Status = tuple[int, str, str, str, Sequence[tuple[str, str]]]


def _padded_string(text: str) -> bytes:
    """A CDR string followed by the zeros that 4-align what comes after it."""
    raw = encoded_string(text)
    return raw + bytes(padding(len(raw), 4))


#: ``_LEVELS[r][level]``: a status's level octet at 4k + r (no alignment: an octet) and
#: the zeros that 4-align the status's name after it.
_LEVELS: Final = tuple(
    tuple(bytes((level,)) + bytes(padding(r + 1, 4)) for level in range(256)) for r in range(4)
)


class DiagnosticArrayEncoder:
    """Encodes DiagnosticArray messages; keeps the encodings of strings that repeat."""

    def __init__(self, frame_id: str = "") -> None:
        self.frame_id = frame_id
        self._cache: dict[str, bytes] = {}

    def _string(self, text: str) -> bytes:
        """:func:`_padded_string` of a text that repeats (names, keys), cached."""
        got = self._cache.get(text)
        if got is None:
            got = _padded_string(text)
            if len(self._cache) < 4096:
                self._cache[text] = got
        return got

    def encode(self, stamp_ns: int, statuses: Sequence[Status]) -> bytes:
        """The serialized message, zero-padded to 4 bytes as on the wire.

        The bytes of the CDR rules (tested against rclpy): every string length
        and sequence count is 4-aligned, a status's level octet is not. Written
        as one join of pieces that each end 4-aligned, except a status's last
        value, which the next level octet follows unaligned (``tail``: its bytes
        past a multiple of 4).
        """
        string, padded = self._string, _padded_string
        sec, nanosec = divmod(stamp_ns, 1_000_000_000)
        parts = [HEADER, _STAMP.pack(sec, nanosec), string(self.frame_id)]
        parts.append(_U32.pack(len(statuses)))
        tail = 0
        for level, name, message, hardware_id, values in statuses:
            parts += (
                _LEVELS[tail][level],
                string(name),
                padded(message),
                string(hardware_id),
                _U32.pack(len(values)),
            )
            tail = 0
            for key, value in values:
                parts.append(string(key))
                parts.append(padded(value))
            if values:  # the last value unpadded: an octet may follow
                last = encoded_string(values[-1][1])
                parts[-1] = last
                tail = len(last) % 4
        parts.append(bytes(padding(tail, 4)))  # the message padded to 4 bytes, as on the wire
        return b"".join(parts)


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
