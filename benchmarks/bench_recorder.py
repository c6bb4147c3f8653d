"""The node's recorder without DDS: CPU per message and how long it holds up the callbacks.

Feeds a :class:`~wr_force_monitor.live.recorder.NodeRecorder` (zstd, 1 MB chunks,
as onboard) the nominal message mix of six wheelsets at ``--rate`` Hz (per
sample: 22 input messages as a sensor gateway serializes them and the node's
18 outputs: 40 messages, 4000 a second at 100 Hz), paced in real time from
this (the "callback") thread, for ``--seconds``. Reports:

- the process's CPU time per second (both threads) and per message, against the
  same feeding loop with the recorder disabled in the same run (``off``);
- the callback side: the time of one ``record_serialized`` call, and how late
  the feeding loop wakes up for its next sample (p50, p99, max): the writer
  thread holding the interpreter lock shows up there, as it would delay the
  node's callbacks.

    .venv/bin/python benchmarks/bench_recorder.py [--seconds 20] [--rate 100] [--rounds 2]

To compare with another tree (e.g. main before a change), run it with
``BENCH_TREE=/path/to/that/tree``: the recorder (and the parameter file) then
come from there.
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

os.environ.setdefault("AMENT_PREFIX_PATH", sys.prefix)
ROOT = Path(os.environ.get("BENCH_TREE", Path(__file__).resolve().parents[1]))
sys.path.insert(0, str(ROOT))

from rclpy.serialization import serialize_message  # noqa: E402

from test.live.synthetic import sensor_messages  # noqa: E402
from wr_force_monitor.bag.qos import DEFAULT_QOS, SENSOR_DATA_QOS  # noqa: E402
from wr_force_monitor.config.params import RecorderParams, load_params  # noqa: E402
from wr_force_monitor.live import recorder as recorder_module  # noqa: E402
from wr_force_monitor.live.recorder import NodeRecorder  # noqa: E402

#: Output messages per wheelset and sample: topic suffix, type, size in bytes (two
#: WrenchStamped, one JointState of 40 named values, as the node publishes them).
WRENCH, JOINT_STATE = "geometry_msgs/msg/WrenchStamped", "sensor_msgs/msg/JointState"
OUTPUTS = (
    ("left/contact_wrench", WRENCH, 92),
    ("right/contact_wrench", WRENCH, 92),
    ("safety", JOINT_STATE, 1000),
)


def workload(rate_hz: float) -> list[tuple[int, str, str, bytes]]:
    """One second of messages: (offset ns, topic, type name, serialized bytes)."""
    params = load_params(ROOT / "config" / "ita_tram.yaml")
    n = round(rate_hz)
    out = []
    for t, topic, msg in sensor_messages(params, n, rate_hz=rate_hz, seed=4, t0_ns=0):
        module = type(msg).__module__.partition(".")[0]
        out.append((t, topic, f"{module}/msg/{type(msg).__name__}", serialize_message(msg)))
    stamps = sorted({t for t, *_ in out})
    rng = np.random.default_rng(1)
    for t in stamps:
        for ws in params.vehicle.wheelsets:
            for suffix, ty, size in OUTPUTS:
                data = rng.bytes(size)  # the content does not matter to the recorder, the size
                out.append((t, f"/wr_force_monitor/{ws.id}/{suffix}", ty, data))
    out.sort(key=lambda m: m[0])
    return out


def run(enabled: bool, seconds: float, rate_hz: float, folder: Path) -> dict[str, float]:
    msgs = workload(rate_hz)
    topics = {m[1] for m in msgs}
    qos = {
        t: (DEFAULT_QOS if t.startswith("/wr_force_monitor") else SENSOR_DATA_QOS) for t in topics
    }
    params = RecorderParams(
        enabled=enabled,
        folder=str(folder),
        topics=("inputs", "outputs"),
        max_file_size_mb=512.0,
        max_duration_s=600.0,
        compression="zstd",
        chunk_size_kb=1024.0,
    )
    rec = NodeRecorder(params, topics, qos)
    record = rec.record_serialized
    calls: list[int] = []
    late: list[int] = []
    t_start = time.monotonic_ns()
    cpu0 = time.process_time()
    k = 0
    sent = 0
    while k < seconds:
        base = t_start + k * 1_000_000_000
        last_t = -1
        for t, topic, ty, data in msgs:
            if t != last_t:  # a new sample: wait for its time, note how late we woke
                due = base + t
                ahead = due - time.monotonic_ns()
                if ahead > 0:
                    time.sleep(ahead * 1e-9)
                late.append(time.monotonic_ns() - due)
                last_t = t
            c = time.perf_counter_ns()
            now = base + t
            record(topic, ty, data, now, now)
            calls.append(time.perf_counter_ns() - c)
            sent += 1
        k += 1
    cpu = time.process_time() - cpu0
    wall = (time.monotonic_ns() - t_start) * 1e-9
    rec.close()
    lat = np.array(late) * 1e-6
    call = np.array(calls) * 1e-3
    return {
        "cpu_share": cpu / wall,
        "us_per_message": cpu / sent * 1e6,
        "call_p50_us": float(np.percentile(call, 50)),
        "call_p99_us": float(np.percentile(call, 99)),
        "late_p50_ms": float(np.percentile(lat, 50)),
        "late_p99_ms": float(np.percentile(lat, 99)),
        "late_max_ms": float(lat.max()),
        "written": float(rec.messages),
        "dropped": float(rec.dropped),
        "sent": float(sent),
    }


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--seconds", type=float, default=20.0)
    ap.add_argument("--rate", type=float, default=100.0, help="samples per second")
    ap.add_argument("--rounds", type=int, default=2)
    args = ap.parse_args()
    print(f"recorder from {Path(recorder_module.__file__).resolve().parents[2]}", flush=True)
    with tempfile.TemporaryDirectory() as tmp:
        for r in range(args.rounds):
            for enabled in (False, True):
                f = run(enabled, args.seconds, args.rate, Path(tmp) / f"rec{r}")
                print(
                    f"round {r + 1} recorder {'on ' if enabled else 'off'}: "
                    f"CPU {100 * f['cpu_share']:.1f} % of a core "
                    f"({f['us_per_message']:.1f} us per message, {f['sent']:.0f} messages); "
                    f"record call p50 {f['call_p50_us']:.1f} us, p99 {f['call_p99_us']:.1f} us; "
                    f"feeder late p50 {f['late_p50_ms']:.2f} ms, p99 {f['late_p99_ms']:.2f} ms, "
                    f"max {f['late_max_ms']:.1f} ms; written {f['written']:.0f}, "
                    f"dropped {f['dropped']:.0f}; load {os.getloadavg()[0]:.1f}",
                    flush=True,
                )
    return 0


if __name__ == "__main__":
    sys.exit(main())
