"""BagWriter.write_serialized_batch: the same file content as one write_serialized per message.

Every file written here is read back by rosbags, by mcap-python's indexed
reader (summary statistics, chunk indexes and each MessageIndex entry checked
against the chunk's records) and by BagReader, also after truncation.
"""

from __future__ import annotations

import io
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from mcap.data_stream import ReadDataStream
from mcap.reader import make_reader
from mcap.records import Chunk, Message
from mcap.stream_reader import breakup_chunk

from test.bag.conftest import assert_rosbags_reads, check_indexes, chunk_layout, file_records
from test.bag.samples import diagnostics, imu, joint_state, wrench
from wr_force_monitor.bag.errors import BagError
from wr_force_monitor.bag.mcap_format import MESSAGE_HEADER, MESSAGE_HEADER_SIZE
from wr_force_monitor.bag.reader import BagReader
from wr_force_monitor.bag.writer import BagWriter
from wr_force_monitor.cdr.size import trim_serialization

COMPRESSIONS = ["zstd", "lz4", "none"]
TOPICS = ["/ws1/imu", "/ws1/joints", "/ws1/wrench", "/alarms"]
T0 = 1_700_000_000_000_000_000


def _sample_messages(n: int, seed: int = 5) -> list[tuple[str, Any, int]]:
    """n messages over four topics and four types, stamps interleaved and partly equal."""
    rng = np.random.default_rng(seed)
    out: list[tuple[str, Any, int]] = []
    for i in range(n):
        t = T0 + 10_000_000 * (i // 3)
        kind = int(rng.integers(0, 4))
        topic = TOPICS[kind]
        if kind == 0:
            msg: Any = imu(rng, t)
        elif kind == 1:
            msg = joint_state(rng, t, with_velocity=bool(i % 2))
        elif kind == 2:
            msg = wrench(rng, t)
        else:
            msg = diagnostics(t, float(rng.normal()), level=int(rng.integers(0, 3)))
        out.append((topic, msg, t))
    return out


def _serialized(messages: Sequence[tuple[str, Any, int]]) -> list[tuple[str, str, bytes, int]]:
    from rclpy.serialization import serialize_message

    from wr_force_monitor.bag.definitions import type_name_of

    return [
        (topic, type_name_of(msg), trim_serialization(serialize_message(msg), msg), t)
        for topic, msg, t in messages
    ]


def _write_one_by_one(
    target: Path | io.BytesIO, items: Sequence[tuple[str, str, bytes, int]], **kw: Any
) -> None:
    with BagWriter(target, **kw) as w:
        for topic, type_name, data, t in items:
            w.write_serialized(topic, type_name, data, t, t + 7)


def _write_batched(
    target: Path | io.BytesIO,
    items: Sequence[tuple[str, str, bytes, int]],
    batch: int,
    **kw: Any,
) -> None:
    topics = sorted({topic for topic, _, _, _ in items})
    types = [next(ty for tp, ty, _, _ in items if tp == topic) for topic in topics]
    with BagWriter(target, **kw) as w:
        for b0 in range(0, len(items), batch):
            part = items[b0 : b0 + batch]
            index = np.array([topics.index(topic) for topic, _, _, _ in part], dtype=np.int64)
            stamps = np.array([t for _, _, _, t in part], dtype=np.int64)
            w.write_serialized_batch(
                topics, types, index, [d for _, _, d, _ in part], stamps, stamps + 7
            )


def test_message_header_packs_like_mcap_python() -> None:
    from mcap.data_stream import RecordBuilder

    data = b"\x00\x01\x00\x00abc"
    builder = RecordBuilder()
    Message(channel_id=3, sequence=9, log_time=2**63 + 5, publish_time=17, data=data).write(builder)
    header = np.zeros(1, dtype=MESSAGE_HEADER)
    header[0] = (5, 22 + len(data), 3, 9, 2**63 + 5, 17)
    assert MESSAGE_HEADER_SIZE == 31
    assert header.tobytes() + data == builder.end()  # type: ignore[no-untyped-call]


@pytest.mark.parametrize("compression", COMPRESSIONS)
def test_batch_equals_one_by_one(tmp_path: Path, compression: str) -> None:
    messages = _sample_messages(400)
    items = _serialized(messages)
    one, batched = tmp_path / "one.mcap", tmp_path / "batch.mcap"
    _write_one_by_one(one, items, compression=compression, chunk_size=4096)
    _write_batched(batched, items, 97, compression=compression, chunk_size=4096)
    assert file_records(batched) == file_records(one)
    # per-message sequence numbers count per channel from 1
    seqs: dict[str, int] = {}
    for topic, _, _, _, seq in file_records(batched):
        seqs[topic] = seqs.get(topic, 0) + 1
        assert seq == seqs[topic]
    data = batched.read_bytes()
    check_indexes(data)
    assert len(make_reader(io.BytesIO(data)).get_summary().chunk_indexes) > 5  # type: ignore[union-attr]
    assert_rosbags_reads(batched, [(topic, msg, t) for topic, msg, t in messages])
    with BagReader(batched) as reader:
        assert not reader.recovered
        got = [(m.topic, m.data, m.log_time_ns, m.publish_time_ns) for m in reader.messages()]
        assert {i.topic: i.message_count for i in reader.topic_infos()} == {
            topic: sum(1 for tp, _, _ in messages if tp == topic) for topic in TOPICS
        }
    want = [(topic, data, t, t + 7) for topic, _, data, t in items]
    key = lambda r: (r[2], r[0], r[1])
    assert sorted(got, key=key) == sorted(want, key=key)
    assert [g[2] for g in got] == sorted(g[2] for g in got)  # indexed reading: log-time order


def test_batch_and_single_writes_mix(tmp_path: Path) -> None:
    items = _serialized(_sample_messages(120, seed=8))
    path = tmp_path / "mixed.mcap"
    topics = sorted({topic for topic, _, _, _ in items})
    types = [next(ty for tp, ty, _, _ in items if tp == topic) for topic in topics]
    with BagWriter(path, chunk_size=2048) as w:
        for b0 in range(0, len(items), 30):
            part = items[b0 : b0 + 30]
            if (b0 // 30) % 2:
                for topic, type_name, data, t in part:
                    w.write_serialized(topic, type_name, data, t, t + 7)
            else:
                index = np.array([topics.index(tp) for tp, _, _, _ in part])
                stamps = np.array([t for _, _, _, t in part], dtype=np.uint64)
                w.write_serialized_batch(
                    topics, types, index, [d for _, _, d, _ in part], stamps, stamps + 7
                )
        assert w.message_count == len(items)
    one = tmp_path / "one.mcap"
    _write_one_by_one(one, items, chunk_size=2048)
    assert file_records(path) == file_records(one)
    check_indexes(path.read_bytes())


@settings(max_examples=25, deadline=None)
@given(
    sizes=st.lists(st.integers(min_value=4, max_value=600), min_size=1, max_size=80),
    topic_of=st.lists(st.integers(min_value=0, max_value=2), min_size=80, max_size=80),
    batch=st.integers(min_value=1, max_value=90),
    chunk_size=st.integers(min_value=1, max_value=3000),
)
def test_any_split_into_chunks_matches(
    sizes: list[int], topic_of: list[int], batch: int, chunk_size: int
) -> None:
    """Payload sizes, batch sizes and chunk sizes of every kind: same records, valid indexes."""
    names = ["/a", "/b", "/c"]
    items = [
        (
            names[topic_of[i]],
            "std_msgs/msg/Float64MultiArray",
            bytes([0, 1, 0, 0]) + bytes([i % 251]) * (s - 4),
            T0 + 1000 * (i // 2),
        )
        for i, s in enumerate(sizes)
    ]
    one, batched = io.BytesIO(), io.BytesIO()
    _write_one_by_one(one, items, chunk_size=chunk_size, compression="none")
    _write_batched(batched, items, batch, chunk_size=chunk_size, compression="none")
    assert file_records(batched) == file_records(one)
    check_indexes(batched.getvalue())
    # the same chunk boundaries as the one-by-one path (channel records may come earlier)
    assert chunk_layout(batched.getvalue()) == chunk_layout(one.getvalue())


def test_truncated_batch_file_recovers_whole_chunks(tmp_path: Path) -> None:
    messages = _sample_messages(300, seed=11)
    items = _serialized(messages)
    full = tmp_path / "full.mcap"
    _write_batched(full, items, 1000, compression="zstd", chunk_size=4096)
    data = full.read_bytes()
    summary = make_reader(io.BytesIO(data)).get_summary()
    assert summary is not None
    file_order = file_records(full)
    cut = tmp_path / "cut.mcap"
    done = 0  # messages in the chunks before the current one
    assert len(summary.chunk_indexes) >= 4
    for index in summary.chunk_indexes:
        chunk = Chunk.read(ReadDataStream(io.BytesIO(data[index.chunk_start_offset + 9 :])))
        in_chunk = sum(isinstance(r, Message) for r in breakup_chunk(chunk))
        record_end = index.chunk_start_offset + index.chunk_length
        full_end = record_end + index.message_index_length
        for at, expected in (
            (index.chunk_start_offset + 40, done),
            (record_end - 1, done),
            (full_end, done + in_chunk),
            (full_end + 3, done + in_chunk),
        ):
            cut.write_bytes(data[:at])
            with BagReader(cut) as reader:
                assert reader.recovered
                got = [
                    (m.topic, m.data, m.log_time_ns, m.publish_time_ns)
                    for m in reader.messages(deserialize=False)
                ]
            assert got == [r[:4] for r in file_order[:expected]], (at, expected)
        done += in_chunk
    assert done == len(items)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"topic_index": np.array([0, 1])}, r"topic_index has shape \(2,\); expected \(3,\)"),
        ({"topic_index": np.array([0, 0, 2])}, r"topic_index must lie within 0 \.\. 1"),
        ({"topic_index": np.array([0, 0, -1])}, r"topic_index must lie within 0 \.\. 1"),
        ({"log_times_ns": np.array([1.0, 2.0, 3.0])}, "log_times_ns must hold integers"),
        (
            {"log_times_ns": np.array([1, -2, 3])},
            r"log_times_ns = -2 must be within 0 \.\. 2\^64-1",
        ),
        ({"publish_times_ns": np.array([1, 2])}, r"publish_times_ns has shape \(2,\)"),
        ({"type_names": ["std_msgs/msg/Float64MultiArray"]}, "2 topics but 1 type names"),
        ({"topics": ["/a", "b"]}, "must be a fully qualified name"),
    ],
)
def test_batch_refuses_bad_input(kwargs: dict[str, Any], match: str) -> None:
    args: dict[str, Any] = {
        "topics": ["/a", "/b"],
        "type_names": ["std_msgs/msg/Float64MultiArray"] * 2,
        "topic_index": np.array([0, 1, 1]),
        "datas": [bytes(8)] * 3,
        "log_times_ns": np.array([1, 2, 3]),
        "publish_times_ns": None,
    }
    args.update(kwargs)
    buffer = io.BytesIO()
    with BagWriter(buffer) as w, pytest.raises(BagError, match=match):
        w.write_serialized_batch(**args)


def test_empty_batch_writes_nothing() -> None:
    buffer = io.BytesIO()
    with BagWriter(buffer) as w:
        w.write_serialized_batch(["/a"], ["std_msgs/msg/Float64MultiArray"], [], [], [])
        assert w.message_count == 0
    with BagReader(io.BytesIO(buffer.getvalue())) as reader:
        assert reader.message_count == 0
        assert reader.topics() == {}


@settings(max_examples=80, deadline=None)
@given(st.data())
def test_message_index_records_equal_the_lexsorted_rule(data: st.DataObject) -> None:
    """The MessageIndex entries per channel ordered by log time, then offset: the fast
    path (records already in log-time order, sorted by channel alone) equals lexsort."""
    from wr_force_monitor.bag.mcap_chunks import _INDEX_ENTRY, message_index_records

    n = data.draw(st.integers(0, 40))
    channel_ids = np.array(data.draw(st.lists(st.integers(1, 4), min_size=n, max_size=n)))
    steps = data.draw(
        st.lists(st.integers(0 if data.draw(st.booleans()) else -3, 3), min_size=n, max_size=n)
    )
    log_times = (10 + np.cumsum(np.array(steps, dtype=np.int64))).clip(0).astype(np.uint64)
    offsets = np.cumsum(
        np.array(data.draw(st.lists(st.integers(31, 60), min_size=n, max_size=n)), dtype=np.int64)
    ).astype(np.uint64)
    got = message_index_records(channel_ids.astype(np.uint16), log_times, offsets)
    order = np.lexsort((offsets, log_times, channel_ids))
    want = []
    for cid in sorted(set(channel_ids.tolist())):
        rows = [i for i in order.tolist() if channel_ids[i] == cid]
        entries = np.empty(len(rows), dtype=_INDEX_ENTRY)
        entries["log_time"], entries["offset"] = log_times[rows], offsets[rows]
        want.append((cid, len(rows), entries.tobytes()))
    assert [(c, k, part[15:]) for c, k, part in got] == want
