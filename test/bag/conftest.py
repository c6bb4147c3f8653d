"""Shared helpers of the bag tests."""

from __future__ import annotations

import dataclasses
import io
from pathlib import Path
from typing import Any

import pytest
from mcap.data_stream import ReadDataStream
from mcap.reader import make_reader
from mcap.records import Channel, Chunk, Message, MessageIndex
from mcap.stream_reader import StreamReader, breakup_chunk
from rosbags.highlevel import AnyReader


def ros_fields(msg: Any) -> Any:
    """A plain nested structure of an rclpy or rosbags message, for comparison."""
    if hasattr(msg, "get_fields_and_field_types"):  # rclpy
        return {k: ros_fields(getattr(msg, k)) for k in msg.get_fields_and_field_types()}
    if dataclasses.is_dataclass(msg):  # rosbags; constants (upper case) are not fields
        return {
            f.name: ros_fields(getattr(msg, f.name))
            for f in dataclasses.fields(msg)
            if f.name != "__msgtype__" and not f.name.isupper()
        }
    if isinstance(msg, bytes):  # rclpy `byte` is bytes of length 1, rosbags gives an int
        return msg[0] if len(msg) == 1 else list(msg)
    if hasattr(msg, "tolist"):
        return ros_fields(msg.tolist())
    if isinstance(msg, list | tuple):
        return [ros_fields(v) for v in msg]
    return msg


def assert_rosbags_reads(path: Path, expected: list[tuple[str, object, int]]) -> None:
    """rosbags (an independent reader) sees exactly the written messages, field by field."""
    with AnyReader([path]) as reader:
        got = [
            (conn.topic, ros_fields(reader.deserialize(raw, conn.msgtype)), t)
            for conn, t, raw in reader.messages()
        ]
    want = [(topic, ros_fields(msg), t) for topic, msg, t in expected]
    key = lambda item: (item[2], item[0])
    assert sorted(got, key=key) == sorted(want, key=key)


@pytest.fixture
def rosbags_reads() -> Any:
    return assert_rosbags_reads


def file_records(source: Path | io.BytesIO | bytes) -> list[tuple[str, bytes, int, int, int]]:
    """(topic, data, log time, publish time, sequence) of every Message record in file
    order, read by mcap-python's streaming reader (independent of BagReader)."""
    if isinstance(source, Path):
        stream: Any = io.BytesIO(source.read_bytes())
    elif isinstance(source, bytes):
        stream = io.BytesIO(source)
    else:
        stream = source
        stream.seek(0)
    channels: dict[int, str] = {}
    out = []
    for record in StreamReader(stream, skip_magic=False).records:
        if isinstance(record, Channel):
            channels[record.id] = record.topic
        elif isinstance(record, Message):
            out.append(
                (
                    channels[record.channel_id],
                    bytes(record.data),
                    record.log_time,
                    record.publish_time,
                    record.sequence,
                )
            )
    return out


def chunk_layout(data: bytes) -> list[tuple[int, int, int]]:
    """(start time, end time, uncompressed size) of every chunk, from the summary."""
    summary = make_reader(io.BytesIO(data)).get_summary()
    assert summary is not None
    return [
        (i.message_start_time, i.message_end_time, i.uncompressed_size)
        for i in summary.chunk_indexes
    ]


def check_indexes(data: bytes) -> None:
    """Summary statistics and every chunk / message index agree with the chunks' records."""
    reader = make_reader(io.BytesIO(data))
    summary = reader.get_summary()
    assert summary is not None and summary.statistics is not None
    stats = summary.statistics
    counts: dict[int, int] = {}
    all_times: list[int] = []
    for index in summary.chunk_indexes:
        stream = ReadDataStream(io.BytesIO(data[index.chunk_start_offset :]))
        assert stream.read1() == 0x06
        length = stream.read8()
        assert 9 + length == index.chunk_length
        chunk = Chunk.read(stream)
        assert chunk.uncompressed_size == index.uncompressed_size
        assert len(chunk.data) == index.compressed_size
        assert chunk.compression == index.compression
        records = list(breakup_chunk(chunk, validate_crc=True))
        messages = [r for r in records if isinstance(r, Message)]
        times = [m.log_time for m in messages]
        assert (chunk.message_start_time, chunk.message_end_time) == (min(times), max(times))
        assert (index.message_start_time, index.message_end_time) == (min(times), max(times))
        all_times += times
        # each message index: entries ordered by time, each pointing at a message of its channel
        uncompressed = _uncompressed(chunk)
        seen = 0
        for cid, offset in index.message_index_offsets.items():
            s = ReadDataStream(io.BytesIO(data[offset:]))
            assert s.read1() == 0x07
            s.read8()
            mi = MessageIndex.read(s)
            assert mi.channel_id == cid
            assert [t for t, _ in mi.records] == sorted(t for t, _ in mi.records)
            for t, off in mi.records:
                r = ReadDataStream(io.BytesIO(uncompressed[off:]))
                assert r.read1() == 0x05
                r.read8()
                m = Message.read(r, len(uncompressed) - off - 9)
                assert (m.channel_id, m.log_time) == (cid, t)
            seen += len(mi.records)
            counts[cid] = counts.get(cid, 0) + len(mi.records)
        assert seen == len(messages)
        ends = [o for o in index.message_index_offsets.values()]
        assert min(ends) == index.chunk_start_offset + index.chunk_length
    assert stats.chunk_count == len(summary.chunk_indexes)
    assert stats.message_count == len(all_times) == sum(counts.values())
    assert dict(stats.channel_message_counts) == counts
    assert (stats.message_start_time, stats.message_end_time) == (min(all_times), max(all_times))
    assert stats.channel_count == len(summary.channels)
    assert stats.schema_count == len(summary.schemas)


def _uncompressed(chunk: Any) -> bytes:
    if chunk.compression == "zstd":
        import zstandard

        return bytes(zstandard.ZstdDecompressor().decompress(chunk.data, chunk.uncompressed_size))
    if chunk.compression == "lz4":
        import lz4.frame

        return bytes(lz4.frame.decompress(chunk.data))
    return bytes(chunk.data)
