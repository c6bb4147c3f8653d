"""Recording in a series of files: a new file when one grows too large or too long.

File names are ``<prefix>_<YYYYmmdd-HHMMSS>_<index>.mcap``; the time is the UTC
log time of the file's first message (no clock is read here), the index counts
files from 0. Each file repeats the run metadata and is a complete MCAP file on
its own. An operating-system error (disk full, I/O error) closes what can be
closed and raises :class:`BagError` once; the recorder then refuses further
data (``failed``), so the node can report it and keep computing.
"""

from __future__ import annotations

import contextlib
import datetime as dt
import os
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from types import TracebackType
from typing import Any

import numpy as np
import numpy.typing as npt

from wr_force_monitor.bag.errors import BagError
from wr_force_monitor.bag.qos import OfferedQos
from wr_force_monitor.bag.rosbag2_metadata import write_rosbag2_metadata
from wr_force_monitor.bag.writer import BagWriteError, BagWriter, Opener


def file_name(prefix: str, first_log_time_ns: int, index: int) -> str:
    stamp = dt.datetime.fromtimestamp(first_log_time_ns / 1e9, tz=dt.UTC)
    return f"{prefix}_{stamp:%Y%m%d-%H%M%S}_{index}.mcap"


class RotatingBagWriter:
    """Like :class:`BagWriter`, over many files. 0 disables a rotation limit."""

    def __init__(
        self,
        folder: str | os.PathLike[str],
        prefix: str = "wr_force_monitor",
        compression: str = "zstd",
        chunk_size: int = 1024 * 1024,
        max_file_size_bytes: int = 0,
        max_duration_s: float = 0.0,
        metadata: Mapping[str, Mapping[str, str]] | None = None,
        *,
        qos: Mapping[str, OfferedQos] | None = None,
        opener: Opener | None = None,
        write_metadata_yaml: bool = True,
        fsync: bool = False,
        file_metadata: Callable[[int], Mapping[str, Mapping[str, str]]] | None = None,
    ) -> None:
        """``file_metadata(first log time)``: metadata records of each new file beyond
        ``metadata`` (e.g. where the vehicle was when the file began)."""
        if max_file_size_bytes < 0:
            raise BagError(f"max_file_size_bytes = {max_file_size_bytes} must be >= 0")
        if max_duration_s < 0:
            raise BagError(f"max_duration_s = {max_duration_s} must be >= 0")
        if not prefix or "/" in prefix:
            raise BagError(f"file prefix {prefix!r} must be a non-empty name without '/'")
        self.folder = Path(folder)
        self.prefix = prefix
        self.compression = compression
        self.chunk_size = chunk_size
        self.max_file_size_bytes = max_file_size_bytes
        self.max_duration_ns = round(max_duration_s * 1e9)
        self.metadata = {k: dict(v) for k, v in (metadata or {}).items()}
        self._qos: dict[str, OfferedQos] = dict(qos or {})
        self._opener = opener
        self._fsync = fsync
        self._file_metadata = file_metadata
        self._write_metadata_yaml = write_metadata_yaml and opener is None
        self.files: list[Path] = []
        self._writer: BagWriter | None = None
        self._file_start_ns = 0
        self.failed = False
        self.closed = False
        try:
            self.folder.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise BagError(f"cannot create recording folder {self.folder}: {exc.strerror}") from exc

    def set_qos(self, topic: str, qos: OfferedQos) -> None:
        """The QoS recorded for ``topic`` from its next registration in a file on (a topic
        already registered in the current file keeps its channel)."""
        self._qos[topic] = qos
        if self._writer is not None:
            self._writer.set_qos(topic, qos)

    def register_topic(self, topic: str, type_name: str, qos: OfferedQos | None = None) -> None:
        if qos is not None:
            self._qos[topic] = qos
        if self._writer is not None:
            self._writer.register_topic(topic, type_name, qos)

    # -- rotation ----------------------------------------------------------------
    def _needs_new_file(self, log_time_ns: int) -> bool:
        writer = self._writer
        if writer is None:
            return True
        if self.max_file_size_bytes and writer.bytes_written >= self.max_file_size_bytes:
            return True
        elapsed_ns = log_time_ns - self._file_start_ns
        return bool(self.max_duration_ns and elapsed_ns >= self.max_duration_ns)

    def _current(self, log_time_ns: int) -> BagWriter:
        if self._writer is None or self._needs_new_file(log_time_ns):
            return self._open_next(log_time_ns)
        return self._writer

    def _open_next(self, log_time_ns: int) -> BagWriter:
        self._close_current()
        path = self.folder / file_name(self.prefix, log_time_ns, len(self.files))
        metadata = dict(self.metadata)
        if self._file_metadata is not None:
            metadata.update({k: dict(v) for k, v in self._file_metadata(log_time_ns).items()})
        writer = BagWriter(
            path,
            compression=self.compression,
            chunk_size=self.chunk_size,
            metadata=metadata,
            qos=self._qos,
            opener=self._opener,
            fsync=self._fsync,
        )
        self.files.append(path)
        self._writer = writer
        self._file_start_ns = log_time_ns
        return writer

    def _close_current(self) -> None:
        writer, self._writer = self._writer, None
        if writer is not None:
            writer.close()

    def _fail(self, exc: BagWriteError) -> BagError:
        self.failed = True
        with contextlib.suppress(BagError):  # already failing: the first error is reported
            self._close_current()
        written = ", ".join(p.name for p in self.files) or "none"
        return BagError(f"recording to {self.folder} stopped: {exc} (files: {written})")

    def _checked(self) -> None:
        if self.closed:
            raise BagError(f"recorder for {self.folder} is closed")
        if self.failed:
            raise BagError(f"recorder for {self.folder} stopped after an earlier write error")

    # -- data ------------------------------------------------------------------
    def write(
        self, topic: str, msg: Any, log_time_ns: int, publish_time_ns: int | None = None
    ) -> None:
        self._checked()
        try:
            self._current(log_time_ns).write(topic, msg, log_time_ns, publish_time_ns)
        except BagWriteError as exc:
            raise self._fail(exc) from exc

    def write_serialized(
        self,
        topic: str,
        type_name: str,
        data: bytes,
        log_time_ns: int,
        publish_time_ns: int | None = None,
    ) -> None:
        self._checked()
        try:
            self._current(log_time_ns).write_serialized(
                topic, type_name, data, log_time_ns, publish_time_ns
            )
        except BagWriteError as exc:
            raise self._fail(exc) from exc

    def write_serialized_batch(
        self,
        topics: Sequence[str],
        type_names: Sequence[str],
        topic_index: npt.ArrayLike,
        datas: Sequence[bytes],
        log_times_ns: npt.ArrayLike,
        publish_times_ns: npt.ArrayLike | None = None,
    ) -> None:
        """:meth:`BagWriter.write_serialized_batch` into the current file; the rotation
        limits are checked once per batch (at its first log time)."""
        self._checked()
        if len(datas) == 0:
            return
        first = int(np.min(np.asarray(log_times_ns)))
        try:
            self._current(first).write_serialized_batch(
                topics, type_names, topic_index, datas, log_times_ns, publish_times_ns
            )
        except BagWriteError as exc:
            raise self._fail(exc) from exc

    @property
    def bytes_written(self) -> int:
        return 0 if self._writer is None else self._writer.bytes_written

    def close(self) -> None:
        """Close the current file and write the folder's metadata.yaml for this session's files.

        An earlier session's metadata.yaml in the same folder is replaced (its .mcap files
        stay, unlisted); give each session its own folder to keep them all playable.
        """
        if self.closed:
            return
        self.closed = True
        if self.failed:
            return
        try:
            self._close_current()
        except BagWriteError as exc:
            raise self._fail(exc) from exc
        if self._write_metadata_yaml and self.files:
            write_rosbag2_metadata(self.folder, self.files)

    def __enter__(self) -> RotatingBagWriter:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()
