"""Test-wide set-up: ament index inside the venv; the project's parameter file."""

from __future__ import annotations

import os
import sys
from pathlib import Path
from typing import Any

import pytest
import yaml

from wr_force_monitor.config.params import MonitorParams, load_params

# Inside a venv the message definitions live under <venv>/share/<pkg>/msg/.
os.environ.setdefault("AMENT_PREFIX_PATH", sys.prefix)

ROOT = Path(__file__).resolve().parents[1]
#: The paper's coefficients: the tests' numbers do not move when the shipped file is recalibrated.
PARAMS_FILE = ROOT / "config" / "ita_tram_paper.yaml"


def write_params(path: Path, **sections: dict[str, Any]) -> Path:
    """The project's parameter file with some sections' keys replaced."""
    data = yaml.safe_load(PARAMS_FILE.read_text())
    block = data["/**"]["ros__parameters"]
    for name, values in sections.items():
        block.setdefault(name, {}).update(values)
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


@pytest.fixture
def params() -> MonitorParams:
    return load_params(PARAMS_FILE)
