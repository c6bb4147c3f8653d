"""`recover`: a file cut short becomes a finished bag folder that other tools open."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml
from rosbags.highlevel import AnyReader

from test.bag.conftest import ros_fields
from test.bag.samples import imu, twist
from wr_force_monitor.bag.errors import BagError
from wr_force_monitor.bag.qos import SENSOR_DATA_QOS
from wr_force_monitor.bag.reader import BagReader
from wr_force_monitor.bag.recover import recover_bag
from wr_force_monitor.bag.writer import BagWriter
from wr_force_monitor.cli.main import main

N = 400


def _write(path: Path) -> list[tuple[str, object, int, int]]:
    """A two-topic recording; (topic, msg, log time, publish time) of every message."""
    rng = np.random.default_rng(7)
    out = []
    with BagWriter(
        path,
        chunk_size=4096,
        metadata={"run": {"vehicle": "ita_tram"}},
        qos={"/ws1/axlebox/left/imu": SENSOR_DATA_QOS},
    ) as w:
        for i in range(N):
            t = 2_000_000_000 + 10_000_000 * i
            m = imu(rng, t)
            w.write("/ws1/axlebox/left/imu", m, t + 123, t)
            out.append(("/ws1/axlebox/left/imu", m, t + 123, t))
            if i % 4 == 0:
                s = twist(rng, t)
                w.write("/speed", s, t + 456, t + 1)
                out.append(("/speed", s, t + 456, t + 1))
    return out


def test_truncated_file_recovers_into_a_folder_rosbags_reads(tmp_path: Path) -> None:
    full = tmp_path / "run.mcap"
    written = _write(full)
    data = full.read_bytes()
    cut = tmp_path / "cut" / "run.mcap"
    cut.parent.mkdir()
    cut.write_bytes(data[: int(len(data) * 0.6)])  # the writer died 60 % of the way in
    with BagReader(cut) as r:
        assert r.recovered
        kept = [(m.topic, m.data, m.log_time_ns, m.publish_time_ns) for m in r.messages()]
        source_meta = {i.topic: i.metadata for i in r.topic_infos()}
    assert 0 < len(kept) < len(written)

    summary = recover_bag(cut.parent, tmp_path / "fixed")
    assert summary.messages == len(kept)
    assert [f.was_complete for f in summary.files] == [False]
    fixed = tmp_path / "fixed" / "run.mcap"
    with BagReader(fixed) as r:
        assert not r.recovered  # finished and indexed now
        again = sorted((m.topic, m.data, m.log_time_ns, m.publish_time_ns) for m in r.messages())
        assert {i.topic: i.metadata for i in r.topic_infos()} == source_meta  # QoS kept
        assert r.metadata() == {"run": {"vehicle": "ita_tram"}}
    assert again == sorted(kept)  # byte for byte, both times

    # an independent reader opens the folder (metadata.yaml + mcap) and sees every field
    by_time = {(topic, log): msg for topic, msg, log, _ in written}
    with AnyReader([tmp_path / "fixed"]) as reader:
        got = [(c.topic, t, reader.deserialize(raw, c.msgtype)) for c, t, raw in reader.messages()]
    assert len(got) == len(kept)
    for topic, t, msg in got:
        assert ros_fields(msg) == ros_fields(by_time[(topic, t)])
    meta = yaml.safe_load((tmp_path / "fixed" / "metadata.yaml").read_text())
    assert meta["rosbag2_bagfile_information"]["message_count"] == len(kept)


def test_complete_file_is_copied_whole(tmp_path: Path) -> None:
    full = tmp_path / "run.mcap"
    written = _write(full)
    summary = recover_bag(full, tmp_path / "copy")
    assert [f.was_complete for f in summary.files] == [True]
    assert summary.messages == len(written)


def test_cli_recover_prints_what_it_did(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    full = tmp_path / "run.mcap"
    _write(full)
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(full.read_bytes()[:20_000])
    assert main(["recover", str(cut), "-o", str(tmp_path / "out"), "--no-progress"]) == 0
    out = capsys.readouterr().out
    assert "cut short, recovered" in out and "metadata.yaml" in out


@pytest.mark.parametrize(
    ("make", "match"),
    [
        (lambda p: p / "missing.mcap", "does not exist"),
        (lambda p: (p / "empty").mkdir() or p / "empty", "holds no .mcap file"),
        (lambda p: (p / "notes.txt").write_text("x") and p / "notes.txt", "must be a .mcap file"),
    ],
)
def test_bad_input_is_refused_by_name(tmp_path: Path, make: object, match: str) -> None:
    source = make(tmp_path)  # type: ignore[operator]
    with pytest.raises(BagError, match=match):
        recover_bag(source, tmp_path / "out")


def test_existing_output_folder_is_refused_and_left_alone(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    full = tmp_path / "run.mcap"
    _write(full)
    (tmp_path / "out").mkdir()
    (tmp_path / "out" / "keep.txt").write_text("mine")
    assert main(["recover", str(full), "-o", str(tmp_path / "out")]) == 2
    assert "already exists" in capsys.readouterr().err
    assert (tmp_path / "out" / "keep.txt").read_text() == "mine"
