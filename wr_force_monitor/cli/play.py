"""``wr-force-monitor play IN.mcap [--rate X] [--topics ...] [--loop]``: a recording onto ROS."""

from __future__ import annotations

import argparse
import sys
from typing import Any

from wr_force_monitor.cli.progress import add_progress_argument, message_progress


def register(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "play",
        help="publish a recording's sensor topics with their recorded timing",
        description=(
            "Publish the sensor topics of a recording onto the ROS graph at the recorded "
            "rate (or scaled by --rate), with the recorded QoS where the file has it."
        ),
    )
    p.add_argument("input", metavar="IN.mcap", help="recording")
    p.add_argument("--rate", type=float, default=1.0, help="speed factor (2 = twice as fast)")
    p.add_argument("--topics", nargs="+", metavar="TOPIC", help="topics to play (default: sensors)")
    p.add_argument("--loop", action="store_true", help="start again at the end")
    p.add_argument(
        "--wait-for-subscribers",
        type=float,
        default=0.0,
        metavar="S",
        help="wait up to S seconds until every topic has a subscriber",
    )
    add_progress_argument(p)
    p.add_argument("--ros-args", nargs=argparse.REMAINDER, default=[], help="ROS arguments")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from wr_force_monitor.ros.play import play_session, rate_shortfall

    bar, progress = message_progress(args, "play")
    try:
        result = play_session(
            args.input,
            ros_args=args.ros_args,
            rate=args.rate,
            topics=args.topics,
            loop=args.loop,
            wait_for_subscribers_s=args.wait_for_subscribers,
            progress=progress,
        )
    finally:
        bar.close()
    print(
        f"play: {result.published} messages published from {args.input} "
        f"({result.recorded_s:.2f} s of recording in {result.wall_s:.2f} s)"
    )
    shortfall = rate_shortfall(result, args.rate)
    if shortfall is not None:
        print(f"wr-force-monitor play: warning: {shortfall}", file=sys.stderr)
    return 0
