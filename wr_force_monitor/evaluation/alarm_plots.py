"""The alarm timeline of a run: the truth's levels against the published levels (PNG).

One panel per criterion group with any episode; one row per wheel (or
wheelset) and criterion; the truth's WARN / ERROR stretches as broad pale
bars, the published ones as narrow bars inside them, against time.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from wr_force_monitor.errors import MissingExtraError

try:
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from matplotlib.patches import Patch
except ModuleNotFoundError as exc:  # the [report] extra
    raise MissingExtraError("matplotlib", "report", "the report's figures") from exc

from wr_force_monitor.core.safety import ERROR, WARN
from wr_force_monitor.evaluation.alarms import CRITERION_GROUPS, RunAlarms, spans

COLOURS = {WARN: "tab:orange", ERROR: "tab:red"}
DPI = 72


def _rows(run: RunAlarms) -> dict[str, list[tuple[str, str, int]]]:
    """group -> (label, wheelset, column) of the rows with any truth or published level."""
    out: dict[str, list[tuple[str, str, int]]] = {}
    for gname, cols in CRITERION_GROUPS.items():
        rows = []
        for wid in run.truth_levels:
            for c in cols:
                j = int(c)
                if (run.truth_levels[wid][:, j] > 0).any() or (
                    run.published_levels[wid][:, j] > 0
                ).any():
                    rows.append((f"{wid} {c.label}", wid, j))
        if rows:
            out[gname] = rows
    return out


def plot_alarm_timeline(run: RunAlarms, path: Path) -> Path | None:
    """Write the figure; None when neither the truth nor the estimate raised anything."""
    groups = _rows(run)
    if not groups:
        return None
    heights = [max(1, len(r)) for r in groups.values()]
    fig = Figure(
        figsize=(10.0, 1.0 + 0.35 * sum(heights) + 0.5 * len(groups)), dpi=DPI, layout="constrained"
    )
    FigureCanvasAgg(fig)
    axes = fig.subplots(
        len(groups), 1, sharex=True, squeeze=False, gridspec_kw={"height_ratios": heights}
    )[:, 0]
    for ax, (gname, rows) in zip(axes, groups.items(), strict=True):
        for y, (_label, wid, j) in enumerate(rows):
            t = run.t_s[wid]
            for source, levels, half in (
                ("truth", run.truth_levels[wid][:, j], 0.42),
                ("published", run.published_levels[wid][:, j], 0.16),
            ):
                for level in (WARN, ERROR):
                    for a, b in spans(levels == level):
                        t1 = float(t[b]) if b < len(t) else float(t[-1])
                        ax.fill_between(
                            [float(t[a]), t1],
                            y - half,
                            y + half,
                            color=COLOURS[level],
                            alpha=0.3 if source == "truth" else 1.0,
                            lw=0,
                        )
        ax.set_yticks(np.arange(len(rows)), [r[0] for r in rows], fontsize=8)
        ax.set_ylim(-0.6, len(rows) - 0.4)
        ax.set_title(gname, fontsize=9, loc="left")
        ax.grid(axis="x", alpha=0.3)
    axes[-1].set_xlabel("time since the run's start [s]")
    fig.legend(
        handles=[
            Patch(color=COLOURS[WARN], alpha=0.3, label="truth WARN"),
            Patch(color=COLOURS[ERROR], alpha=0.3, label="truth ERROR"),
            Patch(color=COLOURS[WARN], label="published WARN"),
            Patch(color=COLOURS[ERROR], label="published ERROR"),
        ],
        loc="outside upper right",
        ncols=4,
        fontsize=8,
    )
    fig.suptitle(f"{run.name}: alarm levels, truth (broad) vs. published (narrow)", fontsize=10)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path)
    return path
