"""``wr-force-monitor replay IN.mcap --params FILE.yaml -o OUT.mcap``: the node, offline.

Runs the node's processing on a recording (vectorised, no ROS graph) and
writes the node's output topics (``/wr_force_monitor/...``) to OUT.mcap.
"""

from __future__ import annotations

import argparse
from typing import Any

from wr_force_monitor.cli.params_option import add_params_argument, load_checked, params_path
from wr_force_monitor.cli.progress import add_progress_argument, message_progress


def register(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "replay",
        help="run the node's processing on a recording, write its outputs",
        description=(
            "Estimate contact forces from a recording's sensor topics exactly as the "
            "live node does and write the node's output topics to a new MCAP file."
        ),
    )
    p.add_argument("input", metavar="IN.mcap", help="recording with the sensor topics")
    add_params_argument(p)
    p.add_argument("-o", "--output", required=True, metavar="OUT.mcap", help="file to write")
    p.add_argument("--namespace", default="/", help="namespace the sensor topics were recorded in")
    add_progress_argument(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from wr_force_monitor.offline.replay import replay_file

    params = load_checked(params_path(args), "replay")
    bar, progress = message_progress(args, "replay")

    try:
        summary = replay_file(
            args.input, params, args.output, namespace=args.namespace, progress=progress
        )
    finally:
        bar.close()
    samples = sum(summary.samples.values())
    alarms = sum(summary.alarm_changes.values())
    note = " (input was cut short; read up to its last complete chunk)" if summary.truncated else ""
    print(
        f"replay: {samples} samples of {len(summary.samples)} wheelsets over "
        f"{summary.duration_s:.1f} s -> {summary.output_path} "
        f"({summary.messages_written} messages, {alarms} alarm changes, "
        f"{summary.periodic_alarms} periodic status messages){note}"
    )
    return 0
