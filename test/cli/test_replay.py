"""``wr-force-monitor replay``: the node's outputs from a recording, without ROS."""

from __future__ import annotations

import itertools
from pathlib import Path

import numpy as np
import pytest

from test.conftest import PARAMS_FILE, write_params
from test.live.synthetic import Episode, sensor_messages, write_bag
from wr_force_monitor.bag.series import DiagnosticArrays, JointStateArrays, read_bag_series
from wr_force_monitor.cli.main import main
from wr_force_monitor.config.params import load_params
from wr_force_monitor.core.safety import ERROR, OK, STALE
from wr_force_monitor.offline.replay import alarm_changes
from wr_force_monitor.offline.run import estimate_file
from wr_force_monitor.outputs import FIELD_INDEX


@pytest.fixture(scope="module")
def recording(tmp_path_factory: pytest.TempPathFactory) -> Path:
    params = load_params(PARAMS_FILE)
    msgs = sensor_messages(params, 300, episode=Episode("ws3", 1.0, 1.4), seed=31)
    return write_bag(tmp_path_factory.mktemp("rec") / "in.mcap", msgs)


def test_replay_writes_the_node_topics(
    recording: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "out.mcap"
    rc = main(
        ["replay", str(recording), "--params", str(PARAMS_FILE), "-o", str(out), "--no-progress"]
    )
    assert rc == 0
    text = capsys.readouterr().out
    assert "1800 samples of 6 wheelsets over 3.0 s" in text
    topics = read_bag_series(out).topics
    assert "/wr_force_monitor/ws1/left/contact_wrench" in topics
    assert "/wr_force_monitor/alarms" in topics
    _, batch = estimate_file(recording, load_params(PARAMS_FILE))
    e = batch["ws3"]
    w = topics["/wr_force_monitor/ws3/right/contact_wrench"]
    np.testing.assert_array_equal(w.force[:, 2], e.Q_R)  # force.z = Q
    np.testing.assert_array_equal(w.force[:, 1], -e.Y_R)  # force.y = -Y
    s = topics["/wr_force_monitor/ws3/safety"]
    assert isinstance(s, JointStateArrays)
    np.testing.assert_array_equal(s.position[:, FIELD_INDEX["level"]], e.safety.level)
    alarms = topics["/wr_force_monitor/alarms"]
    assert isinstance(alarms, DiagnosticArrays)
    col = alarms.status_names.index("wr_force_monitor: ws3")
    present = np.isfinite(alarms.level)
    change = present.sum(axis=1) == 1  # a level change names one wheelset
    ws3 = alarms.level[change & present[:, col], col]
    levels = [int(x) for x in ws3]
    assert levels[0] == OK and ERROR in levels and levels[-1] == OK
    assert all(a != b for a, b in itertools.pairwise(levels))  # changes only
    # the steady rate: every wheelset's status each alarm_period_s (1 s) of stamp time
    periodic = present.all(axis=1)
    assert "2 periodic status messages" in text and int(periodic.sum()) == 2
    ticks = alarms.stamp_ns[periodic]
    assert np.array_equal(np.diff(ticks), [1_000_000_000])
    assert ticks[0] == w.stamp_ns[0] + 1_000_000_000
    for t, lv in zip(ticks, alarms.level[periodic, col], strict=True):
        last = np.searchsorted(w.stamp_ns, t, side="right") - 1  # last sample at the tick
        assert int(lv) == int(e.safety.level[last])
    diag = topics["/diagnostics"]  # the same statuses for the aggregator, at the same stamps
    assert isinstance(diag, DiagnosticArrays)
    assert np.array_equal(diag.stamp_ns, alarms.stamp_ns)
    assert diag.status_names == alarms.status_names
    assert np.array_equal(diag.level, alarms.level, equal_nan=True)


def test_bad_parameter_file_exit_2(
    recording: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    bad = write_params(tmp_path / "bad.yaml", safety={"unloading_limit": 3.0})
    rc = main(["replay", str(recording), "--params", str(bad), "-o", str(tmp_path / "o.mcap")])
    assert rc == 2
    err = capsys.readouterr().err
    assert "safety.unloading_limit = 3.0 must be <= 1.0" in err and "Traceback" not in err


def test_output_must_not_be_the_input(recording: Path, capsys: pytest.CaptureFixture[str]) -> None:
    rc = main(["replay", str(recording), "--params", str(PARAMS_FILE), "-o", str(recording)])
    assert rc == 2
    assert "must not be the input recording" in capsys.readouterr().err


def test_missing_topic_is_named(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    params = load_params(PARAMS_FILE)
    msgs = [m for m in sensor_messages(params, 5) if m[1] != "/ws4/axlebox/left/imu"]
    bag = write_bag(tmp_path / "in.mcap", msgs)
    rc = main(["replay", str(bag), "--params", str(PARAMS_FILE), "-o", str(tmp_path / "o.mcap")])
    assert rc == 2
    assert "topic /ws4/axlebox/left/imu is missing" in capsys.readouterr().err


def test_alarm_changes_hand_worked() -> None:
    s = 10_000_000  # 10 ms
    stamps = np.array([0, s, 2 * s, 3 * s, 100 * s, 101 * s], dtype=np.int64)
    levels = np.array([0, 0, 1, 1, 1, 0])
    # a 0.97 s gap > 0.5 s: STALE at the last stamp + 0.5 s, then the level again
    assert alarm_changes(stamps, levels, 0.5) == [
        (0, OK, 0),
        (2 * s, 1, 2),
        (3 * s + 500_000_000, STALE, -1),
        (100 * s, 1, 4),
        (101 * s, OK, 5),
    ]


def test_output_says_what_it_was_made_from(
    recording: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Provenance in the output (read with mcap's own reader): parameter file and its hash,
    package version, input file; and a warning when the coefficients are the paper's."""
    import hashlib

    from mcap.reader import make_reader

    from wr_force_monitor import __version__

    out = tmp_path / "out.mcap"
    argv = ["replay", str(recording), "--params", str(PARAMS_FILE), "-o", str(out)]
    assert main([*argv, "--no-progress"]) == 0
    err = capsys.readouterr().err
    assert "warning:" in err and "published" in err and "not calibrated for ITA" in err
    with out.open("rb") as f:
        meta = {m.name: m.metadata for m in make_reader(f).iter_metadata()}
    m = meta["wr_force_monitor"]
    assert m["command"] == "replay" and m["version"] == __version__
    assert m["params"] == str(PARAMS_FILE.resolve())
    assert m["params_sha256"] == hashlib.sha256(PARAMS_FILE.read_bytes()).hexdigest()
    assert m["input"] == str(recording.resolve())
    assert m["input_sha256"] == hashlib.sha256(recording.read_bytes()).hexdigest()
    assert m["coefficients"] == "published" and "published" in m["coefficient_warning"]


def test_progress_in_a_log_is_plain_lines(
    recording: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    argv = ["replay", str(recording), "--params", str(PARAMS_FILE), "-o", str(tmp_path / "o.mcap")]
    assert main(argv) == 0  # stderr is not a terminal here: no bar, a closing line
    err = capsys.readouterr().err
    assert "\r" not in err
    assert any(line.startswith("replay: ") and line.endswith(", done") for line in err.splitlines())
