"""Static equilibrium of the assembly: the initial state of every run.

Newton's method on all free coordinates with a finite-difference Jacobian of
the generalised forces at zero velocity. The suspension preloads already
balance the weights at zero deflection, so what is solved for is mainly the
contact compression of the wheelsets and the bodies following them down.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from wr_force_monitor.errors import WrForceMonitorError
from wr_force_monitor.sim.equations import VehicleEquations

FloatArray = NDArray[np.float64]


class StaticSolveError(WrForceMonitorError):
    """No static equilibrium found (contact never closes, or parameters unstable)."""


def static_equilibrium(
    eq: VehicleEquations, s_ref: float, speed: float, tol_n: float = 1e-3, max_iter: int = 30
) -> FloatArray:
    """Displacements (nb, 6) at which every generalised force is ~0 (|F| < tol_n)."""
    return static_equilibrium_with_track(eq, s_ref, speed, tol_n, max_iter)[0]


def static_equilibrium_with_track(
    eq: VehicleEquations, s_ref: float, speed: float, tol_n: float = 1e-3, max_iter: int = 30
) -> tuple[FloatArray, FloatArray]:
    """Body displacements (nb, 6) and track coordinates (nw, nt) in equilibrium.

    With a track model the rails and sleepers settle under the wheel loads
    with the vehicle (nt = 0: rigid track, an empty array).
    """
    asm = eq.asm
    mask = asm.dof_mask.copy()
    mask[asm.wheelset_index, 4] = 0.0  # the spin angle carries no static load
    free = np.flatnonzero(mask.ravel() > 0)
    q = np.zeros((asm.n_bodies, 6))
    v = np.zeros_like(q)
    nw, nt = eq.nw, eq.nt
    n_free = free.size
    tv = np.zeros((nw, nt))

    def residual(xf: FloatArray) -> FloatArray:
        qq = np.zeros(q.size)
        qq[free] = xf[:n_free]
        tq = xf[n_free:].reshape(nw, nt)
        ev = eq.evaluate(s_ref, speed, qq.reshape(q.shape), v, track_q=tq, track_v=tv)
        return np.concatenate([ev.gen.ravel()[free], ev.track_gen.ravel()])

    # start every body 50 um down, so the (Hertz) contact has stiffness
    start = np.zeros_like(q)
    start[:, 2] = -5e-5
    x = np.concatenate([start.ravel()[free], np.zeros(nw * nt)])
    r = residual(x)
    for _ in range(max_iter):
        if np.max(np.abs(r)) < tol_n:
            break
        h = 1e-7
        J = np.empty((x.size, x.size))
        for k in range(x.size):
            xk = x.copy()
            xk[k] += h
            J[:, k] = (residual(xk) - r) / h
        try:
            dx = np.linalg.solve(J, -r)
        except np.linalg.LinAlgError as exc:
            raise StaticSolveError(f"static equilibrium: singular stiffness ({exc})") from None
        # limit steps to 1 mm / 1 mrad so the Hertz law is not overshot into separation
        dx = np.clip(dx, -1e-3, 1e-3)
        x = x + dx
        r = residual(x)
    else:
        raise StaticSolveError(
            f"static equilibrium not found in {max_iter} iterations "
            f"(largest residual {np.max(np.abs(r)):.3g} N)"
        )
    out = np.zeros(q.size)
    out[free] = x[:n_free]
    return out.reshape(q.shape), x[n_free:].reshape(nw, nt).copy()
