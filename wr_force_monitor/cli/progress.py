"""The ``--progress`` option and message-count progress bar shared by the long commands."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable
from typing import Any


def add_progress_argument(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--progress",
        action=argparse.BooleanOptionalAction,
        default=None,
        help="progress bar (default: when stderr is a terminal)",
    )


def message_progress(args: argparse.Namespace, desc: str) -> tuple[Any, Callable[[int, int], None]]:
    """A tqdm bar (close it when done) and the (done, total) callback that moves it."""
    from tqdm import tqdm

    show = sys.stderr.isatty() if args.progress is None else bool(args.progress)
    bar = tqdm(total=0, unit="msg", unit_scale=True, desc=desc, disable=not show)

    def progress(done: int, total: int) -> None:
        bar.total = total
        bar.update(done - bar.n)

    return bar, progress
