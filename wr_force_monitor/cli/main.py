"""``wr-force-monitor``: one command, one subcommand per job.

Each subcommand lives in its own module ``wr_force_monitor.cli.<name>`` with
``register(subparsers)``; the module imports heavy dependencies inside its
run function so ``--help`` stays fast. User mistakes (a
:class:`~wr_force_monitor.errors.WrForceMonitorError`) are printed as one
clear message with exit code 2, never a traceback.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys
from collections.abc import Callable, Sequence

from wr_force_monitor import __version__
from wr_force_monitor.errors import WrForceMonitorError

#: Subcommand modules, in the order ``--help`` lists them.
COMMANDS: tuple[str, ...] = (
    "demo",
    "info",
    "recover",
    "simulate",
    "budget",
    "calibrate",
    "replay",
    "play",
    "evaluate",
    "coverage",
    "assess",
    "fleet",
    "node",
    "dashboard",
)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="wr-force-monitor",
        description=(
            "Onboard wheel-rail contact force estimation (Q, Y, H, Y/Q) from axle-box "
            "accelerometers, primary-suspension displacements, a bogie gyro and speed."
        ),
    )
    parser.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in COMMANDS:
        module = importlib.import_module(f"wr_force_monitor.cli.{name}")
        module.register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    func: Callable[[argparse.Namespace], int] | None = getattr(args, "func", None)
    if func is None:
        parser.print_help()
        return 2
    try:
        return func(args)
    except WrForceMonitorError as exc:
        print(f"wr-force-monitor {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"wr-force-monitor {args.command}: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        # output piped into a program that stopped reading (e.g. `| head`): not an error
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 0


def _sub_main(name: str) -> int:
    return main([name, *sys.argv[1:]])


def play_main() -> int:
    """Entry point ``play`` (``ros2 run wr_force_monitor play``)."""
    return _sub_main("play")


def replay_main() -> int:
    """Entry point ``replay`` (``ros2 run wr_force_monitor replay``)."""
    return _sub_main("replay")


if __name__ == "__main__":
    sys.exit(main())
