"""The CDR alignment rule and the two cursors that walk CDR bytes: one home for both.

XCDR1 plain CDR (OMG DDS-XTypes 1.3, 7.4.1; what rmw_fastrtps writes for ROS 2
messages): every primitive is aligned to its own size (1, 2, 4 or 8 bytes),
counted *from the first byte after the 4-byte encapsulation header*; the
padding bytes are zero. A string is a uint32 length that counts the
terminating NUL, then its bytes and the NUL. A sequence is a uint32 count, then
its elements; the alignment of the first element is applied only when the
sequence is not empty (an empty sequence of float64 adds no padding).

:func:`align` / :func:`padding` are the rule; :class:`Reader` walks a message
body with it (bounds checked, a :class:`CdrError` naming the byte where the
bytes stop making sense); :class:`Writer` builds a body with it. Every decoder
and encoder of this package (cdr/layout, cdr/inputs, cdr/size,
cdr/fixed_layout, cdr/diagnostics) aligns through these; hot paths that
precompile a whole message into one ``struct.Struct`` compute their offsets
with :func:`align` once, when the layout is built.
"""

from __future__ import annotations

import struct
from collections.abc import Sequence
from typing import Final

from wr_force_monitor.cdr.encapsulation import HEADER, HEADER_SIZE, is_plain_little_endian

_U32: Final = struct.Struct("<I")
_ZEROS: Final = bytes(8)


def padding(pos: int, size: int) -> int:
    """Zero bytes before a primitive of ``size`` bytes at body offset ``pos``."""
    return -pos % size


def align(pos: int, size: int) -> int:
    """Body offset ``pos`` moved up to the next multiple of ``size``."""
    return pos + -pos % size


class CdrError(ValueError):
    """Bytes that do not walk as the message type (what breaks, and at which byte)."""


class Reader:
    """Walks the body of one serialized message; ``pos`` is relative to the body start.

    ``data`` is the whole message, encapsulation header included; a header that
    is not little-endian plain CDR is refused (:func:`is_plain_little_endian`).
    Subclasses set :attr:`error` to raise their own :class:`CdrError` subclass, and
    :attr:`empty_string_ok` to read a string of length 0 (no NUL; some writers) as "".
    """

    error: type[CdrError] = CdrError
    empty_string_ok: bool = False
    __slots__ = ("data", "pos", "size")

    def __init__(self, data: bytes | memoryview, pos: int = 0) -> None:
        if not is_plain_little_endian(bytes(data[:HEADER_SIZE])):
            raise self.error("not little-endian plain CDR (encapsulation header)")
        self.data = data
        self.pos = pos
        self.size = len(data) - HEADER_SIZE  # body bytes

    @property
    def at(self) -> int:
        """The absolute offset of the cursor in the message (header included)."""
        return HEADER_SIZE + self.pos

    def align(self, size: int) -> None:
        self.pos += -self.pos % size

    def need(self, n: int) -> None:
        if self.pos + n > self.size:
            raise self.error(
                f"truncated at byte {self.at} (needs {n} more of a message of "
                f"{self.size + HEADER_SIZE} bytes)"
            )

    def octet(self) -> int:
        self.need(1)
        value = self.data[HEADER_SIZE + self.pos]
        self.pos += 1
        return int(value)

    def u32(self) -> int:
        self.align(4)
        self.need(4)
        (value,) = _U32.unpack_from(self.data, HEADER_SIZE + self.pos)
        self.pos += 4
        return int(value)

    def string_span(self) -> tuple[int, int]:
        """(absolute start, length with the NUL) of the next string; checks the NUL."""
        n = self.u32()
        if n == 0 and self.empty_string_ok:
            return HEADER_SIZE + self.pos, 0
        if n == 0:
            raise self.error(f"CDR string of length 0 (no terminating NUL) at byte {self.at - 4}")
        self.need(n)
        start = HEADER_SIZE + self.pos
        if self.data[start + n - 1] != 0:
            raise self.error(f"CDR string without terminating NUL at byte {start}")
        self.pos += n
        return start, n

    def string(self) -> str:
        start, n = self.string_span()
        return bytes(self.data[start : start + n - 1]).decode("utf-8", "replace") if n else ""

    def float64s(self, count: int) -> int:
        """Skip ``count`` float64 values; returns the absolute offset of the first."""
        if count == 0:
            return HEADER_SIZE + self.pos
        self.align(8)
        self.need(8 * count)
        start = HEADER_SIZE + self.pos
        self.pos += 8 * count
        return start

    def float64_sequence(self) -> tuple[int, int]:
        """(absolute offset, count) of a sequence<float64>."""
        count = self.u32()
        return self.float64s(count), count


class Writer:
    """Builds the body of one message; :meth:`message` prepends the project's header."""

    __slots__ = ("buf",)

    def __init__(self) -> None:
        self.buf = bytearray()

    @property
    def pos(self) -> int:
        return len(self.buf)

    def align(self, size: int) -> None:
        self.buf += _ZEROS[: -len(self.buf) % size]

    def octet(self, value: int) -> None:
        self.buf.append(value)

    def u32(self, value: int) -> None:
        self.align(4)
        self.buf += _U32.pack(value)

    def put(self, item: bytes, alignment: int) -> None:
        """Bytes that start with a primitive of ``alignment`` bytes (a length, a count)."""
        self.buf += _ZEROS[: -len(self.buf) % alignment]
        self.buf += item

    def string(self, text: str) -> None:
        self.put(encoded_string(text), 4)

    def zeros(self, n: int, alignment: int) -> int:
        """``n`` zero bytes after aligning to ``alignment``; returns their body offset."""
        self.align(alignment)
        at = len(self.buf)
        self.buf += bytes(n)
        return at

    def float64s(self, values: Sequence[float]) -> int:
        """float64 ``values`` (a fixed array or a struct's fields) 8-aligned; their body offset."""
        self.align(8)
        at = len(self.buf)
        self.buf += struct.pack(f"<{len(values)}d", *values)
        return at

    def message(self, pad_to: int = 1) -> bytes:
        """Header + body, zero-padded to a multiple of ``pad_to`` bytes (4 on the wire)."""
        return HEADER + bytes(self.buf) + _ZEROS[: -len(self.buf) % pad_to]


def encoded_string(text: str) -> bytes:
    """A CDR string: uint32 length (with the NUL), UTF-8 bytes, NUL (to be put 4-aligned)."""
    raw = text.encode()
    return _U32.pack(len(raw) + 1) + raw + b"\x00"
