"""The node under overload: memory, drops and catch-up at 10 x the nominal input rate.

The node runs as its own process (``wr-force-monitor node``) with its recorder
on (inputs and outputs, zstd, as onboard). This script publishes six
wheelsets' 22 input topics as serialized bytes at ``--rate`` Hz (default
1000 = 10 x nominal) for ``--minutes``, then at 100 Hz for ``--recover-s``,
and subscribes to every safety vector and to /diagnostics. Every minute (and
at the end of the fall-back) it prints the node's RSS, its CPU share, the
input rate actually sent, the safety vectors received per second, the lag of
the newest one behind the newest input published (in stamp time; as seen by
this process, whose publishing loop shares the GIL with its receiving thread:
an upper bound), the recorder's queue and drops, and the input messages the node
took and never took (the inputs' counts and their ``dropped`` and ``lost``, from
/diagnostics; cumulative);
catch-up is the time after the rate falls back until the lag is under 50 ms and
the recorder's queue under 1000 messages, both for good.

    .venv/bin/python benchmarks/bench_overload.py [--minutes 10] [--rate 1000] [--recover-s 60]
        [--executor waitset|events|single]
"""

from __future__ import annotations

import argparse
import os
import struct
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path
from typing import Any

os.environ.setdefault("AMENT_PREFIX_PATH", sys.prefix)
os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from test.live.synthetic import sensor_messages  # noqa: E402
from wr_force_monitor.config.params import load_params  # noqa: E402
from wr_force_monitor.ros.node import EXECUTORS  # noqa: E402

DOMAIN = 140 + os.getpid() % 20
STAMP = struct.Struct("<iI")


def rss_mb(pid: int) -> float:
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024
    return float("nan")


def cpu_seconds(pid: int) -> float:
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


class Outputs:
    """Safety vectors counted (and their newest stamp), the recorder's status kept."""

    def __init__(self) -> None:
        self.count = 0
        self.newest_ns = 0
        self.recorder: dict[str, str] = {}
        self.recorder_message = ""
        self.inputs_dropped: dict[str, int] = {}  # per input topic: never taken by the node
        self.inputs_taken: dict[str, int] = {}  # per input topic: taken (accepted or refused)
        self.lock = threading.Lock()

    def on_safety(self, data: bytes) -> None:
        sec, nsec = STAMP.unpack_from(data, 4)
        t = sec * 1_000_000_000 + nsec
        with self.lock:
            self.count += 1
            self.newest_ns = max(self.newest_ns, t)

    def on_diagnostics(self, msg: Any) -> None:
        for st in msg.status:
            if st.name == "wr_force_monitor: recorder":
                self.recorder = {kv.key: kv.value for kv in st.values}
                self.recorder_message = st.message
            elif st.name.startswith("wr_force_monitor: input "):
                values = {kv.key: kv.value for kv in st.values}
                n = int(values.get("dropped", "0")) + int(values.get("lost", "0"))
                self.inputs_dropped[st.hardware_id] = n
                self.inputs_taken[st.hardware_id] = sum(
                    int(v) for k, v in values.items() if k not in ("dropped", "lost")
                )


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--minutes", type=float, default=10.0)
    ap.add_argument("--rate", type=float, default=1000.0, help="input rate during the overload")
    ap.add_argument("--recover-s", type=float, default=60.0)
    ap.add_argument("--executor", choices=EXECUTORS, default=EXECUTORS[0])
    args = ap.parse_args()

    import rclpy
    from diagnostic_msgs.msg import DiagnosticArray
    from rclpy.context import Context
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.node import Node
    from rclpy.qos import qos_profile_sensor_data
    from rclpy.serialization import serialize_message
    from sensor_msgs.msg import JointState

    params_file = ROOT / "config" / "ita_tram.yaml"
    params = load_params(params_file)

    def cycle(rate: float) -> list[tuple[int, str, bytes]]:
        """One second of input at ``rate``: (offset from the cycle's start, topic, bytes)."""
        msgs = sensor_messages(params, round(rate), rate_hz=rate, seed=3, t0_ns=0)
        return [(t, tp, serialize_message(m)) for t, tp, m in msgs]

    fast, slow = cycle(args.rate), cycle(100.0)
    types = {tp: type(m) for _, tp, m in sensor_messages(params, 1)}
    with tempfile.TemporaryDirectory() as tmp:
        env = dict(os.environ, ROS_DOMAIN_ID=str(DOMAIN))
        cmd = [sys.executable, "-m", "wr_force_monitor.cli.main", "node"]
        cmd += ["--params", str(params_file), "--executor", args.executor]
        cmd += ["--ros-args", "-p", "recorder.enabled:=true"]
        cmd += ["-p", f"recorder.folder:={tmp}/rec"]
        log = (Path(tmp) / "node.log").open("w")
        child = subprocess.Popen(cmd, env=env, cwd=ROOT, stdout=log, stderr=subprocess.STDOUT)
        ctx = Context()
        rclpy.init(context=ctx, domain_id=DOMAIN)
        node = Node("bench_overload", context=ctx)
        out = Outputs()
        subs = [
            node.create_subscription(
                JointState, f"/wr_force_monitor/{w.id}/safety", out.on_safety, 1000, raw=True
            )
            for w in params.vehicle.wheelsets
        ]
        subs.append(
            node.create_subscription(DiagnosticArray, "/diagnostics", out.on_diagnostics, 10)
        )
        pubs = {t: node.create_publisher(ty, t, qos_profile_sensor_data) for t, ty in types.items()}
        ex = SingleThreadedExecutor(context=ctx)
        ex.add_node(node)
        stop = threading.Event()

        def spin() -> None:
            while not stop.is_set():
                ex.spin_once(timeout_sec=0.05)

        spinner = threading.Thread(target=spin, daemon=True)
        spinner.start()
        end = time.monotonic() + 60
        while time.monotonic() < end and not all(p.get_subscription_count() for p in pubs.values()):
            time.sleep(0.05)
        time.sleep(1.0)
        print(
            f"node pid {child.pid}: {args.rate:g} Hz x 6 wheelsets for {args.minutes:g} min, "
            f"then 100 Hz for {args.recover_s:g} s; recorder on; executor {args.executor}",
            flush=True,
        )
        print(
            "phase    t_min  RSS_MB  node_CPU_%  inputs_Hz  safety_per_s  lag_ms  rec_queued  "
            "rec_dropped  inputs_taken  inputs_dropped  load",
            flush=True,
        )
        base_ns = time.time_ns()
        sent = 0
        state = {"t0": time.monotonic(), "cpu": cpu_seconds(child.pid), "sent": 0, "out": 0}
        state_ns = {"published": 0}  # the stamp of the newest input published

        def report(phase: str, minute: float) -> tuple[float, int]:
            now = time.monotonic()
            dt = now - state["t0"]
            cpu = cpu_seconds(child.pid)
            with out.lock:
                n_out, newest = out.count, out.newest_ns
            lag_ms = (state_ns["published"] - newest) * 1e-6 if newest else float("nan")
            queued = int(out.recorder.get("queued", "0"))
            print(
                f"{phase:8} {minute:5.1f}  {rss_mb(child.pid):6.1f}  "
                f"{100 * (cpu - state['cpu']) / dt:10.1f}  {(sent - state['sent']) / dt / 22:9.0f}  "
                f"{(n_out - state['out']) / dt:12.0f}  {lag_ms:6.1f}  {queued:10d}  "
                f"{out.recorder.get('dropped', '?'):>11}  {sum(out.inputs_taken.values()):12d}  "
                f"{sum(out.inputs_dropped.values()):14d}  "
                f"{os.getloadavg()[0]:4.1f}",
                flush=True,
            )
            state.update(t0=now, cpu=cpu, sent=sent, out=n_out)
            return lag_ms, queued

        def publish(
            messages: list[tuple[int, str, bytes]],
            seconds: float,
            start_ns: int,
            phase: str,
            every_s: float,
        ) -> tuple[int, float | None]:
            """Publish ``messages`` cycling for ``seconds``; the stamps go on from ``start_ns``."""
            nonlocal sent
            t_start = time.monotonic_ns()
            k = 0
            next_report = every_s
            caught_up: float | None = None
            while True:
                for off, tp, data in messages:
                    elapsed = k * 1_000_000_000 + off
                    if elapsed >= seconds * 1e9:
                        report(phase, elapsed * 1e-9 / 60)
                        return start_ns + elapsed, caught_up
                    ahead = t_start + elapsed - time.monotonic_ns()
                    if ahead > 0:
                        time.sleep(ahead * 1e-9)
                    stamp = start_ns + elapsed
                    pubs[tp].publish(data[:4] + STAMP.pack(*divmod(stamp, 10**9)) + data[12:])
                    sent += 1
                    state_ns["published"] = stamp
                    if elapsed >= next_report * 1e9:
                        lag, queued = report(phase, elapsed * 1e-9 / 60)
                        next_report += every_s
                        if phase == "fallback":
                            ok = lag < 50.0 and queued < 1000
                            caught_up = (caught_up or elapsed * 1e-9) if ok else None
                k += 1

        stamp_ns, _ = publish(fast, args.minutes * 60, base_ns, "overload", 60.0)
        _, caught = publish(slow, args.recover_s, stamp_ns + 10_000_000, "fallback", 5.0)
        alive = child.poll() is None
        print(
            f"inputs sent {sent}; the node's counts (from its last /diagnostics, topics with a "
            f"status): taken {sum(out.inputs_taken.values())}, dropped oldest-first or lost "
            f"{sum(out.inputs_dropped.values())}",
            flush=True,
        )
        print(
            f"node alive: {'yes' if alive else 'NO'}; caught up after the fall-back: "
            + (f"within {caught:.0f} s" if caught is not None else "no")
            + f" (lag < 50 ms and recorder queue < 1000, checked every 5 s); "
            f"recorder: {out.recorder_message}",
            flush=True,
        )
        child.terminate()
        child.wait(timeout=120)
        stop.set()
        spinner.join(timeout=5)
        node.destroy_node()
        ctx.try_shutdown()
        log.close()
        return 0 if alive else 1


if __name__ == "__main__":
    sys.exit(main())
