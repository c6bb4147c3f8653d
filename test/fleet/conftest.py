"""A small fleet made by the reference model: three trams, two days, both directions.

The line: 5 m tangent, 10 m clothoid, 20 m arc of R 100 m to the left,
10 m clothoid, 5 m tangent (chainage 0-50 m). A run towards increasing
chainage simulates that layout; one towards decreasing chainage simulates
its mirror (a right-hand curve) from chainage 50 m. Tram ``T3`` runs with
dry, unlubricated rails (friction 0.5 instead of 0.32): more Y/Q in the
curve, the fleet's outlier. One recording carries its position as a
``/track_position`` topic (from the model's chainage) instead of run
metadata; one carries neither; one is a corrupted copy; one is cut short.
Simulated once per session (about 10 s of model time each).
"""

from __future__ import annotations

import struct
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest
import yaml

from wr_force_monitor.bag.reader import BagReader
from wr_force_monitor.bag.writer import BagWriter
from wr_force_monitor.config.track_file import TrackGeometryFile

ROOT = Path(__file__).resolve().parents[2]
VEHICLE = ROOT / "config" / "ita_tram_reference_model.yaml"
LINE_M = 50.0
DAY0 = 1767225600.0  # 2026-01-01T00:00:00Z
DAY_S = 86400.0


@dataclass(frozen=True)
class Run:
    name: str
    vehicle: str
    day: int
    direction: str  # increasing / decreasing
    seed: int
    displacement_bias_m: float = 0.0
    location: str = "metadata"  # metadata, topic, none


SAGGED_M = 0.5e-3
RUNS = (
    Run("t1_d0_up", "T1", 0, "increasing", 1),
    Run("t2_d0_up", "T2", 0, "increasing", 2),
    Run("t3_d0_up", "T3", 0, "increasing", 3, SAGGED_M),
    Run("t1_d1_down", "T1", 1, "decreasing", 4),
    Run("t2_d1_up", "T2", 1, "increasing", 5, location="topic"),
    Run("t3_d1_down", "T3", 1, "decreasing", 6, SAGGED_M),
    Run("t1_d1_none", "T1", 1, "increasing", 7, location="none"),
)


def scenario(run: Run):  # type: ignore[no-untyped-def]
    from wr_force_monitor.sim.scenario import parse_scenario

    data = {
        "name": run.name,
        "speed_kmh": 20.0,
        "track": {
            "lead_in_m": 5.0,
            "transition_m": 10.0,
            "arc_m": 20.0,
            "radius_m": 100.0,
            "hand": "left" if run.direction == "increasing" else "right",
            "cant_mm": 0.0,
            "run_out_m": 5.0,
        },
        "friction": 0.32,
        "irregularities": {"quality": "none", "seed": 1},
        "sensors": {
            "rate_hz": 100,
            "noise": True,
            "seed": run.seed,
            "displacement": {
                "noise_std": 2.0e-5,
                "bias": run.displacement_bias_m,
                "quantum": 1.0e-5,
            },
        },
        "start_time_s": DAY0 + run.day * DAY_S + 3600.0,
    }
    return parse_scenario(data, f"<{run.name}>", yaml.safe_dump(data))


def write_line(path: Path) -> Path:
    """The line's track file (curvature in the direction of increasing chainage)."""
    c = np.array([0.0, 5.0, 15.0, 35.0, 45.0, 50.0])
    k = np.array([0.0, 0.0, 0.01, 0.01, 0.0, 0.0])
    TrackGeometryFile(c, k, np.zeros_like(c)).write(path)
    return path


def _point_stamped(stamp_ns: int, x: float) -> bytes:
    """CDR of geometry_msgs/msg/PointStamped (frame_id "map")."""
    frame = b"map\x00"
    head = struct.pack("<4siI", b"\x00\x01\x00\x00", stamp_ns // 10**9, stamp_ns % 10**9)
    body = struct.pack("<I", len(frame)) + frame
    pad = (-(len(head) - 4 + len(body))) % 8
    return head + body + b"\x00" * pad + struct.pack("<3d", x, 0.0, 0.0)


def tag(src: Path, dst: Path, run: Run) -> None:
    """Copy ``src`` with the run metadata (or a position topic) the fleet reads."""
    meta: dict[str, dict[str, str]] = {}
    if run.location == "metadata":
        start = 0.0 if run.direction == "increasing" else LINE_M
        meta["run"] = {
            "vehicle": run.vehicle,
            "start_chainage_m": str(start),
            "direction": run.direction,
        }
    elif run.location in ("topic", "none"):
        meta["run"] = {"vehicle": run.vehicle}
    with BagReader(src) as r, BagWriter(dst, metadata=meta) as w:
        for m in r.messages(deserialize=run.location == "topic"):
            if m.topic.startswith("/truth/"):
                if run.location == "topic" and m.topic == "/truth/ws1/track":
                    k = list(m.msg.name).index("chainage_m")
                    stamp = m.msg.header.stamp.sec * 10**9 + m.msg.header.stamp.nanosec
                    if stamp // 10**7 % 10 == 0:  # 10 Hz of the 100 Hz chainage
                        x = float(m.msg.position[k])
                        if run.direction == "decreasing":
                            x = LINE_M - x
                        w.write_serialized(
                            "/track_position",
                            "geometry_msgs/msg/PointStamped",
                            _point_stamped(stamp, x),
                            m.log_time_ns,
                        )
                continue
            w.write_serialized(m.topic, m.type_name, m.data, m.log_time_ns, m.publish_time_ns)


@dataclass(frozen=True)
class Fleet:
    folder: Path  # the recordings
    line: Path  # track file
    runs: tuple[Run, ...]
    corrupted: Path
    truncated: Path


@pytest.fixture(scope="session")
def fleet(tmp_path_factory: pytest.TempPathFactory) -> Fleet:
    from wr_force_monitor.sim.recording import simulate

    raw = tmp_path_factory.mktemp("fleet_raw")
    folder = tmp_path_factory.mktemp("fleet")
    for run in RUNS:
        sim = raw / f"{run.name}.mcap"
        simulate(scenario(run), VEHICLE, sim, progress=False)
        tag(sim, folder / f"{run.name}.mcap", run)
    good = (folder / f"{RUNS[0].name}.mcap").read_bytes()
    corrupted = folder / "corrupted.mcap"
    # the magic and the first records kept, the rest overwritten with noise
    noise = np.random.default_rng(3).integers(0, 256, len(good) - 200, dtype=np.uint8)
    corrupted.write_bytes(good[:200] + noise.tobytes())
    truncated = folder / "truncated.mcap"
    truncated.write_bytes(good[: int(len(good) * 0.6)])
    return Fleet(folder, write_line(folder.parent / "line.csv"), RUNS, corrupted, truncated)
