"""Wheel-rail contact forces of n wheelsets at once: the API the vehicle model calls.

Frames and signs are those of docs/physics.md section 1 (track frame: x along the
track, y left, z up; roll + = left side up; yaw + = nose left). Per wheel up
to two patches, index 0 = tread, 1 = flange (the flange side of the wheel:
root and flank), from the precomputed geometry table of
:mod:`wr_force_monitor.sim.contact_geometry`; elastic Hertz normal contact
with penetration and a small Hunt-Crossley damping; creepages from the
wheelset motion; Polach's saturated creep forces on Kalker's coefficients.

Arrays of the per-patch parts have shape (n, 2, 2): [wheelset, wheel
(0 left, 1 right), patch (0 tread, 1 flange)].

Penetration: the table gives the vertical gap g of each patch for the
wheelset at its nominal height; with the wheelset raised by z and the rail
raised by dz the vertical gap is g + z - dz and the normal penetration
delta = -(g + z - dz) cos(gamma) (first order in the gap; gamma the contact
angle). Rail irregularities shift the rail laterally by dy (the table is
entered at u = y - dy).
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from wr_force_monitor.sim import contact_geometry as cg
from wr_force_monitor.sim.contact_geometry import (
    GeometryTable,
    TableGrid,
    WheelsetTrackLayout,
    build_geometry_table,
)
from wr_force_monitor.sim.creep import polach_core
from wr_force_monitor.sim.errors import SimError
from wr_force_monitor.sim.hertz import hertz_constants
from wr_force_monitor.sim.kalker import kalker_coefficients, shear_modulus
from wr_force_monitor.sim.profiles import rail_profile, wheel_profile

_numba: Any
try:  # compiled kernel when numba is there; the numpy path is the reference and fallback
    import numba as _numba
except ImportError:  # pragma: no cover - numba is the [sim] extra
    _numba = None

#: Whether evaluate() runs the compiled per-patch kernel (else the vectorised numpy path).
HAVE_KERNEL = _numba is not None

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]

LEFT, RIGHT = 0, 1
TREAD, FLANGE = cg.TREAD, cg.FLANGE
#: The third zone: the wheel's back on a grooved rail's check face (GeometryTable.check).
CHECK = 2

# extra per-patch fields appended to the geometry fields
C_H, A1, B1, C11, C22, C23, KX0, KY0, EM0, SP0, MU = range(
    cg.N_GEOMETRY_FIELDS, cg.N_GEOMETRY_FIELDS + 11
)
N_FIELDS = cg.N_GEOMETRY_FIELDS + 11

#: Lower bound of the lateral relative curvature B as a fraction of A: keeps Hertz
#: defined where the wheel root and the rail corner are nearly conformal.
MIN_CURVATURE_RATIO = 0.1
#: Forward speed below which creepages are referred to this speed instead [m/s].
MIN_REFERENCE_SPEED_M_S = 0.5
#: Contact angle above which a touching patch counts as flange contact [rad].
FLANGE_ANGLE_RAD = math.radians(45.0)

#: Rows of the state array of ``WheelRailContact.evaluate_state`` (the ContactInput fields).
N_STATE_ROWS = 15

_SIDE = np.array([1.0, -1.0])  # +1 left, -1 right (mirror)
_add_reduce = np.add.reduce


@dataclass
class ContactInput:
    """Wheelset states relative to the track frame; every field a float array of shape (n,)."""

    y: FloatArray
    z: FloatArray
    roll: FloatArray
    yaw: FloatArray
    y_dot: FloatArray
    z_dot: FloatArray
    roll_dot: FloatArray
    yaw_dot: FloatArray
    speed: FloatArray
    spin_omega: FloatArray
    curvature: FloatArray
    rail_left_dy: FloatArray
    rail_left_dz: FloatArray
    rail_right_dy: FloatArray
    rail_right_dz: FloatArray

    def validate(self) -> None:
        """Check shapes and values (evaluate() does not, to stay fast): raises SimError."""
        n = None
        for name, value in vars(self).items():
            arr = np.asarray(value)
            if arr.ndim != 1 or arr.dtype != np.float64:
                raise SimError(f"ContactInput.{name}: must be a 1-D float64 array")
            if n is None:
                n = arr.shape[0]
            elif arr.shape[0] != n:
                raise SimError(f"ContactInput.{name}: has {arr.shape[0]} rows, y has {n}")
            if not np.all(np.isfinite(arr)):
                raise SimError(f"ContactInput.{name}: must be finite")
        if np.any(self.speed < 0.0):
            raise SimError("ContactInput.speed: must be >= 0 (the track frame runs forwards)")

    @classmethod
    def at_rest(cls, n: int, speed: float = 0.0, nominal_radius_m: float = 0.35) -> ContactInput:
        """n centred wheelsets rolling at ``speed`` (pure rolling), all other fields zero."""
        zero = np.zeros(n)
        return cls(
            y=zero.copy(),
            z=zero.copy(),
            roll=zero.copy(),
            yaw=zero.copy(),
            y_dot=zero.copy(),
            z_dot=zero.copy(),
            roll_dot=zero.copy(),
            yaw_dot=zero.copy(),
            speed=np.full(n, speed),
            spin_omega=np.full(n, speed / nominal_radius_m),
            curvature=zero.copy(),
            rail_left_dy=zero.copy(),
            rail_left_dz=zero.copy(),
            rail_right_dy=zero.copy(),
            rail_right_dz=zero.copy(),
        )


@dataclass
class ContactOutput:
    """Contact forces; Q and Y are forces *by the wheel on the rail* (docs/physics.md section 1)."""

    force_on_wheelset: FloatArray  # (n, 3) sum of both rails' forces on the wheelset [N]
    moment_on_wheelset: FloatArray  # (n, 3) about the wheelset centre [N m]
    Q_left: FloatArray  # (n,) vertical load, + pressing the rail down [N]
    Q_right: FloatArray
    Y_left: FloatArray  # (n,) lateral force on the rail, + towards +y (left) [N]
    Y_right: FloatArray
    # per patch, (n, 2, 2) [wheelset, wheel, patch]
    normal_force: FloatArray  # [N]
    creep_force_long: FloatArray  # contact frame, on the wheel [N]
    creep_force_lat: FloatArray  # contact frame (tangent plane), on the wheel [N]
    Q_normal_part: FloatArray  # parts of Q and Y from the normal and the creep force [N]
    Q_creep_part: FloatArray
    Y_normal_part: FloatArray
    Y_creep_part: FloatArray
    contact_angle: FloatArray  # [rad], + when the rail pushes the wheel towards the centre
    contact_y: FloatArray  # lateral position of the contact point, track frame [m]
    rolling_radius: FloatArray  # [m]
    penetration: FloatArray  # normal approach [m], 0 when not touching
    semi_axis_a: FloatArray  # Hertz semi-axes, a along the rail [m]
    semi_axis_b: FloatArray
    creepage_long: FloatArray  # [-]
    creepage_lat: FloatArray  # [-]
    creepage_spin: FloatArray  # [1/m]
    in_contact: BoolArray  # (n, 2, 2)
    contact_s_wheel: FloatArray  # (n, 2, 2) contact point in wheel profile coordinates [m]
    angle_of_attack: FloatArray  # (n,) = yaw relative to the track [rad]
    n_patches_left: NDArray[np.int_]  # (n,)
    n_patches_right: NDArray[np.int_]
    flange_in_contact_left: BoolArray  # (n,)
    flange_in_contact_right: BoolArray
    #: (n,) the state lies outside the geometry table (|u| or |roll| too large): the
    #: table's edge values were used, the forces are not to be trusted
    outside_table: BoolArray
    #: (n, 2) the check-face patch of a grooved rail (the wheel's flange back on the check
    #: lip; zero on a rail without one): normal force [N], its share of Y (normal and
    #: creep part, by the wheel on the rail) and of Q [N], contact angle [rad], touching
    check_normal_force: FloatArray
    check_Y: FloatArray
    check_Q: FloatArray
    check_contact_angle: FloatArray
    check_in_contact: BoolArray
    #: (n, 10) force_on_wheelset, moment_on_wheelset, Q_left, Q_right, Y_left, Y_right side
    #: by side in one array (the compiled kernel's output, of which those fields are
    #: views): the equations take the generalised and the wheel forces from it in one slice
    packed_forces: FloatArray


@dataclass(frozen=True)
class ContactParameters:
    """Material, friction and damping of the contact."""

    friction: float = 0.32
    young_pa: float = 2.1e11
    poisson: float = 0.28
    damping_s_per_m: float = 1.0  # Hunt-Crossley: N = C delta^1.5 (1 + chi delta_dot)
    flange_friction: float | None = None  # flange patch (e.g. lubricated); None = friction

    def __post_init__(self) -> None:
        if not 0.0 < self.friction <= 1.0:
            raise SimError(f"friction = {self.friction}: must lie in (0, 1]")
        if self.flange_friction is not None and not 0.0 < self.flange_friction <= 1.0:
            raise SimError(f"flange_friction = {self.flange_friction}: must lie in (0, 1]")
        if not self.young_pa > 0.0:
            raise SimError(f"young_pa = {self.young_pa}: must be > 0")
        if not 0.0 <= self.poisson < 0.5:
            raise SimError(f"poisson = {self.poisson}: must lie in [0, 0.5)")
        if not self.damping_s_per_m >= 0.0:
            raise SimError(f"damping_s_per_m = {self.damping_s_per_m}: must be >= 0")


def _contact_fields(geometry: GeometryTable, params: ContactParameters) -> FloatArray:
    """Append Hertz, Kalker and Polach constants to every table patch.

    With N the normal force: a = a1 N^(1/3), b = b1 N^(1/3) and Polach's factors
    (see creep.polach_core) kx = KX0 N^(-1/3), ky = KY0 N^(-1/3),
    eps_M / s_C = EM0 N^(-1/3), sp = SP0 N.
    """
    g = geometry.fields
    if geometry.check is not None:
        g = np.concatenate([g, geometry.check[:, :, None, :]], axis=2)
    fields = np.empty((*g.shape[:-1], N_FIELDS))
    fields[..., : cg.N_GEOMETRY_FIELDS] = g
    # relative curvatures: along the rail only the wheel is curved (normal section)
    curv_a = 0.5 * np.cos(g[..., cg.GAMMA]) / g[..., cg.RADIUS]
    curv_b = 0.5 * (g[..., cg.CURV_WHEEL] + g[..., cg.CURV_RAIL])
    curv_b = np.maximum(curv_b, MIN_CURVATURE_RATIO * curv_a)
    curv_a = np.maximum(curv_a, MIN_CURVATURE_RATIO * curv_b)
    hc = hertz_constants(curv_a, curv_b, params.young_pa, params.poisson)
    a1, b1 = hc.a1, hc.b1
    c11, c22, c23, _ = kalker_coefficients(a1 / b1, params.poisson)
    G = shear_modulus(params.young_pa, params.poisson)
    # friction per patch zone: tread, flange (and the check face: the flange's back)
    flange_mu = params.friction if params.flange_friction is None else params.flange_friction
    mu = np.array([params.friction, flange_mu, flange_mu][: g.shape[2]])
    shape = 1.0 + 6.3 * (1.0 - np.exp(-a1 / b1))
    fields[..., C_H] = hc.c_h
    fields[..., A1] = a1
    fields[..., B1] = b1
    fields[..., C11] = c11
    fields[..., C22] = c22
    fields[..., C23] = c23
    fields[..., KX0] = math.pi * G * a1 * b1 * c11 / (4.0 * mu)
    fields[..., KY0] = math.pi * G * a1 * b1 * c22 / (4.0 * mu)
    fields[..., EM0] = (8.0 / 3.0) * G * b1 * np.sqrt(a1 * b1) * c23 / (mu * shape)
    fields[..., SP0] = 1.5 * G * (a1 * b1) ** 1.5 * c23
    fields[..., MU] = mu
    return fields


@functools.lru_cache(maxsize=8)
def _cached_geometry(
    wheel: str,
    rail: str,
    layout: WheelsetTrackLayout,
    grid: TableGrid,
    file_stamps: tuple[int, int],
) -> GeometryTable:
    """Tables per profile pair and layout; file_stamps (CSV modification times) only key
    the cache, so an edited point list is read again."""
    del file_stamps
    return build_geometry_table(wheel_profile(wheel), rail_profile(rail), layout, grid)


def _file_stamp(name_or_path: str) -> int:
    path = Path(name_or_path)
    return path.stat().st_mtime_ns if path.suffix.lower() == ".csv" and path.is_file() else 0


class WheelRailContact:
    """Contact model of one wheel/rail pair on one track layout, vectorised over wheelsets."""

    def __init__(self, geometry: GeometryTable, params: ContactParameters) -> None:
        self.geometry = geometry
        self.params = params
        self.fields = _contact_fields(geometry, params)
        self.shear_modulus_pa = shear_modulus(params.young_pa, params.poisson)
        nr, nu = self.fields.shape[0], self.fields.shape[1]
        #: patch zones: tread, flange and, on a grooved rail, the check face
        self.n_zones = int(self.fields.shape[2])
        self._flat = np.ascontiguousarray(self.fields.reshape(nr * nu, self.n_zones * N_FIELDS))
        self._nu = nu
        self._corner_offsets = np.array([0, 1, nu, nu + 1], dtype=np.intp)[:, None, None]
        self._u0 = float(geometry.u[0])
        self._inv_du = 1.0 / float(geometry.u[1] - geometry.u[0])
        self._nu_max = nu - 1.000001
        self._r0 = float(geometry.roll[0])
        self._inv_dr = 1.0 / float(geometry.roll[1] - geometry.roll[0])
        self._nr_max = nr - 1.000001
        self._side3 = _SIDE[None, :, None]
        centred = geometry.interpolate(np.array([0.0]), np.array([0.0]))[0]
        self._half_spacing = float(centred[TREAD, cg.RHO_Y])
        self._conicity: dict[tuple[float, str], float] = {}
        self._flange_y: float | None = None
        #: steepest flank point, flange tip and climb threshold of the wheel
        self.flange = cg.flange_geometry(geometry.wheel, geometry.split_m)

    @classmethod
    def build(
        cls,
        wheel_profile: str = "S1002",
        rail_profile: str = "60E1",
        rail_inclination: float = 1.0 / 40.0,
        gauge_m: float = 1.435,
        flange_back_m: float = 1.360,
        nominal_radius_m: float = 0.35,
        friction: float = 0.32,
        young_pa: float = 2.1e11,
        poisson: float = 0.28,
        damping_s_per_m: float = 1.0,
        grid: TableGrid | None = None,
        flange_friction: float | None = None,
    ) -> WheelRailContact:
        """Build (or reuse from this process's cache) the tables for a wheel/rail pair.

        Profiles are built-in names (``S1002``, ``60E1``) or CSV file paths.
        """
        layout = WheelsetTrackLayout(gauge_m, flange_back_m, rail_inclination, nominal_radius_m)
        stamps = (_file_stamp(wheel_profile), _file_stamp(rail_profile))
        geometry = _cached_geometry(
            wheel_profile, rail_profile, layout, grid or TableGrid(), stamps
        )
        params = ContactParameters(friction, young_pa, poisson, damping_s_per_m, flange_friction)
        return cls(geometry, params)

    @property
    def nominal_radius_m(self) -> float:
        return self.geometry.layout.nominal_radius_m

    @property
    def contact_half_spacing_m(self) -> float:
        """Lateral distance of the centred wheelset's contact points from its centre [m]."""
        return self._half_spacing

    def equivalent_conicity(self, amplitude_m: float = 0.003, method: str = "harmonic") -> float:
        """Equivalent conicity at a lateral amplitude (harmonic linearisation by default,
        or ``method="regression"``; see contact_geometry.equivalent_conicity)."""
        key = (amplitude_m, method)
        if key not in self._conicity:
            self._conicity[key] = cg.equivalent_conicity(self.geometry, amplitude_m, method)
        return self._conicity[key]

    @property
    def flange_contact_y_m(self) -> float:
        """Lateral displacement at which the left wheel's contact reaches the flange [m]."""
        if self._flange_y is None:
            self._flange_y = cg.flange_contact_y(self.geometry)
        return self._flange_y

    def wheel_lift(self, out: ContactOutput) -> FloatArray:
        """(n, 2) lift of each wheel along its flange beyond the steepest point [m]
        (FlangeGeometry.lift; 0 for a wheel without flange contact or one in the air)."""
        return self.flange.lift(out.contact_s_wheel[..., FLANGE], out.in_contact[..., FLANGE])

    def climbed(self, out: ContactOutput) -> BoolArray:
        """(n, 2) wheels whose flange contact has come within CLIMB_TIP_MARGIN_M of the tip."""
        return np.asarray(
            out.in_contact[..., FLANGE]
            & (out.contact_s_wheel[..., FLANGE] <= self.flange.s_climb_m)
        )

    def rigid_roll_and_rise(self, y: FloatArray) -> tuple[FloatArray, FloatArray]:
        """Roll angle [rad] and rise z [m] of a rigid wheelset touching both rails at y [m].

        A starting point for static equilibrium (the loaded wheelset then sits a
        few tens of micrometres lower, by the Hertz penetration).
        """
        rc = cg.rigid_contact(self.geometry, np.atleast_1d(np.asarray(y, dtype=np.float64)))
        return rc.roll, rc.rise

    def evaluate(self, inp: ContactInput) -> ContactOutput:
        """Contact forces of all wheelsets for their current states."""
        if HAVE_KERNEL:
            return self.evaluate_kernel(inp)
        return self.evaluate_numpy(inp)  # pragma: no cover

    def evaluate_kernel(self, inp: ContactInput) -> ContactOutput:
        """evaluate() by the compiled loop over wheelsets, wheels and patches."""
        # one contiguous float64 block: a single compiled signature whatever the
        # caller passes (column views, scalars broadcast along the rows)
        state = np.empty((N_STATE_ROWS, inp.y.shape[0]))
        state[0] = inp.y
        state[1] = inp.z
        state[2] = inp.roll
        state[3] = inp.yaw
        state[4] = inp.y_dot
        state[5] = inp.z_dot
        state[6] = inp.roll_dot
        state[7] = inp.yaw_dot
        state[8] = inp.speed
        state[9] = inp.spin_omega
        state[10] = inp.curvature
        state[11] = inp.rail_left_dy
        state[12] = inp.rail_left_dz
        state[13] = inp.rail_right_dy
        state[14] = inp.rail_right_dz
        return self.evaluate_state(state)

    def evaluate_state(self, state: FloatArray) -> ContactOutput:
        """evaluate_kernel() of a ContactInput already laid out as one (N_STATE_ROWS, n)
        float64 array, rows in the order of the ContactInput fields (y, z, roll, yaw,
        y_dot, z_dot, roll_dot, yaw_dot, speed, spin_omega, curvature, rail_left_dy,
        rail_left_dz, rail_right_dy, rail_right_dz)."""
        n = state.shape[1]
        nz = self.n_zones
        patch = np.empty((_N_PATCH_OUT, n, 2, nz))
        force = np.empty((n, 10))
        touching = np.empty((n, 2, nz), dtype=np.bool_)
        flange = np.empty((n, 2), dtype=np.bool_)
        npatch = np.empty((n, 2), dtype=np.int_)
        outside = np.empty(n, dtype=np.bool_)
        _contact_kernel(
            self._flat,
            self.n_zones,
            self._nu,
            self._u0,
            self._inv_du,
            self._nu_max,
            self._r0,
            self._inv_dr,
            self._nr_max,
            self.params.damping_s_per_m,
            MIN_REFERENCE_SPEED_M_S,
            FLANGE_ANGLE_RAD,
            state,
            force,
            patch,
            touching,
            flange,
            npatch,
            outside,
        )
        if nz > 2:
            check = patch[..., CHECK]
            check_n, check_y = check[_P_N], check[_P_YN] + check[_P_YC]
            check_q, check_g = check[_P_QN] + check[_P_QC], check[_P_GAMMA]
            check_t = touching[..., CHECK]
            patch, touching = patch[..., :2], touching[..., :2]
        else:  # a rail without a check lip: zeros, and no copies of the patch arrays
            check_n = check_y = check_q = check_g = np.zeros((n, 2))
            check_t = np.zeros((n, 2), dtype=np.bool_)
        return ContactOutput(
            force_on_wheelset=force[:, :3],
            moment_on_wheelset=force[:, 3:6],
            Q_left=force[:, 6 + LEFT],
            Q_right=force[:, 6 + RIGHT],
            Y_left=force[:, 8 + LEFT],
            Y_right=force[:, 8 + RIGHT],
            check_normal_force=check_n,
            check_Y=check_y,
            check_Q=check_q,
            check_contact_angle=check_g,
            check_in_contact=check_t,
            normal_force=patch[_P_N],
            creep_force_long=patch[_P_FX],
            creep_force_lat=patch[_P_FY],
            Q_normal_part=patch[_P_QN],
            Q_creep_part=patch[_P_QC],
            Y_normal_part=patch[_P_YN],
            Y_creep_part=patch[_P_YC],
            contact_angle=patch[_P_GAMMA],
            contact_y=patch[_P_CY],
            rolling_radius=patch[_P_R],
            penetration=patch[_P_PEN],
            semi_axis_a=patch[_P_A],
            semi_axis_b=patch[_P_B],
            creepage_long=patch[_P_XIX],
            creepage_lat=patch[_P_XIY],
            creepage_spin=patch[_P_SPIN],
            in_contact=touching,
            contact_s_wheel=patch[_P_SW],
            angle_of_attack=state[3].copy(),
            n_patches_left=npatch[:, LEFT],
            n_patches_right=npatch[:, RIGHT],
            flange_in_contact_left=flange[:, LEFT],
            flange_in_contact_right=flange[:, RIGHT],
            outside_table=outside,
            packed_forces=force,
        )

    def evaluate_numpy(self, inp: ContactInput) -> ContactOutput:
        """evaluate() vectorised with numpy (the reference for the compiled kernel)."""
        y = inp.y
        n = y.shape[0]
        roll = inp.roll
        yaw = inp.yaw
        # table entry: left wheel as is, right wheel mirrored -> (n, 2)
        uq = np.empty((n, 2))
        uq[:, 0] = y - inp.rail_left_dy
        uq[:, 1] = inp.rail_right_dy - y
        rq = np.empty((n, 2))
        rq[:, 0] = roll
        rq[:, 1] = -roll
        fu_raw = (uq - self._u0) * self._inv_du
        fr_raw = (rq - self._r0) * self._inv_dr
        fu = np.minimum(np.maximum(fu_raw, 0.0), self._nu_max)
        fr = np.minimum(np.maximum(fr_raw, 0.0), self._nr_max)
        outside = ((fu != fu_raw) | (fr != fr_raw)).any(axis=1)
        iu = fu.astype(np.intp)
        ir = fr.astype(np.intp)
        wu = fu - iu
        wr = fr - ir
        idx = ir * self._nu + iu
        nz = self.n_zones
        corners = np.take(self._flat, idx[None, :, :] + self._corner_offsets, axis=0)
        w = np.empty((4, n, 2, 1))
        w[0, :, :, 0] = (1.0 - wr) * (1.0 - wu)
        w[1, :, :, 0] = (1.0 - wr) * wu
        w[2, :, :, 0] = wr * (1.0 - wu)
        w[3, :, :, 0] = wr * wu
        f = _add_reduce(corners * w, 0).reshape(n, 2, nz, N_FIELDS)
        dz = np.empty((n, 2, 1))
        dz[:, 0, 0] = inp.z - inp.rail_left_dz
        dz[:, 1, 0] = inp.z - inp.rail_right_dz
        gap = f[..., cg.GAP] + dz
        gamma = f[..., cg.GAMMA]
        cgam = np.cos(gamma)
        sside = np.sin(gamma) * self._side3  # sigma sin(gamma), sigma = +1 left, -1 right
        rho_y = f[..., cg.RHO_Y] * self._side3
        rho_z = f[..., cg.RHO_Z]
        rho_x = rho_y * -yaw[:, None, None]
        # wheelset angular velocity and centre velocity (ground-relative, track axes)
        V = inp.speed
        omega = inp.spin_omega
        kappa = inp.curvature
        cphi = np.cos(roll)
        wx = (inp.roll_dot - omega * np.sin(yaw) * cphi)[:, None, None]
        wy = (omega * np.cos(yaw) * cphi)[:, None, None]
        wz = (inp.yaw_dot + V * kappa + omega * np.sin(roll))[:, None, None]
        vx = (V - V * kappa * y)[:, None, None] + wy * rho_z - wz * rho_y
        vy = inp.y_dot[:, None, None] + wz * rho_x - wx * rho_z
        vz = inp.z_dot[:, None, None] + wx * rho_y - wy * rho_x
        inv_v = (1.0 / np.maximum(np.abs(V), MIN_REFERENCE_SPEED_M_S))[:, None, None]
        xi_x = vx * inv_v
        xi_y = (vy * cgam + vz * sside) * inv_v
        spin = (wz * cgam - wy * sside) * inv_v
        # normal contact: Hertz with Hunt-Crossley damping (a check face's table gap is
        # along the normal already)
        normal_gap = gap * cgam
        if nz > 2:
            normal_gap[..., CHECK] = f[..., CHECK, cg.GAP] + dz[..., 0] * cgam[..., CHECK]
        pen = np.maximum(-normal_gap, 0.0)
        pen_dot = vy * sside - vz * cgam
        hunt = np.maximum(1.0 + self.params.damping_s_per_m * pen_dot, 0.0)
        N = f[..., C_H] * pen * np.sqrt(pen) * hunt
        cube = np.cbrt(N)
        n3i = 1.0 / np.maximum(cube, 1e-12)
        a = f[..., A1] * cube
        fx, fy = polach_core(
            xi_x,
            xi_y,
            spin,
            f[..., MU] * N,
            f[..., KX0] * n3i,
            f[..., KY0] * n3i,
            f[..., EM0] * n3i,
            f[..., SP0] * N,
            a,
        )
        # forces of the rail on the wheel, track frame
        Fy_n = -sside * N
        Fz_n = cgam * N
        Fy_c = cgam * fy
        Fz_c = sside * fy
        Fy = Fy_n + Fy_c
        Fz = Fz_n + Fz_c
        Fy_w = _add_reduce(Fy, 2)
        Fz_w = _add_reduce(Fz, 2)
        force = np.empty((n, 3))
        force[:, 0] = _add_reduce(fx.reshape(n, -1), 1)
        force[:, 1] = Fy_w[:, 0] + Fy_w[:, 1]
        force[:, 2] = Fz_w[:, 0] + Fz_w[:, 1]
        moment = np.empty((n, 3))
        moment[:, 0] = _add_reduce((rho_y * Fz - rho_z * Fy).reshape(n, -1), 1)
        moment[:, 1] = _add_reduce((rho_z * fx - rho_x * Fz).reshape(n, -1), 1)
        moment[:, 2] = _add_reduce((rho_x * Fy - rho_y * fx).reshape(n, -1), 1)
        touching = pen > 0.0
        flange = touching[:, :, FLANGE] & (gamma[:, :, FLANGE] > FLANGE_ANGLE_RAD)
        npatch = _add_reduce(touching, 2, dtype=np.int_)
        zero = np.zeros((n, 2))
        if nz > 2:
            check_n, check_y = N[..., CHECK], -(Fy_n + Fy_c)[..., CHECK]
            check_q, check_g = (Fz_n + Fz_c)[..., CHECK], gamma[..., CHECK]
            check_t = touching[..., CHECK]
        else:
            check_n, check_y, check_q, check_g = zero, zero, zero, zero
            check_t = np.zeros((n, 2), dtype=np.bool_)
        two = slice(0, 2)
        N, fx, fy, Fz_n, Fz_c, Fy_n, Fy_c = (
            a_[..., two] for a_ in (N, fx, fy, Fz_n, Fz_c, Fy_n, Fy_c)
        )
        gamma, rho_y, pen, a, xi_x, xi_y, spin, touching = (
            a_[..., two] for a_ in (gamma, rho_y, pen, a, xi_x, xi_y, spin, touching)
        )
        f = f[..., two, :]
        cube = cube[..., two]
        return ContactOutput(
            force_on_wheelset=force,
            moment_on_wheelset=moment,
            Q_left=Fz_w[:, LEFT],
            Q_right=Fz_w[:, RIGHT],
            Y_left=-Fy_w[:, LEFT],
            Y_right=-Fy_w[:, RIGHT],
            normal_force=N,
            creep_force_long=fx,
            creep_force_lat=fy,
            Q_normal_part=Fz_n,
            Q_creep_part=Fz_c,
            Y_normal_part=-Fy_n,
            Y_creep_part=-Fy_c,
            contact_angle=gamma,
            contact_y=rho_y + y[:, None, None],
            rolling_radius=f[..., cg.RADIUS],
            penetration=pen,
            semi_axis_a=a,
            semi_axis_b=f[..., B1] * cube,
            creepage_long=xi_x,
            creepage_lat=xi_y,
            creepage_spin=spin,
            in_contact=touching,
            contact_s_wheel=f[..., cg.S_WHEEL],
            angle_of_attack=yaw.copy(),
            n_patches_left=npatch[:, LEFT],
            n_patches_right=npatch[:, RIGHT],
            flange_in_contact_left=flange[:, LEFT],
            flange_in_contact_right=flange[:, RIGHT],
            outside_table=outside,
            check_normal_force=check_n,
            check_Y=check_y,
            check_Q=check_q,
            check_contact_angle=check_g,
            check_in_contact=check_t,
            packed_forces=np.concatenate([force, moment, Fz_w, -Fy_w], axis=1),
        )


# --- compiled kernel --------------------------------------------------------------
# The same physics as WheelRailContact.evaluate_numpy, one patch at a time (a test
# checks that both agree). Without numba these are plain Python functions.

_P_N, _P_FX, _P_FY, _P_QN, _P_QC, _P_YN, _P_YC, _P_GAMMA = range(8)
_P_CY, _P_R, _P_PEN, _P_A, _P_B, _P_XIX, _P_XIY, _P_SPIN, _P_SW = range(8, 17)
_N_PATCH_OUT = 17


def _jit(func: Callable[..., Any]) -> Callable[..., Any]:
    if _numba is None:  # pragma: no cover
        return func
    compiled: Callable[..., Any] = _numba.njit(cache=True, nogil=True)(func)
    return compiled


@_jit
def _polach_scalar(
    xi_x: float,
    xi_y: float,
    spin: float,
    q_mu: float,
    kx: float,
    ky: float,
    em_per_sc: float,
    sp: float,
    a: float,
) -> tuple[float, float]:
    """creep.polach_core for one patch."""
    ex = kx * xi_x
    ey = ky * xi_y
    eps2 = ex * ex + ey * ey
    eps = max(math.sqrt(eps2), 1e-12)
    c = (-2.0 / math.pi) * q_mu * (1.0 / (1.0 + eps2) + math.atan(eps) / eps)
    fx = c * ex
    fy = c * ey
    sy_c = xi_y + spin * a
    sy_eff = sy_c if abs(sy_c) > abs(xi_y) else xi_y
    em = em_per_sc * math.sqrt(xi_x * xi_x + sy_eff * sy_eff)
    em2 = em * em
    inv = 1.0 / (1.0 + em2)
    delta = (em2 - 1.0) * inv
    km = delta * delta * (delta / 3.0 - 0.5) + 1.0 / 6.0 - (8.0 / 3.0) * (em2 * inv) * inv * inv
    fy = fy + sp * km * spin
    ft = math.sqrt(fx * fx + fy * fy)
    if ft > q_mu:
        scale = q_mu / ft
        fx *= scale
        fy *= scale
    return fx, fy


@_jit
def _contact_kernel(
    table: FloatArray,
    nz: int,
    nu: int,
    u0: float,
    inv_du: float,
    nu_max: float,
    r0: float,
    inv_dr: float,
    nr_max: float,
    chi: float,
    v_min: float,
    flange_angle: float,
    state: FloatArray,
    force: FloatArray,
    patch: FloatArray,
    touching: NDArray[np.bool_],
    flange: NDArray[np.bool_],
    npatch: NDArray[np.int_],
    outside: NDArray[np.bool_],
) -> None:
    nf = N_FIELDS
    y = state[0]
    z = state[1]
    roll = state[2]
    yaw = state[3]
    y_dot = state[4]
    z_dot = state[5]
    roll_dot = state[6]
    yaw_dot = state[7]
    speed = state[8]
    omega = state[9]
    kappa = state[10]
    dyl = state[11]
    dzl = state[12]
    dyr = state[13]
    dzr = state[14]
    for i in range(y.shape[0]):
        V = speed[i]
        om = omega[i]
        cphi = math.cos(roll[i])
        sphi = math.sin(roll[i])
        cpsi = math.cos(yaw[i])
        spsi = math.sin(yaw[i])
        wx = roll_dot[i] - om * spsi * cphi
        wy = om * cpsi * cphi
        wz = yaw_dot[i] + V * kappa[i] + om * sphi
        vcx = V - V * kappa[i] * y[i]
        inv_v = 1.0 / max(abs(V), v_min)
        sfx = sfy = sfz = smx = smy = smz = 0.0
        out_i = False
        for j in range(2):
            if j == 0:
                u = y[i] - dyl[i]
                r = roll[i]
                dz = z[i] - dzl[i]
                sig = 1.0
            else:
                u = dyr[i] - y[i]
                r = -roll[i]
                dz = z[i] - dzr[i]
                sig = -1.0
            fu = (u - u0) * inv_du
            fr = (r - r0) * inv_dr
            if fu < 0.0 or fu > nu_max or fr < 0.0 or fr > nr_max:
                out_i = True
                fu = min(max(fu, 0.0), nu_max)
                fr = min(max(fr, 0.0), nr_max)
            iu = int(fu)
            ir = int(fr)
            wu = fu - iu
            wr = fr - ir
            b00 = ir * nu + iu
            b01 = b00 + 1
            b10 = b00 + nu
            b11 = b10 + 1
            w00 = (1.0 - wr) * (1.0 - wu)
            w01 = (1.0 - wr) * wu
            w10 = wr * (1.0 - wu)
            w11 = wr * wu
            q_w = 0.0
            y_w = 0.0
            count = 0
            for k in range(nz):
                o = k * nf

                gap = (
                    table[b00, o + cg.GAP] * w00
                    + table[b01, o + cg.GAP] * w01
                    + table[b10, o + cg.GAP] * w10
                    + table[b11, o + cg.GAP] * w11
                ) + dz
                gamma = (
                    table[b00, o + cg.GAMMA] * w00
                    + table[b01, o + cg.GAMMA] * w01
                    + table[b10, o + cg.GAMMA] * w10
                    + table[b11, o + cg.GAMMA] * w11
                )
                rho_y = sig * (
                    table[b00, o + cg.RHO_Y] * w00
                    + table[b01, o + cg.RHO_Y] * w01
                    + table[b10, o + cg.RHO_Y] * w10
                    + table[b11, o + cg.RHO_Y] * w11
                )
                rho_z = (
                    table[b00, o + cg.RHO_Z] * w00
                    + table[b01, o + cg.RHO_Z] * w01
                    + table[b10, o + cg.RHO_Z] * w10
                    + table[b11, o + cg.RHO_Z] * w11
                )
                radius = (
                    table[b00, o + cg.RADIUS] * w00
                    + table[b01, o + cg.RADIUS] * w01
                    + table[b10, o + cg.RADIUS] * w10
                    + table[b11, o + cg.RADIUS] * w11
                )
                s_wheel = (
                    table[b00, o + cg.S_WHEEL] * w00
                    + table[b01, o + cg.S_WHEEL] * w01
                    + table[b10, o + cg.S_WHEEL] * w10
                    + table[b11, o + cg.S_WHEEL] * w11
                )
                cg_ = math.cos(gamma)
                ss = sig * math.sin(gamma)
                rho_x = -yaw[i] * rho_y
                vx = vcx + wy * rho_z - wz * rho_y
                vy = y_dot[i] + wz * rho_x - wx * rho_z
                vz = z_dot[i] + wx * rho_y - wy * rho_x
                xi_x = vx * inv_v
                xi_y = (vy * cg_ + vz * ss) * inv_v
                spin = (wz * cg_ - wy * ss) * inv_v
                # (a check face's table gap is along the normal already)
                pen = max(-(gap - dz + dz * cg_), 0.0) if k == CHECK else max(-gap * cg_, 0.0)
                N = 0.0
                a = 0.0
                b = 0.0
                fx = 0.0
                fy = 0.0
                if pen > 0.0:
                    c_h = (
                        table[b00, o + C_H] * w00
                        + table[b01, o + C_H] * w01
                        + table[b10, o + C_H] * w10
                        + table[b11, o + C_H] * w11
                    )
                    hunt = max(1.0 + chi * (vy * ss - vz * cg_), 0.0)
                    N = c_h * pen * math.sqrt(pen) * hunt
                if N > 0.0:
                    cube = N ** (1.0 / 3.0)
                    n3i = 1.0 / cube
                    a = cube * (
                        table[b00, o + A1] * w00
                        + table[b01, o + A1] * w01
                        + table[b10, o + A1] * w10
                        + table[b11, o + A1] * w11
                    )
                    b = cube * (
                        table[b00, o + B1] * w00
                        + table[b01, o + B1] * w01
                        + table[b10, o + B1] * w10
                        + table[b11, o + B1] * w11
                    )
                    kx = n3i * (
                        table[b00, o + KX0] * w00
                        + table[b01, o + KX0] * w01
                        + table[b10, o + KX0] * w10
                        + table[b11, o + KX0] * w11
                    )
                    ky = n3i * (
                        table[b00, o + KY0] * w00
                        + table[b01, o + KY0] * w01
                        + table[b10, o + KY0] * w10
                        + table[b11, o + KY0] * w11
                    )
                    em = n3i * (
                        table[b00, o + EM0] * w00
                        + table[b01, o + EM0] * w01
                        + table[b10, o + EM0] * w10
                        + table[b11, o + EM0] * w11
                    )
                    sp = N * (
                        table[b00, o + SP0] * w00
                        + table[b01, o + SP0] * w01
                        + table[b10, o + SP0] * w10
                        + table[b11, o + SP0] * w11
                    )
                    mu = table[b00, o + MU]
                    fx, fy = _polach_scalar(xi_x, xi_y, spin, mu * N, kx, ky, em, sp, a)
                fy_n = -ss * N
                fz_n = cg_ * N
                fy_c = cg_ * fy
                fz_c = ss * fy
                fy_t = fy_n + fy_c
                fz_t = fz_n + fz_c
                sfx += fx
                sfy += fy_t
                sfz += fz_t
                smx += rho_y * fz_t - rho_z * fy_t
                smy += rho_z * fx - rho_x * fz_t
                smz += rho_x * fy_t - rho_y * fx
                q_w += fz_t
                y_w -= fy_t
                p = patch
                p[0, i, j, k] = N
                p[1, i, j, k] = fx
                p[2, i, j, k] = fy
                p[3, i, j, k] = fz_n
                p[4, i, j, k] = fz_c
                p[5, i, j, k] = -fy_n
                p[6, i, j, k] = -fy_c
                p[7, i, j, k] = gamma
                p[8, i, j, k] = rho_y + y[i]
                p[9, i, j, k] = radius
                p[10, i, j, k] = pen
                p[11, i, j, k] = a
                p[12, i, j, k] = b
                p[13, i, j, k] = xi_x
                p[14, i, j, k] = xi_y
                p[15, i, j, k] = spin
                p[16, i, j, k] = s_wheel
                touching[i, j, k] = pen > 0.0
                if pen > 0.0:
                    count += 1
                if k == 1:
                    flange[i, j] = pen > 0.0 and gamma > flange_angle
            force[i, 6 + j] = q_w
            force[i, 8 + j] = y_w
            npatch[i, j] = count
        force[i, 0] = sfx
        force[i, 1] = sfy
        force[i, 2] = sfz
        force[i, 3] = smx
        force[i, 4] = smy
        force[i, 5] = smz
        outside[i] = out_i
