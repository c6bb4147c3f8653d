"""Reading rosbag2-style MCAP files, including ones cut short by a crash.

A complete file (ending in the MCAP magic, with a summary) is read through its
chunk index. A file without a valid end - the writer was killed or lost power -
is read by a streaming pass that stops cleanly at the first incomplete record;
:attr:`BagReader.recovered` is then True and
:attr:`BagReader.recovered_message_count` tells how many messages were saved.
"""

from __future__ import annotations

import io
import os
import struct
import zlib
from collections.abc import Iterable, Iterator
from pathlib import Path
from types import TracebackType
from typing import IO, Any, NamedTuple

from mcap.exceptions import McapError
from mcap.reader import SeekingReader
from mcap.records import Channel, Message, Metadata, Schema
from mcap.stream_reader import StreamReader

from wr_force_monitor.bag.definitions import message_class
from wr_force_monitor.bag.errors import BagError
from wr_force_monitor.bag.mcap_format import MAGIC

#: Metadata record rosbag2's MCAP plugin keeps its own bag metadata in (not run information).
ROSBAG2_RECORD = "rosbag2"


class BagMessage(NamedTuple):
    """One recorded message: deserialized (``msg``) and as stored (``data``, CDR)."""

    topic: str
    type_name: str
    msg: Any
    data: bytes
    log_time_ns: int
    publish_time_ns: int


class TopicInfo(NamedTuple):
    topic: str
    type_name: str
    message_count: int
    metadata: dict[str, str]


# What a cut-off or damaged stream raises inside the mcap package and the decompressors.
_TRUNCATION_ERRORS: tuple[type[BaseException], ...] = (
    McapError,
    EOFError,
    struct.error,
    ValueError,
    RuntimeError,
    zlib.error,
)


def _check_magic(stream: IO[bytes], name: str) -> None:
    stream.seek(0)
    head = stream.read(len(MAGIC))
    if head != MAGIC:
        raise BagError(f"{name} is not an MCAP file (it does not start with the MCAP magic)")


def _has_valid_end(stream: IO[bytes]) -> bool:
    size = stream.seek(0, io.SEEK_END)
    if size < 2 * len(MAGIC) + 9:
        return False
    stream.seek(size - len(MAGIC))
    return stream.read(len(MAGIC)) == MAGIC


class BagReader:
    """Read an MCAP recording. Use as a context manager or call :meth:`close`."""

    def __init__(self, source: str | os.PathLike[str] | IO[bytes]) -> None:
        self._owns_stream = not hasattr(source, "read")
        if self._owns_stream:
            self.path: Path | None = Path(source)  # type: ignore[arg-type]
            self.name = str(self.path)
            if not self.path.exists():
                raise BagError(f"recording {self.name} does not exist")
            if self.path.is_dir():
                raise BagError(f"recording {self.name} is a directory; give the .mcap file")
            try:
                self._stream: IO[bytes] = open(self.path, "rb")  # noqa: SIM115 - closed in close()
            except OSError as exc:
                raise BagError(f"cannot open recording {self.name}: {exc.strerror}") from exc
        else:
            self.path = None
            self._stream = source  # type: ignore[assignment]
            self.name = str(getattr(source, "name", "<stream>"))
        try:
            _check_magic(self._stream, self.name)
            self._schemas: dict[int, Schema] = {}
            self._channels: dict[int, Channel] = {}
            self._metadata: dict[str, dict[str, str]] = {}
            self._counts: dict[int, int] = {}
            self.profile = ""
            self.library = ""
            self.has_header = False  # False: nothing after the magic (cut before the header)
            self.recovered = False
            self.recovered_message_count = 0
            self.start_time_ns: int | None = None
            self.end_time_ns: int | None = None
            if not (_has_valid_end(self._stream) and self._read_summary()):
                self.recovered = True
                self._scan_stream()
        except BaseException:
            self.close()
            raise

    # -- opening -----------------------------------------------------------------
    def _read_summary(self) -> bool:
        try:
            self._stream.seek(0)
            reader = SeekingReader(self._stream)
            header = reader.get_header()
            summary = reader.get_summary()
            if summary is None or summary.statistics is None:
                return False
            self.profile, self.library = header.profile, header.library
            self.has_header = True
            self._schemas = dict(summary.schemas)
            self._channels = dict(summary.channels)
            stats = summary.statistics
            self._counts = {cid: stats.channel_message_counts.get(cid, 0) for cid in self._channels}
            if stats.message_count:
                self.start_time_ns = stats.message_start_time
                self.end_time_ns = stats.message_end_time
            for record in reader.iter_metadata():
                self._metadata[record.name] = dict(record.metadata)
        except _TRUNCATION_ERRORS:
            self._schemas, self._channels, self._metadata, self._counts = {}, {}, {}, {}
            return False
        return True

    def _stream_records(self) -> Iterator[Any]:
        """Records of a linear pass; stops silently where the file is cut off."""
        self._stream.seek(0)
        records = StreamReader(self._stream, skip_magic=False).records
        while True:
            try:
                record = next(records)
            except StopIteration:
                return
            except _TRUNCATION_ERRORS:
                return
            yield record

    def _scan_stream(self) -> None:
        count = 0
        for record in self._stream_records():
            if isinstance(record, Schema):
                self._schemas[record.id] = record
            elif isinstance(record, Channel):
                self._channels[record.id] = record
                self._counts.setdefault(record.id, 0)
            elif isinstance(record, Metadata):
                self._metadata[record.name] = dict(record.metadata)
            elif isinstance(record, Message):
                count += 1
                self._counts[record.channel_id] = self._counts.get(record.channel_id, 0) + 1
                t = record.log_time
                self.start_time_ns = t if self.start_time_ns is None else min(self.start_time_ns, t)
                self.end_time_ns = t if self.end_time_ns is None else max(self.end_time_ns, t)
            elif type(record).__name__ == "Header":
                self.profile, self.library = record.profile, record.library
                self.has_header = True
        self.recovered_message_count = count

    # -- queries -------------------------------------------------------------------
    def _type_of(self, channel: Channel) -> str:
        schema = self._schemas.get(channel.schema_id)
        return schema.name if schema is not None else ""

    def topics(self) -> dict[str, str]:
        """Topic -> type name (``sensor_msgs/msg/Imu``)."""
        return {c.topic: self._type_of(c) for c in self._channels.values()}

    def topic_infos(self) -> list[TopicInfo]:
        """Per topic: type, message count, channel metadata (sorted by topic)."""
        infos = [
            TopicInfo(c.topic, self._type_of(c), self._counts.get(c.id, 0), dict(c.metadata))
            for c in self._channels.values()
        ]
        return sorted(infos, key=lambda info: info.topic)

    def schema_text(self, type_name: str) -> str:
        """The stored message definition of a type."""
        for schema in self._schemas.values():
            if schema.name == type_name:
                return schema.data.decode()
        raise BagError(f"{self.name} holds no schema for {type_name!r}")

    def metadata(self, *, include_rosbag2: bool = False) -> dict[str, dict[str, str]]:
        """The MCAP Metadata records: name -> key/value map.

        rosbag2's own ``rosbag2`` record (its serialized bag metadata) is left out
        unless ``include_rosbag2``.
        """
        return {
            name: dict(data)
            for name, data in self._metadata.items()
            if include_rosbag2 or name != ROSBAG2_RECORD
        }

    @property
    def message_count(self) -> int:
        return sum(self._counts.values())

    def _selected_channels(self, topics: Iterable[str] | None) -> set[int]:
        if topics is None:
            return set(self._channels)
        wanted = set(topics)
        known = {c.topic for c in self._channels.values()}
        missing = sorted(wanted - known)
        if missing:
            raise BagError(
                f"{self.name} has no topic {', '.join(missing)} "
                f"(topics: {', '.join(sorted(known)) or 'none'})"
            )
        return {cid for cid, c in self._channels.items() if c.topic in wanted}

    def raw_messages(
        self, topics: Iterable[str] | None = None
    ) -> Iterator[tuple[Channel, Message]]:
        """(channel, message record) pairs: log-time order (indexed) or file order (recovered)."""
        selected = self._selected_channels(topics)
        if not self.recovered:
            wanted_topics = [self._channels[cid].topic for cid in selected]
            self._stream.seek(0)
            reader = SeekingReader(self._stream)
            for _, channel, message in reader.iter_messages(topics=wanted_topics):
                yield channel, message
            return
        channels: dict[int, Channel] = {}
        for record in self._stream_records():
            if isinstance(record, Channel):
                channels[record.id] = record
            elif isinstance(record, Message) and record.channel_id in selected:
                channel = channels.get(record.channel_id) or self._channels[record.channel_id]
                yield channel, record

    def messages(
        self, topics: Iterable[str] | None = None, *, deserialize: bool = True
    ) -> Iterator[BagMessage]:
        """The messages of the chosen topics (all when None), deserialized by rclpy."""
        from rclpy.serialization import deserialize_message

        classes: dict[str, Any] = {}
        for channel, record in self.raw_messages(topics):
            type_name = self._type_of(channel)
            msg: Any = None
            if deserialize:
                cls = classes.get(type_name)
                if cls is None:
                    try:
                        cls = message_class(type_name)
                    except BagError as exc:
                        raise BagError(f"{self.name}: topic {channel.topic!r}: {exc}") from exc
                    classes[type_name] = cls
                try:
                    msg = deserialize_message(record.data, cls)
                except RuntimeError as exc:  # rclpy's RMWError for data that is not this type
                    raise BagError(
                        f"{self.name}: topic {channel.topic!r}: a {type_name} message at log "
                        f"time {record.log_time} cannot be deserialized ({exc})"
                    ) from exc
            yield BagMessage(
                channel.topic,
                type_name,
                msg,
                bytes(record.data),
                record.log_time,
                record.publish_time,
            )

    # -- lifetime ------------------------------------------------------------------
    def close(self) -> None:
        if self._owns_stream and hasattr(self, "_stream"):
            self._stream.close()

    def __enter__(self) -> BagReader:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()
