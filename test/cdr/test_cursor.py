"""The one CDR alignment rule and the shared cursors, against hand-worked bytes and rclpy."""

from __future__ import annotations

import struct

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from wr_force_monitor.cdr.cursor import CdrError, Reader, Writer, align, padding
from wr_force_monitor.cdr.encapsulation import HEADER


@pytest.mark.parametrize(
    ("pos", "size", "aligned"),
    [(0, 8, 0), (1, 8, 8), (7, 8, 8), (8, 8, 8), (9, 4, 12), (12, 4, 12), (13, 2, 14), (5, 1, 5)],
)
def test_alignment_by_hand(pos: int, size: int, aligned: int) -> None:
    assert align(pos, size) == aligned == pos + padding(pos, size)


def test_a_header_and_a_double_by_hand() -> None:
    """std_msgs/Header with frame_id "ab" then a float64: sec, nanosec (8 bytes), length 3,
    "ab\\0" (15 bytes of body so far), 1 zero byte to the 8-aligned double at body 16."""
    w = Writer()
    w.buf += struct.pack("<iI", 7, 9)
    w.string("ab")
    w.align(8)
    w.buf += struct.pack("<d", 1.5)
    data = w.message()
    assert data == HEADER + struct.pack("<iII", 7, 9, 3) + b"ab\x00" + bytes(1) + struct.pack(
        "<d", 1.5
    )
    r = Reader(data)
    assert (r.u32(), r.u32(), r.string()) == (7, 9, "ab")
    assert r.float64s(1) == 4 + 16
    assert r.pos == r.size


def test_the_reader_names_the_byte_where_it_stops() -> None:
    w = Writer()
    w.u32(100)  # a string length that runs past the end
    w.buf += b"abc"
    with pytest.raises(CdrError, match=r"truncated at byte 8 \(needs 100 more of a message of 11"):
        Reader(w.message()).string()
    with pytest.raises(CdrError, match="no terminating NUL"):
        Reader(HEADER + bytes(4)).string()
    with pytest.raises(CdrError, match="without terminating NUL at byte 8"):
        Reader(HEADER + struct.pack("<I", 2) + b"ab").string()
    with pytest.raises(CdrError, match="little-endian plain CDR"):
        Reader(b"\x00\x03\x00\x00" + bytes(8))


ops = st.lists(
    st.one_of(
        st.tuples(st.just("octet"), st.integers(0, 255)),
        st.tuples(st.just("u32"), st.integers(0, 2**32 - 1)),
        st.tuples(st.just("string"), st.text(max_size=12)),
        st.tuples(st.just("doubles"), st.lists(st.floats(allow_nan=False), max_size=4)),
    ),
    max_size=12,
)


@settings(max_examples=200, deadline=None)
@given(ops)
def test_what_the_writer_puts_the_reader_reads(items: list[tuple[str, object]]) -> None:
    w = Writer()
    for kind, value in items:
        if kind == "octet":
            w.octet(value)  # type: ignore[arg-type]
        elif kind == "u32":
            w.u32(value)  # type: ignore[arg-type]
        elif kind == "string":
            w.string(value)  # type: ignore[arg-type]
        else:
            values = list(value)  # type: ignore[call-overload]
            w.u32(len(values))
            if values:
                w.align(8)
                w.buf += struct.pack(f"<{len(values)}d", *values)
    data = w.message(pad_to=4)
    assert len(data) % 4 == 0
    r = Reader(data)
    for kind, value in items:
        if kind == "octet":
            assert r.octet() == value
        elif kind == "u32":
            assert r.u32() == value
        elif kind == "string":
            assert r.string() == value
        else:
            at, count = r.float64_sequence()
            assert list(struct.unpack_from(f"<{count}d", data, at)) == list(value)  # type: ignore[call-overload]
    assert r.size - r.pos < 4
