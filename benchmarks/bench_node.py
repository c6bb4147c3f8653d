"""The live node: latency, CPU share and the highest input rate it keeps up with.

The node runs as its own process (``wr-force-monitor node``, recorder off);
this script publishes six wheelsets' sensor topics at a fixed rate and
subscribes to the node's safety outputs, all over DDS on loopback.

- latency: from just before the last input of a sample (its deflection
  message) is published to the arrival of that sample's last wrench in a
  separate receiving process (two DDS hops and the receiver's rclpy callback
  included: an upper bound); p50, p99 and max are of the samples after each
  wheelset's first ``PERIOD_INTERVALS + 1``, which the node holds until their
  sample period is measured (core/sample_period.py; that hold, up to 0.17 s at
  100 Hz, is printed apart as the start-up hold);
- CPU share: the node process's user + system time over the run / wall time, and
  the same by thread: ``main`` (the input loop and callbacks), ``python`` (the other
  Python threads: the recorder's writer, the parameter services), ``dds`` (FastDDS's);
- sustained rate: the highest rate at which >= 99 % of the samples come out
  and the p99 latency stays below 20 ms (no backlog building up).

``--outputs all`` subscribes to all eighteen output topics (as a recorder or a
dashboard would), not only to the one timed. ``--recorder`` runs the node with
its recorder on (inputs and outputs, zstd, as onboard; into a temporary folder)
and reports how many messages the recording holds against what was sent and
published (the writer thread drops the oldest queued messages when it falls
behind). ``--floor`` first runs
benchmarks/floor_node.py at each rate: the same topics and executor with no
processing at all, i.e. what rclpy, FastDDS and this script cost by themselves.

    .venv/bin/python benchmarks/bench_node.py [--seconds 20] [--rates 100 250 500 1000]
        [--outputs one|all] [--floor] [--recorder]

Every line carries the load average of the machine at its end (``load``).
"""

from __future__ import annotations

import argparse
import os
import select
import signal
import struct
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

os.environ.setdefault("AMENT_PREFIX_PATH", sys.prefix)
os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from test.live.synthetic import sensor_messages  # noqa: E402
from wr_force_monitor.config.params import MonitorParams, load_params  # noqa: E402
from wr_force_monitor.core.sample_period import PERIOD_INTERVALS  # noqa: E402

DOMAIN = 180 + os.getpid() % 20
EXECUTOR = os.environ.get("BENCH_NODE_EXECUTOR", "waitset")
STAMP = struct.Struct("<iI")


def cpu_seconds(pid: int) -> float:
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def thread_cpu_seconds(pid: int) -> dict[str, float]:
    """CPU seconds of a process's threads by kind: ``main`` (the Python main thread: the
    node's input loop and callbacks), ``python`` (its other Python threads: the recorder's
    writer, the parameter services) and ``dds`` (FastDDS's own threads, named ``dds.*``)."""
    out = {"main": 0.0, "python": 0.0, "dds": 0.0}
    tick = os.sysconf("SC_CLK_TCK")
    for task in Path(f"/proc/{pid}/task").iterdir():
        try:
            stat = (task / "stat").read_text()
        except OSError:  # the thread ended meanwhile
            continue
        name = stat[stat.index("(") + 1 : stat.rindex(")")]
        fields = stat.rsplit(")", 1)[1].split()
        out[thread_kind(pid, int(task.name), name)] += (int(fields[11]) + int(fields[12])) / tick
    return out


def thread_kind(pid: int, tid: int, name: str) -> str:
    """``main``, ``dds`` or ``python`` (:func:`thread_cpu_seconds`) for thread ``tid`` of ``pid``
    named ``name`` (the kernel's name: Python's own threads are all called after the program)."""
    if tid == pid:
        return "main"
    return "dds" if name.startswith("dds.") else "python"


def output_topics(params: MonitorParams, outputs: str) -> tuple[str, list[str]]:
    """The timed topic (last wheelset's right wrench, its sample's last wrench) and the others."""
    last_ws = params.vehicle.wheelsets[-1].id
    timed = f"/wr_force_monitor/{last_ws}/right/contact_wrench"
    others = []
    if outputs == "all":
        for ws in params.vehicle.wheelsets:
            others += [
                f"/wr_force_monitor/{ws.id}/{side}/contact_wrench" for side in ("left", "right")
            ]
            others.append(f"/wr_force_monitor/{ws.id}/safety")
        others.remove(timed)
    return timed, others


def receive(params_file: Path, outputs: str, out_file: Path) -> int:
    """The receiving process: arrival time of every timed output, written at SIGINT.

    A process of its own (EventsExecutor, raw messages), so that neither the
    publishing loop nor a Python executor in the same interpreter delays it.
    """
    import rclpy
    from geometry_msgs.msg import WrenchStamped
    from rclpy.executors import ExternalShutdownException
    from rclpy.experimental.events_executor import EventsExecutor
    from rclpy.node import Node
    from sensor_msgs.msg import JointState

    params = load_params(params_file)
    timed, others = output_topics(params, outputs)
    rclpy.init()
    node = Node("bench_receiver")
    stamps: list[int] = []
    arrivals: list[int] = []

    def on_output(data: bytes) -> None:
        arrivals.append(time.monotonic_ns())
        sec, nanosec = STAMP.unpack_from(data, 4)  # after the CDR encapsulation header
        stamps.append(sec * 1_000_000_000 + nanosec)

    def ignore(data: bytes) -> None:
        return None

    subs = [node.create_subscription(WrenchStamped, timed, on_output, 1000, raw=True)]
    for topic in others:
        ty = JointState if topic.endswith("/safety") else WrenchStamped
        subs.append(node.create_subscription(ty, topic, ignore, 1000, raw=True))
    ex = EventsExecutor()
    ex.add_node(node)
    ready = False
    try:
        while rclpy.ok():
            ex.spin_once(timeout_sec=0.05)
            if not ready and node.count_publishers(timed) > 0:
                ready = True
                print("ready", flush=True)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    np.save(out_file, np.array([stamps, arrivals], dtype=np.int64))
    sys.stdout.flush()
    os._exit(0)  # not the interpreter's teardown of a busy EventsExecutor: it can hang


def run_rate(
    rate_hz: float,
    seconds: float,
    params_file: Path,
    *,
    floor: bool = False,
    outputs: str = "one",
    recorder: Path | None = None,
) -> dict[str, float]:
    """One run of the node (or the floor node) at ``rate_hz``; CPU shares are of one core
    (``cpu_share_main``, ``_python``, ``_dds``: by thread, :func:`thread_cpu_seconds`)."""
    import rclpy
    from rclpy.context import Context
    from rclpy.node import Node
    from rclpy.qos import qos_profile_sensor_data

    params = load_params(params_file)
    n = round(rate_hz * seconds)
    msgs = sensor_messages(params, n, rate_hz=rate_hz, seed=1)
    env = dict(os.environ, ROS_DOMAIN_ID=str(DOMAIN))
    if floor:
        cmd = [sys.executable, str(ROOT / "benchmarks" / "floor_node.py")]
    else:
        cmd = [sys.executable, "-m", "wr_force_monitor.cli.main", "node"]
    cmd += ["--params", str(params_file), "--executor", EXECUTOR]
    if recorder is not None and not floor:
        folder = recorder / f"rec_{rate_hz:g}"
        cmd += ["--ros-args", "-p", "recorder.enabled:=true", "-p", f"recorder.folder:={folder}"]
    log = Path(os.environ.get("BENCH_NODE_LOG", os.devnull)).open("w")  # noqa: SIM115
    child = subprocess.Popen(cmd, env=env, cwd=ROOT, stdout=log, stderr=subprocess.STDOUT)
    arrivals_file = params_file.with_name(f"arrivals_{rate_hz:g}_{floor}.npy")
    receiver_cmd = [sys.executable, __file__, "--receive", str(arrivals_file)]
    receiver_cmd += ["--outputs", outputs, "--params", str(params_file)]
    receiver = subprocess.Popen(
        receiver_cmd,
        env=env,
        cwd=ROOT,
        stdout=subprocess.PIPE,
    )
    ctx = Context()
    rclpy.init(context=ctx, domain_id=DOMAIN)
    node = Node("bench", context=ctx)
    types = {t: type(m) for _, t, m in msgs}
    pubs = {t: node.create_publisher(ty, t, qos_profile_sensor_data) for t, ty in types.items()}
    end = time.monotonic() + 30
    while time.monotonic() < end and not all(p.get_subscription_count() for p in pubs.values()):
        time.sleep(0.05)
    assert receiver.stdout is not None
    readable, _, _ = select.select([receiver.stdout], [], [], 30.0)
    if not readable or receiver.stdout.readline().strip() != b"ready":
        for proc in (receiver, child):
            proc.kill()
        raise RuntimeError("the receiving process saw no output publisher within 30 s")
    deflection = f"/{params.vehicle.wheelsets[-1].id}/primary/deflection"
    sent: dict[int, int] = {}
    t0 = time.monotonic_ns()
    cpu0 = cpu_seconds(child.pid)
    threads0 = thread_cpu_seconds(child.pid)
    own0 = time.process_time()
    first = msgs[0][0]
    for t_ns, topic, msg in msgs:
        ahead = t0 + (t_ns - first) - time.monotonic_ns()
        if ahead > 0:
            time.sleep(ahead * 1e-9)
        if topic == deflection:
            sent[t_ns] = time.monotonic_ns()  # just before the sample's last input goes out
        pubs[topic].publish(msg)
    wall = (time.monotonic_ns() - t0) * 1e-9
    cpu = cpu_seconds(child.pid) - cpu0
    threads = {k: v - threads0[k] for k, v in thread_cpu_seconds(child.pid).items()}
    own = time.process_time() - own0
    time.sleep(1.0)  # the last outputs on their way
    for proc in (receiver, child):
        proc.send_signal(signal.SIGINT)
    receiver.wait(timeout=30)
    child.wait(timeout=30)
    log.close()
    node.destroy_node()
    ctx.try_shutdown()
    stamps, arrivals = np.load(arrivals_file)
    got = dict(zip(stamps.tolist(), arrivals.tolist(), strict=True))
    # The node holds each wheelset's first PERIOD_INTERVALS + 1 samples until their period
    # is measured (core/sample_period.py): their latency is that start-up hold (up to
    # 0.17 s at 100 Hz, about 1 % of a 20 s run: it alone would set the p99), reported
    # apart as ``startup_ms``; p50/p99/max are of the samples after it, floor and node alike.
    held = sorted(sent)[: PERIOD_INTERVALS + 1]
    startup = [got[k] - sent[k] for k in held if k in got]
    lat = np.array([got[k] - sent[k] for k in sorted(sent)[len(held) :] if k in got]) * 1e-6
    recorded = float("nan")
    if recorder is not None and not floor:
        recorded = recorded_share(recorder / f"rec_{rate_hz:g}", len(msgs), len(stamps))
    return {
        "recorded": recorded,
        "load": os.getloadavg()[0],
        "rate_hz": rate_hz,
        "received": (len(lat) + len(startup)) / max(len(sent), 1),
        "p50_ms": float(np.percentile(lat, 50)) if lat.size else float("nan"),
        "p99_ms": float(np.percentile(lat, 99)) if lat.size else float("nan"),
        "max_ms": float(lat.max()) if lat.size else float("nan"),
        "startup_ms": max(startup) * 1e-6 if startup else float("nan"),
        "cpu_share": cpu / wall,
        **{f"cpu_share_{kind}": seconds / wall for kind, seconds in threads.items()},
        "publisher_cpu_share": own / wall,  # this script's own publishing (same 2 cores)
    }


def recorded_share(folder: Path, inputs_sent: int, samples_out: int) -> float:
    """Messages in the recording / (inputs sent + 3 outputs per sample received).

    The timed topic's count stands for every wheelset's: slightly above 1 when the
    node published samples the receiver missed, below 1 when the recorder dropped."""
    from wr_force_monitor.bag.reader import BagReader

    n = 0
    for path in sorted(folder.glob("*.mcap")):
        with BagReader(path) as reader:
            n += sum(
                info.message_count
                for info in reader.topic_infos()
                if info.topic not in ("/diagnostics", "/wr_force_monitor/alarms")
            )
    return n / max(inputs_sent + 18 * samples_out, 1)


def threads(r: dict[str, float]) -> str:
    return ", ".join(
        f"{kind} {100 * r[f'cpu_share_{kind}']:.1f}" for kind in ("main", "python", "dds")
    )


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
    ap.add_argument(
        "--recorder", action="store_true", help="the node records its inputs and outputs"
    )
    ap.add_argument("--receive", type=Path, help=argparse.SUPPRESS)  # the receiving process
    ap.add_argument("--params", type=Path, help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.receive is not None:
        return receive(args.params, args.outputs, args.receive)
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
                    f"p99 {f['p99_ms']:.2f} ms, max {f['max_ms']:.1f} ms, node CPU {100 * f['cpu_share']:.1f} % of one core ({threads(f)}), "
                    f"{100 * f['received']:.1f} % of samples out; load {f['load']:.1f}",
                    flush=True,
                )
            rec = Path(tmp) if args.recorder else None
            r = run_rate(rate, seconds, params_file, outputs=args.outputs, recorder=rec)
            keeps_up = r["received"] >= 0.99 and r["p99_ms"] < 20.0
            best = rate if keeps_up else best
            print(
                f"{rate:6.0f} Hz x 6 wheelsets: latency p50 {r['p50_ms']:.2f} ms, "
                f"p99 {r['p99_ms']:.2f} ms, max {r['max_ms']:.1f} ms "
                f"(start-up hold {r['startup_ms']:.0f} ms), node CPU {100 * r['cpu_share']:.1f} % of one core ({threads(r)}), "
                f"{100 * r['received']:.1f} % of samples out{'' if keeps_up else '  (falls behind)'}; "
                f"publisher CPU {100 * r['publisher_cpu_share']:.0f} %"
                + (f"; recorded {100 * r['recorded']:.1f} %" if args.recorder else "")
                + f"; load {r['load']:.1f}",
                flush=True,
            )
        print(f"highest rate sustained without backlog: {best:.0f} Hz (goal 1000 Hz)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
