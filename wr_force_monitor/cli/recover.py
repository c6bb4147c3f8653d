"""``wr-force-monitor recover IN -o OUT_FOLDER``: finish a recording cut short by a crash."""

from __future__ import annotations

import argparse
from typing import Any

from wr_force_monitor.cli.progress import add_progress_argument, message_progress


def register(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "recover",
        help="copy a recording cut short by a crash into a finished, indexed bag folder",
        description=(
            "Read a bag folder or .mcap file whose writer was killed (no MCAP footer) up to "
            "its last complete chunk and write every readable message, unchanged, with its "
            "log and publish times, QoS and schemas, into finished MCAP files in a new bag "
            "folder with a metadata.yaml, so that rosbags, ros2 bag or Foxglove can open it. "
            "Complete files are copied as they are."
        ),
    )
    p.add_argument("input", metavar="IN", help="bag folder or .mcap file")
    p.add_argument("-o", "--output", required=True, metavar="OUT_FOLDER", help="new bag folder")
    p.add_argument(
        "--compression", choices=("zstd", "lz4", "none"), default="zstd", help="of the output"
    )
    add_progress_argument(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from wr_force_monitor.bag.recover import recover_bag

    bar, progress = message_progress(args, "recover")

    try:
        summary = recover_bag(
            args.input, args.output, compression=args.compression, progress=progress
        )
    finally:
        bar.close()
    for f in summary.files:
        state = "complete, copied" if f.was_complete else "cut short, recovered"
        print(f"{f.source}: {state}: {f.messages} messages -> {f.target}")
    print(f"recover: {summary.messages} messages in {summary.folder} (with metadata.yaml)")
    return 0
