"""The fast read path (chunk indexes, strided rows, batched decoding) equals the plain one.

The plain path walks every record header of a chunk and decodes each chunk's
messages on their own (what the reader did before); the fast one takes the
message positions from the chunk's MessageIndex records, views equally spaced
messages without copying and decodes a topic's messages over many chunks at
once. Both must give the same arrays, bit for bit, on any file: also when the
index lies, misses messages, or the chunk holds other records between them.
"""

from __future__ import annotations

import struct
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from test.bag.samples import mixed_recording
from wr_force_monitor.bag import scan, series
from wr_force_monitor.bag.errors import BagError
from wr_force_monitor.bag.scan import ScanState, _indexed_positions, _walk
from wr_force_monitor.bag.series import message_rows, read_bag_series
from wr_force_monitor.bag.writer import BagWriter
from wr_force_monitor.cdr.layout import Layout


def _write(path: Path, n: int, chunk_size: int) -> Path:
    with BagWriter(path, compression="lz4", chunk_size=chunk_size) as w:
        for topic, msg, t in mixed_recording(n):
            w.write(topic, msg, t)
    return path


def _same_series(a: series.BagSeries, b: series.BagSeries) -> None:
    assert a.topics.keys() == b.topics.keys()
    assert (a.truncated, a.message_count) == (b.truncated, b.message_count)
    for topic, x in a.topics.items():
        y = b.topics[topic]
        assert type(x) is type(y)
        for name, value in vars(x).items():
            other = vars(y)[name]
            if isinstance(value, np.ndarray):
                np.testing.assert_array_equal(value, other, err_msg=f"{topic}.{name}")
            else:
                assert value == other, (topic, name)


@pytest.fixture
def plain(monkeypatch: pytest.MonkeyPatch):  # type: ignore[no-untyped-def]
    """Read as before: no chunk index, one decoding per chunk and topic."""

    def read(path: Path) -> series.BagSeries:
        with monkeypatch.context() as m:
            m.setattr(scan, "_message_index_offsets", lambda body: None)
            m.setattr(series, "DECODE_BATCH_BYTES", 1)
            return read_bag_series(path)

    return read


@pytest.mark.parametrize("chunk_size", [4096, 1 << 20])
def test_file_read_fast_equals_plain(
    tmp_path: Path,
    plain,  # type: ignore[no-untyped-def]
    chunk_size: int,
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    path = _write(tmp_path / "run.mcap", 120, chunk_size)
    expected = plain(path)
    used: list[bool] = []
    real = scan._indexed_positions

    def spy(content: bytes, indexed: np.ndarray | None, state: ScanState) -> np.ndarray:
        used.append(indexed is not None)
        return real(content, indexed, state)

    monkeypatch.setattr(scan, "_indexed_positions", spy)
    _same_series(read_bag_series(path), expected)
    assert any(used)  # the chunks' indexes were taken


def test_truncated_file_read_fast_equals_plain(tmp_path: Path, plain) -> None:  # type: ignore[no-untyped-def]
    whole = _write(tmp_path / "run.mcap", 200, 4096).read_bytes()
    for cut in (0.31, 0.5, 0.77, 0.93):
        part = tmp_path / f"cut{cut}.mcap"
        part.write_bytes(whole[: int(len(whole) * cut)])
        fast = read_bag_series(part)
        assert fast.truncated
        _same_series(fast, plain(part))


def test_a_lying_index_is_not_trusted(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, plain
) -> None:  # type: ignore[no-untyped-def]
    path = _write(tmp_path / "run.mcap", 60, 4096)
    expected = plain(path)
    real = scan._message_index_offsets
    for lie in (
        lambda o: o + 1,
        lambda o: o[::2],
        lambda o: o[:1],
        lambda o: np.concatenate([o, o]),
    ):
        monkeypatch.setattr(scan, "_message_index_offsets", lambda body, f=lie: f(real(body)))
        _same_series(read_bag_series(path), expected)


def _record(opcode: int, body: bytes) -> bytes:
    return struct.pack("<BQ", opcode, len(body)) + body


def _message(channel: int, data: bytes) -> bytes:
    return _record(scan.OP_MESSAGE, struct.pack("<HIQQ", channel, 1, 5, 5) + data)


def _channel(cid: int, topic: str) -> bytes:
    t = topic.encode()
    body = struct.pack("<HH", cid, 1) + struct.pack("<I", len(t)) + t
    return _record(scan.OP_CHANNEL, body + struct.pack("<I", 3) + b"cdr" + struct.pack("<I", 0))


@settings(max_examples=50, deadline=None)
@given(st.data())
def test_positions_from_a_partial_index_equal_a_walk(data: st.DataObject) -> None:
    """Channel records and unindexed messages between indexed ones are found by the gap walk."""
    kinds = data.draw(st.lists(st.sampled_from(["m", "c"]), min_size=1, max_size=30))
    content, starts, messages = b"", [], []
    for i, k in enumerate(kinds):
        starts.append(len(content))
        if k == "m":
            messages.append(len(content))
            content += _message(1 + i % 3, bytes(data.draw(st.integers(0, 40))))
        else:
            content += _channel(1 + i % 3, f"/t{i}")
    indexed = [p for p in messages if data.draw(st.booleans())]
    walked: list[int] = []
    state_walk = ScanState()
    _walk(memoryview(content), 0, len(content), state_walk, walked)
    state_fast = ScanState()
    got = _indexed_positions(content, np.array(indexed, dtype=np.int64), state_fast)
    assert got.tolist() == walked == messages
    assert state_fast.channels == state_walk.channels


@settings(max_examples=60, deadline=None)
@given(st.data())
def test_message_rows_strided_equals_gathered(data: st.DataObject) -> None:
    length = data.draw(st.integers(1, 20))
    n = data.draw(st.integers(0, 12))
    regular = data.draw(st.booleans())
    stride = data.draw(st.integers(length, length + 9))
    if regular:
        start = data.draw(st.integers(0, 5))
        offsets = start + stride * np.arange(n, dtype=np.int64)
    else:
        gaps = data.draw(st.lists(st.integers(length, length + 9), min_size=n, max_size=n))
        offsets = np.cumsum([0, *gaps])[:n].astype(np.int64)
    size = int(offsets[-1]) + length if n else length
    buffer = np.random.default_rng(n).integers(0, 256, size, dtype=np.uint8)
    got = message_rows(buffer, offsets, length)
    want = np.array([buffer[o : o + length] for o in offsets.tolist()], dtype=np.uint8).reshape(
        n, length
    )
    np.testing.assert_array_equal(got, want)


def _bytewise_matches(rows: np.ndarray, reference: np.ndarray, spans: list[tuple[int, int]]):  # type: ignore[no-untyped-def]
    ok = np.ones(len(rows), dtype=bool)
    for start, stop in spans:
        ok &= np.all(rows[:, start:stop] == reference[start:stop], axis=1)
    return ok


@settings(max_examples=80, deadline=None)
@given(st.data())
def test_structure_compared_in_words_equals_bytewise(data: st.DataObject) -> None:
    """_matches (spans joined, compared 8/4/2/1 bytes at a time, on strided rows too)
    equals comparing every structural byte, also for rows that differ in one byte."""
    length = data.draw(st.integers(1, 70))
    n = data.draw(st.integers(1, 12))
    rng = np.random.default_rng(data.draw(st.integers(0, 2**32 - 1)))
    base = rng.integers(0, 256, length, dtype=np.uint8)
    rows = np.tile(base, (n, 1))
    for _ in range(data.draw(st.integers(0, 6))):  # some rows differ in a byte
        rows[data.draw(st.integers(0, n - 1)), data.draw(st.integers(0, length - 1))] ^= 1 << int(
            data.draw(st.integers(0, 7))
        )
    spans = [
        tuple(sorted((data.draw(st.integers(0, length)), data.draw(st.integers(0, length)))))
        for _ in range(data.draw(st.integers(0, 6)))
    ]
    if data.draw(st.booleans()):  # strided rows (a topic among others in a buffer)
        wide = np.zeros((n, length + 7), dtype=np.uint8)
        wide[:, 3 : 3 + length] = rows
        rows = wide[:, 3 : 3 + length]
    layout = Layout(length, {}, tuple(spans))  # type: ignore[arg-type]
    got = series._matches(rows, rows[0], layout)
    np.testing.assert_array_equal(got, _bytewise_matches(rows, rows[0], spans))  # type: ignore[arg-type]


def test_message_rows_outside_the_buffer_is_refused() -> None:
    buffer = np.zeros(10, dtype=np.uint8)
    with pytest.raises(ValueError, match="outside the buffer"):
        message_rows(buffer, np.array([0, 6], dtype=np.int64), 5)
    with pytest.raises(ValueError, match="outside the buffer"):
        message_rows(buffer, np.array([-1], dtype=np.int64), 2)


def _deflections(n: int) -> list[bytes]:
    """JointState bytes that break the bulk rule here and there: another length (no
    velocities), a joint name changed (same length, other structure), big-endian CDR."""
    from rclpy.serialization import serialize_message
    from rosbags.typesys import Stores, get_typestore

    from test.bag.samples import joint_state
    from wr_force_monitor.cdr.size import trim_serialization

    store = get_typestore(Stores.ROS2_JAZZY)
    rng = np.random.default_rng(3)
    out = []
    for i in range(n):
        msg = joint_state(rng, 1_700_000_000_000_000_000 + i * 10_000_000, with_velocity=i % 7 != 3)
        if i % 11 == 5:
            msg.name = ["left_vertical", "right_vertical", "left_lateral", "right_LATERAL"]
        data = trim_serialization(serialize_message(msg), msg)
        if i % 13 == 8:
            data = bytes(
                store.serialize_cdr(
                    store.deserialize_cdr(data, "sensor_msgs/msg/JointState"),
                    "sensor_msgs/msg/JointState",
                    little_endian=False,
                )
            )
        out.append(data)
    return out


def _write_bytes(path: Path, datas: list[bytes]) -> Path:
    with BagWriter(path, compression="lz4", chunk_size=2048) as w:
        for i, data in enumerate(datas):
            t = 1_700_000_000_000_000_000 + i * 10_000_000
            w.write_serialized("/ws1/primary/deflection", "sensor_msgs/msg/JointState", data, t)
            w.write_serialized("/other", "sensor_msgs/msg/JointState", datas[-1 - i], t + 1)
    return path


def test_a_batch_of_chunks_with_odd_messages_equals_plain_and_rclpy(
    tmp_path: Path,
    plain,  # type: ignore[no-untyped-def]
) -> None:
    """Messages that break the bulk rule, spread over the chunks of one batch, take the
    per-message decoder; the numbers equal the per-chunk read and rclpy's."""
    path = _write_bytes(tmp_path / "odd.mcap", _deflections(150))
    fast = read_bag_series(path)
    assert fast.fallback_decoded > 0 and fast.fast_decoded > fast.fallback_decoded
    _same_series(fast, plain(path))
    _same_series(fast, read_bag_series(path, fast=False))


def test_a_malformed_message_in_a_batch_is_named(tmp_path: Path, plain) -> None:  # type: ignore[no-untyped-def]
    datas = _deflections(60)
    datas[37] = datas[37][:-9]  # cut: its sequences run past the end
    path = _write_bytes(tmp_path / "bad.mcap", datas)
    for read in (read_bag_series, plain):
        with pytest.raises(
            BagError,
            match=r"topic '/(ws1/primary/deflection|other)': a sensor_msgs/msg/JointState message cannot be deserialized",
        ):
            read(path)
