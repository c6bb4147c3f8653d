"""Fixed-step semi-implicit Euler with a linearly implicit wheel-rail contact.

The suspension, the inertial frame terms and the car bodies are integrated
with symplectic (semi-implicit) Euler: ``v+ = v + dt a(q, v)``, ``q+ = q + dt v+``.
The contact is far stiffer (Hertz, ~1e9 N/m, and creep damping ~1e6 N s/m on
a 1100 kg wheelset at tram speeds), so for the wheelset coordinates
(y, z, roll, spin, yaw) its forces are linearised about the current state with the
Jacobians J_q, J_v from one batched contact evaluation (base state and eight
perturbed copies in the same call: four positions, five rates) and the update solves, per wheelset,

    (M - dt J_v - dt^2 J_q) dv = dt (F(q, v) + dt J_q v)

(linearly implicit Euler). The contact is implicit in time too: F and the
Jacobians are evaluated with the wheelsets at their start state on the rails
of the end of the step (curvature, irregularities, speed at t + dt), so the
rails' motion under the wheels over the step enters F exactly, not through a
linearised drift. (An earlier version evaluated them on the start's rails and
added J_q times the rails' drift, projected on y, z and roll; the projection
left the force the update applied 0.8-1.4 kN rms away from the contact force
recorded as the truth on irregular track: docs/reference-model.md, 'Force
budget'.) Steady states are exact regardless of the Jacobian; the step is
limited by the suspension, not by the contact.

The truth of a step is the contact force the update applied (``step``):
each wheel's Q and Y as the update's linear prediction, the contact's
details from the output at the end of the step.

With a track model (``sim.track_structure``) the rail and sleeper bodies
under each wheelset join that wheelset's implicit block: the contact sees
``rel = q_w + S q_t``, so its Jacobians with respect to the track
coordinates are ``J S`` (and ``S^T J``, ``S^T J S`` for the reaction on the
track), and the pads and ballast add their exact linear ``-K``, ``-C``; the
block of 5 + nt coordinates is solved the same way. The rail pads (~1e9 N/m
on ~170 kg of rail) are as stiff as the contact, which is why they are
implicit too.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from wr_force_monitor.errors import WrForceMonitorError
from wr_force_monitor.sim.equations import (
    ContactLinearisation,
    Evaluation,
    VehicleEquations,
    contact_mean,
    contact_rows,
)

FloatArray = NDArray[np.float64]

#: A step in which a contact patch closes, or whose end-of-step contact force (F_y, F_z
#: of a wheelset) misses the linearisation's prediction by more than this, is redone in
#: SUBSTEPS parts (on rigid track too: there a flange patch closing inside a 1.25 ms step
#: gave single-step wheel loads of up to 1.6 MN on the tram in R 50 m).
SUBSTEP_FORCE_TOLERANCE_N = 10000.0
SUBSTEPS = 4
#: Sub-steps of sub-steps at most this deep (1.25 ms -> 0.31 ms -> 78 us).
MAX_SUBSTEP_DEPTH = 2


class SimulationDivergedError(WrForceMonitorError):
    """The state became non-finite or left the range the contact tables cover."""


class ContactTableExitError(SimulationDivergedError):
    """A wheelset left the contact tables (derailed); ``wheelset`` is its index."""

    def __init__(self, message: str, wheelset: int) -> None:
        super().__init__(message)
        self.wheelset = wheelset


@dataclass(frozen=True)
class _Piece:
    """What one piece of a step (the step, or a sub-step) applied, with its share of it."""

    weight: float
    end: Any  # contact output at the piece's end state
    wheels: FloatArray  # (nw, 4) Q_left, Q_right, Y_left, Y_right of the update [N]
    gen: FloatArray  # (nw, 5) F_y, F_z, M_x, M_y, M_z of the update [N, N m]


@dataclass
class State:
    t: float
    s_ref: float  # chainage of the first wheelset
    q: FloatArray  # (nb, 6)
    v: FloatArray  # (nb, 6)
    track_q: FloatArray | None = None  # (nw, nt) track coordinates; None: undeflected
    track_v: FloatArray | None = None


class SemiImplicitEuler:
    """One step at a time; keeps the last evaluation and accelerations for the sensors."""

    def __init__(self, eq: VehicleEquations, dt: float, jacobian_interval: int = 1) -> None:
        if not dt > 0:
            raise WrForceMonitorError(f"integrator step dt = {dt} must be > 0")
        self.eq = eq
        self.dt = dt
        self.jacobian_interval = max(1, jacobian_interval)
        self._count = 0
        self._lin: ContactLinearisation | None = None
        asm = eq.asm
        self.inv_mass = asm.dof_mask / asm.mass6
        dofs = list(VehicleEquations.WHEELSET_DOFS)
        if dofs != [1, 2, 3, 4, 5]:  # pragma: no cover - the slice below relies on it
            raise RuntimeError("wheelset coordinates must be 1..5")
        nw, nt = asm.n_wheelsets, eq.nt
        td = eq.track_dynamics
        m_block = np.zeros((nw, 5 + nt, 5 + nt))
        for i in range(nw):
            m_block[i, :5, :5] = np.diag(asm.mass6[i, dofs])
            if td is not None:
                m_block[i, 5:, 5:] = np.diag(td.mass)
        self._M = m_block
        self._S = np.zeros((5, 0)) if td is None else td.S
        self._K = np.zeros((0, 0)) if td is None else td.stiffness
        self._C = np.zeros((0, 0)) if td is None else td.damping
        self.last: Evaluation | None = None
        self.last_acc: FloatArray | None = None
        #: what the last step applied (see :meth:`step`): the contact output at its end,
        #: the wheels' forces (nw, 4: Q_left, Q_right, Y_left, Y_right) and the
        #: generalised contact forces (nw, 5) of the update
        self.last_applied: Any = None
        self.last_applied_wheels: FloatArray | None = None
        self.last_applied_gen: FloatArray | None = None
        #: steps (and sub-steps) redone in SUBSTEPS parts so far
        self.substepped = 0

    def step(self, st: State, speed: float, speed_next: float) -> State:
        """Advance one step; ``last`` is the evaluation at its start, ``last_acc`` the
        accelerations over it, ``last_applied*`` the contact force it applied.

        The contact is implicit: the velocity update takes the contact force at
        the end of the step, linearised about the start state, so the force that
        accelerated the wheelsets is neither the contact output at the start nor
        the one at the end (on irregular track each is 0.2-1.5 kN rms away from
        it). ``last_applied_gen`` is that force exactly (F_y, F_z, M_x, M_y, M_z:
        M a minus every other force), ``last_applied_wheels`` the same linear
        prediction of each wheel's Q and Y (they add up to F_y and F_z), with
        sub-steps the mean over them weighted by their share of the step; the
        truth of the step. ``last_applied`` is the contact output at the end of
        the step (sub-steps: their mean), for the contact's details (patches,
        angles, contact points); its F_y, F_z are within ``SUBSTEP_FORCE_TOLERANCE_N``
        of the applied ones (else the step is sub-stepped).
        """
        new, ev, pieces = self._advance(st, speed, speed_next, self.dt, 0)
        self.last = ev
        self.last_acc = (new.v - st.v) / self.dt
        self.last_applied = contact_mean([(p.weight, p.end) for p in pieces])
        self.last_applied_wheels = sum((p.weight * p.wheels for p in pieces), np.zeros(1))
        self.last_applied_gen = sum((p.weight * p.gen for p in pieces), np.zeros(1))
        return new

    def _advance(
        self, st: State, speed: float, speed_next: float, dt: float, depth: int
    ) -> tuple[State, Evaluation, list[_Piece]]:
        """One linearly implicit step of length dt (sub-stepped where the linearisation fails).

        Returns the end state, the evaluation at the start and what each piece of the step
        applied (one piece unless sub-stepped).
        """
        eq, nw, nt = self.eq, self.eq.nw, self.eq.nt
        # the contact is implicit in time as well: its base is the wheelsets' start state
        # on the rails (curvature, irregularities, speed) of the end of the step
        s_end = st.s_ref + 0.5 * dt * (speed + speed_next)
        kappa_e, chain_e = self._wheelset_track(s_end)
        rails_e = eq.rails(kappa_e, eq.rail_offsets(chain_e))
        tq = np.zeros((nw, nt)) if st.track_q is None else st.track_q
        tv = np.zeros((nw, nt)) if st.track_v is None else st.track_v
        qr, vr = eq.relative_to_rails(st.q[:nw], st.v[:nw], tq, tv)
        lin = self._lin
        if lin is None or depth > 0 or self._count % self.jacobian_interval == 0:
            lin = eq.contact_jacobian_relative(qr, vr, speed_next, rails_e)
            self._lin = lin
            out, base, wheels = lin.out, lin.base, lin.wheels
        else:
            out = eq.evaluate_contact(qr, vr, speed_next, rails_e, 1)
            base, wheels = eq.contact_generalised(out), eq.wheel_forces(out)
        Jq, Jv = lin.Jq, lin.Jv
        if depth == 0:
            self._count += 1
        outside = getattr(out, "outside_table", None)
        if outside is not None and outside.any():
            i = int(np.argmax(outside))
            raise ContactTableExitError(
                f"wheelset {eq.asm.names[i]} left the contact tables at t = {st.t:.3f} s "
                f"(chainage {st.s_ref:.2f} m, lateral {st.q[i, 1] * 1e3:.1f} mm, roll "
                f"{st.q[i, 3] * 1e3:.1f} mrad): flange climb, derailment or an unstable run",
                i,
            )
        ev = eq.evaluate(st.s_ref, speed, st.q, st.v, out, base, (speed_next - speed) / dt, tq, tv)
        acc = ev.gen * self.inv_mass
        v_new = st.v + dt * acc
        w = slice(1, 6)  # the wheelset coordinates y, z, roll, spin, yaw (WHEELSET_DOFS)
        Aq, Av = self._block_jacobians(Jq, Jv)
        A = self._M - dt * Av - dt * dt * Aq
        vb = np.concatenate([st.v[:nw, w], tv], axis=1)
        fb = np.concatenate([ev.gen[:nw, w], ev.track_gen], axis=1)
        rhs = dt * (fb + dt * (Aq @ vb[:, :, None])[:, :, 0])
        vb_new = vb + np.linalg.solve(A, rhs[:, :, None])[:, :, 0]
        v_new[:nw, w] = vb_new[:, :5]
        v_new *= self.eq.asm.dof_mask
        q_new = st.q + dt * v_new
        tv_new = vb_new[:, 5:]
        tq_new = tq + dt * tv_new
        # the contact force this update applied: the linear prediction at the end of the
        # step, in the wheelsets' coordinates relative to the rail bodies
        rel_q = dt * v_new[:nw, w]
        rel_v = v_new[:nw, w] - st.v[:nw, w]
        if nt:
            rel_q = rel_q + dt * (tv_new @ self._S.T)
            rel_v = rel_v + (tv_new - tv) @ self._S.T
        gen_applied = base + (Jq @ rel_q[:, :, None] + Jv @ rel_v[:, :, None])[:, :, 0]
        wheels_applied = (
            wheels
            + (lin.wheels_Jq @ rel_q[:, :, None] + lin.wheels_Jv @ rel_v[:, :, None])[:, :, 0]
        )
        # with a track model the position Jacobians are limited entry by entry (minmod,
        # equations.contact_jacobian), so the wheels' prediction can miss F_y, F_z by up
        # to a few hundred N at a jump of the contact; the gap is shared by the two
        # wheels, keeping H = -F_y and Q_left + Q_right = F_z of the update exact
        gap_y = -gen_applied[:, 0] - wheels_applied[:, 2] - wheels_applied[:, 3]
        gap_z = gen_applied[:, 1] - wheels_applied[:, 0] - wheels_applied[:, 1]
        half_z, half_y = 0.5 * gap_z, 0.5 * gap_y
        wheels_applied[:, 0] += half_z
        wheels_applied[:, 1] += half_z
        wheels_applied[:, 2] += half_y
        wheels_applied[:, 3] += half_y
        if not math.isfinite(q_new.sum() + v_new.sum() + tq_new.sum()):
            raise SimulationDivergedError(
                f"the simulation diverged at t = {st.t:.4f} s (chainage {st.s_ref:.2f} m); "
                "reduce integrator.step_s"
            )
        new = State(
            t=st.t + dt,
            s_ref=s_end,
            q=q_new,
            v=v_new,
            track_q=tq_new if nt else None,
            track_v=tv_new if nt else None,
        )
        # the start state as the end-of-step check takes it (the same as qr, vr unless
        # a state without track coordinates runs on a track model)
        if st.track_q is None and eq.track_dynamics is not None:
            q0, v0 = st.q[:nw], st.v[:nw]
        else:
            q0, v0 = qr, vr
        q1, v1 = eq.relative_to_rails(new.q[:nw], new.v[:nw], new.track_q, new.track_v)
        if depth >= MAX_SUBSTEP_DEPTH:
            end = eq.evaluate_contact(q1, v1, speed_next, rails_e, 1)
            return new, ev, [_Piece(1.0, end, wheels_applied, gen_applied)]
        held, end = self._linearisation_held(q0, v0, q1, v1, speed_next, rails_e, Jq, Jv)
        if held:
            return new, ev, [_Piece(1.0, end, wheels_applied, gen_applied)]
        self.substepped += 1
        sub = st
        n = SUBSTEPS
        pieces: list[_Piece] = []
        for k in range(n):
            v_a = speed + (speed_next - speed) * k / n
            v_b = speed + (speed_next - speed) * (k + 1) / n
            sub, _, parts = self._advance(sub, v_a, v_b, dt / n, depth + 1)
            pieces += [_Piece(p.weight / n, p.end, p.wheels, p.gen) for p in parts]
        self._lin = None  # the next step takes a fresh Jacobian
        new = State(new.t, new.s_ref, sub.q, sub.v, sub.track_q, sub.track_v)
        return new, ev, pieces

    def _linearisation_held(
        self,
        q0: FloatArray,
        v0: FloatArray,
        q1: FloatArray,
        v1: FloatArray,
        speed_next: float,
        rails: FloatArray,
        Jq: FloatArray,
        Jv: FloatArray,
    ) -> tuple[bool, Any]:
        """Whether the contact force at the end of the step is the linearisation's prediction,
        and the contact output at the end of the step.

        A patch closing (or a large contact-point jump) inside the step breaks it: the
        light rail bodies of the track model, and on rigid track the wheelset itself,
        then take the unlinearised jump in one explicit kick (a 1 MN spike at a flange
        contact with 1.25 ms); the step is then redone in SUBSTEPS parts. The rails under the wheelset
        (curvature, irregularities) at the end of the step are the same for the
        prediction and the actual force: one batched contact call evaluates the
        start state (q0, v0) and the end state (q1, v1), relative to the rail bodies,
        on them (``rails``: VehicleEquations.rails at the end of the step). Compared:
        F_y, F_z per wheelset, within SUBSTEP_FORCE_TOLERANCE_N.
        """
        eq, nw = self.eq, self.eq.nw
        out = eq.evaluate_contact(
            np.concatenate([q0, q1]), np.concatenate([v0, v1]), speed_next, rails, 2
        )
        g = eq.contact_generalised(out)
        dq = (q1 - q0)[:, 1:6, None]
        dv = (v1 - v0)[:, 1:6, None]
        predicted = g[:nw] + (Jq @ dq)[:, :, 0] + (Jv @ dv)[:, :, 0]
        miss = np.abs(g[nw:, :2] - predicted[:, :2])
        patches = np.asarray(out.in_contact).reshape(2, nw, -1)
        closed = patches[1] & ~patches[0]  # a patch that was open at the start of the step
        held = not (closed.any() or miss.max() > SUBSTEP_FORCE_TOLERANCE_N)
        return held, contact_rows(out, nw, 2 * nw)

    def _block_jacobians(self, Jq: FloatArray, Jv: FloatArray) -> tuple[FloatArray, FloatArray]:
        """Per wheelset (nw, 5 + nt, 5 + nt): d(forces)/d(q), d(forces)/d(v) of the implicit block.

        Contact on the relative coordinates rel = q_w + S q_t, pads and ballast -K, -C.
        """
        if self.eq.nt == 0:
            return Jq, Jv
        S, St = self._S, self._S.T
        nw, n = Jq.shape[0], 5 + self.eq.nt
        out = []
        for J, lin in ((Jq, self._K), (Jv, self._C)):
            JS = J @ S
            block = np.empty((nw, n, n))
            block[:, :5, :5] = J
            block[:, :5, 5:] = JS
            block[:, 5:, :5] = St @ J
            block[:, 5:, 5:] = St @ JS - lin
            out.append(block)
        return out[0], out[1]

    def _wheelset_track(self, s_ref: float) -> tuple[FloatArray, FloatArray]:
        path = self.eq.path
        row = path.row(s_ref)
        nw = self.eq.nw
        return path.get(row, "kappa")[:nw], path.get(row, "chainage")[:nw]
