"""``wr-force-monitor info FILE.mcap|BAG_FOLDER``: what a recording holds."""

from __future__ import annotations

import argparse
import datetime as dt
from pathlib import Path
from typing import Any

from wr_force_monitor.errors import InputDataError

#: Metadata values longer than this (or of several lines) are summarised unless --full.
SHORT_VALUE_CHARS = 120


def register(sub: Any) -> None:
    parser = sub.add_parser(
        "info",
        help="topics, types, message counts, time span and metadata of a recording",
        description=(
            "Show the topics, message types and counts, start/end/duration and the metadata "
            "records of an MCAP recording, or of every file of a rosbag2 folder (the files "
            "its metadata.yaml lists, else its .mcap files). A file cut short by a crash is "
            "read up to its last complete chunk and reported as recovered; a file holding "
            "nothing but the MCAP magic is reported as empty (exit code 1). Long metadata "
            "values (the embedded scenario and vehicle YAML) are summarised; --full prints them."
        ),
    )
    parser.add_argument("file", metavar="FILE.mcap|FOLDER", help="recording or bag folder")
    parser.add_argument("--full", action="store_true", help="print metadata values in full")
    parser.set_defaults(func=run)


def _time(ns: int | None) -> str:
    if ns is None:
        return "-"
    stamp = dt.datetime.fromtimestamp(ns / 1e9, tz=dt.UTC)
    return f"{stamp:%Y-%m-%d %H:%M:%S.%f} UTC ({ns / 1e9:.9f} s)"


def _value(value: str, full: bool) -> str:
    if full:
        return value.replace("\n", "\n      ")
    if "\n" not in value and len(value) <= SHORT_VALUE_CHARS:
        return value
    lines = value.splitlines()
    first = next((ln.strip() for ln in lines if ln.strip() and not ln.lstrip().startswith("#")), "")
    if len(first) > 60:
        first = first[:57] + "..."
    return f"<{len(lines)} lines, {len(value.encode())} bytes; --full prints it> {first}"


def describe(path: str, *, full: bool = False) -> tuple[str, bool]:
    """The text ``info`` prints for one file, and whether the file holds a recording."""
    from wr_force_monitor.bag.reader import BagReader

    with BagReader(path) as reader:
        infos = reader.topic_infos()
        start, end = reader.start_time_ns, reader.end_time_ns
        lines = [
            f"file:      {path}",
            f"profile:   {reader.profile or '-'}",
            f"library:   {reader.library or '-'}",
        ]
        holds = reader.has_header
        if not holds:
            lines.append(
                "state:     EMPTY - nothing after the MCAP magic (the writer stopped before "
                "writing its header): no messages, nothing to recover"
            )
        elif reader.recovered:
            lines.append(
                "state:     RECOVERED - the file has no valid end (writer killed or power lost); "
                f"{reader.recovered_message_count} messages read up to the last complete chunk"
            )
        else:
            lines.append("state:     complete")
        lines += [
            f"messages:  {reader.message_count}",
            f"start:     {_time(start)}",
            f"end:       {_time(end)}",
            "duration:  "
            + ("-" if start is None or end is None else f"{(end - start) / 1e9:.3f} s"),
            f"topics:    {len(infos)}",
        ]
        width = max((len(i.topic) for i in infos), default=0)
        type_width = max((len(i.type_name) for i in infos), default=0)
        for info in infos:
            lines.append(
                f"  {info.topic:<{width}}  {info.type_name:<{type_width}}  {info.message_count:>9}"
            )
        metadata = reader.metadata()
        lines.append(f"metadata:  {len(metadata)} record(s)")
        for name, data in metadata.items():
            lines.append(f"  {name}:")
            for key, value in data.items():
                lines.append(f"    {key}: {_value(value, full)}")
    return "\n".join(lines), holds


def bag_files(folder: Path) -> list[Path]:
    """The files of a rosbag2 folder: those metadata.yaml lists, else its .mcap files."""
    import yaml

    meta = folder / "metadata.yaml"
    if meta.is_file():
        try:
            info = yaml.safe_load(meta.read_text(encoding="utf-8"))["rosbag2_bagfile_information"]
            listed = [folder / str(p) for p in info["relative_file_paths"]]
        except (yaml.YAMLError, KeyError, TypeError) as exc:
            raise InputDataError(
                f"{meta}: not a rosbag2 metadata file (needs "
                f"rosbag2_bagfile_information.relative_file_paths): {exc}"
            ) from exc
        missing = [str(p) for p in listed if not p.is_file()]
        if missing:
            raise InputDataError(f"{meta} lists files that are missing: {', '.join(missing)}")
        return listed
    files = sorted(folder.glob("*.mcap"))
    if not files:
        raise InputDataError(f"bag folder {folder} has no metadata.yaml and no .mcap file")
    return files


def run(args: argparse.Namespace) -> int:
    path = Path(args.file)
    if path.is_dir():
        files = bag_files(path)
        texts, empty = [], []
        for f in files:
            text, holds = describe(str(f), full=args.full)
            texts.append(text)
            if not holds:
                empty.append(f.name)
        print(f"bag folder: {path} ({len(files)} file(s))\n")
        print("\n\n".join(texts))
    else:
        text, holds = describe(args.file, full=args.full)
        print(text)
        empty = [] if holds else [path.name]
    return 1 if empty else 0
