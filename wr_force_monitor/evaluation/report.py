"""One self-contained HTML report: tables, extra sections and every figure embedded (base64 PNG)."""

from __future__ import annotations

import base64
import html
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

from wr_force_monitor.config.params import MonitorParams
from wr_force_monitor.evaluation.compare import RunEvaluation
from wr_force_monitor.evaluation.plots import run_figures
from wr_force_monitor.evaluation.run_conditions import run_conditions
from wr_force_monitor.evaluation.tables import format_tables
from wr_force_monitor.progress import progress_iter

STYLE = """
body { font-family: sans-serif; margin: 2em; max-width: 1250px; color: #222; }
pre { font-size: 11px; background: #f6f6f6; padding: 0.8em; overflow-x: auto; }
img { max-width: 100%; border: 1px solid #ddd; margin: 0.4em 0; }
h2 { border-bottom: 1px solid #ccc; }
"""


@dataclass(frozen=True)
class ReportSection:
    heading: str
    text: str  # preformatted plain text (tables) ...
    html_body: str = ""  # ... or ready HTML


def img_tag(path: Path) -> str:
    data = base64.b64encode(path.read_bytes()).decode("ascii")
    return f'<img alt="{html.escape(path.stem)}" src="data:image/png;base64,{data}">'


def write_report(
    directory: Path,
    evaluations: Sequence[RunEvaluation],
    params: MonitorParams,
    *,
    title: str,
    sections: Sequence[ReportSection] = (),
    figure_runs: Sequence[str] | None = None,
    intro: str = "",
    figures: Callable[[RunEvaluation, MonitorParams, Path], list[Path]] = run_figures,
    run_sections: Mapping[str, Sequence[ReportSection]] | None = None,
    run_labels: Mapping[str, str] | None = None,
    verdict: ReportSection | None = None,
    progress: bool = False,
) -> Path:
    """PNGs of the chosen runs (all by default) into ``directory`` and ``directory/report.html``.

    ``verdict`` opens the report, then ``sections``; each run's
    heading names its conditions (speed, radius, cant, friction, irregularity
    class, noise, rate: run_conditions.py) and ``run_labels`` (its role and
    class, say); ``run_sections`` adds text per run (its EN 14363 assessment,
    alarm figure) before ``figures`` (default: every figure of plots.run_figures).
    """
    directory.mkdir(parents=True, exist_ok=True)
    parts = [
        "<!DOCTYPE html><html><head><meta charset='utf-8'>",
        f"<title>{html.escape(title)}</title><style>{STYLE}</style></head><body>",
        f"<h1>{html.escape(title)}</h1>",
    ]
    if verdict is not None:
        parts.append(f"<h2>{html.escape(verdict.heading)}</h2>")
        parts.append(f"<pre>{html.escape(verdict.text)}</pre>{verdict.html_body}")
    parts += [
        f"<p>Parameters: {html.escape(params.source)}; distribution model "
        f"<b>{html.escape(params.estimator.distribution.model)}</b>.</p>",
    ]
    if intro:
        parts.append(f"<p>{html.escape(intro)}</p>")
    for sec in sections:
        parts.append(f"<h2>{html.escape(sec.heading)}</h2>")
        if sec.text:
            parts.append(f"<pre>{html.escape(sec.text)}</pre>")
        parts.append(sec.html_body)
    parts.append("<h2>Agreement tables (paper Tables 4-6 layout)</h2>")
    parts.append(
        "<p>Cells: agreement % (paper Eq. 37) and (RMSE kN); without SF = plain balance "
        "with a load-proportional split, with SF = surrogate corrections and fitted distribution.</p>"
    )
    parts.append(f"<pre>{html.escape(format_tables(evaluations))}</pre>")
    chosen = set(figure_runs) if figure_runs is not None else {e.name for e in evaluations}
    for ev in progress_iter(
        [e for e in evaluations if e.name in chosen], "figures", "run", enabled=progress
    ):
        cond = run_conditions(ev.scenario, params.vehicle.friction_coefficient)
        label = (run_labels or {}).get(ev.name, "")
        heading = f"Run {ev.name}" + (f" ({label})" if label else "")
        if cond is not None:
            heading += f": {cond.heading()}"
        parts.append(f"<h2>{html.escape(heading)}</h2>")
        for sec in (run_sections or {}).get(ev.name, ()):
            parts.append(f"<h3>{html.escape(sec.heading)}</h3>")
            if sec.text:
                parts.append(f"<pre>{html.escape(sec.text)}</pre>")
            parts.append(sec.html_body)
        for png in figures(ev, params, directory / "figures"):
            parts.append(img_tag(png))
    parts.append("</body></html>")
    out = directory / "report.html"
    out.write_text("\n".join(parts), encoding="utf-8")
    return out
