"""Where the package's own files are: the shipped parameter, vehicle and scenario files.

In a source checkout they are in the repository's ``config/``; once installed
(``pip install``, ``colcon build``) they are in the package's share directory
``<prefix>/share/wr_force_monitor/config/`` (setup.py's ``data_files``). The
prefixes searched are those of ``AMENT_PREFIX_PATH`` (a sourced ROS or colcon
workspace), then the interpreter's own (a venv or a plain ``pip install``).
"""

from __future__ import annotations

import os
import sys
from pathlib import Path
from typing import Final

PACKAGE: Final = "wr_force_monitor"
#: The parameter file the commands use by default: calibrated for the reference tram.
DEFAULT_PARAMS: Final = "ita_tram.yaml"
#: The same vehicle with the paper's published coefficients (fitted to the paper's SIMPACK model).
PAPER_PARAMS: Final = "ita_tram_paper.yaml"
#: The reference model's description of the tram (``simulate --vehicle``).
REFERENCE_VEHICLE: Final = "ita_tram_reference_model.yaml"
#: The scenario folder (S1-S4, the calibration grid).
SCENARIOS: Final = "scenarios"
#: The campaign folder (calibration.yaml, validation.yaml, test.yaml: docs/evaluation.md).
CAMPAIGN: Final = "campaign"

#: The repository root when running from a source checkout (it holds package.xml).
_CHECKOUT: Final = Path(__file__).resolve().parents[2]


def prefixes() -> list[Path]:
    """Install prefixes to search: AMENT_PREFIX_PATH's entries, then ``sys.prefix``."""
    raw = os.environ.get("AMENT_PREFIX_PATH", "")
    found = [Path(p) for p in raw.split(os.pathsep) if p]
    own = Path(sys.prefix)
    if own not in found:
        found.append(own)
    return found


def config_roots() -> list[Path]:
    """Folders that may hold the package's ``config/`` files, in the order searched."""
    roots = []
    if (_CHECKOUT / "package.xml").is_file() and (_CHECKOUT / "config").is_dir():
        roots.append(_CHECKOUT / "config")
    roots.extend(p / "share" / PACKAGE / "config" for p in prefixes())
    return roots


def config_path(*parts: str) -> Path:
    """The package's ``config/<parts>``; the first root holding it, else the checkout's path.

    The fallback (a path that does not exist) makes the reader's "file not found"
    name what was looked for.
    """
    for root in config_roots():
        candidate = root.joinpath(*parts)
        if candidate.exists():
            return candidate
    return Path("config").joinpath(*parts)
