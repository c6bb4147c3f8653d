"""Equations of motion of the reference vehicle in the moving track frames.

Each body i moves with the track frame at its own chainage ``s_i`` (speed V
imposed). Newton-Euler in that frame (small displacements u relative to it,
derivation in docs/reference-model.md):

    m (y'' + V^2 kappa cos(phi) + g sin(phi)) = F_y
    m (z'' - V^2 kappa sin(phi) + g cos(phi)) = F_z
    Ixx (roll'')                         = M_x  (+ I_spin Omega w_z, wheelsets)
    Iyy (pitch'')                        = M_y
    Izz (yaw'' + V^2 kappa' cos(phi))    = M_z  (- I_spin Omega w_x, wheelsets)

with w_z = yaw' + V kappa cos(phi) and w_x = roll' + V phi' the absolute rates.
F and M are suspension forces (computed from attachment-point displacements,
see :class:`PathTable` for the curve geometry between the bodies' frames) and,
on wheelsets, the contact forces from ``contact.evaluate``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Final, Protocol

import numpy as np
from numpy.typing import NDArray

from wr_force_monitor.constants import GRAVITY
from wr_force_monitor.sim.bodies import Assembly
from wr_force_monitor.sim.irregularities import RailOffsets, no_offsets
from wr_force_monitor.sim.track import Track
from wr_force_monitor.sim.track_features import RailOffsetSource
from wr_force_monitor.sim.track_structure import TrackDynamics

FloatArray = NDArray[np.float64]

#: Grid step of the precomputed path geometry [m].
PATH_STEP_M = 0.05


class ContactOutputLike(Protocol):
    force_on_wheelset: FloatArray
    moment_on_wheelset: FloatArray


class ContactLike(Protocol):
    """What the equations need of ``sim.contact.WheelRailContact``."""

    def evaluate(self, inp: Any) -> Any: ...


def _rx(phi: FloatArray) -> FloatArray:
    c, s = np.cos(phi), np.sin(phi)
    o, z = np.ones_like(phi), np.zeros_like(phi)
    return np.stack(
        [np.stack([o, z, z], -1), np.stack([z, c, -s], -1), np.stack([z, s, c], -1)], -2
    )


def _rz(psi: FloatArray) -> FloatArray:
    c, s = np.cos(psi), np.sin(psi)
    o, z = np.ones_like(psi), np.zeros_like(psi)
    return np.stack(
        [np.stack([c, -s, z], -1), np.stack([s, c, z], -1), np.stack([z, z, o], -1)], -2
    )


def cross(a: FloatArray, b: FloatArray) -> FloatArray:
    """Row-wise cross product of (n, 3) arrays (faster than np.cross for small n)."""
    out = np.empty_like(b)
    out[:, 0] = a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1]
    out[:, 1] = a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2]
    out[:, 2] = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
    return out


class PathTable:
    """Curve geometry seen by every body and element, on a grid of the reference chainage.

    The reference chainage ``s`` is that of the first wheelset; body i is at
    ``s - position_i``. Stored per grid node and interpolated linearly:

    * per body: kappa, d kappa/ds, phi_se, d phi_se/ds, cant h, section code;
    * per element: the rotation R_ab from the track frame of body b to that of
      body a (Rx(-phi_a) Rz(dpsi) Rx(phi_b)), the nominal gap
      G = o_ab + R_ab (c_b + r_b) - (c_a + r_a) between the attachment points at
      zero displacement (the versine of a chord in a curve, the twist in a cant
      ramp) and dG/ds;
    * per rotational element: the small-angle vector of R_ab.
    """

    def __init__(self, asm: Assembly, track: Track, s_min: float, s_max: float) -> None:
        self.step = PATH_STEP_M
        n = int(np.ceil((s_max - s_min) / self.step)) + 2
        self.s0 = s_min
        s: FloatArray = s_min + self.step * np.arange(n, dtype=np.float64)
        self.n = n
        nb = asm.n_bodies
        sb = s[:, None] - asm.position_m[None, :]  # (n, nb)
        flat = sb.ravel()
        cols: dict[str, FloatArray] = {
            "kappa": track.curvature(flat).reshape(n, nb),
            "kappa_rate": track.curvature_rate(flat).reshape(n, nb),
            "phi": track.cant_angle(flat).reshape(n, nb),
            "phi_rate": track.cant_angle_rate(flat).reshape(n, nb),
            "cant": track.cant_m(flat).reshape(n, nb),
            "section": track.section_code(flat).reshape(n, nb).astype(float),
            "chainage": sb,
        }
        ea, eb = asm.elem_a, asm.elem_b
        E = ea.shape[0]
        R, o = self._frames(track, s, asm.position_m[ea], asm.position_m[eb])
        c_a = np.zeros((E, 3))
        c_a[:, 2] = asm.com_height_m[ea]
        c_b = np.zeros((E, 3))
        c_b[:, 2] = asm.com_height_m[eb]
        G = o + np.einsum("neij,ej->nei", R, c_b + asm.r_b) - (c_a + asm.r_a)[None]
        dG = np.gradient(G, self.step, axis=0)
        cols["R"] = R.reshape(n, E * 9)
        cols["G"] = G.reshape(n, E * 3)
        cols["dG"] = dG.reshape(n, E * 3)
        if asm.rot_a.shape[0]:
            Rr, _ = self._frames(track, s, asm.position_m[asm.rot_a], asm.position_m[asm.rot_b])
            ang = 0.5 * np.stack(
                [
                    Rr[..., 2, 1] - Rr[..., 1, 2],
                    Rr[..., 0, 2] - Rr[..., 2, 0],
                    Rr[..., 1, 0] - Rr[..., 0, 1],
                ],
                -1,
            )
            cols["Rr"] = Rr.reshape(n, -1)
            cols["rot_angle"] = ang.reshape(n, -1)
            cols["rot_rate"] = np.gradient(ang, self.step, axis=0).reshape(n, -1)
        self._names = list(cols)
        body_keys = ["kappa", "kappa_rate", "phi", "phi_rate", "cant", "section", "chainage"]
        if self._names[:7] != body_keys:  # pragma: no cover - the dict order above
            raise RuntimeError("per-body path columns out of order")
        self._slices: dict[str, slice] = {}
        start = 0
        for k in self._names:
            w = cols[k].shape[1]
            self._slices[k] = slice(start, start + w)
            start += w
        self.table = np.concatenate([cols[k] for k in self._names], axis=1)
        self._body_block = slice(0, self._slices["chainage"].stop)
        self._E = E
        self._R = int(asm.rot_a.shape[0])
        # (name -> columns, shape of one row's view) for get()
        self._views: dict[str, tuple[slice, tuple[int, ...] | None]] = {
            k: (
                self._slices[k],
                (-1, 3, 3)
                if k in ("R", "Rr")
                else (-1, 3)
                if k in ("G", "dG", "rot_angle", "rot_rate")
                else None,
            )
            for k in self._names
        }
        # the rows of the last two chainages asked for: a step asks for its start and
        # its end, the next step for its end and the one after (the same rows, the
        # same bits, computed once)
        self._cache_s = [float("nan"), float("nan")]
        self._cache_row: list[FloatArray] = [self.table[0], self.table[0]]

    @staticmethod
    def _frames(
        track: Track, s: FloatArray, pos_a: FloatArray, pos_b: FloatArray
    ) -> tuple[FloatArray, FloatArray]:
        n, E = s.shape[0], pos_a.shape[0]
        sa = (s[:, None] - pos_a[None, :]).ravel()
        sb = (s[:, None] - pos_b[None, :]).ravel()
        dx, dy, dpsi = track.relative_pose(sa, sb)
        phi_a = track.cant_angle(sa)
        phi_b = track.cant_angle(sb)
        rxa_t = np.swapaxes(_rx(phi_a), -1, -2)
        R = rxa_t @ _rz(dpsi) @ _rx(phi_b)
        o = np.einsum("kij,kj->ki", rxa_t, np.stack([dx, dy, np.zeros_like(dx)], -1))
        return R.reshape(n, E, 3, 3), o.reshape(n, E, 3)

    def row(self, s_ref: float) -> FloatArray:
        """The table interpolated at the reference chainage ``s_ref`` [m] (read only)."""
        cs = self._cache_s
        if s_ref == cs[0]:
            return self._cache_row[0]
        if s_ref == cs[1]:
            return self._cache_row[1]
        x = (s_ref - self.s0) / self.step
        i = min(max(int(x // 1), 0), self.n - 2)
        w = x - i
        t = self.table
        row: FloatArray = t[i] + w * (t[i + 1] - t[i])
        # the older of the two cached rows makes way
        cs[1], self._cache_row[1] = cs[0], self._cache_row[0]
        cs[0], self._cache_row[0] = s_ref, row
        return row

    def bodies(self, row: FloatArray) -> FloatArray:
        """(7, nb): kappa, kappa_rate, phi, phi_rate, cant, section, chainage of every body."""
        block: FloatArray = row[self._body_block].reshape(7, -1)
        return block

    def get(self, row: FloatArray, name: str) -> FloatArray:
        cols, shape = self._views[name]
        v = row[cols]
        return v if shape is None else v.reshape(shape)


#: The wheel forces of a contact output (``VehicleEquations.wheel_forces``), in order.
WHEEL_FORCE_FIELDS: Final = ("Q_left", "Q_right", "Y_left", "Y_right")


@dataclass
class Evaluation:
    """Everything computed at one instant that sensors and truth use."""

    gen: FloatArray  # (nb, 6) generalised forces incl. inertial frame terms
    kappa: FloatArray  # (nb,)
    kappa_rate: FloatArray
    phi: FloatArray
    phi_rate: FloatArray
    cant: FloatArray
    section: FloatArray
    chainage: FloatArray
    deflection: FloatArray  # (E, 3) point b minus point a, frame of a
    deflection_rate: FloatArray  # (E, 3)
    contact: Any  # ContactOutput of the base (unperturbed) wheelsets
    contact_gen: FloatArray  # (nw, 5) F_y, F_z, M_x, M_y, M_z of the contact on each wheelset
    track_gen: FloatArray  # (nw, nt) forces on the track coordinates (nt = 0: rigid track)


@dataclass
class ContactLinearisation:
    """The contact at a base state and its Jacobians (``VehicleEquations.contact_jacobian``).

    ``base`` and ``Jq``, ``Jv``: the generalised forces (F_y, F_z, M_x, M_y, M_z) on
    each wheelset and their derivatives with respect to (y, z, roll, spin, yaw);
    ``wheels`` and ``wheels_Jq``, ``wheels_Jv`` the same for each wheel's force on
    the rail (Q_left, Q_right, Y_left, Y_right): the generalised forces are sums of
    the wheels' (F_y = -(Y_left + Y_right), F_z = Q_left + Q_right), so a linear
    prediction of the wheels adds up to that of F_y and F_z.
    """

    out: Any  # ContactOutput of the base (unperturbed) wheelsets
    base: FloatArray  # (nw, 5)
    Jq: FloatArray  # (nw, 5, 5)
    Jv: FloatArray  # (nw, 5, 5)
    wheels: FloatArray  # (nw, 4)
    wheels_Jq: FloatArray  # (nw, 4, 5)
    wheels_Jv: FloatArray  # (nw, 4, 5)


class VehicleEquations:
    """Forces and accelerations of the assembly on a track, vectorised over bodies."""

    #: wheelset coordinates handled implicitly with the contact Jacobian
    WHEELSET_DOFS = (1, 2, 3, 4, 5)
    #: of those, the ones the contact depends on by position (not the spin angle)
    WHEELSET_POSITION_DOFS = (1, 2, 3, 5)

    def __init__(
        self,
        asm: Assembly,
        track: Track,
        contact: ContactLike,
        make_contact_input: Callable[..., Any],
        irregularities: RailOffsetSource | None,
        s_min: float,
        s_max: float,
        track_dynamics: TrackDynamics | None = None,
    ) -> None:
        self.asm = asm
        self.track_dynamics = track_dynamics
        #: number of track coordinates per wheelset (0: rigid track)
        self.nt = 0 if track_dynamics is None else track_dynamics.n
        self.track = track
        self.contact = contact
        self.make_input = make_contact_input
        self.irr = irregularities
        self.path = PathTable(asm, track, s_min, s_max)
        nb = asm.n_bodies
        E = asm.elem_a.shape[0]
        self.Wa = np.zeros((nb, E))
        self.Wa[asm.elem_a, np.arange(E)] = 1.0
        self.Wb = np.zeros((nb, E))
        self.Wb[asm.elem_b, np.arange(E)] = 1.0
        Rn = asm.rot_a.shape[0]
        self.Wra = np.zeros((nb, Rn))
        self.Wrb = np.zeros((nb, Rn))
        if Rn:
            self.Wra[asm.rot_a, np.arange(Rn)] = 1.0
            self.Wrb[asm.rot_b, np.arange(Rn)] = 1.0
        self.nw = asm.n_wheelsets
        self.r0 = asm.vehicle.wheel_radius_m
        self.spin_inertia = asm.vehicle.wheelset_spin_inertia
        self.zero_offsets = no_offsets(self.nw)
        self._buffers: dict[tuple[str, int], FloatArray] = {}
        self._jac_buffers: (
            tuple[FloatArray, FloatArray, tuple[Any, Any], tuple[Any, Any]] | None
        ) = None
        self._jac_sign: FloatArray = np.ones(0)
        # the coordinates the contact takes (y, z, roll, yaw: the position ones, as in
        # contact_input) and where they are among the implicit ones (WHEELSET_DOFS)
        self._contact_cols = np.array(self.WHEELSET_POSITION_DOFS)
        self._position_cols = np.array(
            [self.WHEELSET_DOFS.index(d) for d in self.WHEELSET_POSITION_DOFS]
        )
        from wr_force_monitor.sim.contact import ContactInput

        #: the contact takes its input as one state array (WheelRailContact.evaluate_state):
        #: the same values as a ContactInput, without building one per call
        self._direct = make_contact_input is ContactInput and callable(
            getattr(contact, "evaluate_state", None)
        )
        self.kin_mask = np.ones((nb, 6))
        self.kin_mask[: self.nw, 4] = 0.0
        # point kinematics as matrices on the flattened state: the displacement of the
        # attachment point of element e on body a is u_a + theta_a x r_a = J_a u (3 rows per
        # element); columns of the wheelset spin are zero (the axle boxes do not spin).
        self.Ja_t, self.Ja_r = self._point_matrices(asm.elem_a, asm.r_a, nb)
        self.Jb_t, self.Jb_r = self._point_matrices(asm.elem_b, asm.r_b, nb)
        self.Ja = self.Ja_t + self.Ja_r
        self.Jb = self.Jb_t + self.Jb_r
        self.JaT = np.ascontiguousarray(self.Ja.T)
        self.JbT = np.ascontiguousarray(self.Jb.T)
        # the same, stacked, so that evaluate() does one product where it did two to four:
        # positions -> (theta_a x r_a, theta_b x r_b, u_a + theta_a x r_a, u_b + ...),
        # rates -> (d_a', d_b'), forces (F_a, F_b) -> generalised forces and moments
        self._J_pos = np.vstack([self.Ja_r, self.Jb_r, self.Ja, self.Jb])
        self._J_rate = np.vstack([self.Ja, self.Jb])
        self._J_gen = np.hstack([self.JaT, self.JbT])
        self._W_gen = np.hstack([self.Wa, self.Wb])

    def _point_matrices(
        self, body: NDArray[np.int64], r: FloatArray, nb: int
    ) -> tuple[FloatArray, FloatArray]:
        """(3E, 6 nb) matrices of the translation part and of theta x r."""
        E = body.shape[0]
        jt = np.zeros((3 * E, 6 * nb))
        jr = np.zeros((3 * E, 6 * nb))
        for e in range(E):
            c = 6 * int(body[e])
            rows = slice(3 * e, 3 * e + 3)
            jt[rows, c : c + 3] = np.eye(3)
            x, y, z = r[e]
            # theta x r = -[r]x theta
            jr[rows, c + 3 : c + 6] = -np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])
        mask = self.kin_mask.ravel()
        return jt * mask, jr * mask

    # -- contact ---------------------------------------------------------------
    def relative_to_rails(
        self, qw: FloatArray, vw: FloatArray, track_q: FloatArray | None, track_v: FloatArray | None
    ) -> tuple[FloatArray, FloatArray]:
        """Wheelset coordinates (nw, 6) relative to the deflected rails (TrackDynamics.S)."""
        td = self.track_dynamics
        if td is None or track_q is None or track_v is None:
            return qw, vw
        qr = qw.copy()
        vr = vw.copy()
        qr[:, 1:6] += track_q @ td.S.T
        vr[:, 1:6] += track_v @ td.S.T
        return qr, vr

    def track_forces(
        self, contact_gen: FloatArray, track_q: FloatArray | None, track_v: FloatArray | None
    ) -> FloatArray:
        """Forces on the track coordinates (nw, nt): the contact's reaction and pads/ballast."""
        td = self.track_dynamics
        if td is None:
            return np.zeros((self.nw, 0))
        tq = np.zeros((self.nw, td.n)) if track_q is None else track_q
        tv = np.zeros((self.nw, td.n)) if track_v is None else track_v
        return contact_gen @ td.S + td.forces(tq, tv)

    def rail_offsets(self, chainage_ws: FloatArray) -> RailOffsets:
        if self.irr is None:
            return self.zero_offsets
        return self.irr.rail_offsets(chainage_ws)

    def contact_input(
        self,
        qw: FloatArray,
        vw: FloatArray,
        speed: float,
        kappa: FloatArray,
        offsets: RailOffsets,
        reps: int,
    ) -> Any:
        """ContactInput for ``reps`` stacked copies of the wheelsets; qw, vw (reps*nw, 6)."""
        n = qw.shape[0]

        def rep(a: FloatArray, key: str) -> FloatArray:
            if reps == 1:
                return a
            buf = self._buffers.get((key, reps))
            if buf is None:
                buf = self._buffers[(key, reps)] = np.empty(reps * a.shape[0])
            buf.reshape(reps, -1)[:] = a
            return buf

        return self.make_input(
            y=qw[:, 1],
            z=qw[:, 2],
            roll=qw[:, 3],
            yaw=qw[:, 5],
            y_dot=vw[:, 1],
            z_dot=vw[:, 2],
            roll_dot=vw[:, 3],
            yaw_dot=vw[:, 5],
            speed=np.full(n, speed),
            spin_omega=speed / self.r0 + vw[:, 4],
            curvature=rep(kappa, "kappa"),
            rail_left_dy=rep(offsets.left_dy, "ldy"),
            rail_left_dz=rep(offsets.left_dz, "ldz"),
            rail_right_dy=rep(offsets.right_dy, "rdy"),
            rail_right_dz=rep(offsets.right_dz, "rdz"),
        )

    def rails(self, kappa: FloatArray, offsets: RailOffsets) -> FloatArray:
        """(5, nw) the rails under each wheelset as the contact takes them: curvature
        [1/m] and the offsets left dy, left dz, right dy, right dz [m]."""
        out = np.empty((5, kappa.shape[0]))
        out[0] = kappa
        out[1] = offsets.left_dy
        out[2] = offsets.left_dz
        out[3] = offsets.right_dy
        out[4] = offsets.right_dz
        return out

    def evaluate_contact(
        self, qw: FloatArray, vw: FloatArray, speed: float, rails: FloatArray, reps: int
    ) -> Any:
        """``contact.evaluate(contact_input(qw, vw, speed, kappa, offsets, reps))`` with
        the rails given as :meth:`rails` does (the same input values, laid out once)."""
        if not self._direct:
            offsets = RailOffsets(rails[1], rails[2], rails[3], rails[4])
            return self.contact.evaluate(self.contact_input(qw, vw, speed, rails[0], offsets, reps))
        state = np.empty((15, qw.shape[0]))
        state[0:4] = qw[:, self._contact_cols].T  # y, z, roll, yaw
        state[4:8] = vw[:, self._contact_cols].T  # their rates
        state[8] = speed
        np.add(speed / self.r0, vw[:, 4], out=state[9])  # spin_omega
        state[10:15].reshape(5, reps, -1)[:] = rails[:, None, :]
        return self.contact.evaluate_state(state)  # type: ignore[attr-defined]

    @staticmethod
    def contact_generalised(out: Any) -> FloatArray:
        """(n, 5) F_y, F_z, M_x, M_y, M_z of the contact on each wheelset [N, N m] (read only)."""
        return _packed_forces(out)[:, 1:6]

    @staticmethod
    def wheel_forces(out: Any) -> FloatArray:
        """(n, 4) Q_left, Q_right, Y_left, Y_right of each wheelset [N] (read only)."""
        return _packed_forces(out)[:, 6:10]

    def contact_jacobian(
        self,
        q: FloatArray,
        v: FloatArray,
        speed: float,
        kappa: FloatArray,
        offsets: RailOffsets,
        eps_q: float = 1e-6,
        eps_v: float = 1e-4,
        track_q: FloatArray | None = None,
        track_v: FloatArray | None = None,
    ) -> ContactLinearisation:
        """Contact at the base state and its Jacobians by one batched evaluation.

        With a track model the base state is the wheelsets relative to the
        deflected rails; the Jacobians are with respect to those relative
        coordinates (the integrator maps them onto the track coordinates).

        Jacobians: d(F_y, F_z, M_x, M_y, M_z) / d(y, z, roll, spin, yaw) and the same
        of the wheels' Q and Y (M_y turns the spin perturbation; the contact does
        not depend on the spin angle).
        """
        nw = self.nw
        qw, vw = self.relative_to_rails(q[:nw], v[:nw], track_q, track_v)
        return self.contact_jacobian_relative(
            qw, vw, speed, self.rails(kappa, offsets), eps_q, eps_v
        )

    def contact_jacobian_relative(
        self,
        qw: FloatArray,
        vw: FloatArray,
        speed: float,
        rails: FloatArray,
        eps_q: float = 1e-6,
        eps_v: float = 1e-4,
    ) -> ContactLinearisation:
        """:meth:`contact_jacobian` of wheelsets (nw, 6) already relative to the rails,
        on the rails of :meth:`rails`."""
        nw = self.nw
        pos = self.WHEELSET_POSITION_DOFS
        vel = self.WHEELSET_DOFS
        # with a track model, positions are also perturbed backwards (see below)
        sides = 2 if self.track_dynamics is not None else 1
        n_pos = sides * len(pos)
        copies = 1 + n_pos + len(vel)
        if self._jac_buffers is None:
            rows_q = np.concatenate([np.arange((1 + k) * nw, (2 + k) * nw) for k in range(n_pos)])
            cols_q = np.tile(np.repeat(np.array(pos), nw), sides)
            first_v = 1 + n_pos
            rows_v = np.concatenate(
                [np.arange((first_v + k) * nw, (first_v + k + 1) * nw) for k in range(len(vel))]
            )
            cols_v = np.repeat(np.array(vel), nw)
            self._jac_buffers = (
                np.empty((copies * nw, 6)),
                np.empty((copies * nw, 6)),
                (rows_q, cols_q),
                (rows_v, cols_v),
            )
            sign = np.ones(rows_q.shape[0])
            sign[len(pos) * nw :] = -1.0
            self._jac_sign = sign
        Q, Vv, iq, iv = self._jac_buffers
        Q.reshape(copies, nw, 6)[:] = qw
        Vv.reshape(copies, nw, 6)[:] = vw
        Q[iq] += eps_q * self._jac_sign
        Vv[iv] += eps_v
        out = self.evaluate_contact(Q, Vv, speed, rails, copies)
        nd = len(vel)
        ng = nd + len(WHEEL_FORCE_FIELDS)
        g = _packed_forces(out)[:, 1:10].reshape(copies, nw, ng)
        base = g[0]
        Jq = np.zeros((nw, ng, nd))
        n_one = len(pos)
        # (n_one, nw, ng): the forward difference of each position coordinate
        forward = (g[1 : 1 + n_one] - base) / eps_q
        if sides == 2:
            # minmod of the one-sided differences: across a jump of the contact (a patch
            # closing, a contact-point jump) one side sees the jump and the other does
            # not; the light rail bodies of the track model cannot take the spurious
            # 1e10 N/m the jump's side gives (the step's matrix turns indefinite)
            backward = (base - g[1 + n_one : 1 + 2 * n_one]) / eps_q
            forward = np.where(
                forward * backward > 0.0,
                np.where(np.abs(forward) < np.abs(backward), forward, backward),
                0.0,
            )
        Jq[:, :, self._position_cols] = forward.transpose(1, 2, 0)
        Jv = np.transpose((g[1 + n_pos :] - base) / eps_v, (1, 2, 0))
        return ContactLinearisation(
            out=contact_rows(out, 0, nw),
            base=base[:, :nd],
            Jq=Jq[:, :nd],
            Jv=Jv[:, :nd],
            wheels=base[:, nd:],
            wheels_Jq=Jq[:, nd:],
            wheels_Jv=Jv[:, nd:],
        )

    # -- forces -----------------------------------------------------------------
    def evaluate(
        self,
        s_ref: float,
        speed: float,
        q: FloatArray,
        v: FloatArray,
        contact_out: Any | None = None,
        contact_gen: FloatArray | None = None,
        accel_long: float = 0.0,
        track_q: FloatArray | None = None,
        track_v: FloatArray | None = None,
    ) -> Evaluation:
        """Generalised forces on every body (contact evaluated unless given).

        ``track_q``, ``track_v`` (nw, nt): the track coordinates, when there is a
        track model (None: undeflected track).
        """
        asm = self.asm
        path = self.path
        row = path.row(s_ref)
        kappa, kappa_rate, phi, phi_rate, cant, section, chainage = path.bodies(row)
        R = path.get(row, "R")
        G = path.get(row, "G")
        dG = path.get(row, "dG")

        uf = q.ravel()
        vf = v.ravel()
        E = G.shape[0]
        rot_a, rot_b, da, db = (self._J_pos @ uf).reshape(4, E, 3)  # theta x r, u + theta x r
        d = G + (R @ db[:, :, None])[:, :, 0] - da
        dva, dvb = (self._J_rate @ vf).reshape(2, E, 3)
        dd = (R @ dvb[:, :, None])[:, :, 0] - dva + speed * dG

        F = asm.stiffness * d + asm.damping * dd + asm.preload_on_a
        over = np.abs(d[:, 1]) - asm.clearance_y_m
        if np.any(over > 0):
            F[:, 1] += np.where(over > 0, asm.bump_stiffness * np.sign(d[:, 1]) * over, 0.0)
        Fb = -(F[:, None, :] @ R)[:, 0, :]  # -R^T F
        # J^T F gives the force and r x F; the rotated arm adds (theta x r) x F, the
        # gravitational (pendulum) stiffness of a body standing on springs
        gen = (self._J_gen @ np.concatenate([F.ravel(), Fb.ravel()])).reshape(-1, 6)
        gen[:, 3:6] += self._W_gen @ np.concatenate([cross(rot_a, F), cross(rot_b, Fb)])
        gen += asm.external_force

        if asm.rot_a.shape[0]:
            Rr = path.get(row, "Rr")
            ang = path.get(row, "rot_angle")
            ang_rate = path.get(row, "rot_rate")
            ra, rb = asm.rot_a, asm.rot_b
            rel = ang + np.einsum("rij,rj->ri", Rr, q[rb, 3:6]) - q[ra, 3:6]
            rel_rate = np.einsum("rij,rj->ri", Rr, v[rb, 3:6]) - v[ra, 3:6] + speed * ang_rate
            Ma = asm.rot_stiffness * rel + asm.rot_damping * rel_rate
            Mb = -np.einsum("rji,rj->ri", Rr, Ma)
            gen[:, 3:6] += self.Wra @ Ma + self.Wrb @ Mb

        # inertial terms of the moving track frame, gravity with cant
        m = asm.mass6[:, 0]
        V2 = speed * speed
        cphi, sphi = np.cos(phi), np.sin(phi)
        centripetal = V2 * kappa
        gen[:, 0] -= m * accel_long
        gen[:, 1] -= m * (centripetal * cphi + GRAVITY * sphi)
        gen[:, 2] -= m * (GRAVITY * cphi - centripetal * sphi)
        gen[:, 5] -= asm.mass6[:, 5] * V2 * kappa_rate * cphi

        nw = self.nw
        # gyroscopic moments of the spinning wheelsets; spin follows the speed
        omega = speed / self.r0 + v[:nw, 4]
        gen[:nw, 4] -= self.spin_inertia * accel_long / self.r0
        wz = v[:nw, 5] + speed * kappa[:nw] * cphi[:nw]
        wx = v[:nw, 3] + speed * phi_rate[:nw]
        gen[:nw, 3] += self.spin_inertia * omega * wz
        gen[:nw, 5] -= self.spin_inertia * omega * wx

        if contact_out is None or contact_gen is None:
            offsets = self.rail_offsets(chainage[:nw])
            qr, vr = self.relative_to_rails(q[:nw], v[:nw], track_q, track_v)
            contact_out = self.contact.evaluate(
                self.contact_input(qr, vr, speed, kappa[:nw], offsets, 1)
            )
            contact_gen = self.contact_generalised(contact_out)
        gen[:nw, 1:6] += contact_gen
        # longitudinal contact force (it acts where a wheelset is free in x)
        gen[:nw, 0] += np.asarray(contact_out.force_on_wheelset)[:nw, 0]
        gen *= asm.dof_mask
        return Evaluation(
            gen=gen,
            kappa=kappa,
            kappa_rate=kappa_rate,
            phi=phi,
            phi_rate=phi_rate,
            cant=cant,
            section=section,
            chainage=chainage,
            deflection=d,
            deflection_rate=dd,
            contact=contact_out,
            contact_gen=contact_gen,
            track_gen=self.track_forces(contact_gen, track_q, track_v),
        )


def _packed_forces(out: Any) -> FloatArray:
    """(n, 10) force_on_wheelset, moment_on_wheelset, then the wheel forces
    (WHEEL_FORCE_FIELDS) of a contact output: its ``packed_forces``
    (sim.contact.ContactOutput), or the same columns gathered from its fields
    for a contact that has none."""
    packed: FloatArray | None = getattr(out, "packed_forces", None)
    if packed is not None:
        return packed
    return np.concatenate(
        [
            np.asarray(out.force_on_wheelset, dtype=float),
            np.asarray(out.moment_on_wheelset, dtype=float),
            np.stack([np.asarray(getattr(out, n), dtype=float) for n in WHEEL_FORCE_FIELDS], -1),
        ],
        axis=1,
    )


def contact_rows(out: Any, start: int, stop: int) -> Any:
    """A view of a batched contact output restricted to rows ``start:stop``."""
    return _Sliced(out, start, stop)


class _Sliced:
    """Attribute proxy: every array attribute of ``out`` cut to rows start:stop."""

    def __init__(self, out: Any, start: int, stop: int) -> None:
        self._out = out
        self._start = start
        self._stop = stop

    def __getattr__(self, name: str) -> Any:
        value = getattr(self._out, name)
        if isinstance(value, np.ndarray) and value.ndim >= 1:
            return value[self._start : self._stop]
        return value


def contact_mean(pieces: list[tuple[float, Any]]) -> Any:
    """The contact output a step applied: its pieces' outputs weighted by their share
    of the step (weights summing to 1, e.g. four sub-steps of 1/4).

    Float arrays are averaged; a boolean array (a patch touching) is true where
    any piece has it true; integer arrays (patch counts) take the largest. One
    piece is returned as it is.
    """
    if len(pieces) == 1:
        return pieces[0][1]
    return _Mean(pieces)


class _Mean:
    """Attribute proxy: each array attribute the weighted mean over the pieces."""

    def __init__(self, pieces: list[tuple[float, Any]]) -> None:
        self._pieces = pieces
        self._cache: dict[str, Any] = {}

    def __getattr__(self, name: str) -> Any:
        if name.startswith("_"):
            raise AttributeError(name)
        if name in self._cache:
            return self._cache[name]
        values = [getattr(out, name) for _, out in self._pieces]
        first = values[0]
        if not isinstance(first, np.ndarray):
            mean: Any = first
        elif first.dtype == np.bool_:
            mean = np.logical_or.reduce(values)
        elif np.issubdtype(first.dtype, np.integer):
            mean = np.maximum.reduce(values)
        else:
            mean = sum(
                w * np.asarray(v, dtype=float)
                for (w, _), v in zip(self._pieces, values, strict=True)
            )
        self._cache[name] = mean
        return mean
