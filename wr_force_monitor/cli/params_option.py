"""The ``--params`` option of the commands that run the estimator, and the warning they print.

Default: the package's ``config/ita_tram.yaml`` (calibrated for the reference
tram; the repository's in a checkout, else the installed share directory).
A file whose coefficients were not calibrated for its vehicle is still used,
with a warning on stderr naming why (``MonitorParams.coefficient_warning``).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from wr_force_monitor.config.files import DEFAULT_PARAMS, config_path
from wr_force_monitor.config.params import MonitorParams, load_params


def add_params_argument(parser: argparse.ArgumentParser, what: str = "parameter file") -> None:
    parser.add_argument(
        "--params",
        type=Path,
        default=None,
        metavar="FILE.yaml",
        help=f"{what} (default: the package's config/{DEFAULT_PARAMS})",
    )


def params_path(args: argparse.Namespace) -> Path:
    """The file given with ``--params``, or the package's default."""
    given: Path | None = args.params
    return given if given is not None else config_path(DEFAULT_PARAMS)


def load_checked(path: Path, command: str) -> MonitorParams:
    """Load and validate; warn on stderr when the coefficients do not belong to the vehicle."""
    params = load_params(path)
    warning = params.coefficient_warning()
    if warning is not None:
        print(f"wr-force-monitor {command}: warning: {warning}", file=sys.stderr)
    return params
