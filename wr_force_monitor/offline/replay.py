"""Replay: the node's processing on a recording, without a ROS graph.

The recording's sensor topics go through :func:`~wr_force_monitor.offline.inputs.load_recording`
and the batch estimator (vectorised), and the node's output topics are
written to a new MCAP file under the node's private namespace:

- ``/wr_force_monitor/<ws>/left|right/contact_wrench`` and ``/<ws>/safety`` for
  every sample the node would publish (all inputs present, estimate valid);
- ``/wr_force_monitor/alarms`` on every change of a wheelset's level, STALE
  included (a gap in the header stamps longer than ``inputs.stale_timeout_s``),
  and every ``node.alarm_period_s`` of stamp time with every wheelset's status,
  as the live node's timer does;
- ``/diagnostics`` with the same statuses at the same times (named
  ``wr_force_monitor: <ws>`` for the aggregator). The live node adds the
  per-input message counts and its recorder's status there; replay adds the
  number of samples published so far.

Log time and publish time of every written message are its header stamp.
The numbers equal the live node's (tests play a file into the node over DDS
and compare).
"""

from __future__ import annotations

import os
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import numpy.typing as npt

from wr_force_monitor.bag.qos import ALARM_QOS, DEFAULT_QOS
from wr_force_monitor.bag.writer import BagWriter, MessageBlock
from wr_force_monitor.cdr.diagnostics import DIAGNOSTIC_ARRAY, DiagnosticArrayEncoder
from wr_force_monitor.cdr.fixed_layout import FixedLayout, joint_state_layout, wrench_stamped_layout
from wr_force_monitor.config.params import MonitorParams
from wr_force_monitor.config.provenance import PROVENANCE, file_sha256, output_provenance
from wr_force_monitor.core.estimator import WheelsetEstimate, limits_for
from wr_force_monitor.core.safety import STALE
from wr_force_monitor.interface import (
    DIAGNOSTICS_TOPIC,
    alarms_topic,
    contact_frame,
    safety_topic,
    wrench_topic,
)
from wr_force_monitor.offline.inputs import Recording, load_recording
from wr_force_monitor.offline.run import estimate_recording
from wr_force_monitor.outputs import (
    FIELD_INDEX,
    SAFETY_FIELDS,
    StatusFields,
    safety_columns,
    stale_fields,
    status_fields,
    status_record,
)

Progress = Callable[[int, int], None]  # (done, total) messages


@dataclass(frozen=True)
class ReplaySummary:
    input_path: str
    output_path: str
    samples: dict[str, int]  # wheelset id -> published samples
    alarm_changes: dict[str, int]  # wheelset id -> alarm messages written on level changes
    messages_written: int
    duration_s: float  # header-stamp span of the input samples
    truncated: bool
    periodic_alarms: int = 0  # steady-rate alarm messages (every wheelset in each)


def _fixed_block(
    topic: str,
    layout: FixedLayout,
    stamps: npt.NDArray[np.int64],
    values: npt.NDArray[np.float64],
) -> MessageBlock:
    """The messages of one output topic: encoded by ``layout`` rows at a time, as written."""

    def fill(out: npt.NDArray[np.uint8], start: int, stop: int) -> None:
        layout.encode_into(out, stamps[start:stop], values[start:stop])

    def place(
        buffer: npt.NDArray[np.uint8],
        dest: npt.NDArray[np.int64],
        start: int,
        stop: int,
        head: npt.NDArray[np.uint8],
    ) -> None:
        layout.scatter_into(buffer, dest, stamps[start:stop], values[start:stop], head)

    return MessageBlock(topic, layout.type_name, stamps, stamps, layout.size, fill, place=place)


def alarm_changes(
    stamp_ns: npt.NDArray[np.int64], levels: npt.NDArray[np.int64], stale_timeout_s: float
) -> list[tuple[int, int, int]]:
    """(stamp, level, sample index or -1 for STALE) of every change of the alarm level.

    A gap between published samples longer than the stale timeout inserts a
    STALE change at the last stamp plus the timeout. Vectorised; equal to
    :func:`alarm_changes_loop`, the rule written sample by sample (tested).
    """
    n = len(stamp_ns)
    lv = np.asarray(levels, dtype=np.int64)
    if n == 0:
        return []
    if bool(np.any(lv == STALE)):  # a sample's own level is never STALE; keep the plain rule
        return alarm_changes_loop(stamp_ns, levels, stale_timeout_s)
    timeout_ns = round(stale_timeout_s * 1e9)
    t = np.asarray(stamp_ns, dtype=np.int64)
    gap = np.zeros(n, dtype=bool)
    gap[1:] = (t[1:] - t[:-1]) > timeout_ns
    change = np.ones(n, dtype=bool)
    change[1:] = gap[1:] | (lv[1:] != lv[:-1])
    out: list[tuple[int, int, int]] = []
    gaps = set(np.flatnonzero(gap).tolist())
    for i in np.flatnonzero(change).tolist():
        if i in gaps:  # the level before a gap is a sample's, never STALE: announce it
            out.append((int(t[i - 1]) + timeout_ns, STALE, -1))
        out.append((int(t[i]), int(lv[i]), i))
    return out


def alarm_changes_loop(
    stamp_ns: npt.NDArray[np.int64], levels: npt.NDArray[np.int64], stale_timeout_s: float
) -> list[tuple[int, int, int]]:
    """:func:`alarm_changes` one sample at a time (the rule as the live node applies it)."""
    timeout_ns = round(stale_timeout_s * 1e9)
    out: list[tuple[int, int, int]] = []
    current: int | None = None
    last_t: int | None = None
    for i in range(len(stamp_ns)):
        t = int(stamp_ns[i])
        if last_t is not None and t - last_t > timeout_ns and current != STALE:
            out.append((last_t + timeout_ns, STALE, -1))
            current = STALE
        lv = int(levels[i])
        if lv != current:
            out.append((t, lv, i))
            current = lv
        last_t = t
    return out


StatusList = list[tuple[str, StatusFields]]


def periodic_statuses(
    stamps: dict[str, npt.NDArray[np.int64]],
    columns: dict[str, npt.NDArray[np.float64]],
    params: MonitorParams,
    start_ns: int,
    end_ns: int,
) -> list[tuple[int, StatusList]]:
    """(stamp, every wheelset's status) each ``node.alarm_period_s`` after ``start_ns``.

    A wheelset's status at a tick is that of its last published sample at or
    before the tick, or STALE when there is none or it is older than
    ``inputs.stale_timeout_s`` (what the live node's timer reports).
    """
    period_ns = round(params.node.alarm_period_s * 1e9)
    timeout_ns = round(params.inputs.stale_timeout_s * 1e9)
    safety = params.estimator.safety
    ticks = np.arange(start_ns + period_ns, end_ns + 1, period_ns, dtype=np.int64)
    at = {wid: np.searchsorted(st, ticks, side="right") - 1 for wid, st in stamps.items()}
    out: list[tuple[int, StatusList]] = []
    for k, t in enumerate(ticks.tolist()):
        statuses: StatusList = []
        for wid, st in stamps.items():
            i = int(at[wid][k])
            if i < 0:
                statuses.append((wid, stale_fields(wid, None, ())))
            elif t - int(st[i]) > timeout_ns:
                statuses.append((wid, stale_fields(wid, (t - int(st[i])) * 1e-9, ())))
            else:
                vmap = dict(zip(SAFETY_FIELDS, columns[wid][i].tolist(), strict=True))
                fields = status_fields(wid, vmap, safety, int(st[i]))
                keys = fields[2] + [("samples_published", str(i + 1))]
                statuses.append((wid, (fields[0], fields[1], keys)))
        out.append((t, statuses))
    return out


def _wheelset_blocks(
    wid: str,
    stamps: npt.NDArray[np.int64],
    e: WheelsetEstimate,
    ok: npt.NDArray[np.bool_],
    columns: npt.NDArray[np.float64],
) -> list[MessageBlock]:
    n = int(ok.sum())
    zeros = np.zeros(n)
    blocks = []
    for side, Q, Y in (("left", e.Q_L[ok], e.Y_L[ok]), ("right", e.Q_R[ok], e.Y_R[ok])):
        layout = wrench_stamped_layout(contact_frame(wid, side))
        vals = np.stack([zeros, -Y, Q, zeros, zeros, zeros], axis=1)
        blocks.append(_fixed_block(wrench_topic(wid, side), layout, stamps, vals))
    layout = joint_state_layout(wid, SAFETY_FIELDS)
    blocks.append(_fixed_block(safety_topic(wid), layout, stamps, columns))
    return blocks


def replay_recording(
    rec: Recording,
    estimates: dict[str, WheelsetEstimate],
    params: MonitorParams,
    out_path: str | os.PathLike[str],
    *,
    progress: Progress | None = None,
    compression: str = "zstd",
    metadata: Mapping[str, Mapping[str, str]] | None = None,
) -> ReplaySummary:
    """Write the node's outputs for an already estimated recording (``metadata``: MCAP
    metadata records, e.g. the provenance ``replay_file`` writes)."""
    blocks: list[MessageBlock] = []
    # (stamp, statuses) of the alarms topic; /diagnostics gets the same statuses
    alarms: list[tuple[int, StatusList]] = []
    published: dict[str, npt.NDArray[np.int64]] = {}
    published_columns: dict[str, npt.NDArray[np.float64]] = {}
    samples: dict[str, int] = {}
    changes: dict[str, int] = {}
    safety = params.estimator.safety
    first, last = None, None
    for wid, e in estimates.items():
        stamps_all = rec.stamp_ns[wid]
        complete = rec.complete.get(wid, np.ones(stamps_all.shape, dtype=bool))
        ok = e.valid & complete
        stamps = stamps_all[ok]
        sig = rec.signals[wid]
        limits = limits_for(params.vehicle, wid, safety)
        columns = safety_columns(e, sig.curvature, sig.cant_angle, limits, safety, params)[ok]
        blocks += _wheelset_blocks(wid, stamps, e, ok, columns)
        samples[wid] = int(ok.sum())
        published[wid], published_columns[wid] = stamps, columns
        levels = columns[:, FIELD_INDEX["level"]].astype(np.int64)
        ch = alarm_changes(stamps, levels, params.inputs.stale_timeout_s)
        changes[wid] = len(ch)
        for t, lv, i in ch:
            if lv == STALE:
                fields = stale_fields(wid, params.inputs.stale_timeout_s, ())
            else:
                vmap = dict(zip(SAFETY_FIELDS, columns[i].tolist(), strict=True))
                fields = status_fields(wid, vmap, safety, t)
            alarms.append((t, [(wid, fields)]))
        if stamps_all.size:
            lo, hi = int(stamps_all[0]), int(stamps_all[-1])
            first = lo if first is None else min(first, lo)
            last = hi if last is None else max(last, hi)
    periodic = (
        periodic_statuses(published, published_columns, params, first, last)
        if first is not None and last is not None
        else []
    )
    for t, statuses in periodic:
        alarms.append((t, statuses))
    # extra messages (alarms, diagnostics): (stamp, topic index, serialized) in stamp order
    alarm_k, diag_k = len(blocks), len(blocks) + 1
    # the same bytes on both topics (replay's /diagnostics carries the alarm statuses)
    encoder = DiagnosticArrayEncoder()
    extras = []
    for t, items in alarms:
        data = encoder.encode(t, [status_record(w, f) for w, f in items])
        extras += [(t, alarm_k, data), (t, diag_k, data)]
    extras.sort(key=lambda x: (x[0], x[1]))
    # merge every topic by stamp (stable: wrench left, right, safety of one sample in order)
    stamps_cat = np.concatenate([b.log_time_ns for b in blocks] or [np.zeros(0, np.int64)])
    block_of = np.concatenate(
        [np.full(len(b), k, dtype=np.int64) for k, b in enumerate(blocks)]
        or [np.zeros(0, np.int64)]
    )
    order = np.argsort(stamps_cat, kind="stable")
    merged = block_of[order]
    qos = {b.topic: DEFAULT_QOS for b in blocks}
    qos[alarms_topic()] = ALARM_QOS
    qos[DIAGNOSTICS_TOPIC] = DEFAULT_QOS
    if extras:
        # an alarm goes before the first sample message stamped at or after it
        extra_stamps = np.array([t for t, _, _ in extras], dtype=np.int64)
        at = np.searchsorted(stamps_cat[order], extra_stamps, side="left")
        merged = np.insert(merged, at, np.array([k for _, k, _ in extras], dtype=np.int64))
        for k, topic in ((alarm_k, alarms_topic()), (diag_k, DIAGNOSTICS_TOPIC)):
            mine = [(t, data) for t, kk, data in extras if kk == k]
            times = np.array([t for t, _ in mine], dtype=np.int64)
            blocks.append(
                MessageBlock(topic, DIAGNOSTIC_ARRAY, times, times, datas=[d for _, d in mine])
            )
    total = len(merged)
    with BagWriter(out_path, compression=compression, qos=qos, metadata=metadata) as w:
        w.write_blocks(
            blocks,
            merged,
            progress=None if progress is None else (lambda done: progress(done, total)),
        )
    written = total
    duration = 0.0 if first is None or last is None else (last - first) * 1e-9
    return ReplaySummary(
        input_path=rec.path,
        output_path=str(out_path),
        samples=samples,
        alarm_changes=changes,
        periodic_alarms=len(periodic),
        messages_written=written,
        duration_s=duration,
        truncated=rec.truncated,
    )


def replay_file(
    in_path: str | os.PathLike[str],
    params: MonitorParams,
    out_path: str | os.PathLike[str],
    *,
    namespace: str = "/",
    progress: Progress | None = None,
) -> ReplaySummary:
    """Read, estimate and write: ``wr-force-monitor replay``."""
    if Path(in_path).resolve() == Path(out_path).resolve():
        from wr_force_monitor.errors import InputDataError

        raise InputDataError(f"output {out_path} must not be the input recording")
    rec = load_recording(in_path, params, namespace=namespace)
    estimates = estimate_recording(params, rec)
    provenance = output_provenance(
        "replay",
        params.source,
        params.provenance,
        params.coefficient_warning(),
        input=str(Path(in_path).resolve()),
        input_sha256=file_sha256(in_path),
        namespace=namespace,
    )
    return replay_recording(
        rec, estimates, params, out_path, progress=progress, metadata={PROVENANCE: provenance}
    )


__all__ = [
    "ReplaySummary",
    "alarm_changes",
    "periodic_statuses",
    "replay_file",
    "replay_recording",
]
