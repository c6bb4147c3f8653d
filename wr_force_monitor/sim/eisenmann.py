"""Dynamic wheel loads on irregular track against Eisenmann's relation.

Eisenmann's relation (J. Eisenmann, "Stress distribution in the permanent way
due to heavy axle loads and high speeds", AREA Bulletin 71, 1970; restated in
C. Esveld, *Modern Railway Track*, 2nd ed., 2001, section 6.3) for the
standard deviation of the dynamic wheel load about the static load Q0:

    s(Q) = n * phi(V) * Q0,   n = 0.1 (very good track), 0.2 (good), 0.3 (poor)
    phi = 1                      for V <= 60 km/h
    phi = 1 + (V - 60) / 140     for 60 < V <= 200 km/h

The reference model is run on tangent track with random irregularities of
the matching quality class (``sim.irregularities``: very_good, good, poor)
and the standard deviation of every wheel's Q (the truth, 40 Hz bandwidth at
100 Hz) about its mean is compared with ``n phi`` (scripts/check_eisenmann.py
prints the table of docs/reference-model.md).

Beside the anchor, a hand check of the model's own figure
(:func:`twist_load_fraction`): at tram speeds the irregularities' 1-70 m
waves pass the wheels at 0.1-6 Hz, below the bogie's modes, and the spread of
Q is the quasi-static load transfer of each bogie on its primary springs under
the track's twist (the cross-level difference over the wheelbase); the
vertical dynamics add little (a level-only run gives a tenth of it).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any, Final

import numpy as np

from wr_force_monitor.errors import ConfigError
from wr_force_monitor.sim.irregularities import Irregularities
from wr_force_monitor.sim.runner import RunResult, run_in_memory
from wr_force_monitor.sim.scenario import Scenario, parse_scenario

#: Eisenmann's n per track category (the quality classes of the same names).
EISENMANN_N: Final[dict[str, float]] = {"very_good": 0.1, "good": 0.2, "poor": 0.3}
#: Samples before this time are left out (the irregularities fade in over the first 10 m).
SETTLE_S: Final = 3.0


def eisenmann_fraction(quality: str, speed_kmh: float) -> float:
    """n phi(V): Eisenmann's standard deviation of Q as a fraction of Q0."""
    if quality not in EISENMANN_N:
        raise ConfigError(
            f"quality = {quality!r}: Eisenmann's relation knows {', '.join(EISENMANN_N)}"
        )
    if not 0 < speed_kmh <= 200:
        raise ConfigError(f"speed_kmh = {speed_kmh} must be in (0, 200] for Eisenmann's relation")
    phi = 1.0 if speed_kmh <= 60 else 1.0 + (speed_kmh - 60.0) / 140.0
    return EISENMANN_N[quality] * phi


def tangent_run(
    quality: str,
    speed_kmh: float,
    seed: int,
    duration_s: float,
    topology: str = "tram",
    structure: str = "ballasted",
) -> Scenario:
    """A tangent run on irregular track of this quality class, long enough for ``duration_s``."""
    length = speed_kmh / 3.6 * duration_s + 30.0
    data: dict[str, Any] = {
        "name": f"eisenmann_{quality}_V{speed_kmh:g}_seed{seed}",
        "speed_kmh": speed_kmh,
        "track": {"tangent": True, "lead_in_m": 10.0, "run_out_m": length, "structure": structure},
        "irregularities": {"quality": quality, "seed": seed},
        "duration_s": duration_s,
        "topology": topology,
    }
    return parse_scenario(data, data["name"], "")


@dataclass(frozen=True)
class WheelLoadStatistics:
    """Per wheel (ws order, left then right): mean Q [N] and std(Q) / mean."""

    names: tuple[str, ...]
    mean_n: np.ndarray
    std_fraction: np.ndarray
    #: the hand check of :func:`twist_load_fraction` on the same run (nan: not computed)
    twist_fraction: float = float("nan")

    @property
    def mean_fraction(self) -> float:
        return float(np.mean(self.std_fraction))


def wheel_load_statistics(run: RunResult, settle_s: float = SETTLE_S) -> WheelLoadStatistics:
    keep = run.t >= settle_s
    if not np.any(keep):
        raise ConfigError(f"the run is shorter than the {settle_s} s settling time")
    names: list[str] = []
    means: list[float] = []
    fractions: list[float] = []
    for w in run.sim.vehicle.wheelsets:
        for side in ("left", "right"):
            q = run.truth_of(f"{w.wid}.Q_{side}")[keep]
            names.append(f"{w.wid}.{side}")
            means.append(float(np.mean(q)))
            fractions.append(float(np.std(q) / np.mean(q)))
    return WheelLoadStatistics(tuple(names), np.array(means), np.array(fractions))


def twist_load_fraction(run: RunResult, settle_s: float = SETTLE_S) -> float:
    """Hand check: std of each wheel's quasi-static load change from the track's twist
    under its bogie, as a fraction of its mean Q, averaged over the wheels.

    A torsionally rigid bogie frame on four primary springs (kz per axle box at
    +-Ls/2) takes the mean roll of its two wheelsets; each wheelset rolls with
    its rails, phi_i = c_i / (2 b_c) (c the cross level at the wheelset, b_c the
    contact half spacing), so the springs of wheelset 1 deflect by
    +-(Ls/2)(phi_1 - phi_2)/2 and move between its wheels

        dQ = kz (Ls/2)^2 (c_1 - c_2) / (4 b_c^2)

    (no car body, no secondary suspension, no dynamics). Evaluated on the run's
    own cross level at the wheelsets' chainages, samples after ``settle_s``.
    """
    sim = run.sim
    irr = sim.eq.irr
    if not isinstance(irr, Irregularities):
        raise ConfigError("the twist check needs a run on random irregularities only")
    keep = run.t >= settle_s
    s_ref = np.array([sim.scenario.distance_at(float(t)) for t in run.t[keep]])
    veh = sim.vehicle
    b_c = float(sim.contact.contact_half_spacing_m)
    k = veh.primary.kz_n_per_m * (veh.primary.spring_spacing_m / 2) ** 2 / (4 * b_c**2)
    fractions: list[float] = []
    for i, w in enumerate(veh.wheelsets):
        partner = [j for j, o in enumerate(veh.wheelsets) if o.bogie == w.bogie and j != i]
        if len(partner) != 1:
            raise ConfigError(f"wheelset {w.wid}: the twist check needs two-axle bogies")
        p_i, p_j = w.position_m, veh.wheelsets[partner[0]].position_m
        c_i = np.interp(s_ref - p_i, irr.s_grid, irr.cross_level_m)
        c_j = np.interp(s_ref - p_j, irr.s_grid, irr.cross_level_m)
        dq = k * (c_i - c_j)
        for side in ("left", "right"):
            q0 = float(np.mean(run.truth_of(f"{w.wid}.Q_{side}")[keep]))
            fractions.append(float(np.std(dq)) / q0)
    return float(np.mean(fractions))


def run_statistics(
    vehicle_path: str | Path,
    quality: str,
    speed_kmh: float,
    seed: int,
    duration_s: float,
    topology: str = "tram",
    structure: str = "ballasted",
) -> WheelLoadStatistics:
    sc = tangent_run(quality, speed_kmh, seed, duration_s, topology, structure)
    run = run_in_memory(sc, vehicle_path)
    return replace(wheel_load_statistics(run), twist_fraction=twist_load_fraction(run))
