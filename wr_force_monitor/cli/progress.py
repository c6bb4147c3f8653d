"""The ``--progress/--no-progress`` option and message-count progress of the long commands."""

from __future__ import annotations

import argparse
from collections.abc import Callable

from wr_force_monitor.progress import Progress


def add_progress_argument(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--progress",
        action=argparse.BooleanOptionalAction,
        default=True,
        help="progress on stderr: a bar on a terminal, a line every 10 s in a log (default: on)",
    )


def message_progress(
    args: argparse.Namespace, desc: str
) -> tuple[Progress, Callable[[int, int], None]]:
    """A progress display (close it when done) and the (done, total) callback that moves it."""
    bar = Progress(None, desc, "msg", enabled=bool(args.progress), scale_unit=True)
    return bar, bar.update_to
