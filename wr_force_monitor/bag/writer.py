"""rosbag2-compatible MCAP writer for ROS 2 messages.

What a file holds, as rosbag2's MCAP storage plugin writes it: header profile
``ros2``; one schema per message type (encoding ``ros2msg``, the complete
definition text, see :mod:`wr_force_monitor.bag.definitions`); one channel per
topic (message encoding ``cdr``, metadata ``offered_qos_profiles`` and
``topic_type_hash``); messages serialized by rclpy; log time = receive time,
publish time = header stamp. Run information goes into MCAP Metadata records.

Crash safety: the file is chunked and every finished chunk (with its message
index) is flushed to the operating system at once, so a writer killed with
SIGKILL leaves a file that :class:`~wr_force_monitor.bag.reader.BagReader`
reads up to its last complete chunk.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from functools import partial
from pathlib import Path
from types import TracebackType
from typing import IO, Any, Final, Literal

import numpy as np
import numpy.typing as npt

from wr_force_monitor import __version__
from wr_force_monitor.bag.definitions import (
    full_message_definition,
    normalize_type_name,
    type_description_hash,
    type_name_of,
)
from wr_force_monitor.bag.errors import BagError
from wr_force_monitor.bag.mcap_chunks import ChunkedMcapWriter, message_headers, message_records
from wr_force_monitor.bag.mcap_format import MESSAGE_HEADER_SIZE
from wr_force_monitor.bag.qos import DEFAULT_QOS, OfferedQos, offered_qos_profiles_yaml
from wr_force_monitor.bag.rosbag2_metadata import (
    RECORD_NAME,
    bag_metadata,
    file_entry,
    serialized_metadata,
    topic_entry,
)
from wr_force_monitor.cdr.size import trim_serialization

Compression = Literal["zstd", "lz4", "none"]
COMPRESSIONS: Final = ("lz4", "none", "zstd")
PROFILE: Final = "ros2"
MESSAGE_ENCODING: Final = "cdr"
SCHEMA_ENCODING: Final = "ros2msg"
#: Bytes of a Message record besides its data (opcode, length, channel, sequence, 2 times).
MESSAGE_RECORD_OVERHEAD: Final = 1 + 8 + 2 + 4 + 8 + 8

Opener = Callable[[Path], IO[bytes]]
#: Messages put into records per step of :meth:`BagWriter.write_blocks` (bounds the memory).
BLOCK_STEP_MESSAGES: Final = 50_000


@dataclass(frozen=True)
class MessageBlock:
    """The messages of one topic, in stamp order, for :meth:`BagWriter.write_blocks`.

    Either every message has ``size`` bytes and ``fill(out, start, stop)`` writes the
    CDR bytes of messages ``start .. stop - 1`` into the rows of ``out`` (shape
    ``(stop - start, size)``; e.g. :meth:`~wr_force_monitor.cdr.fixed_layout.FixedLayout.encode_into`),
    or ``datas`` holds each message's bytes (``size`` 0, ``fill`` None). With ``size``
    and ``fill``, ``place(buffer, dest, start, stop, head)`` may write the same bytes
    straight to ``buffer[dest[i] : dest[i] + size]`` for message ``start + i``, and row
    ``i`` of ``head`` (its Message record header, ``(stop - start, h)`` bytes) right
    before them, at ``dest[i] - h`` (e.g.
    :meth:`~wr_force_monitor.cdr.fixed_layout.FixedLayout.scatter_into`): the writer
    then uses it, with no rows in between.
    """

    topic: str
    type_name: str
    log_time_ns: npt.NDArray[np.int64]
    publish_time_ns: npt.NDArray[np.int64]
    size: int = 0
    fill: Callable[[npt.NDArray[np.uint8], int, int], None] | None = None
    datas: Sequence[bytes] = ()
    place: (
        Callable[
            [npt.NDArray[np.uint8], npt.NDArray[np.int64], int, int, npt.NDArray[np.uint8]], None
        ]
        | None
    ) = None

    def __len__(self) -> int:
        return len(self.log_time_ns)


def library_string() -> str:
    """The MCAP header's library field."""
    from mcap import __version__ as mcap_version

    return f"wr_force_monitor {__version__}; records of mcap-python {mcap_version}"


class BagWriteError(BagError):
    """Writing to the file failed at the operating system (disk full, I/O error)."""

    def __init__(self, message: str, errno: int | None) -> None:
        super().__init__(message)
        self.errno = errno


def _open_for_writing(path: Path) -> IO[bytes]:
    return open(path, "wb")


class _ChunkFlushingStream:
    """Counts what the MCAP writer hands on; flushes (and fsyncs if asked) after every chunk."""

    def __init__(self, raw: IO[bytes], fsync: bool = False) -> None:
        self.raw = raw
        self.fsync = fsync and hasattr(raw, "fileno")
        self.position = 0
        self.flushed_position = 0

    def write(self, data: bytes | bytearray | memoryview) -> int:
        written = self.raw.write(data)
        self.position += len(data)
        return written if written is not None else len(data)

    def tell(self) -> int:
        return self.position

    def flush(self) -> None:
        self.raw.flush()
        if self.fsync:
            os.fsync(self.raw.fileno())
        self.flushed_position = self.position


def _header_stamp_ns(msg: Any) -> int | None:
    header = getattr(msg, "header", None)
    stamp = getattr(header, "stamp", None)
    if stamp is None:
        return None
    return int(stamp.sec) * 1_000_000_000 + int(stamp.nanosec)


def _place(
    buffer: npt.NDArray[np.uint8],
    dest: npt.NDArray[np.int64],
    b: MessageBlock,
    channel_id: int,
    first_sequence: int,
    log: npt.NDArray[np.uint64],
    pub: npt.NDArray[np.uint64],
    r0: int,
    r1: int,
) -> None:
    """The Message records of messages ``r0 .. r1 - 1`` of a block, into ``buffer`` at
    offsets ``dest`` (ascending)."""
    fill = b.fill
    if fill is None:
        datas = b.datas[r0:r1]
        sizes = [len(d) for d in datas]
        seq = np.arange(first_sequence, first_sequence + len(datas), dtype=np.uint32)
        raw = message_headers(channel_id, seq, log, pub, sizes).tobytes()
        h, view = MESSAGE_HEADER_SIZE, memoryview(buffer)  # type: ignore[arg-type]
        for i, (at, d) in enumerate(zip(dest.tolist(), datas, strict=True)):
            view[at : at + h] = raw[i * h : (i + 1) * h]
            view[at + h : at + h + len(d)] = d
        return
    if b.place is not None:  # the records' headers and the messages, put in place
        seq = np.arange(first_sequence, first_sequence + (r1 - r0), dtype=np.uint32)
        headers = message_headers(channel_id, seq, log, pub, b.size)
        head = headers.view(np.uint8).reshape(r1 - r0, MESSAGE_HEADER_SIZE)
        b.place(buffer, dest + MESSAGE_HEADER_SIZE, r0, r1, head)
        return
    rows = message_records(
        channel_id, first_sequence, log, pub, b.size, lambda out: fill(out, r0, r1)
    )
    scatter_rows(buffer, dest, rows)


def scatter_rows(
    buffer: npt.NDArray[np.uint8], dest: npt.NDArray[np.int64], rows: npt.NDArray[np.uint8]
) -> None:
    """``buffer[dest[i] : dest[i] + w] = rows[i]`` for every row ``i`` (``dest`` ascending,
    rows not overlapping): one numpy assignment, ``buffer`` seen as one ``w``-byte item
    starting at every byte and each row one such item (a copy per row inside numpy,
    however irregular the spacing)."""
    m, w = rows.shape
    if m == 0:
        return
    if int(dest[0]) < 0 or int(dest[-1]) + w > buffer.shape[0]:
        raise ValueError(
            f"scatter_rows: rows at {int(dest[0])} .. {int(dest[-1]) + w} "
            f"outside the buffer of {buffer.shape[0]} bytes"
        )
    if m > 1 and int(np.diff(dest).min()) < w:
        raise ValueError(f"scatter_rows: destinations closer than the row width {w}")
    item = np.dtype((np.void, w))
    items: npt.NDArray[np.void] = np.ndarray(
        (buffer.shape[0] - w + 1,), dtype=item, buffer=buffer, strides=(1,)
    )
    items[dest] = np.ascontiguousarray(rows).view(item).reshape(m)


class BagWriter:
    """Write one MCAP file; see the module docstring for what it contains.

    ``target`` is a path or an already open binary stream (``IO[bytes]``, e.g.
    ``BytesIO``; it is left open). ``opener`` opens a path (tests inject fakes).
    ``qos`` gives the offered QoS per topic (default: rclpy's default profile).
    """

    def __init__(
        self,
        target: str | os.PathLike[str] | IO[bytes],
        compression: str = "zstd",
        chunk_size: int = 1024 * 1024,
        metadata: Mapping[str, Mapping[str, str]] | None = None,
        *,
        qos: Mapping[str, OfferedQos] | None = None,
        opener: Opener | None = None,
        fsync: bool = False,
    ) -> None:
        if compression not in COMPRESSIONS:
            raise BagError(
                f"compression {compression!r} is not one of {', '.join(sorted(COMPRESSIONS))}"
            )
        if not isinstance(chunk_size, int) or chunk_size <= 0:
            raise BagError(f"chunk_size {chunk_size!r} must be a positive number of bytes")
        self.compression = compression
        self._qos: dict[str, OfferedQos] = dict(qos or {})
        self._fsync = fsync
        self._owns_stream = not hasattr(target, "write")
        if self._owns_stream:
            self.path: Path | None = Path(target)  # type: ignore[arg-type]
            self.name = str(self.path)
            try:
                raw = (opener or _open_for_writing)(self.path)
            except OSError as exc:
                raise BagWriteError(
                    f"cannot create recording {self.name}: {exc.strerror or exc}", exc.errno
                ) from exc
        else:
            self.path = None
            raw = target  # type: ignore[assignment]
            self.name = str(getattr(raw, "name", "<stream>"))
        self._stream = _ChunkFlushingStream(raw, fsync)
        self._writer = ChunkedMcapWriter(
            self._stream,  # type: ignore[arg-type]
            chunk_size=chunk_size,
            compression=compression,
        )
        self._schemas: dict[str, int] = {}
        self._channels: dict[str, tuple[int, str]] = {}
        self._sequence: dict[int, int] = {}
        self._closed = False
        self._failed = False
        self.message_count = 0
        self._start_ns: int | None = None
        self._end_ns: int | None = None
        self._channel_meta: dict[str, dict[str, str]] = {}
        self._guard(lambda: self._writer.start(profile=PROFILE, library=library_string()))
        # rosbag2 reads the QoS strings by the version in this record; say "9" from the start
        # so that a file cut short is understood too. close() writes the complete record.
        self._write_rosbag2_record()
        for name, data in (metadata or {}).items():
            self.add_metadata(name, dict(data))

    # -- error handling --------------------------------------------------------
    def _guard(self, action: Callable[[], object]) -> None:
        if self._closed:
            raise BagError(f"recording {self.name} is closed")
        if self._failed:
            raise BagError(f"recording {self.name} failed earlier and takes no more data")
        try:
            action()
            if self._stream.position != self._stream.flushed_position:
                self._stream.flush()
        except OSError as exc:
            self._failed = True
            raise BagWriteError(
                f"writing recording {self.name} failed: {exc.strerror or exc}", exc.errno
            ) from exc

    # -- topics ------------------------------------------------------------------
    def set_qos(self, topic: str, qos: OfferedQos) -> None:
        """The offered QoS written when ``topic`` is registered (no effect once it is)."""
        if topic not in self._channels:
            self._qos[topic] = qos

    def register_topic(
        self,
        topic: str,
        type_name: str,
        qos: OfferedQos | None = None,
        *,
        channel_metadata: Mapping[str, str] | None = None,
        schema_definition: str | None = None,
    ) -> int:
        """Declare a topic (done automatically by the first write). Returns the channel id.

        ``channel_metadata`` (offered QoS, type hash) and ``schema_definition`` (the
        ros2msg text) replace what would be derived from the installed message
        packages, verbatim: used when copying a recording, so nothing is re-derived
        and types this machine does not have are copied too.
        """
        known = self._channels.get(topic)
        if known is not None and known[1] == type_name:
            return known[0]  # known under this (normalized) name: the hot path of batches
        type_name = normalize_type_name(type_name)
        if known is not None:
            if known[1] != type_name:
                raise BagError(
                    f"topic {topic!r} is recorded as {known[1]}; cannot also write {type_name}"
                )
            return known[0]
        if not topic.startswith("/"):
            raise BagError(f"topic {topic!r} must be a fully qualified name starting with '/'")
        if qos is not None:
            self._qos[topic] = qos
        definition = (
            full_message_definition(type_name) if schema_definition is None else schema_definition
        ).encode()
        ids: list[int] = []

        def register() -> None:
            schema_id = self._schemas.get(type_name)
            if schema_id is None:
                schema_id = self._writer.register_schema(type_name, SCHEMA_ENCODING, definition)
                self._schemas[type_name] = schema_id
            channel_meta = (
                dict(channel_metadata)
                if channel_metadata is not None
                else {
                    "offered_qos_profiles": offered_qos_profiles_yaml(
                        (self._qos.get(topic, DEFAULT_QOS),)
                    ),
                    "topic_type_hash": type_description_hash(type_name),
                }
            )
            ids.append(
                self._writer.register_channel(topic, MESSAGE_ENCODING, schema_id, channel_meta)
            )
            self._channel_meta[topic] = channel_meta

        self._guard(register)
        self._channels[topic] = (ids[0], type_name)
        return ids[0]

    def topics(self) -> dict[str, str]:
        """Topic -> type name of what was written so far."""
        return {topic: type_name for topic, (_, type_name) in self._channels.items()}

    # -- data ------------------------------------------------------------------
    def write(
        self, topic: str, msg: Any, log_time_ns: int, publish_time_ns: int | None = None
    ) -> None:
        """Serialize and write one message. publish time defaults to the header stamp."""
        from rclpy.serialization import serialize_message

        type_name = type_name_of(msg)
        if publish_time_ns is None:
            stamp = _header_stamp_ns(msg)
            publish_time_ns = log_time_ns if stamp is None else stamp
        data = trim_serialization(serialize_message(msg), msg)
        self.write_serialized(topic, type_name, data, log_time_ns, publish_time_ns)

    def write_serialized(
        self,
        topic: str,
        type_name: str,
        data: bytes,
        log_time_ns: int,
        publish_time_ns: int | None = None,
    ) -> None:
        """Write one already CDR-serialized message."""
        if publish_time_ns is None:
            publish_time_ns = log_time_ns
        for label, value in (("log_time_ns", log_time_ns), ("publish_time_ns", publish_time_ns)):
            if not 0 <= value < 2**64:
                raise BagError(
                    f"{label} = {value} on topic {topic!r} must be within 0 .. 2^64-1 ns"
                )
        known = self._channels.get(topic)
        if known is not None and known[1] == type_name:
            channel_id = known[0]
        else:
            channel_id = self.register_topic(topic, type_name)
        sequence = self._sequence.get(channel_id, 0) + 1
        self._sequence[channel_id] = sequence
        self._guard(
            lambda: self._writer.add_message(
                channel_id, int(log_time_ns), data, int(publish_time_ns), sequence
            )
        )
        self.message_count += 1
        if self._start_ns is None or log_time_ns < self._start_ns:
            self._start_ns = log_time_ns
        if self._end_ns is None or log_time_ns > self._end_ns:
            self._end_ns = log_time_ns

    def write_serialized_batch(
        self,
        topics: Sequence[str],
        type_names: Sequence[str],
        topic_index: npt.ArrayLike,
        datas: Sequence[bytes],
        log_times_ns: npt.ArrayLike,
        publish_times_ns: npt.ArrayLike | None = None,
    ) -> None:
        """Write many already CDR-serialized messages, in the given order, in one call.

        Message ``j`` goes to ``topics[topic_index[j]]`` (type ``type_names[...]``)
        with ``datas[j]`` and the log / publish time ``log_times_ns[j]`` /
        ``publish_times_ns[j]`` (default: the log time). Equivalent to one
        :meth:`write_serialized` per message, without the per-message cost.
        """
        if len(topics) != len(type_names):
            raise BagError(
                f"write_serialized_batch: {len(topics)} topics but {len(type_names)} type names"
            )
        n = len(datas)
        index = np.asarray(topic_index)
        log = np.asarray(log_times_ns)
        pub = log if publish_times_ns is None else np.asarray(publish_times_ns)
        for label, arr in (
            ("topic_index", index),
            ("log_times_ns", log),
            ("publish_times_ns", pub),
        ):
            if arr.shape != (n,):
                raise BagError(
                    f"write_serialized_batch: {label} has shape {arr.shape}; "
                    f"expected ({n},), one per message"
                )
            if n and arr.dtype.kind not in "iu":
                raise BagError(
                    f"write_serialized_batch: {label} must hold integers, not {arr.dtype}"
                )
        if n == 0:
            return
        if int(index.min()) < 0 or int(index.max()) >= len(topics):
            raise BagError(
                f"write_serialized_batch: topic_index must lie within 0 .. {len(topics) - 1}"
            )
        for label, arr in (("log_times_ns", log), ("publish_times_ns", pub)):
            lo, hi = int(arr.min()), int(arr.max())
            if lo < 0 or hi >= 2**64:
                bad = lo if lo < 0 else hi
                raise BagError(
                    f"write_serialized_batch: {label} = {bad} must be within 0 .. 2^64-1 ns"
                )
        ids = np.array(
            [self.register_topic(t, ty) for t, ty in zip(topics, type_names, strict=True)],
            dtype=np.uint16,
        )
        channel_ids = ids[index]
        # sequence numbers per channel, counting on from the last one written: the rank of
        # each message among its topic's in this batch (a stable sort, no loop per topic)
        counts = np.bincount(index, minlength=len(topics))
        firsts = np.array([self._sequence.get(int(cid), 0) for cid in ids], dtype=np.int64)
        order = np.argsort(index, kind="stable")
        group_start = np.cumsum(counts) - counts
        rank = np.empty(n, dtype=np.int64)
        rank[order] = np.arange(n) - group_start[index[order]]
        sequences = (firsts[index] + rank + 1).astype(np.uint32)
        for k in np.flatnonzero(counts).tolist():
            self._sequence[int(ids[k])] = int(firsts[k] + counts[k])
        log_u = log.astype(np.uint64)
        pub_u = pub.astype(np.uint64)
        self._guard(lambda: self._writer.add_messages(channel_ids, sequences, log_u, pub_u, datas))
        self.message_count += n
        lo, hi = int(log.min()), int(log.max())
        self._start_ns = lo if self._start_ns is None else min(self._start_ns, lo)
        self._end_ns = hi if self._end_ns is None else max(self._end_ns, hi)

    def write_blocks(
        self,
        blocks: Sequence[MessageBlock],
        order: npt.ArrayLike,
        *,
        progress: Callable[[int], None] | None = None,
    ) -> None:
        """Write the messages of ``blocks`` interleaved: message ``j`` is the next
        unwritten message of ``blocks[order[j]]`` (so ``order`` holds each block's index
        as often as it has messages). The file equals one :meth:`write_serialized` per
        message in that order, byte for byte, at a fraction of the cost: the records of
        fixed-size messages are packed with numpy, rows of a block at a time, and only
        cut per message where the chunks join them. ``progress(done)`` after each step.
        """
        order = np.asarray(order)
        n = len(order)
        if order.ndim != 1 or (n and order.dtype.kind not in "iu"):
            raise BagError("write_blocks: order must be a 1-d array of block indexes")
        if n and (int(order.min()) < 0 or int(order.max()) >= len(blocks)):
            raise BagError(f"write_blocks: order must lie within 0 .. {len(blocks) - 1}")
        counts = np.bincount(order, minlength=len(blocks)) if n else np.zeros(len(blocks))
        for k, b in enumerate(blocks):
            if int(counts[k]) != len(b):
                raise BagError(
                    f"write_blocks: {b.topic}: {len(b)} messages, but order names it "
                    f"{int(counts[k])} times"
                )
            if (b.fill is None) == (b.size > 0) or (b.fill is None and len(b.datas) != len(b)):
                raise BagError(f"write_blocks: {b.topic}: give either size and fill, or datas")
            if b.place is not None and b.fill is None:
                raise BagError(f"write_blocks: {b.topic}: place needs size and fill")
            if len(b.publish_time_ns) != len(b):
                raise BagError(f"write_blocks: {b.topic}: one publish time per message")
            for label, arr in (("log", b.log_time_ns), ("publish", b.publish_time_ns)):
                if len(arr) and (int(arr.min()) < 0 or int(arr.max()) >= 2**64):
                    raise BagError(
                        f"write_blocks: {b.topic}: {label} times must be within 0 .. 2^64-1 ns"
                    )
        if len({b.topic for b in blocks}) != len(blocks):
            raise BagError("write_blocks: one block per topic")
        if n == 0:
            return
        ids = [self.register_topic(b.topic, b.type_name) for b in blocks]
        first_seq = [self._sequence.get(cid, 0) + 1 for cid in ids]
        done = [0] * len(blocks)  # messages of each block written so far
        data_sizes = [
            np.full(len(b), b.size, dtype=np.int64)
            if b.fill is not None
            else np.fromiter(map(len, b.datas), dtype=np.int64, count=len(b))
            for b in blocks
        ]
        spare = np.empty(0, dtype=np.uint8)
        for j0 in range(0, n, BLOCK_STEP_MESSAGES):
            step = order[j0 : j0 + BLOCK_STEP_MESSAGES]
            sizes = np.empty(len(step), dtype=np.int64)
            channel_ids = np.empty(len(step), dtype=np.uint16)
            log_times = np.empty(len(step), dtype=np.uint64)
            where = [(k, np.flatnonzero(step == k)) for k in np.unique(step).tolist()]
            for k, at in where:
                sizes[at] = MESSAGE_HEADER_SIZE + data_sizes[k][done[k] : done[k] + len(at)]
                channel_ids[at] = ids[k]
                log_times[at] = blocks[k].log_time_ns[done[k] : done[k] + len(at)]
            starts = np.cumsum(sizes) - sizes  # of each record in the step's buffer
            need = int(sizes.sum())
            if spare.shape[0] < need:  # one buffer for every step (its pages mapped once)
                spare = np.empty(need, dtype=np.uint8)
            buffer = spare[:need]  # every byte of it is written below
            for k, at in where:
                b, r0 = blocks[k], done[k]
                r1 = done[k] = r0 + len(at)
                log = b.log_time_ns[r0:r1].astype(np.uint64)
                pub = b.publish_time_ns[r0:r1].astype(np.uint64)
                _place(buffer, starts[at], b, ids[k], first_seq[k] + r0, log, pub, r0, r1)
            add = partial(
                self._writer.add_record_buffer, buffer.data, sizes, channel_ids, log_times
            )
            self._guard(add)
            if progress is not None:
                progress(min(j0 + BLOCK_STEP_MESSAGES, n))
        for k, cid in enumerate(ids):
            self._sequence[cid] = first_seq[k] - 1 + len(blocks[k])
        self.message_count += n
        lo = min(int(b.log_time_ns.min()) for b in blocks if len(b))
        hi = max(int(b.log_time_ns.max()) for b in blocks if len(b))
        self._start_ns = lo if self._start_ns is None else min(self._start_ns, lo)
        self._end_ns = hi if self._end_ns is None else max(self._end_ns, hi)

    def add_metadata(self, name: str, data: Mapping[str, str]) -> None:
        """Write an MCAP Metadata record (name + string map), e.g. the scenario of a run."""
        if not isinstance(name, str) or not name:
            raise BagError(f"metadata name {name!r} must be a non-empty string")
        for key, value in data.items():
            if not isinstance(key, str) or not isinstance(value, str):
                raise BagError(f"metadata {name!r}: entry {key!r}: {value!r} must map str to str")
        self._guard(lambda: self._writer.add_metadata(name, dict(data)))

    def _write_rosbag2_record(self) -> None:
        entries = [
            topic_entry(
                topic,
                type_name,
                self._sequence.get(channel_id, 0),
                self._channel_meta.get(topic, {}),
            )
            for topic, (channel_id, type_name) in sorted(self._channels.items())
        ]
        name = self.path.name if self.path is not None else ""
        files = [file_entry(name, self._start_ns, self._end_ns, self.message_count)]
        content = bag_metadata(entries, files, self._start_ns, self._end_ns)
        self._guard(lambda: self._writer.add_metadata(RECORD_NAME, serialized_metadata(content)))

    @property
    def bytes_written(self) -> int:
        """Approximate file size so far (file bytes plus the open chunk, uncompressed)."""
        return self._stream.position + self._writer.open_chunk_bytes

    @property
    def closed(self) -> bool:
        return self._closed

    def close(self) -> None:
        """Finish the file (summary, footer) and close it if this writer opened it."""
        if self._closed:
            return
        try:
            if not self._failed:
                self._write_rosbag2_record()
                self._guard(self._writer.finish)
        finally:
            self._closed = True
            if self._owns_stream:
                try:
                    self._stream.raw.close()
                except OSError as exc:
                    if not self._failed:
                        self._failed = True
                        raise BagWriteError(
                            f"closing recording {self.name} failed: {exc.strerror or exc}",
                            exc.errno,
                        ) from exc

    def __enter__(self) -> BagWriter:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()
