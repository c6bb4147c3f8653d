"""Fixed-step semi-implicit Euler with a linearly implicit wheel-rail contact.

The suspension, the inertial frame terms and the car bodies are integrated
with symplectic (semi-implicit) Euler: ``v+ = v + dt a(q, v)``, ``q+ = q + dt v+``.
The contact is far stiffer (Hertz, ~1e9 N/m, and creep damping ~1e6 N s/m on
a 1100 kg wheelset at tram speeds), so for the wheelset coordinates
(y, z, roll, spin, yaw) its forces are linearised about the current state with the
Jacobians J_q, J_v from one batched contact evaluation (base state and eight
perturbed copies in the same call: four positions, five rates) and the update solves, per wheelset,

    (M - dt J_v - dt^2 J_q) dv = dt (F(q, v) + dt J_q v)

(linearly implicit Euler). Steady states are exact regardless of the
Jacobian; the step is limited by the suspension, not by the contact.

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

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from wr_force_monitor.errors import WrForceMonitorError
from wr_force_monitor.sim.equations import Evaluation, VehicleEquations
from wr_force_monitor.sim.irregularities import RailOffsets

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
        self._Jq: FloatArray | None = None
        self._Jv: FloatArray | None = None
        self._half_spacing = float(getattr(eq.contact, "contact_half_spacing_m", 0.75))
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
        #: steps (and sub-steps) redone in SUBSTEPS parts so far
        self.substepped = 0

    def step(self, st: State, speed: float, speed_next: float) -> State:
        new, ev = self._advance(st, speed, speed_next, self.dt, 0)
        self.last = ev
        self.last_acc = (new.v - st.v) / self.dt
        return new

    def _advance(
        self, st: State, speed: float, speed_next: float, dt: float, depth: int
    ) -> tuple[State, Evaluation]:
        """One linearly implicit step of length dt (sub-stepped where the linearisation fails)."""
        eq, nw, nt = self.eq, self.eq.nw, self.eq.nt
        kappa_w, chain_w = self._wheelset_track(st.s_ref)
        offsets = eq.rail_offsets(chain_w)
        tq = np.zeros((nw, nt)) if st.track_q is None else st.track_q
        tv = np.zeros((nw, nt)) if st.track_v is None else st.track_v
        Jq, Jv = self._Jq, self._Jv
        if Jq is None or Jv is None or depth > 0 or self._count % self.jacobian_interval == 0:
            out, base, Jq, Jv = eq.contact_jacobian(
                st.q, st.v, speed, kappa_w, offsets, track_q=tq, track_v=tv
            )
            self._Jq, self._Jv = Jq, Jv
        else:
            qr, vr = eq.relative_to_rails(st.q[:nw], st.v[:nw], tq, tv)
            out = eq.contact.evaluate(eq.contact_input(qr, vr, speed, kappa_w, offsets, 1))
            base = eq.contact_generalised(out)
        if depth == 0:
            self._count += 1
        outside = getattr(out, "outside_table", None)
        if outside is not None and np.any(outside):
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
        # the contact depends on the wheelset's position relative to the rails: the
        # rails' own motion over the step enters the linearised end-of-step force like
        # the wheelset's (without it the lag of one step acts as a damper
        # k_contact * dt ~ 3 MN s/m between wheel and rail whenever the rails move,
        # e.g. on a dip or a ramp); with a track model its reaction on the rail bodies too
        drift = self._rail_drift(chain_w, 0.5 * dt * (speed + speed_next), offsets)
        shift = (Jq @ drift[:, :, None])[:, :, 0]
        if nt:
            shift = np.concatenate([shift, shift @ self._S], axis=1)
        rhs = dt * (fb + dt * (Aq @ vb[:, :, None])[:, :, 0] - shift)
        vb_new = vb + np.linalg.solve(A, rhs[:, :, None])[:, :, 0]
        v_new[:nw, w] = vb_new[:, :5]
        v_new *= self.eq.asm.dof_mask
        q_new = st.q + dt * v_new
        tv_new = vb_new[:, 5:]
        tq_new = tq + dt * tv_new
        if not np.isfinite(q_new.sum() + v_new.sum() + tq_new.sum()):
            raise SimulationDivergedError(
                f"the simulation diverged at t = {st.t:.4f} s (chainage {st.s_ref:.2f} m); "
                "reduce integrator.step_s"
            )
        new = State(
            t=st.t + dt,
            s_ref=st.s_ref + 0.5 * dt * (speed + speed_next),
            q=q_new,
            v=v_new,
            track_q=tq_new if nt else None,
            track_v=tv_new if nt else None,
        )
        held = depth >= MAX_SUBSTEP_DEPTH or self._linearisation_held(st, new, speed_next, Jq, Jv)
        if not held:
            self.substepped += 1
            sub = st
            n = SUBSTEPS
            for k in range(n):
                v_a = speed + (speed_next - speed) * k / n
                v_b = speed + (speed_next - speed) * (k + 1) / n
                sub, _ = self._advance(sub, v_a, v_b, dt / n, depth + 1)
            self._Jq = None  # the next step takes a fresh Jacobian
            new = State(new.t, new.s_ref, sub.q, sub.v, sub.track_q, sub.track_v)
        return new, ev

    def _linearisation_held(
        self,
        st: State,
        new: State,
        speed_next: float,
        Jq: FloatArray,
        Jv: FloatArray,
    ) -> bool:
        """Whether the contact force at the end of the step is the linearisation's prediction.

        A patch closing (or a large contact-point jump) inside the step breaks it: the
        light rail bodies of the track model, and on rigid track the wheelset itself,
        then take the unlinearised jump in one explicit kick (a 1 MN spike at a flange
        contact with 1.25 ms); the step is then redone in SUBSTEPS parts. The rails under the wheelset
        (curvature, irregularities) at the end of the step are the same for the
        prediction and the actual force: one batched contact call evaluates the
        start state and the end state on them. Compared: F_y, F_z per wheelset,
        within SUBSTEP_FORCE_TOLERANCE_N.
        """
        eq, nw = self.eq, self.eq.nw
        kappa_n, chain_n = self._wheelset_track(new.s_ref)
        off_n = eq.rail_offsets(chain_n)
        q0, v0 = eq.relative_to_rails(st.q[:nw], st.v[:nw], st.track_q, st.track_v)
        q1, v1 = eq.relative_to_rails(new.q[:nw], new.v[:nw], new.track_q, new.track_v)
        out = eq.contact.evaluate(
            eq.contact_input(
                np.concatenate([q0, q1]), np.concatenate([v0, v1]), speed_next, kappa_n, off_n, 2
            )
        )
        g = eq.contact_generalised(out)
        dq = (q1 - q0)[:, 1:6, None]
        dv = (v1 - v0)[:, 1:6, None]
        predicted = g[:nw] + (Jq @ dq)[:, :, 0] + (Jv @ dv)[:, :, 0]
        miss = np.abs(g[nw:, :2] - predicted[:, :2])
        patches = np.asarray(out.in_contact).reshape(2, nw, -1)
        closed = patches[1] & ~patches[0]  # a patch that was open at the start of the step
        return not (np.any(closed) or np.max(miss) > SUBSTEP_FORCE_TOLERANCE_N)

    def _rail_drift(self, chain_w: FloatArray, ds: float, offsets: RailOffsets) -> FloatArray:
        """(nw, 5) change of the rails' position over a step of ds [m], as the contact sees it.

        In the wheelset's contact coordinates (y, z, roll, spin, yaw): the mean
        lateral and vertical rail offsets and the roll of the rail pair,
        (dz_left - dz_right) / (2 * contact half spacing); the gauge change (rails
        apart) has no such coordinate and is left to the next step.
        """
        eq = self.eq
        drift = np.zeros((eq.nw, 5))
        if eq.irr is None:
            return drift
        end = eq.rail_offsets(chain_w + ds)
        drift[:, 0] = 0.5 * (end.left_dy + end.right_dy - offsets.left_dy - offsets.right_dy)
        dl = end.left_dz - offsets.left_dz
        dr = end.right_dz - offsets.right_dz
        drift[:, 1] = 0.5 * (dl + dr)
        drift[:, 2] = (dl - dr) / (2.0 * self._half_spacing)
        return drift

    def _block_jacobians(self, Jq: FloatArray, Jv: FloatArray) -> tuple[FloatArray, FloatArray]:
        """Per wheelset (nw, 5 + nt, 5 + nt): d(forces)/d(q), d(forces)/d(v) of the implicit block.

        Contact on the relative coordinates rel = q_w + S q_t, pads and ballast -K, -C.
        """
        if self.eq.nt == 0:
            return Jq, Jv
        S, St = self._S, self._S.T
        out = []
        for J, lin in ((Jq, self._K), (Jv, self._C)):
            JS = J @ S
            top = np.concatenate([J, JS], axis=2)
            bottom = np.concatenate([St @ J, St @ JS - lin], axis=2)
            out.append(np.concatenate([top, bottom], axis=1))
        return out[0], out[1]

    def _wheelset_track(self, s_ref: float) -> tuple[FloatArray, FloatArray]:
        path = self.eq.path
        row = path.row(s_ref)
        nw = self.eq.nw
        return path.get(row, "kappa")[:nw], path.get(row, "chainage")[:nw]
