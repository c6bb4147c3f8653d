"""Everything the node does between receiving a message and publishing, without ROS.

:class:`MonitorCore` routes input messages (rclpy messages or anything with
the same fields) to the wheelsets that use their topic, validates them
(:mod:`~wr_force_monitor.live.validation`), matches them by stamp
(:class:`~wr_force_monitor.live.matching.WheelsetMatcher`), runs each
wheelset's :class:`~wr_force_monitor.live.pipeline.WheelsetPipeline` and keeps
the alarm state. It returns plain results; the node turns them into
messages. Receive times are passed in (``now_ns``), never read here.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from enum import Enum
from functools import partial
from pathlib import Path
from typing import Any, NamedTuple

from wr_force_monitor.cdr.inputs import (
    BODY,
    JointStateReader,
    frame_id_of,
    imu_values,
    malformed_reason,
    twist_speed,
)
from wr_force_monitor.config.params import MonitorParams, wheelset_topics
from wr_force_monitor.config.track_file import TrackGeometryFile
from wr_force_monitor.core.safety import STALE, SafetyParams
from wr_force_monitor.core.sample_period import rate_hz
from wr_force_monitor.interface import (
    RUN_DIRECTION_KEY,
    RUN_START_CHAINAGE_KEY,
    RUN_VEHICLE_KEY,
    resolve,
)
from wr_force_monitor.live.matching import INPUT_LABELS, Input, MatchedSample, WheelsetMatcher
from wr_force_monitor.live.pipeline import WheelsetPipeline
from wr_force_monitor.live.validation import (
    BAD_KINDS,
    TopicCheck,
    deflection_from_values,
    deflection_sample,
    imu_from_values,
    imu_sample,
    speed_from_values,
    speed_sample,
)
from wr_force_monitor.outputs import (
    SAFETY_FIELDS,
    StatusFields,
    offset_fields,
    safety_values,
    stale_fields,
    status_fields,
)

RawHandler = Callable[[bytes, int], "list[SampleResult] | None"]
#: A wheelset and the matcher method one topic's samples go to (sample, receive time).
Feed = tuple["_WheelsetState", Callable[[Any, int], list[MatchedSample]]]


class TopicKind(Enum):
    AXLEBOX_IMU = "axlebox_imu"
    BOGIE_IMU = "bogie_imu"
    SPEED = "speed"
    DEFLECTION = "deflection"


@dataclass(frozen=True)
class Route:
    """Where one input topic goes: the wheelsets and their input slot."""

    topic: str
    kind: TopicKind
    targets: tuple[tuple[str, Input], ...]  # (wheelset id, slot)


class SampleResult(NamedTuple):
    """One published sample of one wheelset (a NamedTuple: built for every sample)."""

    wheelset_id: str
    stamp_ns: int
    Q_L: float
    Q_R: float
    Y_L: float
    Y_R: float
    values: tuple[float, ...]  # safety vector (messages.SAFETY_FIELDS)
    level: int
    level_changed: bool
    status: StatusFields | None  # the alarm status when the level changed, else None


@dataclass(frozen=True)
class StatusChange:
    """A wheelset's alarm level changed without a sample (it went STALE)."""

    wheelset_id: str
    status: StatusFields


@dataclass
class _WheelsetState:
    wheelset_id: str
    matcher: WheelsetMatcher
    pipeline: WheelsetPipeline
    topics: dict[Input, str]
    level: int | None = None  # alarm level last announced; None before the first
    last_values: tuple[float, ...] | None = None  # safety vector of the last published sample
    last_missing: tuple[str, ...] = ()
    stamp_ns: int | None = None
    published: int = 0


@dataclass
class MonitorCore:
    params: MonitorParams
    started_ns: int
    namespace: str = "/"
    routes: dict[str, Route] = field(init=False)
    checks: dict[str, TopicCheck] = field(init=False)
    wheelsets: dict[str, _WheelsetState] = field(init=False)
    #: receive time of the last accepted message per topic
    _last_receive: dict[str, int] = field(init=False, default_factory=dict)
    _raw: dict[str, RawHandler] = field(init=False)
    _feeds: dict[str, list[Feed]] = field(init=False)

    def __post_init__(self) -> None:
        p = self.params
        track_file = None
        if p.track.source == "file":
            track_file = TrackGeometryFile.load(Path(p.track.file))
        ip = p.inputs
        self.wheelsets = {}
        targets: dict[str, list[tuple[str, Input]]] = {}
        kinds: dict[str, TopicKind] = {}
        speed = resolve(ip.speed_topic, self.namespace)
        for ws in p.vehicle.wheelsets:
            wt = wheelset_topics(p, ws.id, self.namespace)
            slots = {
                Input.LEFT_IMU: (wt.left_imu, TopicKind.AXLEBOX_IMU),
                Input.RIGHT_IMU: (wt.right_imu, TopicKind.AXLEBOX_IMU),
                Input.BOGIE_IMU: (wt.bogie_imu, TopicKind.BOGIE_IMU),
                Input.SPEED: (speed, TopicKind.SPEED),
                Input.DEFLECTION: (wt.deflection, TopicKind.DEFLECTION),
            }
            if track_file is not None:
                del slots[Input.BOGIE_IMU]  # curvature and cant come from the file
            for slot, (topic, kind) in slots.items():
                targets.setdefault(topic, []).append((ws.id, slot))
                kinds[topic] = kind
            self.wheelsets[ws.id] = _WheelsetState(
                wheelset_id=ws.id,
                matcher=WheelsetMatcher(
                    ip.stamp_tolerance_s, ip.stale_timeout_s, need_bogie=track_file is None
                ),
                pipeline=WheelsetPipeline(p, ws.id, track_file),
                topics={slot: t for slot, (t, _) in slots.items()},
            )
        self.routes = {t: Route(t, kinds[t], tuple(v)) for t, v in targets.items()}
        self.checks = {t: TopicCheck(t, ip, p.plausibility) for t in self.routes}
        self._use_velocity = ip.deflection_rates == "sensor"
        self._feeds = {t: self._feeds_of(r) for t, r in self.routes.items()}
        self._raw = {t: self._raw_handler(r) for t, r in self.routes.items()}

    # -- inputs --------------------------------------------------------------
    def on_message(self, topic: str, msg: Any, now_ns: int) -> list[SampleResult]:
        """One input message received at ``now_ns``; returns the samples to publish."""
        route = self.routes[topic]
        check = self.checks[topic]
        sample: Any
        if route.kind is TopicKind.DEFLECTION:
            sample = deflection_sample(msg, check, now_ns, use_velocity=self._use_velocity)
        elif route.kind is TopicKind.SPEED:
            sample = speed_sample(msg, check, now_ns)
        else:
            bogie = route.kind is TopicKind.BOGIE_IMU
            sample = imu_sample(msg, check, now_ns, use_force=not bogie, use_yaw=bogie)
        if sample is None:
            return []
        self._last_receive[topic] = now_ns
        if check.order.just_reset:
            self._follow_clock_reset(topic)
        return self._deliver(self._feeds[topic], sample, now_ns)

    def on_malformed(self, topic: str, data: bytes, now_ns: int, detail: str = "") -> None:
        """A message of ``topic`` that could not be decoded: counted, its reason kept."""
        kind = self.routes[topic].kind
        reason = malformed_reason(kind.value, data) or detail or "could not be decoded"
        self.checks[topic].refuse("malformed", f"malformed: {reason}", now_ns)

    def _follow_clock_reset(self, topic: str) -> None:
        """The topic's sender reset its clock: forget what was buffered on the old one."""
        for wid, slot in self.routes[topic].targets:
            self.wheelsets[wid].matcher.restart_input(slot)

    def on_raw(self, topic: str, data: bytes, now_ns: int) -> list[SampleResult] | None:
        """Like :meth:`on_message` on the serialized message; None if it needs rclpy."""
        return self._raw[topic](data, now_ns)

    def _feeds_of(self, route: Route) -> list[Feed]:
        """The target wheelsets of a topic with the matcher method its samples go to."""
        feeds: list[Feed] = []
        for wid, slot in route.targets:
            st = self.wheelsets[wid]
            m = st.matcher
            if route.kind is TopicKind.DEFLECTION:
                feeds.append((st, m.add_deflection))
            elif route.kind is TopicKind.SPEED:
                feeds.append((st, m.add_speed))
            else:
                feeds.append((st, partial(m.add_imu, slot)))
        return feeds

    def _deliver(self, feeds: list[Feed], sample: Any, now_ns: int) -> list[SampleResult]:
        """Hand one accepted sample to its wheelsets; run those whose matcher released some."""
        out: list[SampleResult] = []
        for st, add in feeds:
            matched = add(sample, now_ns)
            if matched:
                out += self._run(st, matched, now_ns)
        return out

    def _raw_handler(self, route: Route) -> RawHandler:
        """:meth:`on_raw` of one topic.

        Hot path (every input message): the reader, the check and the target
        wheelsets' matcher methods are resolved here once.
        """
        topic, check, last_receive = route.topic, self.checks[route.topic], self._last_receive
        feeds, deliver, order = self._feeds[topic], self._deliver, check.order
        read: Callable[[bytes], Any]
        accept: Callable[[Any, int], Any]  # values read -> validated sample, or None (counted)
        if route.kind is TopicKind.DEFLECTION:
            read = JointStateReader().read
            use_velocity = self._use_velocity

            def accept(js: Any, now_ns: int) -> Any:
                return deflection_from_values(
                    js[0], js[1], js[2], js[3], check, now_ns, use_velocity=use_velocity
                )

        elif route.kind is TopicKind.SPEED:
            read = twist_speed

            def accept(tw: Any, now_ns: int) -> Any:
                return speed_from_values(tw[0], tw[1], check, now_ns)

        else:
            read = imu_values
            bogie = route.kind is TopicKind.BOGIE_IMU

            def accept(iv: Any, now_ns: int) -> Any:
                t, fx, fy, fz, yaw = iv
                return imu_from_values(
                    t, fx, fy, fz, yaw, check, now_ns, use_force=not bogie, use_yaw=bogie
                )

        frame = b""  # the topic's frame_id as serialized (length + text), once known

        def on_raw(data: bytes, now_ns: int) -> list[SampleResult] | None:
            nonlocal frame
            values = read(data)
            if values is None:
                return None
            if not (frame and data.startswith(frame, BODY + 8)):
                frame_id = frame_id_of(data)
                check.check_frame(frame_id, now_ns)
                if frame_id and frame_id == check.frame_id:
                    frame = data[BODY + 8 : BODY + 12 + len(frame_id.encode()) + 1]
            sample = accept(values, now_ns)
            if sample is None:
                return []
            last_receive[topic] = now_ns
            if order.just_reset:
                self._follow_clock_reset(topic)
            return deliver(feeds, sample, now_ns)

        return on_raw

    def _run(
        self, st: _WheelsetState, matched: list[MatchedSample], now_ns: int
    ) -> list[SampleResult]:
        wid = st.wheelset_id
        out: list[SampleResult] = []
        pl = st.pipeline
        for m in matched:
            if not m.complete:
                st.last_missing = m.missing
            for r in pl.process(m, now_ns):  # one, or none while the first are held
                e = r.estimate
                if not (r.complete and e.valid):
                    continue  # invalid rows advance the filters like replay's NaN rows
                values = safety_values(
                    e, r.curvature, r.cant_angle, pl.limits, pl.safety, self.params
                )
                level = e.safety.level
                changed = level != st.level
                st.level, st.last_values, st.stamp_ns = level, values, r.stamp_ns
                st.published += 1
                status = self._status(wid) if changed else None
                out.append(
                    SampleResult(
                        wid, r.stamp_ns, e.Q_L, e.Q_R, e.Y_L, e.Y_R, values, level, changed, status
                    )
                )
        return out

    # -- time ----------------------------------------------------------------
    def poll(self, now_ns: int) -> tuple[list[SampleResult], list[StatusChange]]:
        """Release samples that waited too long and mark wheelsets STALE."""
        samples: list[SampleResult] = []
        changes: list[StatusChange] = []
        for wid, st in self.wheelsets.items():
            samples += self._run(st, st.matcher.poll(now_ns), now_ns)
            if st.pipeline.is_stale(now_ns, self.started_ns) and st.level != STALE:
                status = self._stale_status(wid, now_ns)
                st.level = STALE
                changes.append(StatusChange(wid, status))
        return samples, changes

    def _stale_status(self, wid: str, now_ns: int) -> StatusFields:
        st = self.wheelsets[wid]
        last = st.pipeline.last_complete_received_ns
        age = None if last is None else (now_ns - last) * 1e-9
        missing = self.missing_inputs(wid, now_ns) or st.last_missing
        return stale_fields(wid, age, missing, self.refusals(wid, now_ns))

    def refusals(self, wid: str, now_ns: int) -> tuple[str, ...]:
        """The wheelset's inputs' problems of the last stale timeout: ``label: reason``."""
        st = self.wheelsets[wid]
        timeout = round(self.params.inputs.stale_timeout_s * 1e9)
        out = []
        for slot, label in zip(Input, INPUT_LABELS, strict=True):
            topic = st.topics.get(slot)
            problem = None if topic is None else self.checks[topic].last_problem
            if problem is not None and now_ns - problem[0] <= timeout:
                out.append(f"{label} {problem[2]}")
        return tuple(out)

    def missing_inputs(self, wid: str, now_ns: int) -> tuple[str, ...]:
        """Inputs of the wheelset with no accepted message for the stale timeout (a message
        refused as bad counts as none)."""
        st = self.wheelsets[wid]
        timeout = round(self.params.inputs.stale_timeout_s * 1e9)
        out = []
        for slot, label in zip(Input, INPUT_LABELS, strict=True):
            if slot not in st.topics:
                continue
            seen = self._last_receive.get(st.topics[slot])
            if seen is None or now_ns - seen > timeout:
                out.append(label)
        return tuple(out)

    def statuses(self, now_ns: int) -> list[tuple[str, StatusFields]]:
        """Every wheelset's current status (STALE until its first sample)."""
        out = []
        for wid, st in self.wheelsets.items():
            if st.level == STALE or st.last_values is None:
                out.append((wid, self._stale_status(wid, now_ns)))
            else:
                out.append((wid, self._status(wid)))
        return out

    def _status(self, wid: str) -> StatusFields:
        st = self.wheelsets[wid]
        if st.last_values is None or st.stamp_ns is None:
            raise RuntimeError(f"{wid}: no sample yet")  # pragma: no cover - callers check
        vmap = dict(zip(SAFETY_FIELDS, st.last_values, strict=True))
        return status_fields(wid, vmap, st.pipeline.safety, st.stamp_ns)

    def run_record(self) -> dict[str, str]:
        """The recorder's ``run`` metadata record for a file that begins now.

        The vehicle (``recorder.vehicle_id``, when set) and, with ``track.source:
        file``, where the vehicle's reference point is on the line: the node places a
        wheelset at ``track.start_chainage_m + s - position_m`` (s its distance
        travelled), so the reference point is at ``start_chainage_m + s``, towards
        increasing chainage (the direction the node's track lookup assumes). With the
        onboard track estimate the node does not know where it is: no location.
        The distance is that of the newest sample of the first wheelset.
        """
        out: dict[str, str] = {}
        vehicle = self.params.recorder.vehicle_id
        if vehicle:
            out[RUN_VEHICLE_KEY] = vehicle
        if self.params.track.source == "file":
            first = next(iter(self.wheelsets.values()))
            chainage = self.params.track.start_chainage_m + first.pipeline.distance_m
            out[RUN_START_CHAINAGE_KEY] = f"{chainage:.3f}"
            out[RUN_DIRECTION_KEY] = "increasing"
        return out

    def offset_statuses(self) -> list[tuple[str, StatusFields]]:
        """Per wheelset with a published sample: the status of its sensor offsets."""
        zeroing = self.params.estimator.zeroing
        return [
            (wid, offset_fields(st.pipeline.estimator.offset_estimate, zeroing))
            for wid, st in self.wheelsets.items()
            if st.last_values is not None
        ]

    def input_counts(self, wid: str) -> list[tuple[str, str]]:
        """KeyValues: accepted and bad messages per input of the wheelset."""
        st = self.wheelsets[wid]
        keys: list[tuple[str, str]] = []
        for slot, label in zip(Input, INPUT_LABELS, strict=True):
            if slot not in st.topics:
                continue
            chk = self.checks[st.topics[slot]]
            keys.append((f"{label}.accepted", str(chk.accepted)))
            keys += [(f"{label}.{kind}", str(chk.bad[kind])) for kind in BAD_KINDS]
        keys.append(("samples_incomplete", str(st.pipeline.incomplete)))
        keys.append(("samples_published", str(st.published)))
        # the rate the filters are designed for (core/sample_period.py; the declared
        # inputs.nominal_rate_hz until the first samples have measured it)
        keys.append(("sample_rate_hz", f"{rate_hz(st.pipeline.sample_period_ns):.6g}"))
        return keys

    @property
    def safety(self) -> SafetyParams:
        """The safety limits in force."""
        first = next(iter(self.wheelsets.values()), None)
        return self.params.estimator.safety if first is None else first.pipeline.safety

    def set_safety(self, safety: SafetyParams) -> None:
        for st in self.wheelsets.values():
            st.pipeline.set_safety(safety)
