"""``wr-force-monitor info``."""

from __future__ import annotations

from pathlib import Path

import pytest
from geometry_msgs.msg import TwistStamped
from sensor_msgs.msg import Imu

from wr_force_monitor.bag.writer import BagWriter
from wr_force_monitor.cli.main import main


def _recording(path: Path) -> None:
    with BagWriter(path, chunk_size=2048, metadata={"scenario": {"name": "curve R150"}}) as w:
        for i in range(100):
            t = 2_000_000_000 + i * 10_000_000  # 2.00 s .. 2.99 s
            w.write("/ws1/axlebox/left/imu", Imu(), t)
            if i % 2 == 0:
                w.write("/speed", TwistStamped(), t)


def test_info_complete_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "run.mcap"
    _recording(path)
    assert main(["info", str(path)]) == 0
    out = capsys.readouterr().out
    assert "state:     complete" in out
    assert "messages:  150" in out
    assert "duration:  0.990 s" in out
    assert "(2.000000000 s)" in out
    lines = out.splitlines()
    imu_line = next(line for line in lines if "/ws1/axlebox/left/imu" in line)
    assert imu_line.split()[1:] == ["sensor_msgs/msg/Imu", "100"]
    speed_line = next(line for line in lines if line.strip().startswith("/speed"))
    assert speed_line.split()[1:] == ["geometry_msgs/msg/TwistStamped", "50"]
    assert "  scenario:" in out
    assert "    name: curve R150" in out


def test_info_recovered_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "run.mcap"
    _recording(path)
    data = path.read_bytes()
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(data[: len(data) // 2])
    assert main(["info", str(cut)]) == 0
    out = capsys.readouterr().out
    assert "RECOVERED" in out
    count = int(next(line for line in out.splitlines() if line.startswith("messages:")).split()[1])
    assert 0 < count < 150
    assert f"{count} messages read up to the last complete chunk" in out


def test_info_errors_are_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["info", str(tmp_path / "absent.mcap")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("wr-force-monitor info: error: recording ")
    assert "absent.mcap does not exist" in err
    text = tmp_path / "x.mcap"
    text.write_text("plain text")
    assert main(["info", str(text)]) == 2
    assert "is not an MCAP file" in capsys.readouterr().err


def test_info_of_a_bag_folder_lists_its_files(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Like `ros2 bag info FOLDER`: the files metadata.yaml lists, else every .mcap file."""
    folder = tmp_path / "bag"
    folder.mkdir()
    _recording(folder / "bag_0.mcap")
    _recording(folder / "bag_1.mcap")
    assert main(["info", str(folder)]) == 0
    out = capsys.readouterr().out
    assert out.startswith(f"bag folder: {folder} (2 file(s))")
    assert f"file:      {folder / 'bag_0.mcap'}" in out and f"{folder / 'bag_1.mcap'}" in out
    (folder / "metadata.yaml").write_text(
        "rosbag2_bagfile_information:\n  relative_file_paths: [bag_1.mcap]\n"
    )
    assert main(["info", str(folder)]) == 0
    out = capsys.readouterr().out
    assert "(1 file(s))" in out and "bag_0.mcap" not in out
    (folder / "metadata.yaml").write_text(
        "rosbag2_bagfile_information:\n  relative_file_paths: [bag_9.mcap]\n"
    )
    assert main(["info", str(folder)]) == 2
    assert "lists files that are missing" in capsys.readouterr().err
    empty = tmp_path / "empty"
    empty.mkdir()
    assert main(["info", str(empty)]) == 2
    assert "has no metadata.yaml and no .mcap file" in capsys.readouterr().err


def test_a_file_with_only_the_magic_is_empty_not_recovered(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "magic.mcap"
    path.write_bytes(b"\x89MCAP0\r\n")
    assert main(["info", str(path)]) == 1
    out = capsys.readouterr().out
    assert "state:     EMPTY" in out and "RECOVERED" not in out


def test_long_metadata_values_are_summarised(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    vehicle = "# comment\n" + "\n".join(f"key{i}: {i}" for i in range(80))
    path = tmp_path / "run.mcap"
    with BagWriter(path, metadata={"vehicle": {"yaml": vehicle, "topology": "tram"}}) as w:
        w.write("/speed", TwistStamped(), 1)
    assert main(["info", str(path)]) == 0
    out = capsys.readouterr().out
    assert "    topology: tram" in out
    assert f"    yaml: <81 lines, {len(vehicle)} bytes; --full prints it> key0: 0" in out
    assert "key79" not in out
    assert main(["info", str(path), "--full"]) == 0
    assert "key79: 79" in capsys.readouterr().out
