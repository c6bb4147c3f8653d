"""Bad-input campaign against the real node process over DDS: one table of every fault kind.

An independent rclpy publisher sends six wheelsets' valid 100 Hz input as
serialized bytes (what a sensor gateway puts on the wire), in windows of
``--window-s`` seconds; in each window one fault is injected at 0.3 s (the
faulty message replaces the valid one unless the fault adds one). The node
runs as ``wr-force-monitor node`` with its recorder on, as onboard. For each
fault the table gives:

- node alive: the node process still runs at the end of the window;
- bad numbers: safety vectors published with a non-finite value, with |Q| or
  |Y| above 10 x the static wheel load, or for the stamp of the faulty sample
  on a wheelset that uses the faulted topic (a number from bad data); must be 0;
- diagnostic: what /diagnostics said about it: the faulted topic's input
  status that first counts a bad message more than before the fault (its
  counts, not its text, attribute it: two faults in a row can have the same
  text), with the kinds counted; the wheelset's STALE status for a topic that
  stops;
- recovery: from the end of the fault to the last safety vector of the window
  that differs from the same stream without the fault (computed by the
  ROS-free core, relative 1e-3 on Q and Y; a missing vector counts as
  different): the time until the outputs are right again.

    .venv/bin/python benchmarks/fault_campaign.py [--window-s 2] [--output out/faults.md]

The load average is printed beside the table (the machine is shared).
"""

from __future__ import annotations

import argparse
import copy
import math
import os
import struct
import subprocess
import sys
import tempfile
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

os.environ.setdefault("AMENT_PREFIX_PATH", sys.prefix)
os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from test.live.synthetic import T0_NS, sensor_messages  # noqa: E402
from wr_force_monitor.config.params import MonitorParams, load_params  # noqa: E402
from wr_force_monitor.live.monitor import MonitorCore  # noqa: E402
from wr_force_monitor.outputs import FIELD_INDEX  # noqa: E402

DOMAIN = 160 + os.getpid() % 20
PERIOD_NS = 10_000_000
FAULT_ROW = 30  # 0.3 s into the window
DAY_NS = 86_400 * 10**9
STAMP = struct.Struct("<iI")
Row = tuple[int, str, Any]  # (fake stamp, topic, message object or serialized bytes)


@dataclass
class Fault:
    name: str
    topic: str  # the faulted topic ("" for all)
    apply: Callable[[list[Row]], list[Row]]  # message objects -> the window as sent
    end_row: int = FAULT_ROW  # last faulty row
    rate_hz: float = 100.0
    stale: bool = False  # the diagnostic is the wheelset's STALE status
    kept: bool = False  # the faulty sample is legitimately used (only counted or noted)
    extra_rows: int = 0  # the window is this much longer (a topic that stops)


def _replace(topic: str, change: Callable[[Any], Any], rows: range | None = None) -> Callable:
    rows = rows or range(FAULT_ROW, FAULT_ROW + 1)

    def apply(window: list[Row]) -> list[Row]:
        t0 = window[0][0]
        out = []
        for t, tp, m in window:
            if tp == topic and round((t - t0) / PERIOD_NS) in rows:
                m = change(copy.deepcopy(m))
                if m is None:
                    continue
            out.append((t, tp, m))
        return out

    return apply


def _set(path: str, value: float) -> Callable[[Any], Any]:
    def change(msg: Any) -> Any:
        *parents, leaf = path.split(".")
        obj = msg
        for p in parents:
            obj = getattr(obj, p)
        setattr(obj, leaf, value)
        return msg

    return change


def _position(j: int, value: float) -> Callable[[Any], Any]:
    def change(msg: Any) -> Any:
        pos = list(msg.position)
        pos[j] = value
        msg.position = pos
        return msg

    return change


def _bytes(topic: str, mangle: Callable[[bytes], bytes]) -> Callable:
    """The faulty row's message serialized and mangled (a marker: serialized later)."""

    def change(msg: Any) -> Any:
        return _Mangled(msg, mangle)

    return _replace(topic, change)


@dataclass
class _Mangled:
    msg: Any
    mangle: Callable[[bytes], bytes]


def _extra(topic: str, make: Callable[[list[Row], int], Row]) -> Callable:
    """A message added after the faulty row's one (duplicates, late messages)."""

    def apply(window: list[Row]) -> list[Row]:
        t0 = window[0][0]
        out = []
        for k, (t, tp, m) in enumerate(window):
            out.append((t, tp, m))
            if tp == topic and round((t - t0) / PERIOD_NS) == FAULT_ROW:
                out.append(make(window, k))
        return out

    return apply


def _stamp(msg: Any, t_ns: int) -> Any:
    msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(t_ns, 10**9)
    return msg


def faults() -> list[Fault]:
    imu, bogie, speed, defl = (
        "/ws2/axlebox/left/imu",
        "/bogie1/imu",
        "/speed",
        "/ws3/primary/deflection",
    )
    out: list[Fault] = []
    # malformed encodings
    names_at = 4 + 8 + 4 + len(b"primary\x00")
    for name, topic, mangle in (
        ("Imu truncated to 60 bytes", imu, lambda b: b[:60]),
        ("Imu missing its last 8 bytes", imu, lambda b: b[:-8]),
        ("JointState truncated in its positions", defl, lambda b: b[: len(b) - 20]),
        (
            "JointState announcing 100000 names",
            defl,
            lambda b: b[:names_at] + struct.pack("<I", 100_000) + b[names_at + 4 :],
        ),
        ("TwistStamped truncated to 30 bytes", speed, lambda b: b[:30]),
        ("100 bytes of garbage", bogie, lambda b: bytes(range(100))),
        ("encapsulation header alone", imu, lambda b: b"\x00\x01\x00\x00"),
        ("big-endian encapsulation, garbage body", speed, lambda b: b"\x00\x00" + b[2:40]),
    ):
        out.append(Fault(f"malformed: {name}", topic, _bytes(topic, mangle)))
    # values in every field
    for vname, v in (("NaN", math.nan), ("inf", math.inf), ("1e300", 1e300), ("subnormal", 5e-324)):
        for axis in ("x", "y", "z"):
            out.append(
                Fault(
                    f"{vname} in axle-box linear_acceleration.{axis}",
                    imu,
                    _replace(imu, _set(f"linear_acceleration.{axis}", v)),
                )
            )
        out.append(
            Fault(
                f"{vname} in bogie angular_velocity.z",
                bogie,
                _replace(bogie, _set("angular_velocity.z", v)),
            )
        )
        out.append(Fault(f"{vname} in speed", speed, _replace(speed, _set("twist.linear.x", v))))
        for j, jn in enumerate(
            ("left_vertical", "right_vertical", "left_lateral", "right_lateral")
        ):
            out.append(Fault(f"{vname} in deflection {jn}", defl, _replace(defl, _position(j, v))))
    for f in out:
        f.kept = "subnormal" in f.name  # a plausible number close to zero, used as such
    out.append(Fault("speed 1e6 m/s", speed, _replace(speed, _set("twist.linear.x", 1e6))))
    # names and lengths

    def names(new: list[str], pos: list[float] | None = None) -> Callable[[Any], Any]:
        def change(msg: Any) -> Any:
            msg.name = new
            msg.position = pos if pos is not None else (list(msg.position) + [0.0] * 4)[: len(new)]
            return msg

        return change

    std = ["left_vertical", "right_vertical", "left_lateral", "right_lateral"]
    out += [
        Fault("wrong joint name", defl, _replace(defl, names([*std[:3], "rightlateral"]))),
        Fault("missing joint name", defl, _replace(defl, names(std[:3]))),
        Fault("extra joint name (kept)", defl, _replace(defl, names([*std, "spare"])), kept=True),
        Fault("repeated joint name", defl, _replace(defl, names([*std, "left_vertical"]))),
        Fault("3 positions for 4 names", defl, _replace(defl, names(std, [0.0, 0.0, 0.0]))),
        Fault(
            "2 velocities for 4 names",
            defl,
            _replace(defl, lambda m: (setattr(m, "velocity", [0.0, 0.0]), m)[1]),
        ),
        Fault("empty frame_id (kept)", imu, _replace(imu, _set("header.frame_id", "")), kept=True),
        Fault(
            "other frame_id (kept)",
            imu,
            _replace(imu, _set("header.frame_id", "ws5_left")),
            kept=True,
        ),
    ]
    # stamps
    out += [
        Fault(
            "stamp going backwards (a late message)",
            imu,
            _extra(imu, lambda w, k: (w[k][0], imu, copy.deepcopy(_older(w, k, imu, 5)))),
            kept=True,  # the sample of that stamp is the valid one; the late copy is refused
        ),
        Fault(
            "duplicate stamp",
            speed,
            _extra(speed, lambda w, k: (w[k][0], speed, copy.deepcopy(w[k][2]))),
            kept=True,
        ),
        Fault("zero stamp", defl, _replace(defl, lambda m: _stamp(m, 0))),
        Fault("stamp one day in the future", defl, _replace(defl, lambda m: _Ahead(m, DAY_NS))),
        Fault("stamp one day in the future", speed, _replace(speed, lambda m: _Ahead(m, DAY_NS))),
    ]
    # a topic that stops for 1.5 s (longer than the stale timeout)
    stop = range(FAULT_ROW, FAULT_ROW + 150)
    out.append(
        Fault(
            "speed topic stops for 1.5 s",
            speed,
            _replace(speed, lambda m: None, stop),
            end_row=stop[-1],
            stale=True,
            extra_rows=len(stop),
        )
    )
    out.append(
        Fault(
            "deflection topic stops for 1.5 s",
            defl,
            _replace(defl, lambda m: None, stop),
            end_row=stop[-1],
            stale=True,
            extra_rows=len(stop),
        )
    )
    out.append(Fault("10 x rate (1 kHz, all inputs)", "", lambda w: w, rate_hz=1000.0))
    return out


@dataclass
class _Ahead:
    msg: Any
    ahead_ns: int


def _older(window: list[Row], k: int, topic: str, rows_back: int) -> Any:
    t = window[k][0] - rows_back * PERIOD_NS
    return next(m for tt, tp, m in window if tp == topic and tt == t)


#: (receive time, status name, hardware_id, level, message, KeyValues)
Diagnostic = tuple[float, str, str, int, str, dict[str, str]]
#: KeyValues of an input status that are not counts of bad messages
NOT_BAD = frozenset({"accepted", "lost"})


@dataclass
class Received:
    safety: list[tuple[float, str, int, tuple[float, ...]]] = field(default_factory=list)
    diagnostics: list[Diagnostic] = field(default_factory=list)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--window-s", type=float, default=2.0)
    ap.add_argument("--output", type=Path, help="also write the table (Markdown) here")
    ap.add_argument("--only", help="run the faults whose name contains this")
    args = ap.parse_args()

    import rclpy
    from diagnostic_msgs.msg import DiagnosticArray
    from rclpy.context import Context
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.node import Node
    from rclpy.qos import qos_profile_sensor_data
    from rclpy.serialization import serialize_message
    from sensor_msgs.msg import JointState

    from wr_force_monitor.cdr.inputs import joint_state_values

    params_file = ROOT / "config" / "ita_tram.yaml"
    params = load_params(params_file)
    wids = [w.id for w in params.vehicle.wheelsets]
    static = {
        w.id: max(w.static_wheel_load_left_n, w.static_wheel_load_right_n)
        for w in params.vehicle.wheelsets
    }
    chosen = [f for f in faults() if args.only is None or args.only in f.name]
    rows = round(args.window_s * 100)

    # the windows as sent (serialized) and the outputs of the same stream without faults
    print(f"preparing {len(chosen)} windows of {args.window_s} s ...", flush=True)
    reference = MonitorCore(params, started_ns=T0_NS)
    expected: dict[tuple[str, int], tuple[float, ...]] = {}
    windows: list[list[tuple[int, str, bytes, bool]]] = []
    plain: list[int] = []  # per window: messages sent that the node can decode, stamped in it
    start_ns = T0_NS
    for k, fault in enumerate(chosen):
        n = (rows + fault.extra_rows) * round(fault.rate_hz / 100)
        clean = sensor_messages(params, n, rate_hz=fault.rate_hz, seed=k + 1, t0_ns=start_ns)
        for t, tp, m in clean:
            for r in reference.on_message(tp, m, t):
                expected[(r.wheelset_id, r.stamp_ns)] = r.values
        sent = []
        n_plain = 0
        for t, tp, m in fault.apply(clean):
            shift = True
            n_plain += not isinstance(m, _Mangled | _Ahead)
            if isinstance(m, _Mangled):
                data = m.mangle(serialize_message(m.msg))
                shift = data[:2] == b"\x00\x01"  # a stamp where a little-endian one would be
            elif isinstance(m, _Ahead):
                data = serialize_message(m.msg)
                sec, nsec = STAMP.unpack_from(data, 4)
                data = (
                    data[:4]
                    + STAMP.pack(*divmod(sec * 10**9 + nsec + m.ahead_ns, 10**9))
                    + data[12:]
                )
            else:
                data = serialize_message(m)
                shift = m.header.stamp.sec != 0 or m.header.stamp.nanosec != 0
                n_plain -= not shift
            sent.append((t, tp, data, shift and len(data) >= 12))
        windows.append(sent)
        plain.append(n_plain)
        start_ns += round(n * 1e9 / fault.rate_hz) + PERIOD_NS

    with tempfile.TemporaryDirectory() as tmp:
        env = dict(os.environ, ROS_DOMAIN_ID=str(DOMAIN))
        log_path = Path(tmp) / "node.log"
        log = log_path.open("w")
        cmd = [
            sys.executable,
            "-m",
            "wr_force_monitor.cli.main",
            "node",
            "--params",
            str(params_file),
        ]
        cmd += ["--ros-args", "-p", "recorder.enabled:=true", "-p", f"recorder.folder:={tmp}/rec"]
        child = subprocess.Popen(cmd, env=env, cwd=ROOT, stdout=log, stderr=subprocess.STDOUT)
        ctx = Context()
        rclpy.init(context=ctx, domain_id=DOMAIN)
        node = Node("fault_campaign", context=ctx)
        got = Received()
        offset = [0]  # real stamp - fake stamp, set when publishing starts

        def on_safety(wid: str) -> Callable[[bytes], None]:
            def cb(data: bytes) -> None:
                v = joint_state_values(data)
                if v is not None:
                    got.safety.append((time.monotonic(), wid, v[0] - offset[0], tuple(v[2])))

            return cb

        def on_diag(msg: Any) -> None:
            now = time.monotonic()
            for st in msg.status:
                level = st.level[0] if isinstance(st.level, bytes) else int(st.level)
                values = {kv.key: kv.value for kv in st.values}
                got.diagnostics.append((now, st.name, st.hardware_id, level, st.message, values))

        subs = [
            node.create_subscription(
                JointState, f"/wr_force_monitor/{w}/safety", on_safety(w), 2000, raw=True
            )
            for w in wids
        ]
        subs.append(node.create_subscription(DiagnosticArray, "/diagnostics", on_diag, 100))
        topics = {tp for w in windows for _, tp, _, _ in w}
        types = {t: type(m) for _, t, m in sensor_messages(params, 1)}
        pubs = {t: node.create_publisher(types[t], t, qos_profile_sensor_data) for t in topics}
        ex = SingleThreadedExecutor(context=ctx)
        ex.add_node(node)
        spin = threading.Thread(target=lambda: _spin(ex, ctx), daemon=True)
        spin.start()
        end = time.monotonic() + 60
        while time.monotonic() < end and not all(p.get_subscription_count() for p in pubs.values()):
            time.sleep(0.05)
        while time.monotonic() < end and not all(node.count_publishers(s.topic_name) for s in subs):
            time.sleep(0.05)
        time.sleep(1.0)

        results = []
        real0 = time.time_ns()
        offset[0] = real0 - T0_NS
        mono0 = time.monotonic_ns()
        for k, (fault, sent) in enumerate(zip(chosen, windows, strict=True)):
            w_start = time.monotonic()
            first_fake = sent[0][0]
            for t, tp, data, shift in sent:
                ahead = mono0 + (t - T0_NS) - time.monotonic_ns()
                if ahead > 0:
                    time.sleep(ahead * 1e-9)
                if shift:
                    sec, nsec = STAMP.unpack_from(data, 4)
                    stamp = sec * 10**9 + nsec + offset[0]
                    data = data[:4] + STAMP.pack(*divmod(stamp, 10**9)) + data[12:]
                pubs[tp].publish(data)
            w_end = time.monotonic()
            alive = child.poll() is None
            results.append((fault, alive, w_start, w_end, first_fake, sent[-1][0]))
            print(
                f"  [{k + 1}/{len(chosen)}] {fault.name}: node {'alive' if alive else 'DEAD'}",
                flush=True,
            )
        time.sleep(2.0)
        child.terminate()
        child.wait(timeout=60)
        log.close()
        node.destroy_node()
        ctx.try_shutdown()
        spin.join(timeout=5)
        node_log = log_path.read_text()
        recorded = _recorded_input_stamps(Path(tmp) / "rec", set(types))

    load = os.getloadavg()
    lines = [
        "| fault | topic | node alive | bad numbers published | diagnostic | recovery (s) "
        "| inputs lost on the way |",
        "|---|---|---|---|---|---|---|",
    ]
    for (fault, alive, w_start, w_end, first_fake, last_fake), n_plain in zip(
        results, plain, strict=True
    ):
        lo, hi = first_fake + offset[0], last_fake + offset[0]
        lost = n_plain - sum(1 for t in recorded if lo <= t <= hi)
        users = set(wids) if not fault.topic else _users(params, fault.topic)
        fast = fault.rate_hz > 100.0
        fault_stamp = first_fake + FAULT_ROW * round(1e9 / fault.rate_hz)
        end_stamp = first_fake + fault.end_row * round(1e9 / fault.rate_hz)
        in_window = [s for s in got.safety if first_fake <= s[2] <= last_fake]
        bad = 0
        for _, wid, stamp, values in in_window:
            q = max(abs(values[FIELD_INDEX[f]]) for f in ("Q_L", "Q_R", "Y_L", "Y_R"))
            if not all(math.isfinite(v) for v in values) or q > 10 * static[wid]:
                bad += 1
            elif fault.topic and wid in users and stamp == fault_stamp and not fault.kept:
                bad += 1  # a number for the faulty sample
        diag = _diagnostic(got, fault, w_start, w_end + 1.5, fault_time(fault, w_start))
        if fast:
            want = sum(1 for (_, st) in expected if first_fake <= st <= last_fake)
            rate = (n_plain / 22) / (w_end - w_start)
            diag += (
                f"; inputs sent at {rate:.0f} Hz; {len(in_window)} of {want} safety vectors "
                "received here"
            )
        rec = _recovery(expected, in_window, end_stamp, last_fake, missing_is_wrong=not fast)
        lines.append(
            f"| {fault.name} | {fault.topic or 'all'} | {'yes' if alive else 'NO'} | {bad} | "
            f"{diag.replace('|', '/')} | {rec} | {lost} |"
        )
    header = (
        f"fault campaign: {len(results)} faults, windows of {args.window_s} s, node with recorder on; "
        f"load average {load[0]:.1f} {load[1]:.1f} {load[2]:.1f}; "
        f"tracebacks in the node's log: {node_log.count('Traceback')}. Inputs lost on the "
        "way: decodable messages sent in the window that the node's recording lacks (best "
        "effort DDS on a loaded machine); a recovery longer than 1 s comes with such losses "
        "(each lost message is a missing sample, and the outputs differ from the run without "
        "it for a while)"
    )
    text = header + "\n\n" + "\n".join(lines) + "\n"
    print(text)
    if args.output is not None:
        args.output.parent.mkdir(parents=True, exist_ok=True)
        args.output.write_text(text)
    return 0 if all(r[1] for r in results) else 1


def _recorded_input_stamps(folder: Path, topics: set[str]) -> list[int]:
    """Header stamps (publish times) of the input messages in the node's recording."""
    from mcap.reader import make_reader

    out: list[int] = []
    for path in sorted(folder.glob("*.mcap")):
        with path.open("rb") as f:
            for _, channel, message in make_reader(f).iter_messages():
                if channel.topic in topics:
                    out.append(message.publish_time)
    return out


def _spin(ex: Any, ctx: Any) -> None:
    from rclpy.executors import ExternalShutdownException

    try:
        while ctx.ok():
            ex.spin_once(timeout_sec=0.05)
    except ExternalShutdownException:
        pass


def _users(params: MonitorParams, topic: str) -> set[str]:
    core = MonitorCore(params, started_ns=0)
    return {wid for wid, _ in core.routes[topic].targets}


def fault_time(fault: Fault, w_start: float) -> float:
    """When the fault was sent (monotonic), from its window's start."""
    return w_start + FAULT_ROW / 100.0


def _bad_counts(d: Diagnostic) -> dict[str, int]:
    return {k: int(v) for k, v in d[5].items() if k not in NOT_BAD and v.isdigit()}


def _diagnostic(got: Received, fault: Fault, t0: float, t1: float, sent: float) -> str:
    """The text /diagnostics gave for this fault (module docstring)."""
    seen = [d for d in got.diagnostics if t0 < d[0] <= t1]
    if fault.stale:
        stale = [d for d in seen if d[3] == 3]
        return stale[0][4] if stale else "(no STALE status)"
    if not fault.topic:
        rec = [d for d in seen if d[1] == "wr_force_monitor: recorder"]
        inputs = {d[4] for d in seen if d[1].startswith("wr_force_monitor: input ") and d[3]}
        last = rec[-1][4] if rec else "(no recorder status)"
        return f"recorder: {last}" + (f"; inputs: {'; '.join(sorted(inputs))}" if inputs else "")

    def mine(d: Diagnostic) -> bool:
        return d[2] == fault.topic and d[1].startswith("wr_force_monitor: input ")

    # the topic's counts just before the fault was sent (the statuses arrive once a second
    # and immediately after a change; one published before the fault counts what came before)
    before: dict[str, int] = {}
    for d in got.diagnostics:
        if d[0] < sent and mine(d):
            before = _bad_counts(d)
    for d in got.diagnostics:
        if d[0] <= sent or d[0] > t1 or not mine(d):
            continue
        counts = _bad_counts(d)
        grown = sorted(k for k, n in counts.items() if n > before.get(k, 0))
        if grown:
            kinds = ", ".join(f"{k} +{counts[k] - before.get(k, 0)}" for k in grown)
            return f"{d[4]} [{kinds}]"
    return "(none: the sample is used)" if fault.kept else "(no status counted it)"


def _recovery(
    expected: dict[tuple[str, int], tuple[float, ...]],
    window: list[tuple[float, str, int, tuple[float, ...]]],
    end_stamp: int,
    last_stamp: int,
    *,
    missing_is_wrong: bool = True,
) -> str:
    live = {(wid, stamp): values for _, wid, stamp, values in window}
    last_wrong = None
    for (wid, stamp), ref in expected.items():
        if not end_stamp < stamp <= last_stamp:
            continue
        v = live.get((wid, stamp))
        if v is None and not missing_is_wrong:
            continue
        same = v is not None and all(
            math.isclose(v[FIELD_INDEX[f]], ref[FIELD_INDEX[f]], rel_tol=1e-3, abs_tol=1.0)
            for f in ("Q_L", "Q_R", "Y_L", "Y_R")
        )
        if not same and (last_wrong is None or stamp > last_wrong):
            last_wrong = stamp
    if last_wrong is None:
        return "0 (right at once)"
    if last_wrong >= last_stamp - 50_000_000:
        return f"not within the window ({(last_wrong - end_stamp) * 1e-9:.2f} s and more)"
    return f"{(last_wrong - end_stamp) * 1e-9:.2f}"


if __name__ == "__main__":
    sys.exit(main())
