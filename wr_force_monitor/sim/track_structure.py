"""Track flexibility: a co-moving rail and sleeper under every wheelset.

Each wheelset runs on its own piece of track that moves along with it (the
"moving track" of SIMPACK, GENSYS and VI-Rail): the two rails as one body with
lateral, vertical and roll freedoms on the rail pads (or the embedding), and,
on a ballasted line, the sleeper below as a second such body on the ballast.
Coordinates per wheelset, relative to the unloaded track (its own weight is
carried at zero deflection), track frame of the wheelset:

    rail_y, rail_z, rail_roll [, sleeper_y, sleeper_z, sleeper_roll]

The rails move laterally together (the gauge stays; its spreading is not
modelled) and vertically each on its own (z +- b roll, b the contact half
spacing). The material track does not travel with the vehicle, so no frame
(centripetal, gravity-with-cant) terms act on these bodies, and the convective
terms of a moving load on a beam are neglected (tram speeds are far below the
track's critical speed).

Equivalent of the continuous track (a beam on a Winkler foundation, the
classic Zimmermann/Hetenyi solution, e.g. Esveld, *Modern Railway Track*, 2001,
ch. 6; Knothe & Grassie, Vehicle System Dynamics 22, 1993). Per rail, with the
rail's bending stiffness EI and the foundation modulus kappa [N/m^2]:

    beta = (kappa / (4 EI))^(1/4)                      [1/m]
    static point stiffness  k = 2 kappa / beta = 8 EI beta^3
    deflection shape        w(x) = w0 exp(-beta|x|) (cos beta x + sin beta x)

A discrete support (rail seat every a metres: pad k_p in series with ballast
k_b under the sleeper) has kappa = (1/k_p + 1/k_b)^-1 / a; the deflection
under the wheel is spread over n = 2 / (beta a) rail seats, so the co-moving
layers are n rail seats in parallel (their static series stiffness is then
the beam's k exactly). Masses by Rayleigh's method with the static shape,
integral of (w/w0)^2 dx = 3 / (2 beta): rail m_r = mu 3 / (2 beta) (mu the
rail's mass per metre), sleeper m_s = m_seat 3 / (2 beta a). A continuous
support (embedded rail) is one layer of modulus kappa with k = 2 kappa / beta.
Loss factors eta become viscous dampers at the layer's own natural frequency,
c = eta k / omega (pad: the rail on the pad, omega^2 = k_p / m_r; ballast: rail
and sleeper on the ballast, omega^2 = k_b / (m_r + m_s)).

Worked example (ballasted line of the track file, vertical): kappa =
(1/2.25e8 + 1/2.0e7)^-1 / 0.55 = 3.340e7 N/m^2, beta = (3.340e7 / (4 x
6.756e6))^(1/4) = 1.0544 1/m, k = 6.335e7 N/m per rail (63 kN/mm), n = 3.449
rail seats, m_r = 60.02 x 1.4226 = 85.4 kg, m_s = 170 x 2.5866 = 439.7 kg.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cache
from pathlib import Path
from typing import Final

import numpy as np
from numpy.typing import NDArray

from wr_force_monitor.config.reader import Problems, Section, load_yaml_mapping
from wr_force_monitor.errors import ConfigError

FloatArray = NDArray[np.float64]

#: The package's track file (sources of every value are in it).
TRACK_FILE: Final = Path(__file__).resolve().parent / "data" / "track_structures.yaml"
#: Name of the rigid track (no track model): the rails are fixed.
RIGID: Final = "rigid"
#: The structure a scenario runs on unless it names one (``track.structure``).
DEFAULT_STRUCTURE: Final = "ballasted"

#: Coordinate names of the track bodies of one wheelset.
RAIL_COORDINATES: Final = ("rail_y", "rail_z", "rail_roll")
SLEEPER_COORDINATES: Final = ("sleeper_y", "sleeper_z", "sleeper_roll")


@dataclass(frozen=True)
class BeamEquivalent:
    """One direction of one rail on its support, reduced to the co-moving layers."""

    beta_1_per_m: float
    point_stiffness_n_per_m: float  # static, the beam's 2 kappa / beta
    rail_mass_kg: float
    upper_stiffness_n_per_m: float  # pad (or embedding)
    upper_damping_n_s_per_m: float
    sleeper_mass_kg: float  # 0 when there is no sleeper layer
    lower_stiffness_n_per_m: float  # ballast; inf when there is none
    lower_damping_n_s_per_m: float


def winkler_beta(foundation_n_per_m2: float, bending_stiffness_n_m2: float) -> float:
    """beta = (kappa / (4 EI))^(1/4) of a beam on a Winkler foundation [1/m]."""
    return float((foundation_n_per_m2 / (4.0 * bending_stiffness_n_m2)) ** 0.25)


def discrete_equivalent(
    *,
    mass_kg_per_m: float,
    bending_stiffness_n_m2: float,
    spacing_m: float,
    pad_n_per_m: float,
    pad_loss_factor: float,
    sleeper_mass_kg: float,
    ballast_n_per_m: float,
    ballast_loss_factor: float,
) -> BeamEquivalent:
    """Rail on pads on sleepers on ballast (per rail seat values) -> co-moving layers."""
    seat = 1.0 / (1.0 / pad_n_per_m + 1.0 / ballast_n_per_m)
    kappa = seat / spacing_m
    beta = winkler_beta(kappa, bending_stiffness_n_m2)
    n_seats = 2.0 / (beta * spacing_m)
    shape_length = 3.0 / (2.0 * beta)
    m_r = mass_kg_per_m * shape_length
    m_s = sleeper_mass_kg * shape_length / spacing_m
    k_p = n_seats * pad_n_per_m
    k_b = n_seats * ballast_n_per_m
    return BeamEquivalent(
        beta_1_per_m=beta,
        point_stiffness_n_per_m=2.0 * kappa / beta,
        rail_mass_kg=m_r,
        upper_stiffness_n_per_m=k_p,
        upper_damping_n_s_per_m=pad_loss_factor * k_p / math.sqrt(k_p / m_r),
        sleeper_mass_kg=m_s,
        lower_stiffness_n_per_m=k_b,
        lower_damping_n_s_per_m=ballast_loss_factor * k_b / math.sqrt(k_b / (m_r + m_s)),
    )


def continuous_equivalent(
    *,
    mass_kg_per_m: float,
    bending_stiffness_n_m2: float,
    modulus_n_per_m2: float,
    loss_factor: float,
) -> BeamEquivalent:
    """Rail continuously supported on a rigid base (embedded rail) -> one co-moving layer."""
    beta = winkler_beta(modulus_n_per_m2, bending_stiffness_n_m2)
    k = 2.0 * modulus_n_per_m2 / beta
    m_r = mass_kg_per_m * 3.0 / (2.0 * beta)
    return BeamEquivalent(
        beta_1_per_m=beta,
        point_stiffness_n_per_m=k,
        rail_mass_kg=m_r,
        upper_stiffness_n_per_m=k,
        upper_damping_n_s_per_m=loss_factor * k / math.sqrt(k / m_r),
        sleeper_mass_kg=0.0,
        lower_stiffness_n_per_m=math.inf,
        lower_damping_n_s_per_m=0.0,
    )


@dataclass(frozen=True)
class TrackStructure:
    """A named track structure: per rail, its vertical and lateral co-moving equivalents."""

    name: str
    description: str
    vertical: BeamEquivalent
    lateral: BeamEquivalent

    @property
    def has_sleeper(self) -> bool:
        return self.vertical.sleeper_mass_kg > 0.0

    def dynamics(self, half_spacing_m: float, wheel_radius_m: float) -> TrackDynamics:
        return TrackDynamics.build(self, half_spacing_m, wheel_radius_m)


@dataclass(frozen=True)
class TrackDynamics:
    """Linear track bodies of one wheelset: M q'' + C q' + K q = f (same for every wheelset).

    ``S`` (5, nt) maps the track coordinates into the wheelset's contact
    coordinates (y, z, roll, spin, yaw): the contact sees the wheelset
    relative to the rails, ``rel = q_w + S q_t`` with

        y_rel = y - rail_y + r0 rail_roll,  z_rel = z - rail_z,  roll_rel = roll - rail_roll

    (the wheelset centre is r0 above the rails' roll axis at the rail top), so
    the contact's generalised force g on the wheelset puts ``S^T g`` on the
    track coordinates (virtual work): -F_y, -F_z and r0 F_y - M_x.
    """

    structure: TrackStructure
    names: tuple[str, ...]
    mass: FloatArray  # (nt,)
    stiffness: FloatArray  # (nt, nt)
    damping: FloatArray  # (nt, nt)
    S: FloatArray  # (5, nt)

    @property
    def n(self) -> int:
        return int(self.mass.shape[0])

    @classmethod
    def build(
        cls, structure: TrackStructure, half_spacing_m: float, wheel_radius_m: float
    ) -> TrackDynamics:
        v, lat = structure.vertical, structure.lateral
        b2 = half_spacing_m**2

        def pair(lateral: float, vertical: float) -> FloatArray:
            """Per-rail values -> the pair's (y, z, roll): lateral together, vertical each."""
            return np.array([2 * lateral, 2 * vertical, 2 * b2 * vertical])

        rail = pair(lat.rail_mass_kg, v.rail_mass_kg)
        k_up = pair(lat.upper_stiffness_n_per_m, v.upper_stiffness_n_per_m)
        c_up = pair(lat.upper_damping_n_s_per_m, v.upper_damping_n_s_per_m)
        names: tuple[str, ...] = RAIL_COORDINATES
        if structure.has_sleeper:
            sleeper = pair(lat.sleeper_mass_kg, v.sleeper_mass_kg)
            k_lo = pair(lat.lower_stiffness_n_per_m, v.lower_stiffness_n_per_m)
            c_lo = pair(lat.lower_damping_n_s_per_m, v.lower_damping_n_s_per_m)
            mass = np.concatenate([rail, sleeper])
            K = np.block([[np.diag(k_up), -np.diag(k_up)], [-np.diag(k_up), np.diag(k_up + k_lo)]])
            C = np.block([[np.diag(c_up), -np.diag(c_up)], [-np.diag(c_up), np.diag(c_up + c_lo)]])
            names += SLEEPER_COORDINATES
        else:
            mass, K, C = rail, np.diag(k_up), np.diag(c_up)
        S = np.zeros((5, mass.shape[0]))
        S[0, 0] = -1.0
        S[0, 2] = wheel_radius_m
        S[1, 1] = -1.0
        S[2, 2] = -1.0
        return cls(structure, names, mass, K, C, S)

    def forces(self, q: FloatArray, v: FloatArray) -> FloatArray:
        """Track (pad, ballast) forces on the track coordinates, (nw, nt)."""
        out: FloatArray = -(q @ self.stiffness.T) - v @ self.damping.T
        return out


# -- the track file ---------------------------------------------------------------


def _structure(name: str, sec: Section) -> TrackStructure | None:
    """One structure of the track file; None when any of its values breaks a rule."""
    before = len(sec.problems.items)
    description = sec.string("description", "")
    rail = sec.section("rail")
    mu = rail.number("mass_kg_per_m", gt=0)
    ei = {
        "vertical": rail.number("bending_stiffness_vertical_n_m2", gt=0),
        "lateral": rail.number("bending_stiffness_lateral_n_m2", gt=0),
    }
    rail.finish()
    sup = sec.section("support")
    kind = sup.string("kind", choices=("discrete", "continuous"))
    values: dict[str, dict[str, float]] = {}
    if kind == "discrete":
        a = sup.number("spacing_m", gt=0)
        m_s = sup.number("sleeper_mass_kg", gt=0)
        for d in ei:
            values[d] = {
                "pad_n_per_m": sup.number(f"pad_{d}_n_per_m", gt=0),
                "pad_loss_factor": sup.number(f"pad_{d}_loss_factor", ge=0),
                "ballast_n_per_m": sup.number(f"ballast_{d}_n_per_m", gt=0),
                "ballast_loss_factor": sup.number(f"ballast_{d}_loss_factor", ge=0),
            }
    else:
        for d in ei:
            values[d] = {
                "modulus_n_per_m2": sup.number(f"{d}_n_per_m2", gt=0),
                "loss_factor": sup.number(f"{d}_loss_factor", ge=0),
            }
    sup.finish()
    sec.finish()
    if len(sec.problems.items) > before:
        return None
    if kind == "discrete":
        dirs = [
            discrete_equivalent(
                mass_kg_per_m=mu,
                bending_stiffness_n_m2=ei[d],
                spacing_m=a,
                sleeper_mass_kg=m_s,
                **values[d],
            )
            for d in ei
        ]
    else:
        dirs = [
            continuous_equivalent(mass_kg_per_m=mu, bending_stiffness_n_m2=ei[d], **values[d])
            for d in ei
        ]
    return TrackStructure(name, description, dirs[0], dirs[1])


def read_track_file(path: str | Path) -> dict[str, TrackStructure]:
    """Every structure of a track file, checked (all problems reported with their path)."""
    data = load_yaml_mapping(path)
    problems = Problems(str(path))
    root = Section(data, "", problems)
    out: dict[str, TrackStructure] = {}
    for name in root.names():
        if name == RIGID:
            problems.add(name, f"'{RIGID}' is the built-in rigid track and cannot be redefined")
            continue
        structure = _structure(name, root.section(name))
        if structure is not None:
            out[name] = structure
    root.finish()
    problems.raise_if_any()
    return out


@cache
def _package_structures() -> dict[str, TrackStructure]:
    return read_track_file(TRACK_FILE)


def structure_names() -> tuple[str, ...]:
    """Names a scenario may give as ``track.structure`` (the package file's and rigid)."""
    return (*_package_structures(), RIGID)


def track_structure(name: str) -> TrackStructure | None:
    """The package's structure of this name; None for the rigid track."""
    if name == RIGID:
        return None
    known = _package_structures()
    if name not in known:
        raise ConfigError(
            f"track.structure = {name!r} must be one of {', '.join(structure_names())}"
        )
    return known[name]
