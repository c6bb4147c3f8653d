"""Parameters of the reference vehicle, read from the vehicle file.

Two blocks are read:

* ``wr_force_monitor_reference_model: ros__parameters:`` (this model's, in the
  vehicle file ``config/ita_tram_reference_model.yaml``): what only the
  reference model needs (inertias, secondary suspension, bump stops,
  articulation, profiles, elastic constants). All of it is assumed.
* the ``vehicle:`` section of the estimator's block (``/**`` or
  ``wr_force_monitor``): what an operator knows and the estimator also uses
  (masses, wheel radius, primary rates per axle box, spring spacing, half
  wheelbase, h_t, wheelset positions, static spring loads). It lives in the
  parameter file named by the model block's ``vehicle_file`` (relative to the
  vehicle file), or in the vehicle file itself when that key is absent.

The reference model reads the shared block directly here, so the estimator
and the model never share code, only the file.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any, Final

import yaml

from wr_force_monitor.config.reader import Problems, Section, load_yaml_mapping, ros_parameters
from wr_force_monitor.constants import GRAVITY
from wr_force_monitor.errors import ConfigError

ESTIMATOR_NODE: Final = "wr_force_monitor"
MODEL_NODE: Final = "wr_force_monitor_reference_model"
#: Key of the model block naming the estimator's parameter file (its vehicle section).
VEHICLE_FILE_KEY: Final = "vehicle_file"
TOPOLOGIES: Final = ("tram", "one_bogie")


@dataclass(frozen=True)
class Inertia:
    """Mass [kg] and principal moments of inertia about the centre of mass [kg m^2]."""

    mass_kg: float
    ixx: float
    iyy: float
    izz: float


@dataclass(frozen=True)
class WheelsetSpec:
    wid: str
    bogie: int  # index into ReferenceVehicle.bogie_positions_m
    position_m: float  # behind the first wheelset
    static_spring_load_left_n: float
    static_spring_load_right_n: float


@dataclass(frozen=True)
class PrimarySuspension:
    """Per axle box (docs/physics.md section 3)."""

    spring_spacing_m: float  # Ls
    kx_n_per_m: float
    ky_n_per_m: float
    kz_n_per_m: float
    cx_n_s_per_m: float
    cy_n_s_per_m: float
    cz_n_s_per_m: float


@dataclass(frozen=True)
class SecondarySuspension:
    """Per spring (four per body end); per body end a lateral damper, a lateral bump stop
    and a longitudinal traction rod."""

    spring_lateral_spacing_m: float
    spring_longitudinal_spacing_m: float
    height_above_rail_m: float
    kx_n_per_m: float
    ky_n_per_m: float
    kz_n_per_m: float
    cz_n_s_per_m: float
    lateral_damper_n_s_per_m: float
    bump_stop_clearance_m: float
    bump_stop_stiffness_n_per_m: float
    traction_rod_stiffness_n_per_m: float  # longitudinal link bogie <-> body, per body end
    traction_rod_damping_n_s_per_m: float


@dataclass(frozen=True)
class Articulation:
    """Joint between the two car bodies above the centre bogie."""

    stiffness_n_per_m: float
    damping_n_s_per_m: float
    roll_stiffness_n_m_per_rad: float
    roll_damping_n_m_s_per_rad: float
    yaw_stiffness_n_m_per_rad: float
    pitch_stiffness_n_m_per_rad: float


@dataclass(frozen=True)
class ContactSpec:
    """Arguments of ``WheelRailContact.build``."""

    wheel_profile: str
    rail_profile: str
    rail_inclination: float
    gauge_m: float
    flange_back_m: float
    nominal_radius_m: float
    friction: float
    young_pa: float
    poisson: float


@dataclass(frozen=True)
class ReferenceVehicle:
    """Everything the equations of motion need, SI units."""

    name: str
    topology: str
    source: str
    total_mass_kg: float
    wheel_radius_m: float
    rail_centre_distance_m: float
    wheelsets: tuple[WheelsetSpec, ...]
    bogie_positions_m: tuple[float, ...]  # centre of each bogie, behind the first wheelset
    body_support_m: tuple[tuple[float, float], ...]  # (front, rear) support of each body
    half_wheelbase_m: float
    bogie_centre_above_axle_m: float
    primary: PrimarySuspension
    secondary: SecondarySuspension
    articulation: Articulation | None
    held_bogie: int  # its wheelsets are held in x at the imposed speed (traction)
    wheelset: Inertia
    wheelset_spin_inertia: float
    bogie: Inertia
    body: Inertia
    body_com_above_rail_m: float
    contact: ContactSpec

    @property
    def n_wheelsets(self) -> int:
        return len(self.wheelsets)

    @property
    def n_bogies(self) -> int:
        return len(self.bogie_positions_m)

    @property
    def n_bodies(self) -> int:
        return len(self.body_support_m)

    @property
    def model_mass_kg(self) -> float:
        return (
            self.n_wheelsets * self.wheelset.mass_kg
            + self.n_bogies * self.bogie.mass_kg
            + self.n_bodies * self.body.mass_kg
        )


def _inertia(s: Section, mass: float | None = None) -> Inertia:
    m = mass if mass is not None else s.number("mass_kg", gt=0)
    return Inertia(
        mass_kg=m,
        ixx=s.number("ixx_kg_m2", gt=0),
        iyy=s.number("iyy_kg_m2", gt=0),
        izz=s.number("izz_kg_m2", gt=0),
    )


@dataclass(frozen=True)
class ReferenceBlocks:
    """The two parameter blocks the model reads, and the files they came from."""

    estimator: dict[str, Any]  # the estimator's ros__parameters (its vehicle section is read)
    model: dict[str, Any]  # the model's ros__parameters, without vehicle_file
    paths: tuple[Path, ...]  # the vehicle file, then the vehicle_file it names (if any)

    def canonical_text(self) -> str:
        """What of the files the model reads, comments and key order aside (for hashing).

        Read again with PyYAML's plain safe loader (``2.0e3`` stays a string there), so
        the text, and the demo's cached runs keyed by it, are those of earlier versions.
        """
        model_data = yaml.safe_load(self.paths[0].read_text(encoding="utf-8"))
        model = dict(model_data[MODEL_NODE]["ros__parameters"])
        model.pop(VEHICLE_FILE_KEY, None)
        est_data = yaml.safe_load(self.paths[-1].read_text(encoding="utf-8"))
        est_data = {k: v for k, v in est_data.items() if k != MODEL_NODE}
        estimator = ros_parameters(est_data, ESTIMATOR_NODE, str(self.paths[-1]))
        relevant = {
            "vehicle": estimator.get("vehicle"),
            MODEL_NODE: {"ros__parameters": model},
        }
        return yaml.safe_dump(relevant, sort_keys=True)


def reference_blocks(path: str | Path) -> ReferenceBlocks:
    """The model block of the vehicle file and the estimator block it refers to."""
    source = str(path)
    data = load_yaml_mapping(path)
    block = data.get(MODEL_NODE)
    if block is None:
        raise ConfigError(f"{source}: has no '{MODEL_NODE}: ros__parameters:' block")
    model = dict(ros_parameters({MODEL_NODE: block}, MODEL_NODE, source))
    vehicle_file = model.pop(VEHICLE_FILE_KEY, None)
    paths: tuple[Path, ...] = (Path(path),)
    est_data = {k: v for k, v in data.items() if k != MODEL_NODE}
    est_source = source
    if vehicle_file is not None:
        if not isinstance(vehicle_file, str) or not vehicle_file:
            raise ConfigError(
                f"{source}: {VEHICLE_FILE_KEY} = {vehicle_file!r} must name a parameter file"
            )
        vpath = Path(path).parent / vehicle_file
        if not vpath.is_file():
            raise ConfigError(
                f"{source}: {VEHICLE_FILE_KEY} = {vehicle_file!r}: {vpath} is not a file"
            )
        est_data = load_yaml_mapping(vpath)
        est_source = str(vpath)
        paths = (Path(path), vpath)
    estimator = ros_parameters(est_data, ESTIMATOR_NODE, est_source)
    return ReferenceBlocks(dict(estimator), model, paths)


def load_reference_vehicle(path: str | Path, topology: str = "tram") -> ReferenceVehicle:
    """Read and check the vehicle file; ``topology`` "tram" or "one_bogie".

    The one-bogie set-up keeps the first bogie and its two wheelsets and puts
    half a car body on it (the share an end bogie carries in the tram).
    """
    if topology not in TOPOLOGIES:
        raise ConfigError(f"topology = {topology!r} must be one of {', '.join(TOPOLOGIES)}")
    source = str(path)
    blocks = reference_blocks(path)
    problems = Problems(source)
    est = Section(blocks.estimator, "", problems, strict=False)
    model = Section(blocks.model, "", problems)

    veh = est.section("vehicle")
    name = veh.string("name", "")
    total_mass = veh.number("total_mass_kg", gt=0)
    r0 = veh.number("wheel_radius_m", gt=0)
    s0 = veh.number("rail_centre_distance_m", 1.5, gt=0)
    gauge_mm = veh.number("gauge_mm", gt=0)
    friction = veh.number("friction_coefficient", gt=0)
    m_w = veh.number("wheelset_mass_kg", gt=0)
    prim = veh.section("primary")
    bog = veh.section("bogie")
    ids = veh.strings("wheelset_ids")
    ws_sec = veh.section("wheelsets")
    wheelsets: list[WheelsetSpec] = []
    bogie_names: list[str] = []
    for wid in ids:
        w = ws_sec.section(wid)
        b = w.string("bogie")
        if b not in bogie_names:
            bogie_names.append(b)
        wheelsets.append(
            WheelsetSpec(
                wid=wid,
                bogie=bogie_names.index(b),
                position_m=w.number("position_m"),
                static_spring_load_left_n=w.number("static_spring_load_left_n", gt=0),
                static_spring_load_right_n=w.number("static_spring_load_right_n", gt=0),
            )
        )
    kz = prim.number("kz_n_per_m", gt=0)
    cz = prim.number("cz_n_s_per_m", ge=0)
    ky = prim.number("ky_n_per_m", gt=0)
    cy = prim.number("cy_n_s_per_m", ge=0)
    kx = prim.number("kx_n_per_m", gt=0)
    ls = prim.number("spring_spacing_m", gt=0)
    l1 = bog.number("half_wheelbase_m", gt=0)
    h_t = bog.number("centre_height_above_axle_m")

    # -- the model's own block -------------------------------------------------
    mprim = model.section("primary")
    cx = mprim.number("cx_n_s_per_m", ge=0)
    mprim.finish()
    ws_model = model.section("wheelset")
    wheelset = _inertia(ws_model, mass=m_w)
    spin_inertia = ws_model.number("spin_inertia_kg_m2", gt=0)
    ws_model.finish()
    bogie_model = model.section("bogie_frame")
    bogie = _inertia(bogie_model)
    bogie_model.finish()
    body_model = model.section("car_body")
    body = _inertia(body_model)
    body_model.finish()
    body_com = model.number("car_body_com_above_rail_m", gt=0)
    sec = model.section("secondary")
    secondary = SecondarySuspension(
        spring_lateral_spacing_m=sec.number("spring_lateral_spacing_m", gt=0),
        spring_longitudinal_spacing_m=sec.number("spring_longitudinal_spacing_m", gt=0),
        height_above_rail_m=sec.number("height_above_rail_m", gt=0),
        kx_n_per_m=sec.number("kx_n_per_m", gt=0),
        ky_n_per_m=sec.number("ky_n_per_m", gt=0),
        kz_n_per_m=sec.number("kz_n_per_m", gt=0),
        cz_n_s_per_m=sec.number("cz_n_s_per_m", ge=0),
        lateral_damper_n_s_per_m=sec.number("lateral_damper_n_s_per_m", ge=0),
        bump_stop_clearance_m=sec.number("bump_stop_clearance_m", gt=0),
        bump_stop_stiffness_n_per_m=sec.number("bump_stop_stiffness_n_per_m", gt=0),
        traction_rod_stiffness_n_per_m=sec.number("traction_rod_stiffness_n_per_m", ge=0),
        traction_rod_damping_n_s_per_m=sec.number("traction_rod_damping_n_s_per_m", ge=0),
    )
    sec.finish()
    art = model.section("articulation")
    articulation = Articulation(
        stiffness_n_per_m=art.number("stiffness_n_per_m", gt=0),
        damping_n_s_per_m=art.number("damping_n_s_per_m", ge=0),
        roll_stiffness_n_m_per_rad=art.number("roll_stiffness_n_m_per_rad", ge=0),
        roll_damping_n_m_s_per_rad=art.number("roll_damping_n_m_s_per_rad", ge=0),
        yaw_stiffness_n_m_per_rad=art.number("yaw_stiffness_n_m_per_rad", ge=0),
        pitch_stiffness_n_m_per_rad=art.number("pitch_stiffness_n_m_per_rad", ge=0),
    )
    art.finish()
    con = model.section("contact")
    held_name = model.string("speed_held_bogie")
    contact = ContactSpec(
        wheel_profile=con.string("wheel_profile"),
        rail_profile=con.string("rail_profile"),
        rail_inclination=con.number("rail_inclination", ge=0, lt=0.2),
        gauge_m=gauge_mm * 1e-3,
        flange_back_m=con.number("flange_back_m", gt=0),
        nominal_radius_m=r0,
        friction=friction,
        young_pa=con.number("young_pa", gt=0),
        poisson=con.number("poisson", gt=0, lt=0.5),
    )
    con.finish()
    model.finish()
    problems.raise_if_any()

    if len(wheelsets) < 2:
        raise ConfigError(f"{source}: vehicle.wheelset_ids must name at least two wheelsets")
    positions: list[float] = []
    for j in range(len(bogie_names)):
        mine = [w.position_m for w in wheelsets if w.bogie == j]
        if len(mine) != 2:
            raise ConfigError(
                f"{source}: vehicle.wheelsets: bogie {bogie_names[j]!r} has {len(mine)} "
                "wheelsets, the reference model needs exactly two per bogie"
            )
        if abs(abs(mine[1] - mine[0]) - 2 * l1) > 1e-6:
            raise ConfigError(
                f"{source}: vehicle.wheelsets: the wheelsets of {bogie_names[j]!r} are "
                f"{abs(mine[1] - mine[0])} m apart, must be 2 * bogie.half_wheelbase_m = {2 * l1}"
            )
        positions.append(0.5 * (mine[0] + mine[1]))

    if held_name not in bogie_names:
        raise ConfigError(
            f"{source}: speed_held_bogie = {held_name!r} must be one of {', '.join(bogie_names)}"
        )
    held = bogie_names.index(held_name)
    if topology == "one_bogie":
        wheelsets = [w for w in wheelsets if w.bogie == 0]
        positions = positions[:1]
        supports: tuple[tuple[float, float], ...] = ((positions[0], positions[0]),)
        share = Inertia(body.mass_kg / 2, body.ixx / 2, body.iyy / 8, body.izz / 8)
        body_used = share
        articulation_used: Articulation | None = None
        held = 0
    else:
        if len(positions) != 3:
            raise ConfigError(
                f"{source}: the tram topology needs three bogies, the file has {len(positions)}"
            )
        supports = ((positions[0], positions[1]), (positions[1], positions[2]))
        body_used = body
        articulation_used = articulation

    vehicle = ReferenceVehicle(
        name=name or source,
        topology=topology,
        source=source,
        total_mass_kg=total_mass,
        wheel_radius_m=r0,
        rail_centre_distance_m=s0,
        wheelsets=tuple(wheelsets),
        bogie_positions_m=tuple(positions),
        body_support_m=supports,
        half_wheelbase_m=l1,
        bogie_centre_above_axle_m=h_t,
        primary=PrimarySuspension(ls, kx, ky, kz, cx, cy, cz),
        secondary=secondary,
        articulation=articulation_used,
        held_bogie=held,
        wheelset=wheelset,
        wheelset_spin_inertia=spin_inertia,
        bogie=bogie,
        body=body_used,
        body_com_above_rail_m=body_com,
        contact=contact,
    )
    if topology == "tram":
        _check_static_loads(vehicle)
    return vehicle


def static_box_loads_n(vehicle: ReferenceVehicle) -> list[float]:
    """Static load per axle box [N] implied by the masses and the topology.

    Each body is carried half at its front and half at its rear support (all of
    it when both are the same bogie, the one-bogie set-up); the bogie under a
    support carries that share plus its own frame, split over four axle boxes.
    """
    out: list[float] = []
    for ws in vehicle.wheelsets:
        p = vehicle.bogie_positions_m[ws.bogie]
        carried = vehicle.bogie.mass_kg
        for f, r in vehicle.body_support_m:
            if f == r:
                carried += vehicle.body.mass_kg if f == p else 0.0
            else:
                carried += 0.5 * vehicle.body.mass_kg * ((f == p) + (r == p))
        out.append(carried * GRAVITY / 4)
    return out


def _check_static_loads(vehicle: ReferenceVehicle) -> None:
    src = vehicle.source
    if abs(vehicle.model_mass_kg - vehicle.total_mass_kg) > 1.0:
        raise ConfigError(
            f"{src}: the reference model's masses add to {vehicle.model_mass_kg:.1f} kg, "
            f"must equal vehicle.total_mass_kg = {vehicle.total_mass_kg}"
        )
    for w, load in zip(vehicle.wheelsets, static_box_loads_n(vehicle), strict=True):
        for side, given in (
            ("left", w.static_spring_load_left_n),
            ("right", w.static_spring_load_right_n),
        ):
            if abs(given - load) > 0.005 * load:
                raise ConfigError(
                    f"{src}: vehicle.wheelsets.{w.wid}.static_spring_load_{side}_n = {given} "
                    f"must match the load the reference model's masses put on it "
                    f"({load:.0f} N, within 0.5 %)"
                )
