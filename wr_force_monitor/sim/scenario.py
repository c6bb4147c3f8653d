"""Scenario files: what one reference run simulates (schema: docs/scenarios.md).

A scenario names the speed (constant or a profile in time), the track layout
(lead-in tangent, clothoid, arc, clothoid, run-out tangent), friction,
irregularities, sensor settings, the start stamp and the integrator step.
A grid file describes a calibration campaign compactly; :func:`expand_grid`
turns it into one :class:`Scenario` per run.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, Final

import yaml

from wr_force_monitor.config.reader import Problems, Section, load_yaml_mapping
from wr_force_monitor.constants import KMH_PER_M_S
from wr_force_monitor.errors import ConfigError
from wr_force_monitor.sim.irregularities import QUALITY_CLASSES
from wr_force_monitor.sim.sensors import SENSOR_KINDS, SensorError, SensorSettings
from wr_force_monitor.sim.track import Track, curve_layout
from wr_force_monitor.sim.track_features import TrackFeature, parse_features
from wr_force_monitor.sim.track_structure import DEFAULT_STRUCTURE, structure_names
from wr_force_monitor.sim.vehicle_model import TOPOLOGIES, ContactSpec

#: 2026-01-01T00:00:00Z, the default stamp of simulated time 0.
DEFAULT_START_TIME_S: Final = 1767225600.0


@dataclass(frozen=True)
class TrackSpec:
    lead_in_m: float
    transition_m: float
    arc_m: float
    radius_m: float | None  # None: tangent only
    hand: str
    cant_mm: float
    run_out_m: float
    structure: str = DEFAULT_STRUCTURE  # track_structure name, or "rigid"

    @property
    def length_m(self) -> float:
        return self.lead_in_m + 2 * self.transition_m + self.arc_m + self.run_out_m

    def build(self, rail_centre_distance_m: float = 1.5) -> Track:
        return curve_layout(
            lead_in_m=self.lead_in_m,
            transition_m=self.transition_m,
            arc_m=self.arc_m,
            radius_m=self.radius_m,
            hand=self.hand,
            cant_mm=self.cant_mm,
            run_out_m=self.run_out_m,
            rail_centre_distance_m=rail_centre_distance_m,
        )


@dataclass(frozen=True)
class ContactOverrides:
    """A scenario's ``contact:`` block; None keeps the vehicle file's value."""

    wheel_profile: str | None = None  # built-in name (S1002, tram) or a CSV path
    rail_profile: str | None = None  # 60E1, Ri60N or a CSV path
    rail_inclination: float | None = None
    flange_back_m: float | None = None
    gauge_m: float | None = None  # e.g. a gauge widened in a tight curve

    def applied(self, spec: ContactSpec) -> ContactSpec:
        """The vehicle's contact spec with these values put in."""
        values = {k: v for k, v in vars(self).items() if v is not None}
        return replace(spec, **values)


@dataclass(frozen=True)
class IrregularitySpec:
    quality: str = "none"  # "none" or a key of irregularities.QUALITY_CLASSES
    seed: int = 0
    scale: float = 1.0
    sigma_level_mm: float | None = None  # overrides the class's D1 figure
    sigma_alignment_mm: float | None = None


@dataclass(frozen=True)
class Scenario:
    name: str
    source: str
    text: str  # the YAML text the scenario came from (recorded as metadata)
    speed_profile: tuple[tuple[float, float], ...]  # (t [s], V [m/s]), piecewise linear
    track: TrackSpec
    friction: float | None
    irregularities: IrregularitySpec
    sensors: SensorSettings
    start_time_s: float = DEFAULT_START_TIME_S
    duration_s: float | None = None  # None: until the first wheelset leaves the layout
    step_s: float | None = None  # None: chosen from the contact stiffness
    jacobian_interval: int = 1
    topology: str = "tram"
    tags: dict[str, float] = field(default_factory=dict)
    track_features: tuple[TrackFeature, ...] = ()
    flange_friction: float | None = None  # None: the tread's (friction)
    #: overrides of the vehicle file's contact block: e.g. a tram wheel on grooved track
    contact: ContactOverrides = field(default_factory=lambda: ContactOverrides())

    def speed_at(self, t: float) -> float:
        prof = self.speed_profile
        if len(prof) == 1 or t <= prof[0][0]:
            return prof[0][1]
        for (t0, v0), (t1, v1) in itertools.pairwise(prof):
            if t <= t1:
                return v0 + (v1 - v0) * (t - t0) / (t1 - t0)
        return prof[-1][1]

    def distance_at(self, t: float, dt: float = 0.01) -> float:
        """Distance travelled by time t (trapezoidal on the profile)."""
        if len(self.speed_profile) == 1:
            return self.speed_profile[0][1] * t
        n = max(1, int(t / dt))
        h = t / n
        total = 0.0
        for k in range(n):
            total += 0.5 * h * (self.speed_at(k * h) + self.speed_at((k + 1) * h))
        return total

    def default_duration_s(self) -> float:
        """Time for the first wheelset to reach the end of the layout."""
        length = self.track.length_m
        t, dt = 0.0, 0.05
        s = 0.0
        while s < length:
            v = self.speed_at(t)
            if v <= 0 and t > self.speed_profile[-1][0]:
                break
            s += v * dt
            t += dt
        return t


def _track(sec: Section) -> TrackSpec:
    tangent = sec.boolean("tangent", False)
    lead = sec.number("lead_in_m", ge=0)
    trans = sec.number("transition_m", 0.0, ge=0)
    arc = sec.number("arc_m", 0.0, ge=0)
    run_out = sec.number("run_out_m", ge=0)
    structure = sec.string("structure", DEFAULT_STRUCTURE, choices=structure_names())
    radius: float | None = None
    hand = "left"
    cant = 0.0
    if not tangent:
        radius = sec.number("radius_m", gt=0)
        hand = sec.string("hand", choices=("left", "right"))
        cant = sec.number("cant_mm", 0.0, ge=0, lt=200)
        if arc <= 0 and sec.has("arc_m"):
            sec.problems.add(sec._key("arc_m"), f"= {arc} must be > 0 for a curve")
    sec.finish()
    return TrackSpec(lead, trans, arc, radius, hand, cant, run_out, structure)


def _contact(sec: Section) -> ContactOverrides:
    """The scenario's contact overrides (docs/scenarios.md, key ``contact``)."""
    out = ContactOverrides(
        wheel_profile=sec.string("wheel_profile") if sec.has("wheel_profile") else None,
        rail_profile=sec.string("rail_profile") if sec.has("rail_profile") else None,
        rail_inclination=(
            sec.number("rail_inclination", ge=0, lt=0.2) if sec.has("rail_inclination") else None
        ),
        flange_back_m=(
            sec.number("flange_back_m", gt=1.2, lt=1.45) if sec.has("flange_back_m") else None
        ),
        gauge_m=1e-3 * sec.number("gauge_mm", gt=1000, lt=2000) if sec.has("gauge_mm") else None,
    )
    sec.finish()
    return out


def _sensors(sec: Section) -> SensorSettings:
    rate = sec.number("rate_hz", 100.0, ge=10, le=1000)
    errors: dict[str, SensorError] = {}
    for kind in SENSOR_KINDS:
        if sec.has(kind):
            k = sec.section(kind)
            errors[kind] = SensorError(
                noise_std=k.number("noise_std", 0.0, ge=0),
                bias=k.number("bias", 0.0),
                quantum=k.number("quantum", 0.0, ge=0),
            )
            k.finish()
    out = SensorSettings(
        rate_hz=rate,
        anti_alias=sec.boolean("anti_alias", True),
        cutoff_fraction=sec.number("cutoff_fraction", 0.4, gt=0, lt=0.5),
        filter_order=sec.integer("filter_order", 4, ge=1),
        noise=sec.boolean("noise", False),
        seed=sec.integer("seed", 0, ge=0),
        errors=errors,
    )
    sec.finish()
    return out


def _speed(root: Section) -> tuple[tuple[float, float], ...]:
    if root.has("speed_profile"):
        raw = root.data["speed_profile"]
        root.used.add("speed_profile")
        pts: list[tuple[float, float]] = []
        if not isinstance(raw, list) or not raw:
            root.problems.add("speed_profile", "must be a non-empty list of [t_s, speed_kmh]")
            return ((0.0, 1.0),)
        for i, item in enumerate(raw):
            ok = (
                isinstance(item, list)
                and len(item) == 2
                and all(isinstance(x, int | float) and not isinstance(x, bool) for x in item)
            )
            if not ok:
                root.problems.add(f"speed_profile[{i}]", f"= {item!r} must be [t_s, speed_kmh]")
                continue
            t, v = float(item[0]), float(item[1])
            if v < 0:
                root.problems.add(f"speed_profile[{i}]", f"speed = {v} must be >= 0")
            if pts and t <= pts[-1][0]:
                root.problems.add(f"speed_profile[{i}]", f"t = {t} must be after {pts[-1][0]}")
            pts.append((t, v / KMH_PER_M_S))
        if pts and pts[0][1] <= 0:
            root.problems.add("speed_profile[0]", "must start with a speed > 0")
        return tuple(pts) if pts else ((0.0, 1.0),)
    v = root.number("speed_kmh", gt=0, le=120)
    return ((0.0, v / KMH_PER_M_S),)


def parse_scenario(data: dict[str, Any], source: str, text: str) -> Scenario:
    """Check a scenario mapping; every problem is reported with its path."""
    problems = Problems(source)
    root = Section(data, "", problems)
    name = root.string("name")
    speed = _speed(root)
    track = _track(root.section("track"))
    friction = root.number("friction", gt=0, le=1) if root.has("friction") else None
    flange_friction = (
        root.number("flange_friction", gt=0, le=1) if root.has("flange_friction") else None
    )
    irr_sec = root.section("irregularities", optional=True)
    if irr_sec.has("level"):
        irr_sec.used.add("level")
        problems.add(
            "irregularities.level",
            "was replaced by irregularities.quality (a track-quality class: "
            f"{', '.join(['none', *QUALITY_CLASSES])}; docs/scenarios.md)",
        )
    irr = IrregularitySpec(
        quality=irr_sec.string("quality", "none", choices=("none", *QUALITY_CLASSES)),
        seed=irr_sec.integer("seed", 0, ge=0),
        scale=irr_sec.number("scale", 1.0, ge=0),
        sigma_level_mm=(
            irr_sec.number("sigma_level_mm", gt=0) if irr_sec.has("sigma_level_mm") else None
        ),
        sigma_alignment_mm=(
            irr_sec.number("sigma_alignment_mm", gt=0)
            if irr_sec.has("sigma_alignment_mm")
            else None
        ),
    )
    irr_sec.finish()
    contact = _contact(root.section("contact", optional=True))
    features: tuple[TrackFeature, ...] = ()
    if root.has("track_features"):
        root.used.add("track_features")
        features = parse_features(root.data["track_features"], "track_features", root)
    sensors = _sensors(root.section("sensors", optional=True))
    start = root.number("start_time_s", DEFAULT_START_TIME_S, ge=0)
    duration = root.number("duration_s", gt=0) if root.has("duration_s") else None
    integ = root.section("integrator", optional=True)
    step: float | None = None
    if integ.has("step_s") and integ.data["step_s"] != "auto":
        step = integ.number("step_s", gt=0, le=0.005)
    else:
        integ.used.add("step_s")
    jac = integ.integer("jacobian_interval", 1, ge=1)
    integ.finish()
    topology = root.string("topology", "tram", choices=TOPOLOGIES)
    root.string("description", "")
    root.finish()
    problems.raise_if_any()
    return Scenario(
        name=name,
        source=source,
        text=text,
        speed_profile=speed,
        track=track,
        friction=friction,
        irregularities=irr,
        sensors=sensors,
        start_time_s=start,
        duration_s=duration,
        step_s=step,
        jacobian_interval=jac,
        topology=topology,
        track_features=features,
        flange_friction=flange_friction,
        contact=contact,
    )


def load_scenario(path: str | Path) -> Scenario:
    p = Path(path)
    data = load_yaml_mapping(p)
    return parse_scenario(data, str(path), p.read_text(encoding="utf-8"))


# -- calibration grid ------------------------------------------------------------


def _grid_values(sec: Section, key: str, allow_tangent: bool = False) -> list[float | None]:
    raw = sec.data.get(key)
    sec.used.add(key)
    if not isinstance(raw, list) or not raw:
        sec.problems.add(sec._key(key), "must be a non-empty list")
        return []
    out: list[float | None] = []
    for i, item in enumerate(raw):
        if allow_tangent and item == "tangent":
            out.append(None)
        elif isinstance(item, int | float) and not isinstance(item, bool) and item >= 0:
            if key == "radii_m" and item <= 0:
                sec.problems.add(f"{sec._key(key)}[{i}]", f"= {item} must be > 0")
            out.append(float(item))
        else:
            what = "a number >= 0" + (" or 'tangent'" if allow_tangent else "")
            sec.problems.add(f"{sec._key(key)}[{i}]", f"= {item!r} must be {what}")
    return out


def _fmt(x: float) -> str:
    return f"{x:g}".replace(".", "p")


def expand_grid(path: str | Path) -> list[Scenario]:
    """One scenario per grid point (docs/scenarios.md, "Grid files").

    Runs are the product radii x speeds x cants; tangent track is run once per
    speed (cant 0); a canted curve whose cant deficiency at that speed falls
    below ``min_cant_deficiency_mm`` (too much cant excess) is skipped. Names:
    ``<grid name>_R<radius>_V<speed>_h<cant>`` or ``<grid name>_T_V<speed>``.
    """
    p = Path(path)
    source = str(path)
    data = load_yaml_mapping(p)
    problems = Problems(source)
    root = Section(data, "", problems)
    name = root.string("name")
    base = root.data.get("base")
    root.used.add("base")
    if not isinstance(base, dict):
        raise ConfigError(f"{source}: base must be a mapping (a scenario without name/speed)")
    g = root.section("grid")
    radii = _grid_values(g, "radii_m", allow_tangent=True)
    speeds = [v for v in _grid_values(g, "speeds_kmh") if v is not None]
    cants = [v for v in _grid_values(g, "cant_mm") if v is not None]
    hand = g.string("hand", "left", choices=("left", "right"))
    min_d = g.number("min_cant_deficiency_mm", -1e9)
    g.finish()
    root.finish()
    problems.raise_if_any()
    out: list[Scenario] = []
    for radius, speed in itertools.product(radii, speeds):
        for cant in [0.0] if radius is None else cants:
            if radius is not None:
                d = 11.8 * speed**2 / radius - cant
                if d < min_d:
                    continue
                run_name = f"{name}_R{_fmt(radius)}_V{_fmt(speed)}_h{_fmt(cant)}"
            else:
                run_name = f"{name}_T_V{_fmt(speed)}"
            run = dict(base)
            run["name"] = run_name
            run["speed_kmh"] = speed
            track = dict(base.get("track", {}))
            if radius is None:
                track = {k: v for k, v in track.items() if k not in ("radius_m", "hand", "cant_mm")}
                track["tangent"] = True
            else:
                track.update({"radius_m": radius, "hand": hand, "cant_mm": cant})
            run["track"] = track
            text = yaml.safe_dump(run, sort_keys=False)
            sc = parse_scenario(run, f"{source} ({run_name})", text)
            out.append(
                replace(sc, tags={"radius_m": radius or 0.0, "speed_kmh": speed, "cant_mm": cant})
            )
    return out
