"""Recovering recordings cut short by a crash into complete, indexed bag folders.

A recording whose writer was killed (kill -9, power loss) ends without the
MCAP footer and summary. :class:`~wr_force_monitor.bag.reader.BagReader` reads
it up to its last complete chunk, but other tools (``rosbags``, ``ros2 bag``,
Foxglove) want a finished file. :func:`recover_bag` copies every message that
can be read - byte for byte, with its log time and publish time, channel
metadata (offered QoS, type hash), schema text and metadata records - into a
new bag folder with finished MCAP files and a ``metadata.yaml``, the way
``mcap recover`` and ``ros2 bag reindex`` do. Complete files are copied too,
so the output folder is the whole recording.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from wr_force_monitor.bag.errors import BagError
from wr_force_monitor.bag.reader import BagReader
from wr_force_monitor.bag.rosbag2_metadata import write_rosbag2_metadata
from wr_force_monitor.bag.writer import BagWriter

Progress = Callable[[int, int], None]  # (messages copied, messages to copy)


@dataclass(frozen=True)
class RecoveredFile:
    source: str
    target: str
    was_complete: bool
    messages: int


@dataclass(frozen=True)
class RecoverySummary:
    folder: str
    files: tuple[RecoveredFile, ...]

    @property
    def messages(self) -> int:
        return sum(f.messages for f in self.files)


def input_files(source: str | os.PathLike[str]) -> list[Path]:
    """The .mcap files of a bag folder (sorted) or the one file given."""
    path = Path(source)
    if not path.exists():
        raise BagError(f"recording {path} does not exist")
    if path.is_dir():
        files = sorted(path.glob("*.mcap"))
        if not files:
            raise BagError(f"bag folder {path} holds no .mcap file")
        return files
    if path.suffix != ".mcap":
        raise BagError(f"recording {path} must be a .mcap file or a bag folder")
    return [path]


def copy_recording(
    source: Path,
    target: Path,
    *,
    compression: str = "zstd",
    progress: Progress | None = None,
) -> RecoveredFile:
    """Copy what ``source`` holds into a finished MCAP file ``target``."""
    with BagReader(source) as reader:
        total = reader.message_count
        infos = {info.topic: info for info in reader.topic_infos()}
        schemas = {info.type_name: reader.schema_text(info.type_name) for info in infos.values()}
        copied = 0
        with BagWriter(target, compression=compression, metadata=reader.metadata()) as writer:
            for info in infos.values():
                writer.register_topic(
                    info.topic,
                    info.type_name,
                    channel_metadata=info.metadata,
                    schema_definition=schemas[info.type_name],
                )
            for channel, record in reader.raw_messages():
                writer.write_serialized(
                    channel.topic,
                    infos[channel.topic].type_name,
                    record.data,
                    record.log_time,
                    record.publish_time,
                )
                copied += 1
                if progress is not None and copied % 10_000 == 0:
                    progress(copied, total)
        if progress is not None:
            progress(copied, total)
        return RecoveredFile(str(source), str(target), not reader.recovered, copied)


def recover_bag(
    source: str | os.PathLike[str],
    output_folder: str | os.PathLike[str],
    *,
    compression: str = "zstd",
    progress: Progress | None = None,
) -> RecoverySummary:
    """Recover a bag folder or one .mcap file into ``output_folder`` (must not exist yet)."""
    files = input_files(source)
    out = Path(output_folder)
    if out.exists():
        raise BagError(f"output folder {out} already exists; give a new folder")
    if out.resolve() == Path(source).resolve():
        raise BagError(f"output folder {out} must differ from the input")
    try:
        out.mkdir(parents=True)
    except OSError as exc:
        raise BagError(f"cannot create output folder {out}: {exc.strerror or exc}") from exc
    done: list[RecoveredFile] = []
    for path in files:
        done.append(
            copy_recording(path, out / path.name, compression=compression, progress=progress)
        )
    write_rosbag2_metadata(out, [Path(f.target) for f in done])
    return RecoverySummary(str(out), tuple(done))


__all__ = [
    "RecoveredFile",
    "RecoverySummary",
    "copy_recording",
    "input_files",
    "recover_bag",
]
