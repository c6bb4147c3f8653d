"""The node's recorder: topic selection, a full disk reported and survived."""

from __future__ import annotations

import errno
import io
import threading
from pathlib import Path

from mcap.reader import make_reader
from rclpy.serialization import serialize_message
from rosbags.highlevel import AnyReader

from test.live.synthetic import imu, speed
from wr_force_monitor.bag.qos import SENSOR_DATA_QOS
from wr_force_monitor.config.params import RecorderParams
from wr_force_monitor.core.safety import ERROR, OK, WARN
from wr_force_monitor.live.recorder import NodeRecorder, selected_topics


def rp(folder: Path, **kw: object) -> RecorderParams:
    base: dict[str, object] = dict(
        enabled=True,
        folder=str(folder),
        topics=("inputs", "outputs"),
        max_file_size_mb=0.0,
        max_duration_s=0.0,
        compression="none",
        chunk_size_kb=1.0,
    )
    base.update(kw)
    return RecorderParams(**base)  # type: ignore[arg-type]


def test_topic_selection() -> None:
    ins, outs = ["/speed", "/ws1/primary/deflection"], ["/wr_force_monitor/alarms"]
    assert selected_topics(["inputs"], ins, outs) == set(ins)
    assert selected_topics(["outputs", "speed"], ins, outs, "/train") == {
        "/wr_force_monitor/alarms",
        "/train/speed",
    }


class FullDisk(io.BytesIO):
    """A file that accepts ``capacity`` bytes, then fails like a full disk."""

    def __init__(self, capacity: int) -> None:
        super().__init__()
        self.capacity = capacity

    def write(self, data: object) -> int:
        b = bytes(data)  # type: ignore[call-overload]
        if self.tell() + len(b) > self.capacity:
            raise OSError(errno.ENOSPC, "No space left on device")
        return super().write(b)


def test_full_disk_stops_the_recording_and_is_reported(tmp_path: Path) -> None:
    rec = NodeRecorder(
        rp(tmp_path / "rec"),
        {"/speed"},
        {"/speed": SENSOR_DATA_QOS},
        opener=lambda path: FullDisk(20_000),
    )
    assert rec.status()[0] == OK
    for i in range(2000):
        rec.record("/speed", speed(i * 10_000_000, 5.0), i * 10_000_000)  # never raises
    assert rec.flush()
    level, message, keys = rec.status()
    assert level == ERROR
    assert "recording stopped" in message and "No space left on device" in message
    assert 0 < rec.messages < 2000 and not rec.active
    rec.close()


def test_records_selected_topics_readable_by_rosbags(tmp_path: Path) -> None:
    rec = NodeRecorder(
        rp(tmp_path / "rec", compression="zstd"),
        {"/speed"},
        {"/speed": SENSOR_DATA_QOS},
    )
    for i in range(50):
        rec.record("/speed", speed(i * 10_000_000, float(i)), 10**9 + i)
        rec.record("/ws1/axlebox/left/imu", imu(i, "x", (0.0, 0.0, 9.81)), 10**9 + i)  # not chosen
    rec.close()
    files = sorted((tmp_path / "rec").glob("*.mcap"))
    assert len(files) == 1 and (tmp_path / "rec" / "metadata.yaml").exists()
    with AnyReader(files) as r:
        got = [(c.topic, t, r.deserialize(raw, c.msgtype)) for c, t, raw in r.messages()]
    assert [g[0] for g in got] == ["/speed"] * 50
    assert [g[1] for g in got] == [10**9 + i for i in range(50)]  # log time = receive time
    assert [g[2].twist.linear.x for g in got] == [float(i) for i in range(50)]


def test_disabled_recorder_writes_nothing(tmp_path: Path) -> None:
    rec = NodeRecorder(rp(tmp_path / "rec", enabled=False), {"/speed"}, {})
    rec.record("/speed", speed(1, 1.0), 1)
    rec.close()
    assert not (tmp_path / "rec").exists()
    assert rec.status()[:2] == (OK, "recorder off")


def test_unwritable_folder_is_an_error_status_not_a_crash(tmp_path: Path) -> None:
    blocker = tmp_path / "file"
    blocker.write_text("x")
    rec = NodeRecorder(rp(blocker / "rec"), {"/speed"}, {})
    rec.record("/speed", speed(1, 1.0), 1)
    assert rec.status()[0] == ERROR and "cannot create recording folder" in rec.status()[1]


class SlowDisk(io.BytesIO):
    """A file whose writes wait until released: a writer thread stuck on the disk."""

    armed = threading.Event()  # set once the recorder is built (its header is written)

    def __init__(self, release: threading.Event) -> None:
        super().__init__()
        self.release = release

    def write(self, data: object) -> int:
        if self.armed.is_set():
            self.release.wait()
        return super().write(bytes(data))  # type: ignore[call-overload]

    def close(self) -> None:
        self.final = self.getvalue()
        super().close()


def test_a_stuck_disk_never_blocks_the_caller_and_drops_the_oldest(tmp_path: Path) -> None:
    release = threading.Event()
    disks: list[SlowDisk] = []

    def opener(path: object) -> SlowDisk:
        disks.append(SlowDisk(release))
        return disks[-1]

    rec = NodeRecorder(
        rp(tmp_path / "rec", queue_length=100, chunk_size_kb=0.5),
        {"/speed"},
        {"/speed": SENSOR_DATA_QOS},
        opener=opener,
    )
    SlowDisk.armed.set()
    data = serialize_message(speed(1, 1.0))
    for i in range(1000):  # returns at once although nothing can be written
        rec.record_serialized("/speed", "geometry_msgs/msg/TwistStamped", data, i, i)
    # up to a queue's worth may be in the writer's hands (it takes the queue as one batch)
    assert rec.queued <= 100 and rec.dropped >= 1000 - 2 * 100
    level, message, keys = rec.status()
    assert level == WARN and "dropped (oldest first)" in message
    assert dict(keys)["dropped"] == str(rec.dropped)
    release.set()
    assert rec.flush()
    rec.close()
    assert rec.messages + rec.dropped == 1000
    (disk,) = disks
    reader = make_reader(io.BytesIO(disk.final))
    log_times = [m.log_time for _, _, m in reader.iter_messages()]
    assert log_times[-1] == 999 and log_times == sorted(log_times)  # the newest were kept


def test_every_file_carries_its_own_run_record(tmp_path: Path) -> None:
    """Rotated files each get the run record of the moment they begin (read back with
    mcap's own reader)."""
    asked: list[int] = []

    def run_record(first_log_time_ns: int) -> dict[str, str]:
        asked.append(first_log_time_ns)
        return {"vehicle": "T7", "start_chainage_m": f"{100.0 + len(asked):.3f}"}

    rec = NodeRecorder(
        rp(tmp_path / "rec", max_duration_s=1.0),
        {"/speed"},
        {"/speed": SENSOR_DATA_QOS},
        {"wr_force_monitor": {"node": "/wr_force_monitor"}},
        run_metadata=run_record,
    )
    data = serialize_message(speed(1, 1.0))
    for i in range(30):  # 0.1 s apart: 3 s of log time, a new file every second
        rec.record_serialized("/speed", "geometry_msgs/msg/TwistStamped", data, i * 10**8, i)
        assert rec.flush()  # one batch per message: the rotation is checked per batch
    rec.close()
    files = sorted((tmp_path / "rec").glob("*.mcap"))
    assert len(files) == 3
    for k, path in enumerate(files):
        with path.open("rb") as f:
            meta = {m.name: m.metadata for m in make_reader(f).iter_metadata()}
        assert meta["run"] == {"vehicle": "T7", "start_chainage_m": f"{101.0 + k:.3f}"}
        assert meta["wr_force_monitor"] == {"node": "/wr_force_monitor"}
    assert asked == [0, 10 * 10**8, 20 * 10**8]


def test_no_run_record_when_there_is_nothing_to_say(tmp_path: Path) -> None:
    rec = NodeRecorder(
        rp(tmp_path / "rec"), {"/speed"}, {"/speed": SENSOR_DATA_QOS}, run_metadata=lambda t: {}
    )
    rec.record_serialized(
        "/speed", "geometry_msgs/msg/TwistStamped", serialize_message(speed(1, 1.0)), 1, 1
    )
    rec.close()
    (path,) = sorted((tmp_path / "rec").glob("*.mcap"))
    with path.open("rb") as f:
        assert "run" not in {m.name for m in make_reader(f).iter_metadata()}


def test_the_writer_thread_writes_what_one_by_one_writes(tmp_path: Path) -> None:
    """The writer thread's batches (columns, channel ids by first appearance) give the
    same file, byte for byte, as one write per message in queue order; a message object
    between two flushes keeps its place."""
    from wr_force_monitor.bag.rotating import RotatingBagWriter

    jobs: list[tuple[str, str | None, object, int, int]] = []
    for i in range(300):
        t = 10**9 + i * 10_000_000
        jobs.append(
            ("/b/imu", "sensor_msgs/msg/Imu", serialize_message(imu(t, "x", (0, 0, i))), t + 1, t)
        )
        jobs.append(
            ("/a/speed", "geometry_msgs/msg/TwistStamped", serialize_message(speed(t, i)), t + 2, t)
        )
        if i % 100 == 50:
            jobs.append(("/c/speed", None, speed(t, -i), t + 3, t))  # a message object
    topics = {job[0] for job in jobs}
    folders = {kind: tmp_path / kind / "rec" for kind in ("thread", "direct")}
    rec = NodeRecorder(rp(folders["thread"], compression="zstd", chunk_size_kb=4.0), topics, {})
    for topic, type_name, data, log_ns, pub_ns in jobs:
        if type_name is None:
            rec.flush()
            rec.record(topic, data, log_ns)
            rec.flush()
        else:
            assert isinstance(data, bytes)
            rec.record_serialized(topic, type_name, data, log_ns, pub_ns)
    rec.close()
    with RotatingBagWriter(folders["direct"], compression="zstd", chunk_size=4096) as w:
        for topic, type_name, data, log_ns, pub_ns in jobs:
            if type_name is None:
                w.write(topic, data, log_ns)
            else:
                assert isinstance(data, bytes)
                w.write_serialized(topic, type_name, data, log_ns, pub_ns)
    (a,), (b,) = (sorted(f.glob("*.mcap")) for f in folders.values())
    assert a.name == b.name and rec.messages == len(jobs)
    assert a.read_bytes() == b.read_bytes()
