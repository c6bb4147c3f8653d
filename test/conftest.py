"""Test-wide set-up: ament index inside the venv; the project's parameter file; how
pytest-xdist (``make test``: ``-n auto --dist loadgroup``) shares the tests out."""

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


#: Folders whose modules share a session-scoped fixture: one xdist group (one worker), so
#: the fixture is built once (test/evaluation: the synthetic grid of conftest.py).
SHARED_SESSION_FIXTURE = {"test/evaluation"}


@pytest.hookimpl(tryfirst=True)
def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    """Under ``--dist loadgroup`` the tests of one module run on one worker (its
    module-scoped fixtures are built once), and so do the folders of
    :data:`SHARED_SESSION_FIXTURE`; a test's own ``xdist_group`` mark wins. Without
    xdist the marks change nothing."""
    for item in items:
        if item.get_closest_marker("xdist_group") is not None:
            continue
        path = item.path.relative_to(ROOT)
        folder = path.parent.as_posix()
        group = folder if folder in SHARED_SESSION_FIXTURE else path.as_posix()
        item.add_marker(pytest.mark.xdist_group(group))


@pytest.fixture
def params() -> MonitorParams:
    return load_params(PARAMS_FILE)
