"""Shared test fixtures for the core: the shipped vehicle file as estimator parameters."""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path

from wr_force_monitor.config.params import MonitorParams, load_params

ROOT = Path(__file__).resolve().parents[2]
VEHICLE_FILE = ROOT / "config" / "ita_tram_paper.yaml"


@lru_cache(maxsize=1)
def ita_params() -> MonitorParams:
    return load_params(VEHICLE_FILE)
