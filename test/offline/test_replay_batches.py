"""Replay writes its outputs in steps (BagWriter.write_blocks): the file does not depend
on the step size.

The order in the file is the node's: by header stamp, an alarm change before
the sample messages of the same stamp, and per sample the left wrench, the
right wrench and the safety vector of each wheelset in turn.
"""

from __future__ import annotations

import io
import itertools
from pathlib import Path

import pytest
from mcap.reader import make_reader

from test.bag.conftest import assert_rosbags_reads, chunk_layout, file_records
from test.conftest import PARAMS_FILE
from test.live.synthetic import Episode, sensor_messages, write_bag
from wr_force_monitor.bag import writer
from wr_force_monitor.bag.reader import BagReader
from wr_force_monitor.config.params import load_params
from wr_force_monitor.interface import alarms_topic
from wr_force_monitor.offline import replay

ALARMS = "/wr_force_monitor/alarms"


@pytest.fixture(scope="module")
def recording(tmp_path_factory: pytest.TempPathFactory) -> Path:
    params = load_params(PARAMS_FILE)
    msgs = sensor_messages(params, 200, episode=Episode("ws2", 0.6, 1.0), seed=13)
    return write_bag(tmp_path_factory.mktemp("rec") / "in.mcap", msgs)


@pytest.mark.parametrize("batch", [1, 7, 500])
def test_file_is_independent_of_the_step_size(
    recording: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, batch: int
) -> None:
    params = load_params(PARAMS_FILE)
    reference = tmp_path / "one_batch.mcap"
    summary = replay.replay_file(recording, params, reference)
    assert sum(summary.alarm_changes.values()) >= 3  # alarms inserted between sample messages
    monkeypatch.setattr(writer, "BLOCK_STEP_MESSAGES", batch)
    seen: list[tuple[int, int]] = []
    out = tmp_path / "batched.mcap"
    replay.replay_file(recording, params, out, progress=lambda d, t: seen.append((d, t)))
    assert file_records(out) == file_records(reference)
    assert chunk_layout(out.read_bytes()) == chunk_layout(reference.read_bytes())
    total = summary.messages_written
    assert seen[-1] == (total, total)
    assert all(a[0] <= b[0] for a, b in itertools.pairwise(seen))


def test_order_counts_and_readers(recording: Path, tmp_path: Path) -> None:
    params = load_params(PARAMS_FILE)
    out = tmp_path / "out.mcap"
    summary = replay.replay_file(recording, params, out)
    data = out.read_bytes()
    records = file_records(data)
    assert len(records) == summary.messages_written
    times = [r[2] for r in records]
    assert times == sorted(times)  # file order is header-stamp order
    assert all(r[2] == r[3] for r in records)  # publish time = log time = stamp
    for prev, cur in itertools.pairwise(records):
        if cur[0] == alarms_topic() and prev[2] == cur[2]:
            assert prev[0] == alarms_topic()  # an alarm comes before same-stamp samples
    counts: dict[str, int] = {}
    for topic, *_ in records:
        counts[topic] = counts.get(topic, 0) + 1
    assert summary.periodic_alarms == 1  # 2 s of stamps, alarm_period_s 1 s
    assert counts[ALARMS] == sum(summary.alarm_changes.values()) + summary.periodic_alarms
    assert counts["/diagnostics"] == counts[ALARMS]  # the same statuses, for the aggregator
    for wid, n in summary.samples.items():
        for side in ("left", "right"):
            assert counts[f"/wr_force_monitor/{wid}/{side}/contact_wrench"] == n
        assert counts[f"/wr_force_monitor/{wid}/safety"] == n
    # per-topic sequence numbers 1, 2, ...
    seq: dict[str, int] = {}
    for topic, _, _, _, s in records:
        seq[topic] = seq.get(topic, 0) + 1
        assert s == seq[topic]
    stats = make_reader(io.BytesIO(data)).get_summary().statistics  # type: ignore[union-attr]
    assert stats is not None
    assert stats.message_count == len(records)
    assert (stats.message_start_time, stats.message_end_time) == (times[0], times[-1])
    with BagReader(out) as reader:
        msgs = list(reader.messages())
    assert [(m.topic, m.data, m.log_time_ns) for m in msgs] == [r[:3] for r in records]
    assert_rosbags_reads(out, [(m.topic, m.msg, m.log_time_ns) for m in msgs])
