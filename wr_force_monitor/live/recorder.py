"""The node's recorder: chosen topics -> rotating rosbag2-compatible MCAP files.

``recorder.topics`` lists ``inputs`` (every subscribed sensor topic),
``outputs`` (every published topic) and/or explicit topic names. Log time is
the receive (or publish) time the node passes in, publish time the header
stamp. A write error (full disk, I/O error) stops the recording once; the
node keeps computing and reports the recorder's status as ERROR.

Writing (chunking, compression, flushing to disk) happens in a writer thread:
the node's callbacks only append to a bounded queue (``recorder.queue_length``
messages). When the writer falls behind and the queue is full, the oldest
queued message is dropped (counted, reported as WARN): the estimator is never
held up by the disk. The writer wakes every ``WRITER_PERIOD_S`` and writes what
has been queued as one batch (``RotatingBagWriter.write_serialized_batch``: the
record headers packed with numpy), so it holds the interpreter lock for a short
burst per period instead of some microseconds of Python per message, which
would delay the node's callbacks.

An input topic is recorded with the QoS its publisher offered (as ``ros2 bag
record`` does, so that ``play`` re-offers it): ``offered_qos`` is asked once, at
the topic's first recorded message, when discovery has matched the publisher;
the node's own subscription profile stays the fallback. The answer is handed to
the writer thread with that message (the writer is only touched by its thread),
which applies it before the batch holding that message.

Each file's ``run`` metadata record (``run_metadata``, read when the file is
opened) tells the fleet analysis which vehicle recorded it and where it was
(docs/fleet.md).
"""

from __future__ import annotations

import os
import threading
import time
from collections import deque
from collections.abc import Callable, Iterable, Mapping
from typing import Any

import numpy as np

from wr_force_monitor.bag.errors import BagError
from wr_force_monitor.bag.qos import OfferedQos
from wr_force_monitor.bag.rotating import RotatingBagWriter
from wr_force_monitor.bag.writer import Opener
from wr_force_monitor.config.params import RecorderParams
from wr_force_monitor.core.safety import ERROR, OK, WARN
from wr_force_monitor.outputs import StatusFields

STATUS_NAME = "wr_force_monitor: recorder"
#: The metadata record naming the vehicle and where the file began (fleet/location.py
#: reads it; the keys are defined there and in ``outputs.run_record``).
RUN_RECORD = "run"
#: How often the writer thread writes what is queued [s] (what a message can wait before
#: it is written; the queue holds seconds of messages). 4000 messages a second at the
#: nominal rate make batches of 200.
WRITER_PERIOD_S = 0.05
#: (topic, type name or None for a message object, data or message, log time, publish time)
_Job = tuple[str, str | None, Any, int, int]


def selected_topics(
    wanted: Iterable[str], inputs: Iterable[str], outputs: Iterable[str], namespace: str = "/"
) -> set[str]:
    """The topics ``recorder.topics`` names ("inputs", "outputs" or names, relative or absolute)."""
    out: set[str] = set()
    for entry in wanted:
        if entry == "inputs":
            out |= set(inputs)
        elif entry == "outputs":
            out |= set(outputs)
        elif entry.startswith("/"):
            out.add(entry)
        else:
            ns = namespace.rstrip("/")
            out.add(f"{ns}/{entry}")
    return out


class NodeRecorder:
    """The recorder; :meth:`record_serialized` and :meth:`record` only queue (thread-safe
    for one producer, the node's executor thread)."""

    def __init__(
        self,
        params: RecorderParams,
        topics: set[str],
        qos: Mapping[str, OfferedQos],
        metadata: Mapping[str, Mapping[str, str]] | None = None,
        *,
        opener: Opener | None = None,
        offered_qos: Callable[[str], OfferedQos | None] | None = None,
        run_metadata: Callable[[int], Mapping[str, str]] | None = None,
    ) -> None:
        """``run_metadata(first log time)``: each file's ``run`` record (omitted when it
        returns an empty mapping)."""
        self.params = params
        self._offered_qos = offered_qos
        self._asked: set[str] = set()  # topics whose publisher's QoS was asked for
        self._pending_qos: dict[str, OfferedQos] = {}  # asked, not yet given to the writer
        self.topics = topics if params.enabled else set()
        self.error: str | None = None
        self.messages = 0  # written
        self.dropped = 0  # dropped from a full queue (oldest first)
        self._last_drop_ns = 0  # time.monotonic_ns() of the last drop
        self._writer: RotatingBagWriter | None = None
        self._queue: deque[_Job] = deque()
        self._capacity = max(1, params.queue_length)
        self._wake = threading.Event()
        self._stop = False
        self._writing = False  # a batch taken from the queue is being written
        self._thread: threading.Thread | None = None
        if not params.enabled:
            return
        try:
            self._writer = RotatingBagWriter(
                params.folder,
                compression=params.compression,
                chunk_size=max(1, round(params.chunk_size_kb * 1024)),
                max_file_size_bytes=round(params.max_file_size_mb * 1024 * 1024),
                max_duration_s=params.max_duration_s,
                metadata=metadata,
                qos={t: q for t, q in qos.items() if t in self.topics},
                opener=opener,
                file_metadata=None if run_metadata is None else _run_record(run_metadata),
            )
        except BagError as exc:
            self.error = str(exc)
            return
        self._thread = threading.Thread(target=self._write_loop, name="recorder", daemon=True)
        self._thread.start()

    @property
    def active(self) -> bool:
        return self._writer is not None and self.error is None

    @property
    def queued(self) -> int:
        return len(self._queue)

    def wants(self, topic: str) -> bool:
        return self.active and topic in self.topics

    def _put(self, job: _Job) -> None:
        q = self._queue
        if len(q) >= self._capacity:
            q.popleft()  # the writer is behind: drop the oldest, keep what is current
            self.dropped += 1
            self._last_drop_ns = time.monotonic_ns()
        q.append(job)

    def record(self, topic: str, msg: Any, log_time_ns: int) -> None:
        """Queue one message object if its topic is recorded (never raises, never blocks)."""
        if self.wants(topic):
            self._put((topic, None, msg, log_time_ns, 0))

    def record_serialized(
        self, topic: str, type_name: str, data: bytes, log_time_ns: int, publish_time_ns: int
    ) -> None:
        """Queue one already serialized message if its topic is recorded."""
        # Hot path (every recorded message): one membership test and an append.
        if topic in self.topics and self.error is None:
            if self._offered_qos is not None and topic not in self._asked:
                self._asked.add(topic)
                qos = self._offered_qos(topic)
                if qos is not None:
                    self._pending_qos[topic] = qos  # applied by the writer thread
            self._put((topic, type_name, data, log_time_ns, publish_time_ns))

    def _write_loop(self) -> None:
        q, w = self._queue, self._writer
        assert w is not None
        index: dict[str, int] = {}  # topic -> its position in topics / type names
        topics: list[str] = []
        type_names: list[str] = []
        while True:
            if not q:
                if self._stop:
                    return
                self._wake.wait(WRITER_PERIOD_S)
                self._wake.clear()
                continue
            self._writing = True
            batch = [q.popleft() for _ in range(len(q))]
            if self.error is not None:
                self._writing = False
                continue  # stopped by an error: discard what is still queued
            try:
                # asked before their messages were queued: in force before this batch
                for topic in list(self._pending_qos):
                    qos = self._pending_qos.pop(topic, None)
                    if qos is not None:
                        w.set_qos(topic, qos)
                if any(job[1] is None for job in batch):  # message objects (rare): first,
                    for topic, type_name, data, log, _ in batch:  # serialized one by one
                        if type_name is None:
                            w.write(topic, data, log)
                            self.messages += 1
                    batch = [job for job in batch if job[1] is not None]
                if batch:
                    # the batch as columns (one transpose in C, not a Python pass per column)
                    names, kinds, datas, log_ns, pub_ns = zip(*batch, strict=True)
                    # topics in their order of first appearance (the file's channel ids follow it)
                    for topic, type_name in dict.fromkeys(zip(names, kinds, strict=True)):
                        if topic not in index or type_names[index[topic]] != type_name:
                            index[topic] = len(topics)
                            topics.append(topic)
                            type_names.append(type_name)
                    w.write_serialized_batch(
                        topics,
                        type_names,
                        np.fromiter(map(index.__getitem__, names), np.int64, len(names)),
                        datas,
                        np.array(log_ns, dtype=np.int64),
                        np.array(pub_ns, dtype=np.int64),
                    )
                    self.messages += len(names)
            except BagError as exc:
                self.error = str(exc)
            self._writing = False
            if not self._stop:
                self._wake.wait(WRITER_PERIOD_S)  # let the batch grow: one burst per period
                self._wake.clear()

    def flush(self, timeout_s: float = 10.0) -> bool:
        """Wait until the queue is written (tests, shutdown); False on timeout."""
        end = time.monotonic() + timeout_s
        self._wake.set()
        while (
            (self._queue or self._writing) and self._thread is not None and self._thread.is_alive()
        ):
            if time.monotonic() > end:
                return False
            time.sleep(0.005)
        return True

    def status(self) -> StatusFields:
        p = self.params
        keys = [
            ("enabled", str(p.enabled).lower()),
            ("folder", os.fspath(p.folder)),
            ("messages", str(self.messages)),
            ("queued", str(len(self._queue))),
            ("queue_length", str(self._capacity)),
            ("dropped", str(self.dropped)),
        ]
        w = self._writer
        if w is not None:
            keys.append(("files", ",".join(f.name for f in list(w.files))))
            keys.append(("bytes_current_file", str(w.bytes_written)))
        if self.error is not None:
            return ERROR, f"recording stopped: {self.error}", keys
        if not p.enabled:
            return OK, "recorder off", keys
        recent_s = (time.monotonic_ns() - self._last_drop_ns) * 1e-9
        if self.dropped and recent_s < 5.0:
            return (
                WARN,
                f"recorder behind: {self.dropped} messages dropped (oldest first), "
                f"{len(self._queue)} queued",
                keys,
            )
        return OK, f"recording {len(self.topics)} topics to {p.folder}", keys

    def close(self) -> None:
        """Write what is queued, then close the file (the writer thread ends)."""
        t, self._thread = self._thread, None
        if t is not None:
            self._stop = True
            self._wake.set()
            t.join()
        w, self._writer = self._writer, None
        if w is None:
            return
        try:
            w.close()
        except BagError as exc:
            self.error = str(exc)


def _run_record(
    run_metadata: Callable[[int], Mapping[str, str]],
) -> Callable[[int], dict[str, dict[str, str]]]:
    def records(first_log_time_ns: int) -> dict[str, dict[str, str]]:
        run = dict(run_metadata(first_log_time_ns))
        return {RUN_RECORD: run} if run else {}

    return records
