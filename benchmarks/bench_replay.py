"""Replay speed: a six-wheelset, 100 Hz recording of one hour (goal: <= 10 s on one core).

The recording is generated here from pre-serialised messages (one rclpy
serialisation per topic, then stamps and values patched in with numpy) and
written with ``BagWriter.write_serialized_batch``; only ``replay_file`` is timed.

``--baseline REV`` instead times the code of a git revision and this tree on the
same file, in separate processes, old and new interleaved (``--rounds`` pairs),
so both see the same machine load, by their CPU time (``--clock cpu``, default:
what a shared busy machine disturbs least) or wall time; it prints each time,
the medians and their ratio, the load average, and whether the two outputs hold
the same messages.

    .venv/bin/python benchmarks/bench_replay.py [--minutes 60] [--keep DIR]
        [--baseline REV --rounds 3] [--input FILE]

``--input FILE`` times a recording made before (by this generator, e.g. kept with
``--keep``) instead of generating one.
"""

from __future__ import annotations

import argparse
import os
import statistics
import struct
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np

os.environ.setdefault("AMENT_PREFIX_PATH", sys.prefix)
ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from benchmarks.baseline import add_baseline_arguments, extract, run_child  # noqa: E402
from test.live.synthetic import deflection, imu, speed  # noqa: E402
from wr_force_monitor.bag.qos import SENSOR_DATA_QOS  # noqa: E402
from wr_force_monitor.bag.writer import BagWriter  # noqa: E402
from wr_force_monitor.config.params import load_params, wheelset_topics  # noqa: E402
from wr_force_monitor.interface import resolve  # noqa: E402
from wr_force_monitor.offline.replay import replay_file  # noqa: E402

SENTINELS = (1.2345678e-7, 2.3456789e-7, 3.4567891e-7, 4.5678912e-7)


class Template:
    """One serialised message with the offsets of its stamp and of the patched doubles."""

    def __init__(self, msg: Any, type_name: str, n_values: int) -> None:
        from rclpy.serialization import serialize_message

        from wr_force_monitor.cdr.size import trim_serialization

        self.type_name = type_name
        self.data = trim_serialization(serialize_message(msg), msg)
        self.offsets = [self.data.index(struct.pack("<d", s)) for s in SENTINELS[:n_values]]

    def encode(self, stamp_ns: np.ndarray, values: np.ndarray) -> list[bytes]:
        n, size = len(stamp_ns), len(self.data)
        out = np.empty((n, size), dtype=np.uint8)
        out[:] = np.frombuffer(self.data, dtype=np.uint8)
        out[:, 4:8] = (stamp_ns // 10**9).astype("<i4").view(np.uint8).reshape(n, 4)
        out[:, 8:12] = (stamp_ns % 10**9).astype("<u4").view(np.uint8).reshape(n, 4)
        for k, off in enumerate(self.offsets):
            col = np.ascontiguousarray(values[:, k], dtype="<f8")
            out[:, off : off + 8] = col.view(np.uint8).reshape(n, 8)
        flat = out.tobytes()
        return [flat[i * size : (i + 1) * size] for i in range(n)]


def generate(
    path: Path,
    minutes: float,
    rate_hz: float = 100.0,
    metadata: dict[str, dict[str, str]] | None = None,
    start_s: int = 1_700_000_000,
) -> int:
    params = load_params(ROOT / "config" / "ita_tram.yaml")
    s1, s2, s3, s4 = SENTINELS
    t_imu = Template(imu(0, "ws1_left", (0.0, s1, s2), yaw=s3), "sensor_msgs/msg/Imu", 3)
    t_def = Template(deflection(0, (s1, s2, s3, s4)), "sensor_msgs/msg/JointState", 4)
    t_spd = Template(speed(0, s1), "geometry_msgs/msg/TwistStamped", 1)
    topics: list[tuple[str, Template, int]] = []  # (topic, template, kind)
    for ws in params.vehicle.wheelsets:
        wt = wheelset_topics(params, ws.id)
        topics += [(wt.left_imu, t_imu, 0), (wt.right_imu, t_imu, 0), (wt.deflection, t_def, 1)]
    for bogie in sorted({ws.bogie for ws in params.vehicle.wheelsets}):
        topics.append((resolve(f"/{bogie}/imu", "/"), t_imu, 2))
    topics.append(("/speed", t_spd, 3))
    n = round(minutes * 60 * rate_hz)
    block = 6000
    rng = np.random.default_rng(0)
    period = round(1e9 / rate_hz)
    written = 0
    qos = {t: SENSOR_DATA_QOS for t, _, _ in topics}
    names = [t for t, _, _ in topics]
    type_names = [tpl.type_name for _, tpl, _ in topics]
    with BagWriter(path, compression="lz4", qos=qos, metadata=metadata) as w:
        for start in range(0, n, block):
            m = min(block, n - start)
            i = np.arange(start, start + m)
            stamps = start_s * 10**9 + i * period
            t = i / rate_hz
            v = 10.0 + 2.0 * np.sin(t / 60.0)
            kappa = np.where(np.sin(t / 45.0) > 0.3, 1.0 / 300.0, 0.0)
            encoded = []
            for _topic, tpl, kind in topics:
                if kind == 0:
                    vals = np.stack(
                        [
                            v * v * kappa + 0.05 * rng.standard_normal(m),
                            9.81 + 0.2 * rng.standard_normal(m),
                            np.zeros(m),
                        ],
                        axis=1,
                    )
                elif kind == 1:
                    vals = (
                        1e-4 * rng.standard_normal((m, 4))
                        + np.array([0.0, 0.0, 3e-4, 3e-4]) * (v * v * kappa)[:, None]
                    )
                elif kind == 2:
                    vals = np.stack([v * v * kappa, np.full(m, 9.81), v * kappa], axis=1)
                else:
                    vals = v[:, None]
                encoded.append(tpl.encode(stamps, vals))
            # sample-major order: every topic's message of one stamp, then the next stamp
            datas = [data for row in zip(*encoded, strict=True) for data in row]
            index = np.tile(np.arange(len(topics)), m)
            times = np.repeat(stamps, len(topics))
            w.write_serialized_batch(names, type_names, index, datas, times, times)
            written += m * len(topics)
    return written


#: Run in a child process with the tree to time on sys.path: replay, print the seconds.
CHILD = """
import sys, time
sys.path.insert(0, sys.argv[1])
from wr_force_monitor.config.params import load_params
from wr_force_monitor.offline.inputs import load_recording
from wr_force_monitor.offline.run import estimate_recording
try:
    from wr_force_monitor.offline.replay import replay_recording
except ImportError:  # a revision from before the layout of 2026-12-17
    from wr_force_monitor.ros.replay import replay_recording
params = load_params(sys.argv[1] + "/config/ita_tram.yaml")
clock = time.process_time if sys.argv[4] == "cpu" else time.perf_counter
t0 = clock()
rec = load_recording(sys.argv[2], params)
t1 = clock()
est = estimate_recording(params, rec)
t2 = clock()
replay_recording(rec, est, params, sys.argv[3])
t3 = clock()
print(f"{t3 - t0:.3f} {t1 - t0:.3f} {t2 - t1:.3f} {t3 - t2:.3f}")
"""


def _timed(tree: Path, src: Path, out: Path, clock: str) -> list[float]:
    printed = run_child(CHILD, tree, str(src), str(out), clock)
    return [float(x) for x in printed.split()[-4:]]


def _messages(path: Path) -> list[tuple[str, int, bytes]]:
    from wr_force_monitor.bag.reader import BagReader

    with BagReader(path) as r:
        return [(m.topic, m.log_time_ns, m.data) for m in r.messages(deserialize=False)]


def compare(src: Path, folder: Path, baseline: str, rounds: int, clock: str) -> None:
    """Old (``baseline``) and new interleaved, each in its own process.

    ``clock`` "cpu": the child's CPU time (process_time), which a busy shared
    machine disturbs far less than the wall-clock time ("wall").
    """
    old_tree = extract(baseline, folder / "baseline")
    times: dict[str, list[list[float]]] = {"old": [], "new": []}
    for k in range(rounds):
        for label, tree in (("old", old_tree), ("new", ROOT)):
            t = _timed(tree, src, folder / f"{label}.mcap", clock)
            times[label].append(t)
            print(
                f"round {k + 1} {label}: {t[0]:.2f} s {clock} (read and match {t[1]:.2f}, estimate "
                f"{t[2]:.2f}, write {t[3]:.2f})",
                flush=True,
            )
    load = os.getloadavg()
    med = {k: [statistics.median(r[i] for r in v) for i in range(4)] for k, v in times.items()}
    print(
        f"{clock} time: median old {med['old'][0]:.2f} s (read {med['old'][1]:.2f}, estimate "
        f"{med['old'][2]:.2f}, write {med['old'][3]:.2f}), new {med['new'][0]:.2f} s (read "
        f"{med['new'][1]:.2f}, estimate {med['new'][2]:.2f}, write {med['new'][3]:.2f}): "
        f"new/old {med['new'][0] / med['old'][0]:.2f}; load average {load[0]:.1f} "
        f"{load[1]:.1f} {load[2]:.1f}"
    )
    same = _messages(folder / "old.mcap") == _messages(folder / "new.mcap")
    print(f"outputs hold the same messages (topic, log time, bytes): {same}")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--minutes", type=float, default=60.0)
    ap.add_argument("--keep", type=Path, default=None, help="folder to keep the files in")
    ap.add_argument("--input", type=Path, default=None, help="an existing recording to time")
    add_baseline_arguments(ap)
    args = ap.parse_args()
    folder = args.keep or Path(tempfile.mkdtemp(prefix="bench_replay_"))
    folder.mkdir(parents=True, exist_ok=True)
    if args.input is not None:
        src = args.input
        print(f"recording {src} ({src.stat().st_size / 1e6:.0f} MB)", flush=True)
    else:
        src = folder / "hour.mcap"
        t = time.perf_counter()
        count = generate(src, args.minutes)
        gen_s = time.perf_counter() - t
        print(
            f"generated {count} messages ({src.stat().st_size / 1e6:.0f} MB) in {gen_s:.1f} s",
            flush=True,
        )
    if args.baseline:
        compare(src, folder, args.baseline, args.rounds, args.clock)
        if args.keep is None:
            import shutil

            shutil.rmtree(folder)
        return 0
    params = load_params(ROOT / "config" / "ita_tram.yaml")
    t = time.perf_counter()
    summary = replay_file(src, params, folder / "out.mcap")
    took = time.perf_counter() - t
    samples = sum(summary.samples.values())
    print(
        f"replay: {samples} wheelset-samples ({summary.duration_s / 60:.1f} min of data), "
        f"{summary.messages_written} messages written, in {took:.1f} s: "
        f"{samples / took:,.0f} samples/s, {summary.duration_s / took:.0f}x real time "
        f"(goal for 60 min: <= 10 s)"
    )
    if args.keep is None:
        import shutil

        shutil.rmtree(folder)
    return 0


if __name__ == "__main__":
    sys.exit(main())
