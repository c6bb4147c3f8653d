"""A simulated recording is byte for byte the one rclpy-serialized messages make.

The reference model used to serialize each topic's message once with rclpy and
patch copies of it; it now writes through the shared fixed-layout encoder
(cdr/fixed_layout.py). The oracle here is rclpy again: every message of a short
run serialized by rclpy from a message object built field by field (cut at its
real end, gaps zeroed, as the old templates were), swapped in for the layouts,
and the whole MCAP file (schemas, channels, chunks, metadata, summary) compared.
"""

from __future__ import annotations

import hashlib
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from numpy.typing import NDArray
from rclpy.serialization import serialize_message

from test.cdr.test_fixed_layout import imu, joint_state, twist, wrench
from wr_force_monitor.bag.reader import BagReader
from wr_force_monitor.bag.series import WrenchArrays, read_bag_series
from wr_force_monitor.cdr.size import trim_serialization
from wr_force_monitor.sim import messages
from wr_force_monitor.sim.recording import simulate
from wr_force_monitor.sim.scenario import load_scenario

ROOT = Path(__file__).resolve().parents[2]
VEHICLE = ROOT / "config" / "ita_tram_reference_model.yaml"


class RclpyLayout:
    """The oracle in place of a FixedLayout: one rclpy serialization per message."""

    def __init__(self, type_name: str, build: Callable[[int, Sequence[float]], Any]) -> None:
        self.type_name = type_name
        self.build = build
        self.serialized = 0

    def rows(self, stamp_ns: NDArray[np.int64], values: NDArray[np.float64]) -> NDArray[np.uint8]:
        out = []
        for stamp, row in zip(stamp_ns.tolist(), values.tolist(), strict=True):
            msg = self.build(stamp, row)
            out.append(np.frombuffer(trim_serialization(serialize_message(msg), msg), np.uint8))
            self.serialized += 1
        return np.stack(out)


def rclpy_layouts(monkeypatch: pytest.MonkeyPatch) -> list[RclpyLayout]:
    """Replace sim/messages' layout builders by rclpy-backed ones; the list of those made."""
    made: list[RclpyLayout] = []

    def make(type_name: str, build: Callable[[int, Sequence[float]], Any]) -> RclpyLayout:
        made.append(RclpyLayout(type_name, build))
        return made[-1]

    def imu_layout(frame: str, *, orientation: bool) -> RclpyLayout:
        return make("sensor_msgs/msg/Imu", lambda s, v: imu(s, frame, v, orientation))

    def joint_state_layout(frame: str, names: Sequence[str], *, velocity: bool = False) -> Any:
        return make("sensor_msgs/msg/JointState", lambda s, v: joint_state(s, frame, v, names))

    def twist_stamped_layout(frame: str) -> RclpyLayout:
        return make("geometry_msgs/msg/TwistStamped", lambda s, v: twist(s, frame, v))

    def wrench_stamped_layout(frame: str) -> RclpyLayout:
        return make("geometry_msgs/msg/WrenchStamped", lambda s, v: wrench(s, frame, v))

    for builder in (imu_layout, joint_state_layout, twist_stamped_layout, wrench_stamped_layout):
        monkeypatch.setattr(messages, builder.__name__, builder)
    return made


def test_a_recording_is_the_rclpy_serialized_one(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    scenario = load_scenario(ROOT / "config" / "scenarios" / "S1.yaml")  # tram: 3 bogies
    # one file name in two folders: the rosbag2 record names the file
    ours_path, oracle_path = tmp_path / "ours" / "run.mcap", tmp_path / "rclpy" / "run.mcap"
    ours_path.parent.mkdir()
    oracle_path.parent.mkdir()
    ours = simulate(scenario, VEHICLE, ours_path, progress=False, duration_s=0.3)
    made = rclpy_layouts(monkeypatch)
    oracle = simulate(scenario, VEHICLE, oracle_path, progress=False, duration_s=0.3)

    # the oracle wrote every message itself: 30 samples x every topic of the tram
    assert ours.samples == oracle.samples == 30
    assert sum(layout.serialized for layout in made) == oracle.messages == ours.messages
    assert ours.messages == 30 * len(made) and len(made) >= 50
    with BagReader(ours_path) as bag:
        assert set(bag.topics()) >= {"/ws1/axlebox/left/imu", "/bogie3/imu", "/speed"}
    wrench = read_bag_series(ours_path, ["/truth/ws1/left/contact_wrench"])
    arrays = wrench.topics["/truth/ws1/left/contact_wrench"]
    assert isinstance(arrays, WrenchArrays)
    assert np.all(arrays.force[:, 2] > 20e3)  # a loaded wheel: the run's values, not zeros
    a, b = ours_path.read_bytes(), oracle_path.read_bytes()
    assert len(a) > 100_000
    assert hashlib.sha256(a).hexdigest() == hashlib.sha256(b).hexdigest()
