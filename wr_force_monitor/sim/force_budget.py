"""Force budget of each wheelset: every term of its equations against the contact forces.

The onboard balance (docs/physics.md section 4) reads the contact forces of a
wheelset off its Newton-Euler equations, keeping some terms and dropping
others. This module splits the reference model's own wheelset equations
(sim/equations.py, the lateral y, vertical z and roll coordinates) into
named terms, computed from the model's states at every integrator step, and
writes each term as its share of the three forces the estimator gives:
``H = Y_L + Y_R``, ``Q_L`` and ``Q_R`` (forces by the wheel on the rail,
track frame, docs/physics.md section 1). The terms add up to the true contact
forces to rounding.

Derivation (wheelset track frame; C = (C_y, C_z, C_x) the rails' force and
roll moment on the wheelset about its centre, M a its inertia, G_k every
other generalised force of sim/equations.py):

    M a = sum_k G_k + C + Delta          (Delta: the integrator's step term, below)
    H = -C_y,   Q_L + Q_R = C_z,
    C_x = sum_patches (rho_y Q_p + rho_z Y_p)
        = (Lc/2) (Q_L - Q_R) - r0 H + S + R_h

with rho the contact point relative to the wheelset centre, Lc and r0 the
nominal contact spacing and rolling radius the onboard balance assumes, and

    S   = sum_p rho_y Q_p - (Lc/2) (Q_L - Q_R)   lateral shift of the contact points
    R_h = C_x - sum_p rho_y Q_p + r0 H            height of the contact points
                                                   (rolling radius != r0, flange contact)

so ``Q_L - Q_R = (2/Lc) (C_x + r0 H - S - R_h)``. Each term k enters C as
``c_k`` (-G_k for a force, +M a for the inertia, -Delta for the step term);
its share is ``H_k = -c_k,y``, ``(Q_L + Q_R)_k = c_k,z``,
``(Q_L - Q_R)_k = (2/Lc)(c_k,x + r0 H_k)``, and S, R_h add
``-(2/Lc) S`` and ``-(2/Lc) R_h`` to ``Q_L - Q_R``; then
``Q_L = (sum + difference)/2``, ``Q_R = (sum - difference)/2``.

The terms (``TERMS``; ``ONBOARD`` marks those the onboard balance keeps):

* spring_lateral, damper_lateral: primary springs and dampers, y (K d, C d');
* spring_vertical, damper_vertical: the same, z, with the preload (the
  compression forces of docs/physics.md section 3) and their roll moment;
* inertia_lateral, inertia_vertical: wheelset mass times its acceleration
  relative to the track frame (y'', z'');
* curve_acceleration: m V^2 kappa of the moving track frame (centripetal);
* gravity: m g, in the canted track plane;
* (the last three together are the wheelset's specific force m f of docs/physics.md
  section 2, what the accelerometers read)
* roll_inertia: Ixx roll'' of the wheelset;
* gyroscopic: I_spin Omega w_z, the spinning wheelset yawing through the curve;
* spring_arm_roll: the primary forces' arms turned by the wheelset's roll
  ((theta x r) x F);
* contact_shift: S above;
* rolling_radius: R_h above;
* applied_load: constant applied forces (the free-wheelset set-up only);
* integrator_step: M a - G, what is left between the accelerations of the
  step and its forces. The contact force here and in the truth is the force
  the linearly implicit update applied (``SemiImplicitEuler.last_applied_*``),
  so the term is rounding (below 1 N rms on irregular track); it was 0.8-1.4
  kN rms on H and Q there while the truth was the contact output at the
  start of the step. A numerical term, not physics.

Everything comes from the model's own states (deflections and their rates of
the primary elements, accelerations, track geometry, the contact output);
nothing here knows the estimator. Per-step rows pass through the sensors'
anti-alias filter and decimation (a second :class:`SampleChain` with the same
settings), which is linear, so the sampled terms still add up to the sampled
truth.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any, Final

import numpy as np
from numpy.typing import NDArray

from wr_force_monitor.constants import GRAVITY
from wr_force_monitor.sim.bodies import Assembly
from wr_force_monitor.sim.equations import Evaluation
from wr_force_monitor.sim.errors import SimError
from wr_force_monitor.sim.integrator import State
from wr_force_monitor.sim.runner import SampleBlock, Simulation, run_blocks
from wr_force_monitor.sim.sensors import SampleChain

FloatArray = NDArray[np.float64]

#: The three forces of each wheelset the budget splits, in this order.
TARGETS: Final = ("H", "Q_left", "Q_right")

#: (term, kept by the onboard balance of docs/physics.md section 4), in column order.
TERM_SPEC: Final[tuple[tuple[str, bool], ...]] = (
    ("spring_lateral", True),
    ("damper_lateral", True),
    ("spring_vertical", True),
    ("damper_vertical", True),
    ("inertia_lateral", True),
    ("inertia_vertical", True),
    ("curve_acceleration", True),
    ("gravity", True),
    ("roll_inertia", False),
    ("gyroscopic", False),
    ("spring_arm_roll", False),
    ("contact_shift", False),
    ("rolling_radius", False),
    ("applied_load", False),
    ("integrator_step", False),
)
TERMS: Final = tuple(name for name, _ in TERM_SPEC)
ONBOARD: Final = tuple(name for name, kept in TERM_SPEC if kept)
NEGLECTED: Final = tuple(name for name, kept in TERM_SPEC if not kept)
_ONBOARD_MASK: Final = np.array([kept for _, kept in TERM_SPEC])

# generalised coordinates of a wheelset used here: y, z, roll (columns of the 6-vectors)
_YZR: Final = (1, 2, 3)


@dataclass(frozen=True)
class NominalGeometry:
    """The contact geometry the onboard balance assumes (vehicle file's shared block)."""

    contact_spacing_m: float  # Lc: full lateral distance of the two contact points
    wheel_radius_m: float  # r0: their depth below the axle

    def __post_init__(self) -> None:
        if not self.contact_spacing_m > 0:
            raise SimError(f"contact_spacing_m = {self.contact_spacing_m}: must be > 0")
        if not self.wheel_radius_m > 0:
            raise SimError(f"wheel_radius_m = {self.wheel_radius_m}: must be > 0")


@dataclass(frozen=True)
class WheelsetConstants:
    """What the budget needs of the assembly, for its wheelsets only (nw of them)."""

    mass_kg: FloatArray  # (nw,)
    roll_inertia: FloatArray  # (nw,) Ixx [kg m^2]
    spin_inertia: float  # [kg m^2]
    model_radius_m: float  # the model's r0 (spin V / r0)
    arm_m: FloatArray  # (nw, 2, 3) primary attachment points on the wheelset (left, right)
    stiffness: FloatArray  # (nw, 2, 3)
    damping: FloatArray  # (nw, 2, 3)
    preload: FloatArray  # (nw, 2, 3) force on the wheelset at zero deflection
    applied: FloatArray  # (nw, 3) constant applied force / moment (y, z, roll)

    @classmethod
    def of(cls, asm: Assembly) -> WheelsetConstants:
        """From an assembly whose wheelsets carry no element but their primary springs."""
        nw = asm.n_wheelsets
        prim = asm.primary_elements  # (nw, 2)
        wheelset_elements = np.flatnonzero((asm.elem_a < nw) | (asm.elem_b < nw))
        if sorted(wheelset_elements.tolist()) != sorted(prim.ravel().tolist()) or np.any(
            asm.elem_a[prim.ravel()] >= nw
        ):
            raise SimError("force budget: a wheelset carries an element other than its primaries")
        if np.any((asm.rot_a < nw) | (asm.rot_b < nw)):
            raise SimError("force budget: a rotational element acts on a wheelset")
        if np.any(asm.bump_stiffness[prim] != 0.0):
            raise SimError("force budget: a primary element has a bump stop")
        shape = (nw, prim.shape[1] if prim.size else 0, 3)
        return cls(
            mass_kg=asm.mass6[:nw, 0].copy(),
            roll_inertia=asm.mass6[:nw, 3].copy(),
            spin_inertia=float(asm.vehicle.wheelset_spin_inertia),
            model_radius_m=float(asm.vehicle.wheel_radius_m),
            arm_m=asm.r_a[prim].reshape(shape),
            stiffness=asm.stiffness[prim].reshape(shape),
            damping=asm.damping[prim].reshape(shape),
            preload=asm.preload_on_a[prim].reshape(shape),
            applied=asm.external_force[:nw][:, list(_YZR)].copy(),
        )


@dataclass
class StepInputs:
    """Model quantities of T integrator steps, per wheelset (nw), SI units."""

    q: FloatArray  # (T, nw, 6) displacements relative to the track frame
    v: FloatArray  # (T, nw, 6) their rates
    acc: FloatArray  # (T, nw, 6) accelerations over the step
    gen: FloatArray  # (T, nw, 6) generalised forces the equations gave (incl. contact)
    contact_gen: FloatArray  # (T, nw, 5) contact F_y, F_z, M_x, M_y, M_z on the wheelset
    wheels: FloatArray  # (T, nw, 4) Q_left, Q_right, Y_left, Y_right: the truth [N]
    patch_q: FloatArray  # (T, nw, 2, 2) Q of each patch [wheel, patch]
    contact_y: FloatArray  # (T, nw, 2, 2) lateral position of each contact point (track)
    deflection: FloatArray  # (T, nw, 2, 3) primary elements, left and right
    deflection_rate: FloatArray  # (T, nw, 2, 3)
    kappa: FloatArray  # (T, nw)
    phi: FloatArray  # (T, nw)
    speed: FloatArray  # (T,)


def budget_terms(
    inp: StepInputs, const: WheelsetConstants, nominal: NominalGeometry
) -> tuple[FloatArray, FloatArray]:
    """Terms (T, nw, len(TERMS), 3) and truth (T, nw, 3) of H, Q_left, Q_right [N].

    See the module docstring for the derivation; ``terms.sum(axis=2)`` equals
    ``truth`` to rounding when ``inp.gen`` is the sum of the model's forces.
    """
    T, nw = inp.q.shape[:2]
    m = const.mass_kg[None, :]
    lc = nominal.contact_spacing_m
    r0 = nominal.wheel_radius_m
    # generalised forces (y, z, roll) on the wheelset of each source, (T, nw, 3)
    spring_f = const.stiffness * inp.deflection + const.preload  # (T, nw, 2, 3)
    damper_f = const.damping * inp.deflection_rate
    arm = const.arm_m

    def on_wheelset(force: FloatArray) -> tuple[FloatArray, FloatArray]:
        """Split a primary force into its lateral and vertical parts, each with r x F (roll)."""
        lateral = np.zeros((T, nw, 3))
        vertical = np.zeros((T, nw, 3))
        lateral[..., 0] = force[..., 1].sum(-1)
        lateral[..., 2] = (-arm[..., 2] * force[..., 1]).sum(-1)
        vertical[..., 1] = force[..., 2].sum(-1)
        vertical[..., 2] = (arm[..., 1] * force[..., 2]).sum(-1)
        return lateral, vertical

    spring_lat, spring_vert = on_wheelset(spring_f)
    damper_lat, damper_vert = on_wheelset(damper_f)
    # the arms turned by the wheelset's roll and yaw ((theta x r) x F); the axle boxes
    # do not turn with the spin perturbation held in the pitch slot
    theta = inp.q[..., 3:6].copy()
    theta[..., 1] = 0.0
    theta_b = theta[:, :, None, :]
    rot = np.cross(theta_b, np.broadcast_to(arm, theta_b.shape[:2] + arm.shape[1:]))
    arm_moment = np.cross(rot, spring_f + damper_f)[..., 0].sum(-1)
    arm_roll = np.zeros((T, nw, 3))
    arm_roll[..., 2] = arm_moment
    cphi, sphi = np.cos(inp.phi), np.sin(inp.phi)
    v2k = (inp.speed**2)[:, None] * inp.kappa
    curve = np.zeros((T, nw, 3))
    curve[..., 0] = -m * v2k * cphi
    curve[..., 1] = m * v2k * sphi
    gravity = np.zeros((T, nw, 3))
    gravity[..., 0] = -m * GRAVITY * sphi
    gravity[..., 1] = -m * GRAVITY * cphi
    omega = inp.speed[:, None] / const.model_radius_m + inp.v[..., 4]
    wz = inp.v[..., 5] + inp.speed[:, None] * inp.kappa * cphi
    gyro = np.zeros((T, nw, 3))
    gyro[..., 2] = const.spin_inertia * omega * wz
    applied = np.broadcast_to(const.applied[None], (T, nw, 3))
    inertia_lat = np.zeros((T, nw, 3))
    inertia_lat[..., 0] = m * inp.acc[..., 1]
    inertia_vert = np.zeros((T, nw, 3))
    inertia_vert[..., 1] = m * inp.acc[..., 2]
    inertia_roll = np.zeros((T, nw, 3))
    inertia_roll[..., 2] = const.roll_inertia[None, :] * inp.acc[..., 3]
    gen = inp.gen[..., list(_YZR)]
    step = inertia_lat + inertia_vert + inertia_roll - gen
    # each term's part of C (the rails' generalised force on the wheelset)
    part = {
        "spring_lateral": -spring_lat,
        "damper_lateral": -damper_lat,
        "spring_vertical": -spring_vert,
        "damper_vertical": -damper_vert,
        "inertia_lateral": inertia_lat,
        "inertia_vertical": inertia_vert,
        "curve_acceleration": -curve,
        "gravity": -gravity,
        "roll_inertia": inertia_roll,
        "gyroscopic": -gyro,
        "spring_arm_roll": -arm_roll,
        "applied_load": -applied,
        "integrator_step": -step,
    }
    # the contact's own moment split: nominal levers, lateral shift, height
    q_l = inp.wheels[..., 0]
    q_r = inp.wheels[..., 1]
    h_true = inp.wheels[..., 2] + inp.wheels[..., 3]
    rho_y = inp.contact_y - inp.q[..., 1][:, :, None, None]
    lever = (rho_y * inp.patch_q).sum((-1, -2))
    shift = lever - 0.5 * lc * (q_l - q_r)
    height = inp.contact_gen[..., 2] - lever + r0 * h_true
    out = np.zeros((T, nw, len(TERMS), 3))
    for k, name in enumerate(TERMS):
        if name in ("contact_shift", "rolling_radius"):
            diff = -(2.0 / lc) * (shift if name == "contact_shift" else height)
            total = np.zeros_like(diff)
            h = np.zeros_like(diff)
        else:
            c = part[name]
            h = -c[..., 0]
            total = c[..., 1]
            diff = (2.0 / lc) * (c[..., 2] + r0 * h)
        out[:, :, k, 0] = h
        out[:, :, k, 1] = 0.5 * (total + diff)
        out[:, :, k, 2] = 0.5 * (total - diff)
    truth = np.stack([h_true, q_l, q_r], -1)
    return out, truth


def generalised_closure(inp: StepInputs, const: WheelsetConstants) -> FloatArray:
    """(T, nw, 3): the recorded generalised force minus the sum of the budget's sources.

    Zero (to rounding) when the budget knows every force of sim/equations.py on
    the wheelsets' y, z and roll; a new force in the equations shows here.
    """
    T, nw = inp.q.shape[:2]
    m = const.mass_kg[None, :]
    spring_f = const.stiffness * inp.deflection + const.preload
    damper_f = const.damping * inp.deflection_rate
    f = spring_f + damper_f
    arm = const.arm_m
    total = np.zeros((T, nw, 3))
    total[..., 0] = f[..., 1].sum(-1)
    total[..., 1] = f[..., 2].sum(-1)
    total[..., 2] = (arm[..., 1] * f[..., 2] - arm[..., 2] * f[..., 1]).sum(-1)
    theta = inp.q[..., 3:6].copy()
    theta[..., 1] = 0.0
    theta_b = theta[:, :, None, :]
    rot = np.cross(theta_b, np.broadcast_to(arm, theta_b.shape[:2] + arm.shape[1:]))
    total[..., 2] += np.cross(rot, f)[..., 0].sum(-1)
    cphi, sphi = np.cos(inp.phi), np.sin(inp.phi)
    v2k = (inp.speed**2)[:, None] * inp.kappa
    total[..., 0] -= m * (v2k * cphi + GRAVITY * sphi)
    total[..., 1] -= m * (GRAVITY * cphi - v2k * sphi)
    omega = inp.speed[:, None] / const.model_radius_m + inp.v[..., 4]
    wz = inp.v[..., 5] + inp.speed[:, None] * inp.kappa * cphi
    total[..., 2] += const.spin_inertia * omega * wz
    total += const.applied[None]
    total += inp.contact_gen[..., :3]
    gap: FloatArray = inp.gen[..., list(_YZR)] - total
    return gap


class StepRecorder:
    """Collects :class:`StepInputs` step by step (the ``on_step`` hook of ``run_blocks``)."""

    def __init__(self, sim: Simulation) -> None:
        self.nw = sim.asm.n_wheelsets
        self.prim = sim.asm.primary_elements
        self.integrator = sim.integrator
        self._rows: list[FloatArray] = []
        nw = self.nw
        self._layout: tuple[tuple[str, tuple[int, ...]], ...] = (
            ("q", (nw, 6)),
            ("v", (nw, 6)),
            ("acc", (nw, 6)),
            ("gen", (nw, 6)),
            ("contact_gen", (nw, 5)),
            ("wheels", (nw, 4)),
            ("patch_q", (nw, 2, 2)),
            ("contact_y", (nw, 2, 2)),
            ("deflection", (nw, 2, 3)),
            ("deflection_rate", (nw, 2, 3)),
            ("kappa", (nw,)),
            ("phi", (nw,)),
            ("speed", ()),
        )

    def __call__(self, st: State, ev: Evaluation, acc: FloatArray, speed: float) -> None:
        nw = self.nw
        # the contact force the step applied (the truth), in place of the start's
        integ = self.integrator
        c, wheels, contact_gen = (
            integ.last_applied,
            integ.last_applied_wheels,
            integ.last_applied_gen,
        )
        if c is None or wheels is None or contact_gen is None:  # pragma: no cover - every step
            raise SimError("force budget: the integrator recorded no applied contact")
        gen = ev.gen[:nw].copy()
        gen[:, 1:6] += contact_gen - ev.contact_gen
        self._rows.append(
            np.concatenate(
                [
                    st.q[:nw].ravel(),
                    st.v[:nw].ravel(),
                    acc[:nw].ravel(),
                    gen.ravel(),
                    np.ravel(contact_gen),
                    wheels.ravel(),
                    (np.asarray(c.Q_normal_part) + np.asarray(c.Q_creep_part)).ravel(),
                    np.ravel(c.contact_y),
                    ev.deflection[self.prim].ravel(),
                    ev.deflection_rate[self.prim].ravel(),
                    ev.kappa[:nw],
                    ev.phi[:nw],
                    (speed,),
                ]
            )
        )

    def take(self) -> StepInputs:
        """The steps recorded since the last call, as arrays."""
        rows = np.array(self._rows) if self._rows else np.zeros((0, self._width()))
        self._rows = []
        T = rows.shape[0]
        fields: dict[str, FloatArray] = {}
        start = 0
        for name, shape in self._layout:
            size = int(np.prod(shape)) if shape else 1
            fields[name] = rows[:, start : start + size].reshape((T, *shape))
            start += size
        return StepInputs(**fields)

    def _width(self) -> int:
        return sum(int(np.prod(s)) if s else 1 for _, s in self._layout)


@dataclass
class BudgetBlock:
    """One block of samples (the sensor rate) with its force budget."""

    samples: SampleBlock
    terms: FloatArray  # (k, nw, len(TERMS), 3) [N]
    truth: FloatArray  # (k, nw, 3) H, Q_left, Q_right of the contact [N]


def budget_blocks(
    sim: Simulation, nominal: NominalGeometry, on_progress: Any = None
) -> Iterator[BudgetBlock]:
    """Run ``sim`` to its end, yielding each block's samples with its force budget.

    The per-step terms pass through a copy of the run's anti-alias filter and
    decimation, so sample i of the budget belongs to sample i of the truth.
    """
    const = WheelsetConstants.of(sim.asm)
    recorder = StepRecorder(sim)
    nw = sim.asm.n_wheelsets
    width = nw * (len(TERMS) + 1) * 3
    chain = SampleChain(sim.scenario.sensors, sim.integrator.dt, [], width)
    for block in run_blocks(sim, on_progress, on_step=recorder):
        terms, truth = budget_terms(recorder.take(), const, nominal)
        rows = np.concatenate(
            [terms.reshape(terms.shape[0], -1), truth.reshape(truth.shape[0], -1)], 1
        )
        _, sampled = chain.process(rows)
        k = sampled.shape[0]
        cut = nw * len(TERMS) * 3
        yield BudgetBlock(
            samples=block,
            terms=sampled[:, :cut].reshape(k, nw, len(TERMS), 3),
            truth=sampled[:, cut:].reshape(k, nw, 3),
        )


def onboard_part(terms: FloatArray) -> FloatArray:
    """What the onboard balance accounts for: the sum of its kept terms, (..., 3)."""
    kept: FloatArray = terms[..., _ONBOARD_MASK, :].sum(-2)
    return kept
