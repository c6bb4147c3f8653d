"""What a simulated run's conditions were, read back from its recording (report headings).

The reference model records the scenario's YAML text in the ``scenario``
metadata record (docs/reference-model.md); :func:`run_conditions` reads the
keys a reader of the report needs (speed, radius and hand, cant, friction,
irregularity class, sensor noise, bias and rate) with the defaults of
docs/scenarios.md where a key is absent.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import yaml


@dataclass(frozen=True)
class RunConditions:
    speed_kmh: float  # NaN when a speed profile is given
    radius_m: float | None  # None: tangent track
    hand: str
    cant_mm: float
    friction: float
    irregularities: str  # quality class (or ERRI level) and seed, "none"
    noise: bool
    bias: str  # "" or the sensor kinds with a bias
    rate_hz: float
    features: int  # explicit track features (twist, dipped weld, ...)

    def heading(self) -> str:
        speed = "speed profile" if math.isnan(self.speed_kmh) else f"{self.speed_kmh:g} km/h"
        track = "tangent" if self.radius_m is None else f"R {self.radius_m:g} m {self.hand}"
        noise = "noise on" if self.noise else "noise-free"
        if self.bias:
            noise += f", bias ({self.bias})"
        parts = [
            speed,
            track,
            f"cant {self.cant_mm:g} mm",
            f"mu {self.friction:g}",
            f"irregularities {self.irregularities}",
            noise,
            f"{self.rate_hz:g} Hz",
        ]
        if self.features:
            parts.append(f"{self.features} track feature(s)")
        return ", ".join(parts)


def _num(d: Mapping[str, Any], key: str, default: float) -> float:
    v = d.get(key, default)
    return float(v) if isinstance(v, int | float) and not isinstance(v, bool) else default


def _map(d: Mapping[str, Any], key: str) -> Mapping[str, Any]:
    v = d.get(key)
    return v if isinstance(v, Mapping) else {}


def run_conditions(scenario: Mapping[str, str], vehicle_friction: float) -> RunConditions | None:
    """The conditions of a run from its ``scenario`` metadata; None without a scenario text."""
    text = scenario.get("yaml", "")
    try:
        data = yaml.safe_load(text) if text else None
    except yaml.YAMLError:
        return None
    if not isinstance(data, Mapping):
        return None
    track = _map(data, "track")
    tangent = bool(track.get("tangent", False)) or "radius_m" not in track
    irr = _map(data, "irregularities")
    quality = irr.get("quality", irr.get("level", "none"))
    irregular = str(quality) if quality not in (None, "none") else "none"
    if irregular != "none":
        irregular += f" (seed {irr.get('seed', 0)})"
    sensors = _map(data, "sensors")
    noise = bool(sensors.get("noise", False))
    biased = [
        k
        for k in ("accelerometer", "gyroscope", "displacement", "displacement_rate", "speed")
        if _num(_map(sensors, k), "bias", 0.0) != 0.0
    ]
    features = data.get("track_features")
    return RunConditions(
        speed_kmh=_num(data, "speed_kmh", math.nan),
        radius_m=None if tangent else _num(track, "radius_m", math.nan),
        hand=str(track.get("hand", "left")),
        cant_mm=0.0 if tangent else _num(track, "cant_mm", 0.0),
        friction=_num(data, "friction", vehicle_friction),
        irregularities=irregular,
        noise=noise,
        bias=", ".join(biased) if noise else "",
        rate_hz=_num(sensors, "rate_hz", 100.0),
        features=len(features) if isinstance(features, list) else 0,
    )
