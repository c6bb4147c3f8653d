"""Playback of a recording onto the ROS graph (``wr-force-monitor play``).

Messages are deserialized and published in log-time order with their
recorded spacing divided by ``rate``; each topic is offered with the QoS
recorded in its channel metadata (``offered_qos_profiles``) where the file
has one, else rclpy's default. By default the sensor topics are played
(Imu, JointState, TwistStamped outside the node's own namespace).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from typing import Any

import yaml

from wr_force_monitor.bag.definitions import message_class
from wr_force_monitor.bag.reader import BagReader
from wr_force_monitor.errors import InputDataError
from wr_force_monitor.interface import NODE_NAMESPACE

SENSOR_TYPES = frozenset(
    {"sensor_msgs/msg/Imu", "sensor_msgs/msg/JointState", "geometry_msgs/msg/TwistStamped"}
)
Progress = Callable[[int, int], None]


@dataclass(frozen=True)
class RecordedQos:
    history: str = "keep_last"
    depth: int = 10
    reliability: str = "reliable"
    durability: str = "volatile"


def recorded_qos(metadata: dict[str, str]) -> RecordedQos | None:
    """The first offered QoS profile of a channel's metadata, None if absent or unreadable."""
    text = metadata.get("offered_qos_profiles")
    if not text:
        return None
    try:
        profiles = yaml.safe_load(text)
    except yaml.YAMLError:
        return None
    if not isinstance(profiles, list) or not profiles or not isinstance(profiles[0], dict):
        return None
    p = profiles[0]
    depth = p.get("depth", 10)
    return RecordedQos(
        history=str(p.get("history", "keep_last")),
        depth=int(depth) if isinstance(depth, int) and depth > 0 else 10,
        reliability=str(p.get("reliability", "reliable")),
        durability=str(p.get("durability", "volatile")),
    )


def qos_profile(q: RecordedQos | None) -> Any:
    from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

    q = q or RecordedQos()
    return QoSProfile(  # type: ignore[no-untyped-call]
        history=HistoryPolicy.KEEP_ALL if q.history == "keep_all" else HistoryPolicy.KEEP_LAST,
        depth=q.depth,
        reliability=(
            ReliabilityPolicy.BEST_EFFORT
            if q.reliability == "best_effort"
            else ReliabilityPolicy.RELIABLE
        ),
        durability=(
            DurabilityPolicy.TRANSIENT_LOCAL
            if q.durability == "transient_local"
            else DurabilityPolicy.VOLATILE
        ),
    )


def default_topics(types: dict[str, str]) -> list[str]:
    """The sensor topics of a recording."""
    return sorted(
        t
        for t, ty in types.items()
        if ty in SENSOR_TYPES and not t.startswith(NODE_NAMESPACE + "/")
    )


@dataclass
class Schedule:
    """Wall time at which a message of log time ``t`` is due (all in ns)."""

    rate: float
    first_log_ns: int
    start_wall_ns: int

    def due(self, log_time_ns: int, offset_ns: int = 0) -> int:
        return self.start_wall_ns + round((log_time_ns - self.first_log_ns + offset_ns) / self.rate)


#: The played rate counts as reached at this fraction of the requested one.
RATE_TOLERANCE = 0.95


@dataclass(frozen=True)
class PlayResult:
    published: int
    recorded_s: float  # log time played (every loop)
    wall_s: float  # from the first message published to the last
    max_lag_s: float  # how far a message was published after its due time, at most

    @property
    def achieved_rate(self) -> float:
        """Recorded time played per wall second (inf when too short to tell)."""
        return self.recorded_s / self.wall_s if self.wall_s > 0 else math.inf


def rate_shortfall(
    result: PlayResult, rate: float, tolerance: float = RATE_TOLERANCE
) -> str | None:
    """The sentence ``play`` prints when the requested rate was not reached, else None."""
    if result.published < 2 or result.achieved_rate >= tolerance * rate:
        return None
    return (
        f"the requested rate {rate:g} x real time was not reached: {result.recorded_s:.2f} s "
        f"of recording took {result.wall_s:.2f} s ({result.achieved_rate:.2f} x real time); "
        f"messages were published up to {result.max_lag_s:.2f} s after their due time"
    )


def play(
    path: str,
    *,
    rate: float = 1.0,
    topics: Sequence[str] | None = None,
    loop: bool = False,
    wait_for_subscribers_s: float = 0.0,
    context: Any = None,
    progress: Progress | None = None,
    clock: Callable[[], int] = time.monotonic_ns,
    sleep: Callable[[float], None] = time.sleep,
) -> PlayResult:
    """Publish a recording; returns what was published and how well the rate was kept."""
    from rclpy.node import Node
    from rclpy.utilities import ok

    if not rate > 0.0:
        raise InputDataError(f"play: --rate {rate} must be > 0")
    with BagReader(path) as reader:
        types = reader.topics()
        infos = {i.topic: i for i in reader.topic_infos()}
    chosen = list(topics) if topics else default_topics(types)
    unknown = [t for t in chosen if t not in types]
    if unknown:
        raise InputDataError(
            f"{path}: has no topic {', '.join(unknown)} (topics: {', '.join(sorted(types))})"
        )
    if not chosen:
        raise InputDataError(f"{path}: has no sensor topics to play (topics: {', '.join(types)})")
    total = sum(infos[t].message_count for t in chosen)
    node = Node("wr_force_monitor_play", context=context)
    published = 0
    played_ns = 0
    first_wall: int | None = None
    last_wall = 0
    max_lag_ns = 0

    def result() -> PlayResult:
        wall = 0.0 if first_wall is None else (last_wall - first_wall) * 1e-9
        return PlayResult(published, played_ns * 1e-9, wall, max_lag_ns * 1e-9)

    try:
        pubs = {
            t: node.create_publisher(
                message_class(types[t]), t, qos_profile(recorded_qos(infos[t].metadata))
            )
            for t in chosen
        }
        _wait_for_subscribers(pubs.values(), wait_for_subscribers_s, clock, sleep)
        offset = 0
        sched: Schedule | None = None
        while True:
            last = 0
            with BagReader(path) as reader:
                for m in reader.messages(chosen):
                    if sched is None:
                        sched = Schedule(rate, m.log_time_ns, clock())
                    due = sched.due(m.log_time_ns, offset)
                    delay = (due - clock()) * 1e-9
                    if delay > 0:
                        sleep(delay)
                    if not ok(context=context):
                        return result()
                    pubs[m.topic].publish(m.msg)
                    now = clock()
                    max_lag_ns = max(max_lag_ns, now - due)
                    first_wall = now if first_wall is None else first_wall
                    last_wall = now
                    published += 1
                    last = m.log_time_ns
                    played_ns = offset + m.log_time_ns - sched.first_log_ns
                    if progress is not None and published % 100 == 0:
                        progress(published, total)
            if not loop or sched is None:
                break
            offset += last - sched.first_log_ns + 1
        if progress is not None:
            progress(published, total)
        _wait_for_acks(pubs.values())
    finally:
        node.destroy_node()  # type: ignore[no-untyped-call]
    return result()


def play_session(
    path: str,
    *,
    ros_args: Sequence[str] = (),
    rate: float = 1.0,
    topics: Sequence[str] | None = None,
    loop: bool = False,
    wait_for_subscribers_s: float = 0.0,
    progress: Progress | None = None,
) -> PlayResult:
    """:func:`play` inside its own rclpy session (``wr-force-monitor play``); Ctrl-C ends it."""
    import rclpy
    from rclpy.executors import ExternalShutdownException
    from rclpy.utilities import try_shutdown

    rclpy.init(args=["play", "--ros-args", *ros_args])
    result = PlayResult(0, 0.0, 0.0, 0.0)
    try:
        result = play(
            path,
            rate=rate,
            topics=topics,
            loop=loop,
            wait_for_subscribers_s=wait_for_subscribers_s,
            progress=progress,
        )
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        try_shutdown()
    return result


def _wait_for_acks(pubs: Iterable[Any], timeout_s: float = 2.0) -> None:
    """Let reliable readers acknowledge the last messages before the publishers go away."""
    from rclpy.duration import Duration

    for p in pubs:
        p.wait_for_all_acked(Duration(nanoseconds=round(timeout_s * 1e9)))


def _wait_for_subscribers(
    pubs: Iterable[Any],
    timeout_s: float,
    clock: Callable[[], int],
    sleep: Callable[[float], None],
) -> None:
    if timeout_s <= 0:
        return
    end = clock() + round(timeout_s * 1e9)
    pending = list(pubs)
    while pending and clock() < end:
        pending = [p for p in pending if p.get_subscription_count() == 0]
        if pending:
            sleep(0.05)
