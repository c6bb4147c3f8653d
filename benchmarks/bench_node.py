"""The live node: latency, CPU share and the highest input rate it keeps up with.

The node runs as its own process (``wr-force-monitor node``, recorder off);
this script publishes six wheelsets' sensor topics at a fixed rate and
subscribes to the node's safety outputs, all over DDS on loopback.

- latency: from just before the last input of a sample (its deflection
  message) is published to the arrival here of that sample's last wrench
  (two DDS hops and this process's own Python included: an upper bound);
- CPU share: the node process's user + system time over the run / wall time;
- sustained rate: the highest rate at which >= 99 % of the samples come out
  and the p99 latency stays below 20 ms (no backlog building up).

``--outputs all`` subscribes to all eighteen output topics (as a recorder or a
dashboard would), not only to the one timed. ``--floor`` first runs
benchmarks/floor_node.py at each rate: the same topics and executor with no
processing at all, i.e. what rclpy, FastDDS and this script cost by themselves.

    .venv/bin/python benchmarks/bench_node.py [--seconds 20] [--rates 100 250 500 1000]
        [--outputs one|all] [--floor]
"""

from __future__ import annotations

import argparse
import os
import signal
import struct
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path
from typing import Any

import numpy as np

os.environ.setdefault("AMENT_PREFIX_PATH", sys.prefix)
os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from test.ros.synthetic import sensor_messages  # noqa: E402
from wr_force_monitor.config.params import load_params  # noqa: E402

DOMAIN = 180 + os.getpid() % 20
EXECUTOR = os.environ.get("BENCH_NODE_EXECUTOR", "events")
STAMP = struct.Struct("<iI")


def cpu_seconds(pid: int) -> float:
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def spin(ex: Any, ctx: Any) -> None:
    from rclpy.executors import ExternalShutdownException

    try:
        while ctx.ok():
            ex.spin_once(timeout_sec=0.05)
    except ExternalShutdownException:
        pass


def run_rate(
    rate_hz: float, seconds: float, params_file: Path, *, floor: bool = False, outputs: str = "one"
) -> dict[str, float]:
    import rclpy
    from geometry_msgs.msg import WrenchStamped
    from rclpy.context import Context
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.node import Node
    from rclpy.qos import qos_profile_sensor_data
    from sensor_msgs.msg import JointState

    params = load_params(params_file)
    n = round(rate_hz * seconds)
    msgs = sensor_messages(params, n, rate_hz=rate_hz, seed=1)
    env = dict(os.environ, ROS_DOMAIN_ID=str(DOMAIN))
    if floor:
        cmd = [sys.executable, str(ROOT / "benchmarks" / "floor_node.py")]
    else:
        cmd = [sys.executable, "-m", "wr_force_monitor.cli.main", "node"]
    cmd += ["--params", str(params_file), "--executor", EXECUTOR]
    log = Path(os.environ.get("BENCH_NODE_LOG", os.devnull)).open("w")  # noqa: SIM115
    child = subprocess.Popen(cmd, env=env, cwd=ROOT, stdout=log, stderr=subprocess.STDOUT)
    ctx = Context()
    rclpy.init(context=ctx, domain_id=DOMAIN)
    node = Node("bench", context=ctx)
    sent: dict[int, int] = {}
    got: dict[int, int] = {}

    def on_output(data: bytes) -> None:
        sec, nanosec = STAMP.unpack_from(data, 4)  # after the CDR encapsulation header
        got.setdefault(sec * 10**9 + nanosec, time.monotonic_ns())

    def ignore(data: bytes) -> None:
        return None

    # timed: the last wheelset's right wrench, published last of its sample's outputs but one
    last_ws = params.vehicle.wheelsets[-1].id
    out_topic = f"/wr_force_monitor/{last_ws}/right/contact_wrench"
    node.create_subscription(WrenchStamped, out_topic, on_output, 1000, raw=True)
    if outputs == "all":
        for ws in params.vehicle.wheelsets:
            for side in ("left", "right"):
                topic = f"/wr_force_monitor/{ws.id}/{side}/contact_wrench"
                if topic != out_topic:
                    node.create_subscription(WrenchStamped, topic, ignore, 1000, raw=True)
            node.create_subscription(
                JointState, f"/wr_force_monitor/{ws.id}/safety", ignore, 1000, raw=True
            )
    types = {t: type(m) for _, t, m in msgs}
    pubs = {t: node.create_publisher(ty, t, qos_profile_sensor_data) for t, ty in types.items()}
    ex = SingleThreadedExecutor(context=ctx)  # the EventsExecutor holds the GIL while it waits
    ex.add_node(node)
    end = time.monotonic() + 30
    while time.monotonic() < end and not all(p.get_subscription_count() for p in pubs.values()):
        ex.spin_once(timeout_sec=0.05)
    while time.monotonic() < end and node.count_publishers(out_topic) == 0:
        ex.spin_once(timeout_sec=0.05)
    deflection = f"/{last_ws}/primary/deflection"
    spinner = threading.Thread(target=spin, args=(ex, ctx), daemon=True)
    spinner.start()  # receives the outputs while this thread publishes
    t0 = time.monotonic_ns()
    cpu0 = cpu_seconds(child.pid)
    first = msgs[0][0]
    for t_ns, topic, msg in msgs:
        ahead = t0 + (t_ns - first) - time.monotonic_ns()
        if ahead > 0:
            time.sleep(ahead * 1e-9)
        if topic == deflection:
            sent[t_ns] = time.monotonic_ns()
        pubs[topic].publish(msg)
    stop = time.monotonic() + 2.0
    while time.monotonic() < stop and len(got) < len(sent):
        time.sleep(0.01)
    wall = (time.monotonic_ns() - t0) * 1e-9
    cpu = cpu_seconds(child.pid) - cpu0
    child.send_signal(signal.SIGINT)
    child.wait(timeout=30)
    log.close()
    ctx.try_shutdown()
    spinner.join(timeout=5)
    ex.shutdown()
    node.destroy_node()
    lat = np.array([got[k] - sent[k] for k in sent if k in got]) * 1e-6
    return {
        "rate_hz": rate_hz,
        "received": len(lat) / max(len(sent), 1),
        "p50_ms": float(np.percentile(lat, 50)) if lat.size else float("nan"),
        "p99_ms": float(np.percentile(lat, 99)) if lat.size else float("nan"),
        "cpu_share": cpu / wall,
    }


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--seconds", type=float, default=20.0)
    ap.add_argument("--rates", type=float, nargs="+", default=[100.0, 250.0, 500.0, 1000.0])
    ap.add_argument(
        "--outputs",
        choices=("one", "all"),
        default="one",
        help="subscribe to the timed output only, or to all eighteen",
    )
    ap.add_argument("--floor", action="store_true", help="also run the do-nothing floor node")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        params_file = Path(tmp) / "p.yaml"
        params_file.write_text((ROOT / "config" / "ita_tram.yaml").read_text())
        best = 0.0
        print(f"outputs subscribed: {args.outputs}; executor: {EXECUTOR}", flush=True)
        for rate in args.rates:
            seconds = args.seconds if rate == args.rates[0] else min(args.seconds, 8.0)
            if args.floor:
                f = run_rate(rate, seconds, params_file, floor=True, outputs=args.outputs)
                print(
                    f"{rate:6.0f} Hz floor node : latency p50 {f['p50_ms']:.2f} ms, "
                    f"p99 {f['p99_ms']:.2f} ms, node CPU {100 * f['cpu_share']:.1f} % of one core, "
                    f"{100 * f['received']:.1f} % of samples out",
                    flush=True,
                )
            r = run_rate(rate, seconds, params_file, outputs=args.outputs)
            keeps_up = r["received"] >= 0.99 and r["p99_ms"] < 20.0
            best = rate if keeps_up else best
            print(
                f"{rate:6.0f} Hz x 6 wheelsets: latency p50 {r['p50_ms']:.2f} ms, "
                f"p99 {r['p99_ms']:.2f} ms, node CPU {100 * r['cpu_share']:.1f} % of one core, "
                f"{100 * r['received']:.1f} % of samples out{'' if keeps_up else '  (falls behind)'}",
                flush=True,
            )
        print(f"highest rate sustained without backlog: {best:.0f} Hz (goal 1000 Hz)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
