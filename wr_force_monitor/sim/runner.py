"""Run a scenario on the reference vehicle: integrate and yield blocks of samples.

:func:`prepare` builds a run up to its first step, :func:`run_blocks` drives the
integrator and yields blocks of samples at the sensor rate (sensors and truth),
:func:`run_in_memory` keeps them all. Writing them to a recording is
:mod:`wr_force_monitor.sim.recording`'s (this module never imports bag/).
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from wr_force_monitor.sim.bodies import Assembly, build_assembly
from wr_force_monitor.sim.contact_geometry import FLANGE
from wr_force_monitor.sim.equations import WHEEL_FORCE_FIELDS, Evaluation, VehicleEquations
from wr_force_monitor.sim.integrator import ContactTableExitError, SemiImplicitEuler, State
from wr_force_monitor.sim.irregularities import Irregularities
from wr_force_monitor.sim.scenario import ContactOverrides, Scenario
from wr_force_monitor.sim.sensors import IdealSensors, SampleChain, StepRecord
from wr_force_monitor.sim.statics import static_equilibrium_with_track
from wr_force_monitor.sim.track import Track
from wr_force_monitor.sim.track_features import TrackFeatures, combine
from wr_force_monitor.sim.track_structure import track_structure
from wr_force_monitor.sim.truth import CONTACT_FIELDS, truth_block, truth_names
from wr_force_monitor.sim.vehicle_model import (
    ReferenceVehicle,
    load_reference_vehicle,
)

FloatArray = NDArray[np.float64]

#: Largest integrator step [s] whatever the contact stiffness (suspension modes).
MAX_STEP_S = 1.25e-3
#: omega_contact * dt allowed with the linearly implicit contact (docs/reference-model.md).
CONTACT_OMEGA_DT = 2.5
#: Chainage where irregularities begin (faded in over 10 m): every wheelset starts on
#: design track, where the static equilibrium was solved.
IRREGULARITY_START_M = 2.0
#: Integrator steps per output block (and per progress update).
BLOCK_S = 0.5


@dataclass
class SampleBlock:
    """Samples at the sensor rate: times from the run start, sensor and truth columns."""

    t: FloatArray  # (k,)
    sensors: FloatArray  # (k, n_sensor)
    truth: FloatArray  # (k, n_truth)
    track: FloatArray  # (k, nw, 6): chainage, curvature, cant angle, cant, section, speed


@dataclass(frozen=True)
class RunStop:
    """Why a run ended before its duration: a wheel climbed onto the rail or a wheelset
    left the contact tables. Times from the run start, chainage of that wheelset."""

    time_s: float
    wheelset: str
    side: str  # "left", "right" or "" (a whole wheelset)
    chainage_m: float
    reason: str  # "flange climb" or "left the contact tables"
    detail: str

    @property
    def message(self) -> str:
        wheel = f"{self.wheelset} {self.side} wheel" if self.side else f"wheelset {self.wheelset}"
        return (
            f"run stopped at t = {self.time_s:.3f} s: {self.reason} of the {wheel} at chainage "
            f"{self.chainage_m:.2f} m ({self.detail})"
        )


@dataclass
class Simulation:
    """A prepared run: vehicle, contact, equations, initial state, step, sample chain."""

    scenario: Scenario
    vehicle: ReferenceVehicle
    asm: Assembly
    track: Track
    eq: VehicleEquations
    integrator: SemiImplicitEuler
    state: State
    sensors: IdealSensors
    chain: SampleChain
    sensor_names: list[str]
    truth_names: list[str]
    duration_s: float
    contact: Any
    stop: RunStop | None = None


def build_contact(
    vehicle: ReferenceVehicle,
    friction: float | None,
    flange_friction: float | None = None,
    overrides: ContactOverrides | None = None,
) -> Any:
    """The vehicle's contact; ``friction`` (tread) and ``flange_friction`` override the
    vehicle file's coefficient (flange_friction None: the tread's), ``overrides`` its
    profiles, rail inclination and flange-back spacing (a scenario's ``contact:``)."""
    from wr_force_monitor.sim.contact import WheelRailContact

    c = vehicle.contact if overrides is None else overrides.applied(vehicle.contact)
    return WheelRailContact.build(
        wheel_profile=c.wheel_profile,
        rail_profile=c.rail_profile,
        rail_inclination=c.rail_inclination,
        gauge_m=c.gauge_m,
        flange_back_m=c.flange_back_m,
        nominal_radius_m=c.nominal_radius_m,
        friction=c.friction if friction is None else friction,
        young_pa=c.young_pa,
        poisson=c.poisson,
        flange_friction=flange_friction,
    )


def choose_step(
    eq: VehicleEquations,
    q0: FloatArray,
    speed: float,
    rate_hz: float,
    track_q: FloatArray | None = None,
) -> float:
    """Step from the vertical contact stiffness of the loaded wheelsets.

    omega = sqrt(k_zz / m_w) from the contact Jacobian at the static state;
    dt = CONTACT_OMEGA_DT / omega, at most MAX_STEP_S, rounded down so that a
    whole number of steps makes one sensor period.
    """
    kappa = np.zeros(eq.nw)
    offsets = eq.rail_offsets(np.zeros(eq.nw))
    tv = None if track_q is None else np.zeros_like(track_q)
    Jq = eq.contact_jacobian(
        q0, np.zeros_like(q0), speed, kappa, offsets, track_q=track_q, track_v=tv
    ).Jq
    k_zz = float(np.max(-Jq[:, 1, 1]))
    m_w = float(eq.asm.mass6[0, 0])
    omega = np.sqrt(max(k_zz, 1.0) / m_w)
    dt = min(MAX_STEP_S, CONTACT_OMEGA_DT / omega)
    period = 1.0 / rate_hz
    return period / int(np.ceil(period / dt))


def prepare(
    scenario: Scenario,
    vehicle_path: str | Path,
    duration_s: float | None = None,
    contact: Any | None = None,
    make_contact_input: Callable[..., Any] | None = None,
    step_s: float | None = None,
) -> Simulation:
    """Everything up to the first step: static equilibrium on the lead-in tangent."""
    vehicle = load_reference_vehicle(vehicle_path, scenario.topology)
    asm = build_assembly(vehicle)
    track = scenario.track.build(vehicle.rail_centre_distance_m)
    features = TrackFeatures(scenario.track_features) if scenario.track_features else None
    if features is not None:  # cross-level features roll the track frames with the cant
        track = Track(list(track.sections), track.s0, cross_level=features)
    if contact is None:
        contact = build_contact(
            vehicle, scenario.friction, scenario.flange_friction, scenario.contact
        )
    if make_contact_input is None:
        from wr_force_monitor.sim.contact import ContactInput

        make_contact_input = ContactInput
    duration = duration_s or scenario.duration_s or scenario.default_duration_s()
    s_end = scenario.distance_at(duration) + 1.0
    irr = None
    spec = scenario.irregularities
    if spec.quality != "none":
        irr = Irregularities(
            spec.quality,
            spec.seed,
            IRREGULARITY_START_M,
            max(s_end, track.length_m) + 5.0,
            spec.scale,
            None if spec.sigma_level_mm is None else spec.sigma_level_mm * 1e-3,
            None if spec.sigma_alignment_mm is None else spec.sigma_alignment_mm * 1e-3,
        )
    offsets = combine([irr, features])
    structure = track_structure(scenario.track.structure)
    track_dyn = (
        None
        if structure is None
        else structure.dynamics(vehicle.rail_centre_distance_m / 2, vehicle.wheel_radius_m)
    )
    eq = VehicleEquations(
        asm, track, contact, make_contact_input, offsets, -1.0, s_end + 1.0, track_dyn
    )
    v0 = scenario.speed_at(0.0)
    # static state on design tangent track: the zero of the displacement sensors
    eq_static = (
        eq
        if offsets is None
        else VehicleEquations(
            asm, track, contact, make_contact_input, None, -1.0, s_end + 1.0, track_dyn
        )
    )
    q0, tq0 = static_equilibrium_with_track(eq_static, 0.0, v0)
    dt = step_s or scenario.step_s or choose_step(eq_static, q0, v0, scenario.sensors.rate_hz, tq0)
    period = 1.0 / scenario.sensors.rate_hz
    dt = period / max(1, round(period / dt))
    integ = SemiImplicitEuler(eq, dt, scenario.jacobian_interval)
    sensors = IdealSensors(
        asm.n_wheelsets,
        vehicle.n_bogies,
        asm.wheelset_index,
        asm.bogie_index,
        asm.primary_elements,
        vehicle.primary.spring_spacing_m / 2,
        [w.wid for w in vehicle.wheelsets],
    )
    sensors.set_zero(
        eq_static.evaluate(0.0, v0, q0, np.zeros_like(q0)).deflection[asm.primary_elements]
    )
    names_s = sensors.names()
    names_t = truth_names([w.wid for w in vehicle.wheelsets], list(asm.names))
    chain = SampleChain(scenario.sensors, dt, sensors.kinds(), len(names_t))
    return Simulation(
        scenario=scenario,
        vehicle=vehicle,
        asm=asm,
        track=track,
        eq=eq,
        integrator=integ,
        state=State(
            0.0,
            0.0,
            q0,
            np.zeros_like(q0),
            tq0 if eq.nt else None,
            np.zeros_like(tq0) if eq.nt else None,
        ),
        sensors=sensors,
        chain=chain,
        sensor_names=names_s,
        truth_names=names_t,
        duration_s=duration,
        contact=contact,
    )


class _StepBuffer:
    """Raw per-step quantities of one block, one flat row per step."""

    def __init__(self, steps: int, nb: int, nw: int) -> None:
        shapes: list[tuple[str, tuple[int, ...]]] = [
            ("q", (nb, 6)),
            ("v", (nb, 6)),
            ("acc", (nb, 6)),
            ("geo", (4, nb)),
            ("deflection", (nw, 2, 3)),
            ("deflection_rate", (nw, 2, 3)),
            ("speed", ()),
            ("accel_long", ()),
        ]
        shapes += [(f"c.{name}", (nw, *shape)) for name, shape in CONTACT_FIELDS]
        self.shapes = shapes
        self.slices: dict[str, slice] = {}
        start = 0
        for name, shape in shapes:
            size = int(np.prod(shape)) if shape else 1
            self.slices[name] = slice(start, start + size)
            start += size
        self.buf = np.empty((steps, start))

    def view(self, name: str, k: int) -> FloatArray:
        shape = dict(self.shapes)[name]
        return self.buf[:k, self.slices[name]].reshape((k, *shape))


#: Called after every integrator step with the state at its start, the evaluation, the
#: accelerations over the step and the speed (sim/force_budget.py records through it).
StepHook = Callable[[State, Evaluation, FloatArray, float], None]


def run_blocks(
    sim: Simulation,
    on_progress: Callable[[float], None] | None = None,
    on_step: StepHook | None = None,
) -> Iterator[SampleBlock]:
    """Integrate to the end of the run, yielding samples block by block."""
    integ = sim.integrator
    dt = integ.dt
    sc = sim.scenario
    n_steps = round(sim.duration_s / dt)
    factor = sim.chain.factor
    per_block = max(factor, round(BLOCK_S / dt) // factor * factor)
    asm = sim.asm
    nw = asm.n_wheelsets
    buf = _StepBuffer(per_block, asm.n_bodies, nw)
    prim = asm.primary_elements
    st = sim.state
    pos_w = asm.position_m[:nw]
    contact_names = [name for name, _ in CONTACT_FIELDS]
    # each recorded contact field: its column of the applied wheel forces, or None (the
    # contact output at the end of the step)
    contact_columns = [
        (WHEEL_FORCE_FIELDS.index(n) if n in WHEEL_FORCE_FIELDS else None, n) for n in contact_names
    ]
    climbed = getattr(sim.contact, "climbed", None)
    step = 0
    while step < n_steps and sim.stop is None:
        k = min(per_block, n_steps - step)
        t_first = st.t
        for j in range(k):
            v_now = sc.speed_at(st.t)
            v_next = sc.speed_at(st.t + dt)
            try:
                new = integ.step(st, v_now, v_next)
            except ContactTableExitError as exc:
                i = exc.wheelset
                sim.stop = RunStop(
                    st.t,
                    sim.vehicle.wheelsets[i].wid,
                    "",
                    st.s_ref - float(pos_w[i]),
                    "left the contact tables",
                    f"lateral {st.q[i, 1] * 1e3:.1f} mm, roll {st.q[i, 3] * 1e3:.1f} mrad",
                )
                k = j
                break
            ev = integ.last
            acc = integ.last_acc
            if ev is None or acc is None:  # pragma: no cover - set by every step
                raise RuntimeError("integrator produced no evaluation")
            if on_step is not None:
                on_step(st, ev, acc, v_now)
            c = ev.contact
            # the truth: the wheel forces the step applied, the contact's details at its end
            applied = integ.last_applied
            wheels = integ.last_applied_wheels
            if wheels is None:  # pragma: no cover - set by every step
                raise RuntimeError("integrator recorded no applied contact force")
            buf.buf[j] = np.concatenate(
                [
                    st.q.ravel(),
                    st.v.ravel(),
                    acc.ravel(),
                    ev.kappa,
                    ev.kappa_rate,
                    ev.phi,
                    ev.phi_rate,
                    ev.deflection[prim].ravel(),
                    ev.deflection_rate[prim].ravel(),
                    (v_now, (v_next - v_now) / dt),
                    *[
                        wheels[:, i] if i is not None else getattr(applied, n).ravel()
                        for i, n in contact_columns
                    ],
                ]
            )
            if climbed is not None:
                up = climbed(c)
                if np.any(up):
                    sim.stop = _climb_stop(sim, c, up, st.t, st.s_ref, pos_w)
                    k = j + 1
                    st = new
                    break
            st = new
        step += k
        if k == 0:
            sim.state = st
            break
        geo = buf.view("geo", k)
        rec = StepRecord(
            q=buf.view("q", k),
            v=buf.view("v", k),
            acc=buf.view("acc", k),
            kappa=geo[:, 0],
            kappa_rate=geo[:, 1],
            phi=geo[:, 2],
            phi_rate=geo[:, 3],
            deflection=buf.view("deflection", k),
            deflection_rate=buf.view("deflection_rate", k),
            speed=buf.view("speed", k),
            accel_long=buf.view("accel_long", k),
        )
        sensor_rows = sim.sensors.read(rec)
        fields = {n: buf.view(f"c.{n}", k) for n in contact_names}
        truth_rows = truth_block(fields, _wheel_lift(sim.contact, fields), rec.q, rec.v)
        sensors, truth = sim.chain.process(np.concatenate([sensor_rows, truth_rows], axis=1))
        n = sensors.shape[0]
        first = round(t_first / dt)
        idx0 = -(-first // factor)  # first sample index in this block
        t = (idx0 + np.arange(n)) / sc.sensors.rate_hz
        if len(sc.speed_profile) > 1:
            s_ref = np.array([sc.distance_at(ti) for ti in t])
        else:
            s_ref = sc.speed_profile[0][1] * t
        speed = np.array([sc.speed_at(ti) for ti in t])
        ch = s_ref[:, None] - pos_w[None, :]
        flat = ch.ravel()
        trk = np.stack(
            [
                ch,
                sim.track.curvature(flat).reshape(ch.shape),
                sim.track.cant_angle(flat).reshape(ch.shape),
                sim.track.cant_m(flat).reshape(ch.shape),
                sim.track.section_code(flat).reshape(ch.shape).astype(float),
                np.broadcast_to(speed[:, None], ch.shape),
            ],
            -1,
        )
        sim.state = st
        if on_progress is not None:
            on_progress(k * dt)
        yield SampleBlock(t=t, sensors=sensors, truth=truth, track=trk)


def _wheel_lift(contact: Any, fields: dict[str, FloatArray]) -> FloatArray:
    """(T, nw, 2) wheel lift along the flange from the recorded contact fields."""
    s = fields["contact_s_wheel"][..., FLANGE]
    touching = fields["in_contact"][..., FLANGE] > 0.5
    flange = getattr(contact, "flange", None)
    if flange is None:
        return np.zeros(s.shape)
    lift: FloatArray = flange.lift(s, touching)
    return lift


def _climb_stop(
    sim: Simulation, out: Any, up: NDArray[np.bool_], t: float, s_ref: float, pos_w: FloatArray
) -> RunStop:
    """The stop record of the first wheel that climbed (wheelset order, left first)."""
    i, side = (int(x) for x in np.argwhere(up)[0])
    lift = sim.contact.wheel_lift(out)[i, side]
    flange = sim.contact.flange
    return RunStop(
        t,
        sim.vehicle.wheelsets[i].wid,
        ("left", "right")[side],
        s_ref - float(pos_w[i]),
        "flange climb",
        f"flange contact {(flange.h_tip_m - flange.h_steep_m - lift) * 1e3:.1f} mm below the "
        f"flange tip, wheel lift {lift * 1e3:.1f} mm, Y/Q at that step "
        f"{_yq(out, i, side):.2f}",
    )


def _yq(out: Any, i: int, side: int) -> float:
    """Field-side Y/Q of one wheel from a contact output (NaN when unloaded)."""
    q = float((out.Q_left, out.Q_right)[side][i])
    y = float((out.Y_left, out.Y_right)[side][i]) * (1.0 if side == 0 else -1.0)
    return y / q if q > 0.0 else float("nan")


@dataclass
class RunResult:
    """All samples of a run in memory (for tests and in-process calibration)."""

    sim: Simulation
    t: FloatArray
    sensors: FloatArray
    truth: FloatArray
    track: FloatArray
    wall_s: float

    def sensor(self, name: str) -> FloatArray:
        return self.sensors[:, self.sim.sensor_names.index(name)]

    def truth_of(self, name: str) -> FloatArray:
        return self.truth[:, self.sim.truth_names.index(name)]


def run_in_memory(scenario: Scenario, vehicle_path: str | Path, **kwargs: Any) -> RunResult:
    """Simulate and keep every sample; see :func:`prepare` for the keyword arguments."""
    t0 = time.perf_counter()
    sim = prepare(scenario, vehicle_path, **kwargs)
    blocks = list(run_blocks(sim))
    return RunResult(
        sim=sim,
        t=np.concatenate([b.t for b in blocks]),
        sensors=np.concatenate([b.sensors for b in blocks]),
        truth=np.concatenate([b.truth for b in blocks]),
        track=np.concatenate([b.track for b in blocks]),
        wall_s=time.perf_counter() - t0,
    )
