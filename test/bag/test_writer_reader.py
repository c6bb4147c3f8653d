"""Round trips through BagWriter/BagReader, and what another tool (rosbags) reads."""

from __future__ import annotations

import io
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest
from mcap.reader import make_reader
from mcap.stream_reader import StreamReader
from sensor_msgs.msg import Imu
from std_msgs.msg import Float64MultiArray

from test.bag.conftest import ros_fields
from test.bag.samples import mixed_recording
from wr_force_monitor.bag.errors import BagError
from wr_force_monitor.bag.qos import SENSOR_DATA_QOS
from wr_force_monitor.bag.reader import BagReader
from wr_force_monitor.bag.writer import BagWriter

COMPRESSIONS = ["zstd", "lz4", "none"]
RUN_METADATA = {"scenario": {"name": "unit test", "speed_kmh": "20"}, "versions": {"x": "1"}}


def _write(path: Path | io.BytesIO, compression: str, n: int = 40) -> list[tuple[str, Any, int]]:
    records = mixed_recording(n)
    with BagWriter(
        path,
        compression=compression,
        chunk_size=4096,
        metadata=RUN_METADATA,
        qos={"/ws1/axlebox/left/imu": SENSOR_DATA_QOS},
    ) as writer:
        for topic, msg, t in records:
            writer.write(topic, msg, t)
    return records


@pytest.mark.parametrize("compression", COMPRESSIONS)
def test_round_trip_every_field(
    tmp_path: Path, compression: str, rosbags_reads: Callable[..., None]
) -> None:
    path = tmp_path / "run.mcap"
    records = _write(path, compression)
    with BagReader(path) as reader:
        assert not reader.recovered
        assert reader.profile == "ros2"
        assert "wr_force_monitor" in reader.library
        assert reader.metadata() == RUN_METADATA
        assert reader.topics()["/speed"] == "geometry_msgs/msg/TwistStamped"
        got = list(reader.messages())
    assert len(got) == len(records)
    by_key = {(m.topic, m.log_time_ns): m for m in got}
    for topic, msg, t in records:
        m = by_key[(topic, t)]
        assert ros_fields(m.msg) == ros_fields(msg)
        stamp = getattr(msg, "header", None)
        expected_publish = (
            t if stamp is None else stamp.stamp.sec * 1_000_000_000 + stamp.stamp.nanosec
        )
        assert m.publish_time_ns == expected_publish
    rosbags_reads(path, records)


@pytest.mark.parametrize("compression", COMPRESSIONS)
def test_file_structure_is_rosbag2s(tmp_path: Path, compression: str) -> None:
    path = tmp_path / "run.mcap"
    _write(path, compression)
    with open(path, "rb") as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        assert summary is not None
        assert reader.get_header().profile == "ros2"
        assert len(summary.chunk_indexes) > 1
        expected = "" if compression == "none" else compression
        assert {c.compression for c in summary.chunk_indexes} == {expected}
        assert all(c.message_index_length > 0 for c in summary.chunk_indexes)
        schemas = {s.name: s for s in summary.schemas.values()}
        assert schemas["sensor_msgs/msg/Imu"].encoding == "ros2msg"
        f.seek(0)
        n_records = sum(1 for _ in StreamReader(f, validate_crcs=True).records)  # CRCs hold
        assert n_records > len(summary.chunk_indexes)
        for channel in summary.channels.values():
            assert channel.message_encoding == "cdr"
            assert channel.metadata["topic_type_hash"].startswith("RIHS01_")
            qos = channel.metadata["offered_qos_profiles"]
            if channel.topic == "/ws1/axlebox/left/imu":
                assert "reliability: best_effort" in qos
            else:
                assert "reliability: reliable" in qos


def test_stream_target_and_explicit_publish_time() -> None:
    buffer = io.BytesIO()
    writer = BagWriter(buffer, compression="none")
    msg = Float64MultiArray(data=[1.0, 2.0])
    writer.write("/values", msg, 50)  # no header: publish time = log time
    writer.write("/values", msg, 60, publish_time_ns=7)
    writer.close()
    assert writer.bytes_written == len(buffer.getvalue())
    buffer.seek(0)
    with BagReader(buffer) as reader:
        got = [(m.log_time_ns, m.publish_time_ns, list(m.msg.data)) for m in reader.messages()]
    assert got == [(50, 50, [1.0, 2.0]), (60, 7, [1.0, 2.0])]


def test_bytes_written_grows_with_data(tmp_path: Path) -> None:
    with BagWriter(tmp_path / "a.mcap", compression="none", chunk_size=1 << 20) as writer:
        start = writer.bytes_written
        for i in range(100):
            writer.write("/imu", Imu(), i)
        # 100 unflushed messages are counted too (316 bytes CDR + 31 record bytes each).
        assert writer.bytes_written - start >= 100 * (316 + 31)
    assert abs(writer.bytes_written - (tmp_path / "a.mcap").stat().st_size) < 100


def test_topic_filter(tmp_path: Path) -> None:
    path = tmp_path / "run.mcap"
    records = _write(path, "zstd", n=10)
    with BagReader(path) as reader:
        got = list(reader.messages(["/speed"], deserialize=False))
        with pytest.raises(BagError, match=r"has no topic /nope"):
            list(reader.messages(["/nope"]))
    assert len(got) == sum(1 for r in records if r[0] == "/speed")
    assert all(m.msg is None and m.data for m in got)


def test_missing_file(tmp_path: Path) -> None:
    with pytest.raises(BagError, match=r"recording .*absent\.mcap does not exist"):
        BagReader(tmp_path / "absent.mcap")


def test_not_an_mcap_file(tmp_path: Path) -> None:
    path = tmp_path / "notes.mcap"
    path.write_text("hello, this is text\n" * 10)
    with pytest.raises(BagError, match=r"notes\.mcap is not an MCAP file"):
        BagReader(path)


def test_unknown_message_type_names_topic(tmp_path: Path) -> None:
    path = tmp_path / "run.mcap"
    with BagWriter(path) as writer:
        writer._writer.register_schema("acme_msgs/msg/Gadget", "ros2msg", b"float64 x")
        writer._channels["/gadget"] = (
            writer._writer.register_channel("/gadget", "cdr", 1, {}),
            "acme_msgs/msg/Gadget",
        )
        writer._writer.add_message(writer._channels["/gadget"][0], 1, b"\0\1\0\0" + bytes(8), 1)
    with BagReader(path) as reader:
        assert reader.topics() == {"/gadget": "acme_msgs/msg/Gadget"}
        with pytest.raises(BagError, match=r"topic '/gadget'.*acme_msgs/msg/Gadget"):
            list(reader.messages())


def test_writer_refuses_bad_input(tmp_path: Path) -> None:
    with pytest.raises(BagError, match="compression 'gzip' is not one of"):
        BagWriter(tmp_path / "a.mcap", compression="gzip")
    with BagWriter(tmp_path / "b.mcap") as writer:
        writer.write("/imu", Imu(), 1)
        with pytest.raises(BagError, match=r"topic '/imu' is recorded as sensor_msgs/msg/Imu"):
            writer.write("/imu", Float64MultiArray(), 2)
        with pytest.raises(BagError, match=r"log_time_ns = -5 on topic '/imu'"):
            writer.write("/imu", Imu(), -5)
        with pytest.raises(BagError, match="must be a fully qualified name"):
            writer.write("imu", Imu(), 3)
        with pytest.raises(BagError, match=r"metadata 'run': entry 'n': 3 must map str to str"):
            writer.add_metadata("run", {"n": 3})  # type: ignore[dict-item]
        with pytest.raises(BagError, match="not a generated ROS 2 message class"):
            writer.write("/x", object(), 3)
    with pytest.raises(BagError, match="is closed"):
        writer.write("/imu", Imu(), 4)


def test_rosbag2_record_for_ros2_bag(tmp_path: Path) -> None:
    # rosbag2 decodes the offered QoS strings by the version in its "rosbag2" record.
    import yaml

    path = tmp_path / "run.mcap"
    records = _write(path, "zstd", n=10)
    with BagReader(path) as reader:
        assert "rosbag2" not in reader.metadata()
        record = reader.metadata(include_rosbag2=True)["rosbag2"]
    meta = yaml.safe_load(record["serialized_metadata"])
    assert meta["version"] == 9
    assert meta["storage_identifier"] == "mcap"
    assert meta["relative_file_paths"] == ["run.mcap"]
    assert meta["message_count"] == len(records)
    times = [t for _, _, t in records]
    assert meta["starting_time"] == {"nanoseconds_since_epoch": min(times)}
    assert meta["duration"] == {"nanoseconds": max(times) - min(times)}
    counts = {
        e["topic_metadata"]["name"]: e["message_count"] for e in meta["topics_with_message_count"]
    }
    assert counts["/alarms"] == sum(1 for r in records if r[0] == "/alarms")
    imu = next(
        e["topic_metadata"]
        for e in meta["topics_with_message_count"]
        if e["topic_metadata"]["name"] == "/ws1/axlebox/left/imu"
    )
    assert imu["offered_qos_profiles"][0]["reliability"] == "best_effort"
    # a file cut short still has the first record (version 9, nothing counted yet)
    with open(path, "rb") as f:
        summary = make_reader(f).get_summary()
    assert summary is not None
    first_chunk = summary.chunk_indexes[0]
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(path.read_bytes()[: first_chunk.chunk_start_offset + first_chunk.chunk_length])
    with BagReader(cut) as reader:
        first = yaml.safe_load(
            reader.metadata(include_rosbag2=True)["rosbag2"]["serialized_metadata"]
        )
    assert first["version"] == 9
    assert first["message_count"] == 0


def test_fsync_mode_writes_a_normal_file(tmp_path: Path) -> None:
    path = tmp_path / "synced.mcap"
    with BagWriter(path, chunk_size=1024, fsync=True) as writer:
        for i in range(50):
            writer.write("/imu", Imu(), i)
    with BagReader(path) as reader:
        assert not reader.recovered
        assert [m.log_time_ns for m in reader.messages(deserialize=False)] == list(range(50))


def test_corrupt_message_data_names_topic() -> None:
    buffer = io.BytesIO()
    with BagWriter(buffer) as writer:
        writer.write_serialized("/imu", "sensor_msgs/msg/Imu", b"\x00\x01\x00\x00\x05", 42)
    buffer.seek(0)
    with (
        BagReader(buffer) as reader,
        pytest.raises(
            BagError, match=r"topic '/imu': a sensor_msgs/msg/Imu message at log time 42 cannot be"
        ),
    ):
        list(reader.messages())


def test_zstd_chunks_carry_a_content_checksum_that_the_readers_verify(tmp_path: Path) -> None:
    """zstd chunks: CRC32 field 0 ("no CRC validation", MCAP spec), zstd's xxh64 of the
    records in the frame instead; a damaged checksum is refused when decompressed."""
    from mcap.data_stream import ReadDataStream
    from mcap.records import Chunk

    from wr_force_monitor.bag.series import read_bag_series

    path = tmp_path / "run.mcap"
    _write(path, "zstd")
    data = bytearray(path.read_bytes())
    summary = make_reader(io.BytesIO(bytes(data))).get_summary()
    assert summary is not None
    first = summary.chunk_indexes[0]
    for index in summary.chunk_indexes:
        stream = ReadDataStream(io.BytesIO(bytes(data[index.chunk_start_offset + 9 :])))
        chunk = Chunk.read(stream)
        assert chunk.uncompressed_crc == 0
        descriptor = chunk.data[4]  # after the 4-byte frame magic
        assert descriptor & 0b100, "zstd frame without its content checksum flag"
    # the frame's last 4 bytes are the checksum; the chunk's records end where the index says
    end = first.chunk_start_offset + first.chunk_length
    data[end - 1] ^= 0xFF
    damaged = tmp_path / "damaged.mcap"
    damaged.write_bytes(bytes(data))
    with pytest.raises(BagError, match="zstd chunk cannot be decompressed"):
        read_bag_series(damaged, ["/speed"])
    with open(damaged, "rb") as f, pytest.raises(Exception, match=r"(?i)checksum"):
        list(make_reader(f).iter_messages())
