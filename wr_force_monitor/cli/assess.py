"""``wr-force-monitor assess RUN.mcap --params FILE.yaml``: EN 14363 / UIC 518 report of a run.

Estimates the contact forces of every wheelset (the offline estimator) and
prints, per wheelset and track section, the 0.15 %, 50 % and 99.85 %
percentiles of the 2 m sliding means of each quantity beside its limit
(:mod:`wr_force_monitor.core.en14363`; docs/safety-assessment.md). The exit
code is 0 whether or not a limit is exceeded: it is a report, and its last
line says how many checks failed.
"""

from __future__ import annotations

import argparse
import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from wr_force_monitor.cli.params_option import add_params_argument, params_path
from wr_force_monitor.cli.progress import add_progress_argument
from wr_force_monitor.errors import WrForceMonitorError

if TYPE_CHECKING:
    from wr_force_monitor.core.en14363 import (
        QuantityAssessment,
        SectionAssessment,
        WheelsetAssessment,
    )


class AssessError(WrForceMonitorError):
    """A request of the ``assess`` command that cannot be met (names the option)."""


def register(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "assess",
        help="EN 14363 / UIC 518 safety report of a recorded run",
        description=(
            "Estimate the wheel-rail forces of a recording and assess them as EN 14363 / "
            "UIC 518 do offline: 20 Hz low-pass, 2 m sliding means every 0.5 m, and per "
            "track section (tangent, transition, arc) the 0.15 %, 50 % and 99.85 % "
            "percentiles against the limits (Y/Q, Prud'homme track-shift force, unloading). "
            "Exit code 0 even when a limit is exceeded; the last line is the summary."
        ),
    )
    p.add_argument("input", metavar="RUN.mcap", help="recording with the sensor topics")
    add_params_argument(p)
    p.add_argument("--json", metavar="OUT.json", help="also write the results as JSON")
    p.add_argument(
        "--wheelsets",
        nargs="+",
        metavar="WS",
        help="wheelset ids to assess (default: every wheelset of the vehicle)",
    )
    p.add_argument("--namespace", default="/", help="namespace the sensor topics were recorded in")
    add_progress_argument(p)
    p.set_defaults(func=run)


# ---------------------------------------------------------------------------
# text


def _number(x: float | None, unit: str) -> str:
    if x is None or not math.isfinite(x):
        return "-"
    return f"{x / 1000.0:.3f}" if unit == "N" else f"{x:.4f}"


def _label(q: QuantityAssessment) -> str:
    return f"{q.name} [kN]" if q.unit == "N" else q.name


def _check(q: QuantityAssessment) -> str:
    if q.limit is None:
        return ""
    if q.passed is None:
        return "n/a"
    return "pass" if q.passed else "FAIL"


def _section_lines(sec: SectionAssessment) -> list[str]:
    radius = "" if math.isinf(sec.min_radius_m) else f", smallest radius {sec.min_radius_m:.0f} m"
    lines = [f"  {sec.kind}: {sec.length_m:.1f} m ({sec.points} points){radius}"]
    head = f"    {'quantity':<16}{'0.15 %':>10}{'50 %':>10}{'99.85 %':>10}{'limit':>10}"
    lines.append(f"{head}{'ratio':>8}  check")
    for q in sec.quantities:
        ratio = "-" if q.ratio is None else f"{q.ratio:.3f}"
        row = (
            f"    {_label(q):<16}{_number(q.p0_15, q.unit):>10}{_number(q.p50, q.unit):>10}"
            f"{_number(q.p99_85, q.unit):>10}{_number(q.limit, q.unit):>10}{ratio:>8}  {_check(q)}"
        )
        lines.append(row.rstrip())
    return lines


def wheelset_lines(
    a: WheelsetAssessment, q0_l_n: float, q0_r_n: float, track_shift_n: float
) -> list[str]:
    rate = "-" if not math.isfinite(a.sample_rate_hz) else f"{a.sample_rate_hz:.1f} Hz"
    filt = "low-pass 20 Hz" if a.filtered else "no low-pass (nothing above 20 Hz at this rate)"
    lines = [
        f"{a.wheelset_id}: Q0 L/R {q0_l_n / 1000:.2f}/{q0_r_n / 1000:.2f} kN, "
        f"Prud'homme limit {track_shift_n / 1000:.2f} kN, {rate}, {filt}"
    ]
    for sec in a.sections:
        lines += _section_lines(sec)
    for kind in a.absent:
        lines.append(f"  {kind}: absent (no evaluation point in this run)")
    return lines


def _count(n: int, what: str) -> str:
    return f"{n} {what}" if n == 1 else f"{n} {what}s"


def summary_line(results: list[WheelsetAssessment]) -> str:
    checks = [
        (a.wheelset_id, sec.kind, q) for a in results for sec in a.sections for q in sec.checks
    ]
    failed = [c for c in checks if not c[2].passed]
    sections = sum(len(a.sections) for a in results)
    head = (
        f"summary: {_count(len(results), 'wheelset')}, {_count(sections, 'section')}, "
        f"{_count(len(checks), 'limit check')}"
    )
    if not checks:
        return f"{head}: nothing to check (run shorter than one window?)"
    if failed:
        worst = ", ".join(
            f"{ws} {kind} {q.name} (ratio {q.ratio:.3f})" for ws, kind, q in failed[:10]
        )
        more = f" and {len(failed) - 10} more" if len(failed) > 10 else ""
        return f"{head}: {len(failed)} FAILED: {worst}{more}"
    ws, kind, q = max(checks, key=lambda c: c[2].ratio or 0.0)
    return f"{head}: all passed (highest ratio {q.ratio:.3f}: {ws} {kind} {q.name})"


# ---------------------------------------------------------------------------
# JSON


def _finite(x: float | None) -> float | None:
    return x if x is not None and math.isfinite(x) else None


def to_json(
    path: str, params_path: str, results: list[WheelsetAssessment], warning: str | None = None
) -> dict[str, Any]:
    def quantity(q: QuantityAssessment) -> dict[str, Any]:
        return {
            "name": q.name,
            "unit": q.unit,
            "points": q.points,
            "p0_15": _finite(q.p0_15),
            "p50": _finite(q.p50),
            "p99_85": _finite(q.p99_85),
            "limit": q.limit,
            "value": _finite(q.value),
            "ratio": _finite(q.ratio),
            "passed": q.passed,
        }

    def section(sec: SectionAssessment) -> dict[str, Any]:
        return {
            "kind": sec.kind,
            "points": sec.points,
            "length_m": sec.length_m,
            "min_radius_m": _finite(sec.min_radius_m),
            "passed": sec.passed,
            "quantities": [quantity(q) for q in sec.quantities],
        }

    return {
        "recording": path,
        "params": params_path,
        "coefficient_warning": warning,
        "summary": summary_line(results),
        "passed": all(a.passed for a in results),
        "wheelsets": [
            {
                "id": a.wheelset_id,
                "filtered": a.filtered,
                "sample_rate_hz": _finite(a.sample_rate_hz),
                "absent_sections": list(a.absent),
                "passed": a.passed,
                "sections": [section(s) for s in a.sections],
            }
            for a in results
        ],
    }


# ---------------------------------------------------------------------------


@dataclass(frozen=True)
class Assessment:
    results: list[WheelsetAssessment]
    lines: list[str]  # the report's text (without the summary line)
    coefficient_warning: str | None  # why the coefficients may not fit the vehicle


def assess_file(
    path: str,
    params_path: str,
    wheelsets: list[str] | None = None,
    namespace: str = "/",
    progress: bool = False,
) -> Assessment:
    """The assessments of ``path`` and the report's text lines (without the summary)."""
    from wr_force_monitor.config.params import load_params
    from wr_force_monitor.core.en14363 import En14363Params, assess_estimate, run_limits
    from wr_force_monitor.offline.inputs import load_recording
    from wr_force_monitor.offline.run import estimate_recording
    from wr_force_monitor.progress import Progress

    params = load_params(params_path)
    warning = params.coefficient_warning()
    vehicle = params.vehicle
    known = [w.id for w in vehicle.wheelsets]
    ids = wheelsets or known
    unknown = [w for w in ids if w not in known]
    if unknown:
        raise AssessError(
            f"--wheelsets: {', '.join(unknown)} not in the vehicle of {params_path} "
            f"(known: {', '.join(known)})"
        )
    if not Path(path).exists():
        raise AssessError(f"recording {path} does not exist")
    steps = Progress(2 + len(ids), "assess", "step", enabled=progress)  # read, estimate, per ws
    recording = load_recording(path, params, namespace=namespace, wheelsets=list(ids))
    steps.update()
    estimates = estimate_recording(params, recording)
    steps.update()
    safety = params.estimator.safety
    en = En14363Params(window_length_m=safety.window_length_m)
    results: list[WheelsetAssessment] = []
    lines = [
        f"assess: {path} with {params_path}",
        "EN 14363 / UIC 518: 20 Hz low-pass, 2 m sliding means every 0.5 m, percentiles "
        "per section; forces in kN (wheel on rail, track frame), Y/Q field side",
    ]
    if warning is not None:
        lines.append(f"warning: {warning}")
    if recording.truncated:
        lines.append("note: the recording was cut short; read up to its last complete chunk")
    for wid in ids:
        ws = vehicle.wheelset(wid)
        a = assess_estimate(estimates[wid], recording.signals[wid].curvature, ws, safety, en)
        results.append(a)
        steps.update()
        lim = run_limits(ws.static_wheel_load_left_n, ws.static_wheel_load_right_n, safety)
        lines.append("")
        lines += wheelset_lines(a, lim.Q0_L, lim.Q0_R, lim.prudhomme_n)
    steps.close()
    return Assessment(results, lines, warning)


def run(args: argparse.Namespace) -> int:
    params = str(params_path(args))
    done = assess_file(args.input, params, args.wheelsets, args.namespace, args.progress)
    results, lines = done.results, done.lines
    lines.append("")
    lines.append(summary_line(results))
    if args.json:
        out = Path(args.json)
        try:
            out.write_text(
                json.dumps(to_json(args.input, params, results, done.coefficient_warning), indent=2)
                + "\n"
            )
        except OSError as exc:
            raise AssessError(f"--json: cannot write {out}: {exc.strerror}") from exc
        lines.append(f"results written to {out}")
    print("\n".join(lines))
    return 0
