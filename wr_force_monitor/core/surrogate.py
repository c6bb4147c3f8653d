"""Named basis terms, linear correction models and their least-squares fit.

The paper's surrogate functions (docs/physics.md section 5, paper Eqs. 15-28) and
its distribution regressions (section 6, Eqs. 29-36) are all linear in their
coefficients over a few basis terms of speed V, curve radius R and cant
deficiency d. Terms are evaluated **in the paper's units**: V in km/h, R in m,
d in mm, so published coefficients can be entered as printed.

On tangent track R is infinite. Basis terms use the capped radius
``R_eff = 1 / max(|kappa|, 1/R_full)`` (R_full = ``full_weight_radius_m``)
and every correction is multiplied by the curve weight ``w`` of
:func:`wr_force_monitor.core.track.curve_weight`, so terms such as ``R`` stay
finite and the correction is exactly zero on tangent track and continuous
through the transitions.
"""

from __future__ import annotations

import functools
import re
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import cast

import numpy as np
import numpy.typing as npt

from wr_force_monitor.errors import InputDataError

FloatArray = npt.NDArray[np.float64]
BasisFunction = Callable[[FloatArray, FloatArray, FloatArray], FloatArray]


def _ones(v: FloatArray, r: FloatArray, d: FloatArray) -> FloatArray:
    return v * 0.0 + 1.0  # works on floats and arrays alike


#: Basis terms by name: f(V [km/h], R [m], d [mm]). Squares are written ``v * v``: the
#: same bits as numpy's ``v**2`` on arrays, and on floats no pow() (last-bit differences,
#: OverflowError on a huge value).
BASIS_TERMS: Mapping[str, BasisFunction] = {
    "1": _ones,
    "V": lambda v, r, d: v,
    "V2": lambda v, r, d: v * v,
    "R": lambda v, r, d: r,
    "inv_R": lambda v, r, d: 1.0 / r,
    "inv_R2": lambda v, r, d: 1.0 / (r * r),
    "V_over_R": lambda v, r, d: v / r,
    "V2_over_R": lambda v, r, d: (v * v) / r,
    "d": lambda v, r, d: d,
    "V_d": lambda v, r, d: v * d,
    "d_over_R": lambda v, r, d: d / r,
}

BASIS_UNITS = "V [km/h], R [m], d [mm]"

#: The piecewise-linear family (hinges in curvature), named with their knot radius:
#: ``hinge_R<r>`` = max(0, 1/R - 1/r) [1/m] and ``hinge_R<r>_d`` = that times d [mm/m].
#: With ``inv_R`` (and ``d_over_R``) they make a correction piecewise linear in the
#: curvature 1/R with kinks at the knots: a trailing wheelset's loads change their slope
#: where its contact state changes (docs/calibration.md, "Piecewise bases").
HINGE_PATTERN = re.compile(r"hinge_R([0-9]+(?:\.[0-9]+)?)(_d)?")
KNOWN_BASIS = f"{', '.join(BASIS_TERMS)}, hinge_R<radius m>, hinge_R<radius m>_d"


def _hinge(knot_radius_m: float, times_d: bool) -> BasisFunction:
    knot = 1.0 / knot_radius_m

    # (x + |x|) / 2 is max(x, 0) in the same bits on floats and arrays (2x and the
    # halving are exact), so the streamed and the batch estimates stay equal
    def hinge(v: FloatArray, r: FloatArray, d: FloatArray) -> FloatArray:
        x = 1.0 / r - knot
        return (x + abs(x)) * 0.5

    def hinge_d(v: FloatArray, r: FloatArray, d: FloatArray) -> FloatArray:
        return hinge(v, r, d) * d

    return hinge_d if times_d else hinge


@functools.cache
def basis_function(name: str) -> BasisFunction | None:
    """The basis term called ``name`` (a fixed term or a hinge), None if there is none."""
    fixed = BASIS_TERMS.get(name)
    if fixed is not None:
        return fixed
    m = HINGE_PATTERN.fullmatch(name)
    if m is None:
        return None
    radius = float(m.group(1))
    if not radius > 0.0:
        return None
    return _hinge(radius, m.group(2) is not None)


def _scalar_basis(name: str) -> Callable[[float, float, float], float]:
    # the same functions typed for Python floats (they are written to work on both)
    return cast(Callable[[float, float, float], float], _term(name))


def _term(name: str) -> BasisFunction:
    f = basis_function(name)
    if f is None:
        raise ValueError(f"unknown basis term {name!r}; known: {KNOWN_BASIS}")
    return f


def check_basis(names: tuple[str, ...] | list[str]) -> list[str]:
    """Names in ``names`` that are not basis terms (empty if all are known)."""
    return [n for n in names if basis_function(n) is None]


def capped_radius_m(curvature: FloatArray, full_weight_radius_m: float) -> FloatArray:
    """R_eff = 1 / max(|kappa|, 1/R_full): the radius the basis terms see."""
    k = np.maximum(np.abs(np.asarray(curvature, dtype=np.float64)), 1.0 / full_weight_radius_m)
    return np.asarray(1.0 / k)


def design_matrix(
    basis: tuple[str, ...], speed_kmh: FloatArray, radius_m: FloatArray, deficiency_mm: FloatArray
) -> FloatArray:
    """Columns = basis terms evaluated elementwise; shape (n, len(basis))."""
    v = np.asarray(speed_kmh, dtype=np.float64)
    r = np.asarray(radius_m, dtype=np.float64)
    d = np.asarray(deficiency_mm, dtype=np.float64)
    cols = [np.broadcast_to(_term(name)(v, r, d), v.shape) for name in basis]
    if not cols:
        return np.zeros((*v.shape, 0))
    return np.stack(cols, axis=-1)


@dataclass(frozen=True)
class LinearModel:
    """``sum_k c_k * basis_k(V, R, d)``: one surrogate or distribution regression."""

    basis: tuple[str, ...]
    coefficients: tuple[float, ...]
    _scalar_terms: tuple[tuple[Callable[[float, float, float], float], float], ...] = field(
        init=False, repr=False, compare=False
    )

    def __post_init__(self) -> None:
        unknown = check_basis(self.basis)
        if unknown:
            raise ValueError(f"unknown basis term(s) {unknown}; known: {KNOWN_BASIS}")
        if len(self.basis) != len(self.coefficients):
            raise ValueError("basis and coefficients must have the same length")
        # For evaluate_scalar: the non-zero terms as (basis function, coefficient), found
        # once here instead of on every streamed sample (see __reduce__ for pickling).
        terms = tuple(
            (_scalar_basis(name), float(c))
            for name, c in zip(self.basis, self.coefficients, strict=True)
            if c != 0.0
        )
        object.__setattr__(self, "_scalar_terms", terms)

    def __reduce__(self) -> tuple[type[LinearModel], tuple[tuple[str, ...], tuple[float, ...]]]:
        # rebuilt from its fields: the cached terms hold lambdas, which do not pickle
        # (process pools pickle the parameters)
        return (type(self), (self.basis, self.coefficients))

    @classmethod
    def zero(cls, basis: tuple[str, ...] = ()) -> LinearModel:
        return cls(basis, tuple(0.0 for _ in basis))

    def evaluate(
        self, speed_kmh: FloatArray, radius_m: FloatArray, deficiency_mm: FloatArray
    ) -> FloatArray:
        v = np.asarray(speed_kmh, dtype=np.float64)
        r = np.asarray(radius_m, dtype=np.float64)
        d = np.asarray(deficiency_mm, dtype=np.float64)
        out: FloatArray = np.zeros_like(v * r * d)
        for name, c in zip(self.basis, self.coefficients, strict=True):
            if c != 0.0:
                out = out + c * _term(name)(v, r, d)
        return out

    def evaluate_scalar(self, speed_kmh: float, radius_m: float, deficiency_mm: float) -> float:
        """The same sum on Python floats (the streaming fast path)."""
        out = 0.0
        for term, c in self._scalar_terms:
            out = out + c * term(speed_kmh, radius_m, deficiency_mm)
        return out


@dataclass(frozen=True)
class FitResult:
    model: LinearModel
    rmse_before: float  # RMS of the target (the residual with all coefficients zero)
    rmse_after: float  # RMS of the residual after the fit
    condition_number: float  # of the (column-scaled) design matrix
    samples: int


#: Above this the columns of the (scaled) design matrix are too close to dependent.
MAX_CONDITION_NUMBER = 1.0e8


def fit_linear_model(
    basis: tuple[str, ...],
    speed_kmh: FloatArray,
    radius_m: FloatArray,
    deficiency_mm: FloatArray,
    target: FloatArray,
    *,
    column_scale: FloatArray | None = None,
    row_weight: FloatArray | None = None,
    what: str = "model",
) -> FitResult:
    """Ordinary least squares ``min |r (s A c - b)|^2`` (paper Eqs. 17-24).

    ``column_scale`` s multiplies the model only: pass the curve weight w to
    fit ``b = w * (basis . c)`` exactly as the corrections are applied (rows
    with w = 0, tangent track, then carry no information about c).
    ``row_weight`` r multiplies both sides (weighted least squares).
    Rows whose scaled model is zero in every term (tangent track) or that are
    not finite are left out; ``rmse_before``/``rmse_after`` are over the rows used.
    Solved with an SVD of the column-scaled matrix (numerically equal to the
    normal equations ``A^T A c = A^T b`` but stable). Refuses an ill-posed
    fit: fewer rows than terms, a column that is zero everywhere (e.g. a d
    term when all runs have zero cant deficiency), or columns that are
    linearly dependent (e.g. V and V2 when all runs share one speed).
    """
    A = design_matrix(basis, speed_kmh, radius_m, deficiency_mm).reshape(-1, len(basis))
    b = np.asarray(target, dtype=np.float64).reshape(-1)
    if column_scale is not None:
        A = A * np.asarray(column_scale, dtype=np.float64).reshape(-1)[:, None]
    if row_weight is not None:
        rv = np.asarray(row_weight, dtype=np.float64).reshape(-1)
        A = A * rv[:, None]
        b = b * rv
    ok = np.isfinite(b) & np.all(np.isfinite(A), axis=1) & np.any(A != 0.0, axis=1)
    A, b = A[ok], b[ok]
    n, k = A.shape
    if n < max(k, 1) * 3:
        raise InputDataError(
            f"{what}: {n} usable samples for {k} basis terms {list(basis)}; "
            "need at least 3 per term (are the runs curved, and do they carry truth?)"
        )
    scale = np.sqrt(np.mean(A**2, axis=0))
    dead = [basis[i] for i in range(k) if not scale[i] > 0.0]
    if dead:
        raise InputDataError(
            f"{what}: basis term(s) {dead} are zero in every sample; the runs do not "
            "excite them (e.g. no cant deficiency), so their coefficients cannot be fitted"
        )
    As = A / scale
    sv = np.linalg.svd(As, compute_uv=False)
    cond = float(sv[0] / sv[-1]) if sv[-1] > 0 else float("inf")
    if not cond < MAX_CONDITION_NUMBER:
        raise InputDataError(
            f"{what}: ill-posed fit, condition number {cond:.3g} of basis {list(basis)} "
            f"exceeds {MAX_CONDITION_NUMBER:.0e}; the runs do not vary enough "
            "(e.g. all at one speed or one radius): add runs that vary V, R and d"
        )
    cs, *_ = np.linalg.lstsq(As, b, rcond=None)
    c = cs / scale
    resid = b - A @ c
    return FitResult(
        model=LinearModel(tuple(basis), tuple(float(x) for x in c)),
        rmse_before=float(np.sqrt(np.mean(b**2))),
        rmse_after=float(np.sqrt(np.mean(resid**2))),
        condition_number=cond,
        samples=int(n),
    )
