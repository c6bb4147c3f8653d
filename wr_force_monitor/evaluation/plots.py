"""Figures like the paper's Figures 6-17, Y/Q with its limits, and error histograms (PNG).

Matplotlib's object API on the Agg canvas (no pyplot state, no display).
Every figure is drawn against the truth chainage of the wheelset, with the
transitions (light) and the circular arc (darker) shaded.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import numpy.typing as npt

from wr_force_monitor.errors import MissingExtraError

try:
    from matplotlib.axes import Axes
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
except ModuleNotFoundError as exc:  # the [report] extra
    raise MissingExtraError("matplotlib", "report", "the report's figures") from exc

from wr_force_monitor.config.params import MonitorParams
from wr_force_monitor.core.estimator import flange_climb_limit
from wr_force_monitor.core.safety import sliding_mean_distance, yq_limit
from wr_force_monitor.evaluation.compare import RunEvaluation, WheelsetComparison
from wr_force_monitor.evaluation.quantities import QUANTITIES
from wr_force_monitor.evaluation.sections import section_masks
from wr_force_monitor.interface import SECTION_ARC, SECTION_TRANSITION

FloatArray = npt.NDArray[np.float64]

LABELS = {
    "H": "H (outwards) [kN]",
    "Q_outer": "Q outer wheel [kN]",
    "Q_inner": "Q inner wheel [kN]",
    "Y_outer": "Y outer wheel (outwards) [kN]",
    "Y_inner": "Y inner wheel (outwards) [kN]",
}
COLOURS = {"truth": "black", "uncorrected": "tab:orange", "corrected": "tab:blue"}
DPI = 72


def _new_figure(rows: int, width: float = 10.0, row_height: float = 2.0) -> Figure:
    fig = Figure(figsize=(width, 0.8 + row_height * rows), dpi=DPI, layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def shade_sections(ax: Axes, chainage: FloatArray, section: FloatArray) -> None:
    """Shade transitions and arc: spans of consecutive samples with that code."""
    s = np.asarray(chainage, dtype=np.float64)
    code = np.asarray(section, dtype=np.float64)
    for value, alpha in ((SECTION_TRANSITION, 0.10), (SECTION_ARC, 0.22)):
        on = np.isfinite(code) & (code == value) & np.isfinite(s)
        if not on.any():
            continue
        edges = np.flatnonzero(np.diff(np.concatenate([[0], on.astype(np.int8), [0]])))
        for a, b in zip(edges[0::2], edges[1::2], strict=True):
            ax.axvspan(float(s[a]), float(s[b - 1]), color="tab:green", alpha=alpha, lw=0)


def plot_quantity(ev: RunEvaluation, quantity: str) -> Figure:
    """Truth vs. uncorrected vs. corrected of one quantity, one panel per wheelset."""
    comps = list(ev.wheelsets.values())
    fig = _new_figure(len(comps))
    axes = fig.subplots(len(comps), 1, sharex=True, squeeze=False)[:, 0]
    for ax, c in zip(axes, comps, strict=True):
        x = c.chainage_m
        shade_sections(ax, x, c.section)
        ax.plot(x, c.reference[quantity] / 1e3, color=COLOURS["truth"], lw=1.6, label="reference")
        for variant, style in (("uncorrected", "--"), ("corrected", "-")):
            ax.plot(
                x,
                c.estimate[variant][quantity] / 1e3,
                style,
                color=COLOURS[variant],
                lw=1.0,
                label=f"estimate, {variant}",
            )
        m = ev.metrics["corrected"][c.wheelset_id][quantity]["total"]
        u = ev.metrics["uncorrected"][c.wheelset_id][quantity]["total"]
        ax.set_title(
            f"{c.wheelset_id}: total agreement {u.agreement_pct:.2f} % -> {m.agreement_pct:.2f} %, "
            f"RMSE {u.rmse_n / 1e3:.2f} -> {m.rmse_n / 1e3:.2f} kN",
            fontsize=8,
            loc="left",
        )
        ax.set_ylabel("kN", fontsize=8)
        ax.tick_params(labelsize=7)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7, loc="upper right", ncols=3)
    axes[-1].set_xlabel("chainage [m] (shaded: transitions light, arc dark)", fontsize=8)
    fig.suptitle(f"{ev.name}: {LABELS[quantity]}", fontsize=10)
    return fig


def _yq_series(c: WheelsetComparison, window_m: float) -> dict[str, FloatArray]:
    """Field-side Y/Q of the outer and inner wheel (Yf_out = Y_out, Yf_in = -Y_in) and 2 m means."""
    out: dict[str, FloatArray] = {}
    s = c.chainage_m
    ok = np.isfinite(s)
    order_ok = ok.all() and bool(np.all(np.diff(s) >= 0.0))
    for who, ref in (("truth", c.reference), ("estimate", c.estimate["corrected"])):
        with np.errstate(divide="ignore", invalid="ignore"):
            yo = ref["Y_outer"] / ref["Q_outer"]
            yi = -ref["Y_inner"] / ref["Q_inner"]
        out[f"{who}_outer"] = yo
        out[f"{who}_inner"] = yi
        if order_ok:
            out[f"{who}_outer_mean"] = sliding_mean_distance(yo, s, window_m)
            out[f"{who}_inner_mean"] = sliding_mean_distance(yi, s, window_m)
    return out


def plot_yq(ev: RunEvaluation, params: MonitorParams) -> Figure:
    """Y/Q per wheel (outer, inner) with the EN 14363 2 m-mean limit and Nadal's limit."""
    comps = list(ev.wheelsets.values())
    sp = params.estimator.safety
    veh = params.vehicle
    nadal = flange_climb_limit(veh, sp)
    fig = _new_figure(len(comps), row_height=2.2)
    axes = fig.subplots(len(comps), 2, sharex=True, squeeze=False)
    for row, c in enumerate(comps):
        ys = _yq_series(c, sp.window_length_m)
        limit = yq_limit(c.truth.curvature, sp)
        for col, wheel in enumerate(("outer", "inner")):
            ax = axes[row, col]
            x = c.chainage_m
            shade_sections(ax, x, c.section)
            ax.plot(x, ys[f"truth_{wheel}"], color="0.6", lw=0.6, label="reference")
            ax.plot(x, ys[f"estimate_{wheel}"], color="tab:cyan", lw=0.6, label="estimate")
            if f"truth_{wheel}_mean" in ys:
                ax.plot(
                    x, ys[f"truth_{wheel}_mean"], color="black", lw=1.4, label="reference 2 m mean"
                )
                ax.plot(
                    x,
                    ys[f"estimate_{wheel}_mean"],
                    color="tab:blue",
                    lw=1.2,
                    label="estimate 2 m mean",
                )
            ax.plot(x, limit, color="tab:red", lw=1.0, ls="--", label="EN 14363 limit (2 m mean)")
            ax.axhline(nadal, color="tab:purple", lw=1.0, ls=":", label=f"Nadal {nadal:.2f}")
            ax.set_title(f"{c.wheelset_id} {wheel} wheel: Yf/Q", fontsize=8, loc="left")
            ax.tick_params(labelsize=7)
            ax.grid(alpha=0.3)
    handles, labels = axes[0, 0].get_legend_handles_labels()
    fig.legend(handles, labels, fontsize=7, loc="outside lower center", ncols=len(labels))
    for ax in axes[-1]:
        ax.set_xlabel("chainage [m]", fontsize=8)
    fig.suptitle(f"{ev.name}: derailment quotient per wheel (corrected estimate)", fontsize=10)
    return fig


def plot_error_histograms(ev: RunEvaluation) -> Figure:
    """Histograms of estimate - reference in the curve section, all wheelsets pooled."""
    fig = _new_figure(1, width=12.0, row_height=2.6)
    axes = fig.subplots(1, len(QUANTITIES), squeeze=False)[0]
    for ax, q in zip(axes, QUANTITIES, strict=True):
        errs: dict[str, list[FloatArray]] = {"uncorrected": [], "corrected": []}
        for c in ev.wheelsets.values():
            curve = section_masks(c.section)["curve"]
            for v in errs:
                e = (c.estimate[v][q] - c.reference[q])[curve]
                errs[v].append(e[np.isfinite(e)])
        joined = {v: np.concatenate(x) / 1e3 if x else np.zeros(0) for v, x in errs.items()}
        both = np.concatenate(list(joined.values()))
        if both.size:
            lo, hi = float(np.min(both)), float(np.max(both))
            bins = np.linspace(lo, hi if hi > lo else lo + 1e-3, 40)
            for v, e in joined.items():
                ax.hist(e, bins=bins, color=COLOURS[v], alpha=0.55, label=v)
        ax.set_title(q, fontsize=8)
        ax.set_xlabel("estimate - reference [kN]", fontsize=7)
        ax.tick_params(labelsize=7)
    axes[0].legend(fontsize=7)
    fig.suptitle(f"{ev.name}: errors in curves (all wheelsets)", fontsize=10)
    return fig


#: The quantities of the compact figure (the demo's report: one figure per run).
COMPACT_QUANTITIES: tuple[str, ...] = ("H", "Q_outer", "Y_outer", "Y_inner")


def worst_wheelset(ev: RunEvaluation) -> str:
    """The wheelset with the lowest corrected Y agreement over the whole run (the first if none)."""
    tree = ev.metrics["corrected"]
    best, who = math.inf, next(iter(ev.wheelsets))
    for wid in tree:
        for q in ("Y_outer", "Y_inner"):
            a = tree[wid][q]["total"].agreement_pct
            if math.isfinite(a) and a < best:
                best, who = a, wid
    return who


def plot_compact(ev: RunEvaluation) -> Figure:
    """Truth vs. corrected estimate of H, Q outer, Y outer, Y inner of the worst wheelset."""
    wid = worst_wheelset(ev)
    c = ev.wheelsets[wid]
    fig = _new_figure(2, row_height=1.9)
    axes = fig.subplots(2, 2, sharex=True, squeeze=False).ravel()
    x = c.chainage_m
    for ax, q in zip(axes, COMPACT_QUANTITIES, strict=True):
        shade_sections(ax, x, c.section)
        ax.plot(x, c.reference[q] / 1e3, color=COLOURS["truth"], lw=1.2, label="reference")
        ax.plot(
            x, c.estimate["corrected"][q] / 1e3, color=COLOURS["corrected"], lw=0.8,
            label="estimate, corrected",
        )  # fmt: skip
        m = ev.metrics["corrected"][wid][q]["total"]
        ax.set_title(
            f"{LABELS[q]}: {m.agreement_pct:.2f} %, RMSE {m.rmse_n / 1e3:.2f} kN",
            fontsize=8,
            loc="left",
        )
        ax.tick_params(labelsize=7)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7, loc="best")
    for ax in axes[2:]:
        ax.set_xlabel("chainage [m] (shaded: transitions light, arc dark)", fontsize=8)
    fig.suptitle(f"{ev.name}: worst wheelset {wid} (lowest Y agreement), total track", fontsize=10)
    return fig


def compact_figures(ev: RunEvaluation, params: MonitorParams, directory: Path) -> list[Path]:
    """The one figure per run of the demo's report (keeps the report a file one can mail)."""
    return [save(plot_compact(ev), directory / f"{ev.name}_worst.png")]


def save(fig: Figure, path: Path) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=DPI)
    return path


def run_figures(ev: RunEvaluation, params: MonitorParams, directory: Path) -> list[Path]:
    """Every figure of one run as PNG files in ``directory``."""
    paths = [save(plot_quantity(ev, q), directory / f"{ev.name}_{q}.png") for q in QUANTITIES]
    paths.append(save(plot_yq(ev, params), directory / f"{ev.name}_yq.png"))
    paths.append(save(plot_error_histograms(ev), directory / f"{ev.name}_errors.png"))
    return paths
