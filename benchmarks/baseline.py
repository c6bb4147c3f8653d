"""Timing a git revision beside this tree (the ``--baseline REV`` of the benchmarks).

:func:`extract` writes a revision's files into a folder (``git archive``, no
checkout), :func:`run_child` runs a benchmark's child code with one tree first on
``sys.path``, in its own process, and returns what it printed;
:func:`add_baseline_arguments` the command-line options of such a comparison.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def extract(revision: str, folder: Path) -> Path:
    """The files of ``revision`` of this repository, written into ``folder``."""
    folder.mkdir(parents=True, exist_ok=True)
    archive = subprocess.run(
        ["git", "-C", str(ROOT), "archive", revision], check=True, capture_output=True
    ).stdout
    subprocess.run(["tar", "-x", "-C", str(folder)], input=archive, check=True)
    return folder


def run_child(code: str, tree: Path, *args: str) -> str:
    """Run ``code`` (``python -c``) with ``tree`` on the path and as the working folder,
    ``sys.argv[1:]`` = (tree, *args); its standard output, or exit naming the tree."""
    env = dict(os.environ, PYTHONPATH=str(tree), AMENT_PREFIX_PATH=sys.prefix)
    done = subprocess.run(
        [sys.executable, "-c", code, str(tree), *args],
        capture_output=True,
        text=True,
        env=env,
        cwd=tree,
    )
    if done.returncode:
        raise SystemExit(f"benchmark child in {tree} failed:\n{done.stderr}")
    return done.stdout


def add_baseline_arguments(parser: argparse.ArgumentParser) -> None:
    """``--baseline REV``, ``--rounds`` (old/new pairs) and ``--clock cpu|wall``."""
    parser.add_argument(
        "--baseline", metavar="REV", help="also time this git revision, interleaved"
    )
    parser.add_argument("--rounds", type=int, default=3, help="old/new pairs with --baseline")
    parser.add_argument(
        "--clock",
        choices=("cpu", "wall"),
        default="cpu",
        help="with --baseline: time the CPU used (default) or the wall clock",
    )
