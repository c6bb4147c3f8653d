"""The force budget of a run: what the onboard balance keeps and what it neglects, in N.

Runs a scenario on the reference model with sim/force_budget.py recording
every term of each wheelset's equations, against the onboard balance's form
(core/balance.py, docs/physics.md section 4) with the contact spacing Lc and
radius r0 of the vehicle file's ``wr_force_monitor`` block. Per wheelset,
for H, Q_left and Q_right: the mean, rms and largest magnitude of each term,
of the contact force (truth), of the part the balance accounts for, and of
the residual (truth minus balance, the sum of the neglected terms): what the
surrogate corrections of docs/physics.md section 5 have to absorb. Beside them the
same balance run by core on the simulated sensor readings (what the node
computes, uncorrected): its difference from the balance on the model's own
forces is what the sensors add (axle boxes rolling with the wheelset, the
sensor zero, noise when the scenario has it).

Side file: one CSV row per sample (``write_csv``); figure in
:mod:`wr_force_monitor.evaluation.force_budget_plot`.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import numpy.typing as npt

from wr_force_monitor.config.params import MonitorParams, load_params
from wr_force_monitor.core.balance import wheelset_balance
from wr_force_monitor.core.suspension import primary_forces
from wr_force_monitor.errors import ConfigError
from wr_force_monitor.evaluation.sections import section_masks
from wr_force_monitor.progress import Progress
from wr_force_monitor.sim.force_budget import (
    NEGLECTED,
    TARGETS,
    TERM_SPEC,
    TERMS,
    NominalGeometry,
    budget_blocks,
    onboard_part,
)
from wr_force_monitor.sim.runner import prepare
from wr_force_monitor.sim.scenario import Scenario
from wr_force_monitor.sim.vehicle_model import reference_blocks

FloatArray = npt.NDArray[np.float64]

#: Rows of the budget table after the terms.
SUMMARY_ROWS = (
    "contact force (truth)",
    "onboard balance",
    "residual (truth - balance)",
    "sensors - model forces",
    "residual on the sensors",
)


@dataclass(frozen=True)
class ForceBudget:
    """Samples of one run: terms (T, nw, len(TERMS), 3) and truth (T, nw, 3) [N]."""

    name: str
    wheelsets: tuple[str, ...]
    t: FloatArray  # (T,) from the run start [s]
    chainage: FloatArray  # (T, nw) [m]
    section: FloatArray  # (T, nw) 0 tangent, 1 transition, 2 arc
    terms: FloatArray
    truth: FloatArray
    geometry: NominalGeometry
    sensor_balance: FloatArray  # (T, nw, 3): the onboard balance on the simulated sensors

    @property
    def balance(self) -> FloatArray:
        """(T, nw, 3): what the onboard balance accounts for."""
        return onboard_part(self.terms)

    @property
    def residual(self) -> FloatArray:
        """(T, nw, 3): truth minus the onboard balance (= the sum of the neglected terms)."""
        res: FloatArray = self.truth - self.balance
        return res

    @property
    def sensor_effect(self) -> FloatArray:
        """(T, nw, 3): the balance on the sensors minus the balance on the model's own forces."""
        eff: FloatArray = self.sensor_balance - self.balance
        return eff

    @property
    def sensor_residual(self) -> FloatArray:
        """(T, nw, 3): truth minus the balance on the sensors (what the node's balance misses)."""
        res: FloatArray = self.truth - self.sensor_balance
        return res

    def closure(self) -> float:
        """Largest |sum of all terms - truth| over the run [N] (rounding only)."""
        return float(np.max(np.abs(self.terms.sum(axis=2) - self.truth), initial=0.0))

    def index(self, wheelset: str) -> int:
        if wheelset not in self.wheelsets:
            raise ConfigError(
                f"wheelset {wheelset!r}: not in this run (wheelsets: {', '.join(self.wheelsets)})"
            )
        return self.wheelsets.index(wheelset)


def nominal_geometry(params: MonitorParams) -> NominalGeometry:
    """Lc and r0 of the vehicle file's estimator block (what the onboard balance uses)."""
    v = params.vehicle
    return NominalGeometry(v.contact_spacing_m, v.wheel_radius_m)


def run_force_budget(
    scenario: Scenario,
    vehicle_path: str | Path,
    duration_s: float | None = None,
    progress: bool = False,
) -> ForceBudget:
    """Simulate ``scenario`` and keep the force budget of every sample (progress on stderr).

    ``vehicle_path`` is the reference model's vehicle file; the nominal geometry is that of
    the estimator's parameter file it names (its ``vehicle_file``).
    """
    params = load_params(reference_blocks(vehicle_path).paths[-1])
    geometry = nominal_geometry(params)
    sim = prepare(scenario, vehicle_path, duration_s=duration_s)
    with Progress(
        round(sim.duration_s, 3), f"{scenario.name} budget", "sim s", enabled=progress
    ) as bar:
        blocks = list(budget_blocks(sim, geometry, bar.update))
    wheelsets = tuple(w.wid for w in sim.vehicle.wheelsets)
    sensors = np.concatenate([b.samples.sensors for b in blocks])
    return ForceBudget(
        name=scenario.name,
        wheelsets=wheelsets,
        t=np.concatenate([b.samples.t for b in blocks]),
        chainage=np.concatenate([b.samples.track[:, :, 0] for b in blocks]),
        section=np.concatenate([b.samples.track[:, :, 4] for b in blocks]),
        terms=np.concatenate([b.terms for b in blocks]),
        truth=np.concatenate([b.truth for b in blocks]),
        geometry=geometry,
        sensor_balance=sensor_balance(params, wheelsets, sim.sensor_names, sensors),
    )


def sensor_balance(
    params: MonitorParams, wheelsets: tuple[str, ...], names: list[str], sensors: FloatArray
) -> FloatArray:
    """(T, nw, 3): H, Q_L, Q_R of core.balance.wheelset_balance on the simulated sensors.

    The onboard balance as the node runs it on these readings, uncorrected:
    axle-box deflections and their rates -> primary forces (static loads of the
    parameter file), the mean of the two axle-box accelerometers -> specific force.
    """
    v = params.vehicle
    col = {n: i for i, n in enumerate(names)}
    out = np.empty((sensors.shape[0], len(wheelsets), 3))
    for i, wid in enumerate(wheelsets):
        ws = v.wheelset(wid)

        def s(name: str, wid: str = wid) -> FloatArray:
            return sensors[:, col[f"{wid}.{name}"]]

        forces = primary_forces(
            v.primary,
            ws.static_spring_load_left_n,
            ws.static_spring_load_right_n,
            s("defl.left_vertical"),
            s("defl.right_vertical"),
            s("defl.left_lateral"),
            s("defl.right_lateral"),
            s("defl_rate.left_vertical"),
            s("defl_rate.right_vertical"),
            s("defl_rate.left_lateral"),
            s("defl_rate.right_lateral"),
        )
        f_y = 0.5 * (s("left.fy") + s("right.fy"))
        f_z = 0.5 * (s("left.fz") + s("right.fz"))
        bal = wheelset_balance(
            forces,
            f_y,
            f_z,
            ws.mass_kg,
            v.wheel_radius_m,
            v.contact_spacing_m,
            v.primary.spring_spacing_m,
        )
        out[:, i] = np.stack([bal.H, bal.Q_L, bal.Q_R], -1)
    return out


@dataclass(frozen=True)
class Stats:
    mean: float
    rms: float
    peak: float  # largest |value|

    @classmethod
    def of(cls, x: FloatArray) -> Stats:
        if x.size == 0:
            return cls(float("nan"), float("nan"), float("nan"))
        return cls(float(np.mean(x)), float(np.sqrt(np.mean(x * x))), float(np.max(np.abs(x))))


def wheelset_stats(
    budget: ForceBudget, wheelset: str, section: str = "total"
) -> dict[str, list[Stats]]:
    """Row name -> Stats of H, Q_left, Q_right over the samples of ``section``."""
    i = budget.index(wheelset)
    masks = section_masks(budget.section[:, i])
    if section not in masks:
        raise ConfigError(f"section {section!r}: must be one of {', '.join(masks)}")
    m = masks[section]
    rows: dict[str, list[Stats]] = {}
    for k, name in enumerate(TERMS):
        rows[name] = [Stats.of(budget.terms[m, i, k, j]) for j in range(len(TARGETS))]
    arrays = (
        budget.truth,
        budget.balance,
        budget.residual,
        budget.sensor_effect,
        budget.sensor_residual,
    )
    for label, arr in zip(SUMMARY_ROWS, arrays, strict=True):
        rows[label] = [Stats.of(arr[m, i, j]) for j in range(len(TARGETS))]
    return rows


def budget_table(
    budget: ForceBudget, wheelsets: list[str] | None = None, section: str = "total"
) -> str:
    """The budget as text: per wheelset, mean / rms / max|.| of every term [N]."""
    kept = dict(TERM_SPEC)
    lines = [
        f"force budget of {budget.name}: {budget.t.shape[0]} samples, section {section}, "
        f"Lc = {budget.geometry.contact_spacing_m} m, r0 = {budget.geometry.wheel_radius_m} m; "
        f"closure |sum of terms - truth| <= {budget.closure():.1e} N",
    ]
    head = f"{'term':28s} {'kept':4s}" + "".join(
        f" | {t + ' mean':>10s} {'rms':>8s} {'max':>8s}" for t in TARGETS
    )
    for wid in wheelsets or list(budget.wheelsets):
        rows = wheelset_stats(budget, wid, section)
        lines += ["", f"{wid} [N]", head, "-" * len(head)]
        for name, stats in rows.items():
            flag = ("yes" if kept[name] else "no") if name in kept else ""
            if name == SUMMARY_ROWS[0]:
                lines.append("-" * len(head))
            cells = "".join(f" | {s.mean:10.1f} {s.rms:8.1f} {s.peak:8.1f}" for s in stats)
            lines.append(f"{name:28s} {flag:4s}{cells}")
    return "\n".join(lines)


def largest_neglected(
    budget: ForceBudget, section: str = "total"
) -> list[tuple[str, str, str, float]]:
    """(wheelset, target, term, rms) of the largest neglected term per wheelset and target."""
    out = []
    for wid in budget.wheelsets:
        rows = wheelset_stats(budget, wid, section)
        for j, target in enumerate(TARGETS):
            name = max(NEGLECTED, key=lambda n: rows[n][j].rms)
            out.append((wid, target, name, rows[name][j].rms))
    return out


def write_csv(budget: ForceBudget, path: str | Path) -> Path:
    """One row per sample: time, then per wheelset chainage, section, truth and every term."""
    header = ["t_s"]
    cols = [budget.t[:, None]]
    for i, wid in enumerate(budget.wheelsets):
        header += [f"{wid}.chainage_m", f"{wid}.section"]
        cols += [budget.chainage[:, i : i + 1], budget.section[:, i : i + 1]]
        for j, target in enumerate(TARGETS):
            header += [
                f"{wid}.{target}.truth_n",
                f"{wid}.{target}.residual_n",
                f"{wid}.{target}.sensor_balance_n",
            ]
            cols += [
                budget.truth[:, i, j : j + 1],
                budget.residual[:, i, j : j + 1],
                budget.sensor_balance[:, i, j : j + 1],
            ]
            header += [f"{wid}.{target}.{name}_n" for name in TERMS]
            cols.append(budget.terms[:, i, :, j])
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    np.savetxt(
        out,
        np.concatenate(cols, axis=1),
        delimiter=",",
        header=",".join(header),
        comments="",
        fmt="%.9g",
    )
    return out


def summary_table(budget: ForceBudget, section: str = "total") -> str:
    """One Markdown row per wheelset and force: residual and each neglected term, rms / max [N]."""
    head = ["wheelset", "force", "truth rms", "residual rms / max", *NEGLECTED]
    head += ["sensors - model forces", "residual on the sensors"]
    lines = [
        f"force budget of {budget.name} ({section}): rms / max|.| [N] of what the onboard "
        "balance neglects",
        "",
        "| " + " | ".join(head) + " |",
        "|" + "---|" * len(head),
    ]
    for wid in budget.wheelsets:
        rows = wheelset_stats(budget, wid, section)
        for j, target in enumerate(TARGETS):
            res = rows[SUMMARY_ROWS[2]][j]
            shown = (*NEGLECTED, SUMMARY_ROWS[3], SUMMARY_ROWS[4])
            cells = [f"{rows[n][j].rms:.0f} / {rows[n][j].peak:.0f}" for n in shown]
            truth = rows[SUMMARY_ROWS[0]][j].rms
            lines.append(
                f"| {wid} | {target} | {truth:.0f} | {res.rms:.0f} / {res.peak:.0f} | "
                + " | ".join(cells)
                + " |"
            )
    return "\n".join(lines)
