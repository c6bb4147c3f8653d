"""The package's own files: the checkout's config/, else the installed share directory."""

from __future__ import annotations

from pathlib import Path

import pytest

from wr_force_monitor.config import files
from wr_force_monitor.config.files import DEFAULT_PARAMS, config_path

ROOT = Path(__file__).resolve().parents[2]


def test_in_a_checkout_the_repository_files_are_used() -> None:
    assert config_path(DEFAULT_PARAMS) == ROOT / "config" / DEFAULT_PARAMS
    assert config_path("scenarios", "S1.yaml") == ROOT / "config" / "scenarios" / "S1.yaml"


def _install(prefix: Path, name: str) -> Path:
    path = prefix / "share" / "wr_force_monitor" / "config" / name
    path.parent.mkdir(parents=True)
    path.write_text("x: 1\n")
    return path


def test_installed_files_come_from_the_share_directory(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Installed (not a checkout): AMENT_PREFIX_PATH's prefixes first, then sys.prefix."""
    monkeypatch.setattr(files, "_CHECKOUT", tmp_path / "site-packages")
    venv = tmp_path / "venv"
    in_venv = _install(venv, DEFAULT_PARAMS)
    monkeypatch.setattr(files.sys, "prefix", str(venv))
    workspace = tmp_path / "install" / "wr_force_monitor"
    monkeypatch.setenv("AMENT_PREFIX_PATH", str(tmp_path / "empty"))
    assert config_path(DEFAULT_PARAMS) == in_venv  # a sourced prefix without it: sys.prefix
    in_ws = _install(workspace, DEFAULT_PARAMS)
    monkeypatch.setenv("AMENT_PREFIX_PATH", f"{tmp_path / 'empty'}:{workspace}")
    assert config_path(DEFAULT_PARAMS) == in_ws
    # nothing anywhere: the path as documented, so "file not found" names it
    assert config_path("nope.yaml") == Path("config/nope.yaml")
