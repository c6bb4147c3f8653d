"""Alarm validation: the onboard alarm levels against episodes labelled in the truth.

**Truth labels.** The reference forces of each wheelset (Q, Y per wheel, H =
sum of Y) go through :func:`wr_force_monitor.core.safety.assess`, the same
function, windows, hysteresis and duration rule the onboard node and replay
use, with the limits of :func:`wr_force_monitor.core.estimator.limits_for` for
that wheelset (static loads, Prud'homme) and the parameter file's safety
section. Two inputs are the truth's own: the distance travelled is integrated
from the true speed (as the estimator integrates its measured speed), and
Nadal's limit is taken at the run's **true** friction of the flange contact
(the scenario's ``flange_friction``, else its ``friction``, else the vehicle
file's coefficient): the truth says whether the real wheel was at risk of
climbing, the onboard limit (at the parameter file's friction) is part of what
is validated.

**Episodes.** Per wheelset and criterion column (core.safety.Criterion: Y/Q
left/right, flange climb left/right, unloading left/right, track shift, wheel
lift), a WARN episode is a maximal stretch of samples whose level is WARN or
more, an ERROR episode one whose level is ERROR. The first
``skip_start_s`` seconds are left out (the reference model starts from the
tangent-track equilibrium; the estimator's filters settle), as in the metrics.

**Scores per criterion** (the five groups of :data:`CRITERION_GROUPS`):

- *recall*: a truth episode of level L is detected when the published level
  of the same wheel and criterion reaches L at some sample from its start to
  its end + ``grace_s``; its *latency* is the time from the truth's crossing
  to the first such sample (negative when the estimate was there first);
- an ERROR episode is detected **in time** when its latency is at most the
  flange-climb duration rule + 0.1 s (the issue's goal);
- *false alarms per km*: on runs whose truth stays below WARN in every
  criterion and wheelset, the published episodes (rising edges) of each level
  per km travelled by the vehicle;
- *spurious episodes*: on every run, published episodes with no truth
  episode of the same wheel and criterion (at WARN or more) overlapping them.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from typing import Any, Final

import numpy as np
import numpy.typing as npt
import yaml

from wr_force_monitor.config.params import MonitorParams
from wr_force_monitor.core.estimator import WheelsetEstimate, flange_climb_limit, limits_for
from wr_force_monitor.core.safety import (
    ERROR,
    WARN,
    Criterion,
    SafetyInputs,
    SafetyResult,
    assess,
    distance_travelled,
    nadal_limit,
)
from wr_force_monitor.evaluation.truth import WheelsetTruth

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.int64]
BoolArray = npt.NDArray[np.bool_]

#: The criteria as reported: name -> columns of SafetyResult.levels.
CRITERION_GROUPS: Final[dict[str, tuple[Criterion, ...]]] = {
    "EN 14363 Y/Q (2 m mean)": (Criterion.YQ_LEFT, Criterion.YQ_RIGHT),
    "Nadal flange climb (duration rule)": (
        Criterion.FLANGE_CLIMB_LEFT,
        Criterion.FLANGE_CLIMB_RIGHT,
    ),
    "wheel unloading (2 m mean)": (Criterion.UNLOADING_LEFT, Criterion.UNLOADING_RIGHT),
    "Prud'homme, sum Y (2 m mean)": (Criterion.TRACK_SHIFT,),
    "wheel lift (Q <= 0)": (Criterion.WHEEL_LIFT,),
}
#: Allowance after the truth's crossing for an ERROR (the issue: duration rule + 0.1 s).
ERROR_LATENCY_MARGIN_S: Final = 0.1
#: Samples after a truth episode's end in which its detection still counts [s].
DEFAULT_GRACE_S: Final = 0.1
LEVEL_NAMES: Final = {WARN: "WARN", ERROR: "ERROR"}


@dataclass(frozen=True)
class Episode:
    wheelset: str
    criterion: Criterion
    level: int  # WARN or ERROR
    start: int  # sample indices [start, stop)
    stop: int
    start_s: float  # time since the run's first sample
    end_s: float
    peak_ratio: float  # largest value / limit in the episode


@dataclass(frozen=True)
class Detection:
    episode: Episode  # a truth episode
    detected: bool  # the published level reached the episode's level in its window
    latency_s: float  # first such sample - truth crossing (NaN if not detected)
    in_time: bool  # detected, and (ERROR) latency <= duration rule + margin


@dataclass(frozen=True)
class RunAlarms:
    """The alarm validation of one run."""

    name: str
    distance_km: float
    truth_friction: float
    truth_nadal: float
    onboard_nadal: float
    quiet: bool  # the truth stays below WARN everywhere
    truth_episodes: tuple[Episode, ...]
    published_episodes: tuple[Episode, ...]
    detections: tuple[Detection, ...]
    spurious: tuple[Episode, ...]  # published, no overlapping truth episode
    truth_levels: dict[str, IntArray]  # wheelset -> (n, criteria) levels of the truth
    published_levels: dict[str, IntArray]
    t_s: dict[str, FloatArray]  # wheelset -> time since the run's first sample


def true_friction(scenario: Mapping[str, str], default: float) -> float:
    """Friction of the flange contact in a simulated run (scenario metadata's YAML)."""
    text = scenario.get("yaml", "")
    try:
        data = yaml.safe_load(text) if text else None
    except yaml.YAMLError:
        data = None
    if isinstance(data, dict):
        for key in ("flange_friction", "friction"):
            v = data.get(key)
            if isinstance(v, int | float) and not isinstance(v, bool) and v > 0:
                return float(v)
    return default


def truth_safety(
    truth: WheelsetTruth,
    t_s: FloatArray,
    params: MonitorParams,
    wheelset_id: str,
    friction: float,
) -> SafetyResult:
    """The onboard assessment (core.safety.assess) of the reference forces of one wheelset."""
    good = (
        np.isfinite(truth.Q_L)
        & np.isfinite(truth.Q_R)
        & np.isfinite(truth.Y_L)
        & np.isfinite(truth.Y_R)
        & np.isfinite(truth.speed_m_s)
        & np.isfinite(t_s)
    )
    v = np.where(good, truth.speed_m_s, 0.0)
    kappa = np.where(np.isfinite(truth.curvature), truth.curvature, 0.0)
    vehicle = params.vehicle
    lim = limits_for(vehicle, wheelset_id, params.estimator.safety)
    nadal = nadal_limit(math.radians(vehicle.flange_angle_deg), friction)
    # the truth's Y is each wheel's own: no bound on a split it does not estimate
    lim = replace(lim, nadal=nadal, split_friction=0.0)

    def filled(x: FloatArray) -> FloatArray:
        return np.where(good, x, np.nan)

    return assess(
        SafetyInputs(
            t_s=np.asarray(t_s, dtype=np.float64),
            distance_m=distance_travelled(t_s, v),
            speed_m_s=v,
            curvature=kappa,
            H=filled(truth.H),
            Y_L=filled(truth.Y_L),
            Y_R=filled(truth.Y_R),
            Q_L=filled(truth.Q_L),
            Q_R=filled(truth.Q_R),
            valid=good,
        ),
        lim,
        params.estimator.safety,
    )


def spans(mask: BoolArray) -> list[tuple[int, int]]:
    """[start, stop) index ranges of the True stretches of ``mask``."""
    m = np.asarray(mask, dtype=np.int8)
    edges = np.flatnonzero(np.diff(np.concatenate(([0], m, [0]))))
    return [(int(a), int(b)) for a, b in zip(edges[0::2], edges[1::2], strict=True)]


def episodes_of(
    wheelset: str, levels: IntArray, ratios: FloatArray, t_s: FloatArray, keep: BoolArray
) -> list[Episode]:
    """Every WARN and ERROR episode of every criterion column (samples outside ``keep`` ignored)."""
    out: list[Episode] = []
    for c in Criterion:
        col = levels[:, int(c)]
        for level in (WARN, ERROR):
            for a, b in spans((col >= level) & keep):
                r = ratios[a:b, int(c)]
                peak = float(np.nanmax(r)) if np.isfinite(r).any() else math.nan
                out.append(
                    Episode(wheelset, c, level, a, b, float(t_s[a]), float(t_s[b - 1]), peak)
                )
    return out


def _detect(
    ep: Episode, published: IntArray, t_s: FloatArray, grace_s: float, error_allow_s: float
) -> Detection:
    col = published[:, int(ep.criterion)]
    end_t = t_s[ep.stop - 1] + grace_s
    stop = int(np.searchsorted(t_s, end_t, side="right"))
    hit = np.flatnonzero(col[ep.start : max(stop, ep.start + 1)] >= ep.level)
    if hit.size == 0:
        return Detection(ep, False, math.nan, False)
    first = ep.start + int(hit[0])
    if first == ep.start:  # already raised at the crossing: since when
        before = col[: ep.start + 1] >= ep.level
        k = ep.start
        while k > 0 and before[k - 1]:
            k -= 1
        first = k
    latency = float(t_s[first] - t_s[ep.start])
    in_time = ep.level < ERROR or latency <= error_allow_s + 1e-9
    return Detection(ep, True, latency, in_time)


def validate_run(
    name: str,
    estimates: Mapping[str, WheelsetEstimate],
    truths: Mapping[str, WheelsetTruth],
    params: MonitorParams,
    scenario: Mapping[str, str],
    *,
    skip_start_s: float = 1.0,
    grace_s: float = DEFAULT_GRACE_S,
) -> RunAlarms:
    """Truth episodes, published episodes and their matching for one run (module docstring)."""
    friction = true_friction(scenario, params.vehicle.friction_coefficient)
    flange = math.radians(params.vehicle.flange_angle_deg)
    error_allow_s = params.estimator.safety.flange_climb_duration_s + ERROR_LATENCY_MARGIN_S
    truth_eps: list[Episode] = []
    pub_eps: list[Episode] = []
    detections: list[Detection] = []
    spurious: list[Episode] = []
    t_levels: dict[str, IntArray] = {}
    p_levels: dict[str, IntArray] = {}
    times: dict[str, FloatArray] = {}
    distance_km = 0.0
    for wid, est in estimates.items():
        truth = truths[wid]
        t_abs = np.asarray(est.t_s, dtype=np.float64)
        t = t_abs - t_abs[0] if t_abs.size else t_abs
        ts = truth_safety(truth, t_abs, params, wid, friction)
        keep = t >= skip_start_s
        t_eps = episodes_of(wid, ts.levels, ts.ratios, t, keep)
        published = np.where(est.valid[:, None], est.safety.levels, 0)
        p_eps = episodes_of(wid, published, est.safety.ratios, t, keep)
        truth_eps += t_eps
        pub_eps += p_eps
        detections += [_detect(e, published, t, grace_s, error_allow_s) for e in t_eps]
        truth_on = ts.levels >= WARN
        for e in p_eps:
            lo = int(np.searchsorted(t, t[e.start] - grace_s, side="left"))
            hi = int(np.searchsorted(t, t[e.stop - 1] + grace_s, side="right"))
            if not truth_on[lo:hi, int(e.criterion)].any():
                spurious.append(e)
        t_levels[wid], p_levels[wid], times[wid] = ts.levels, published, t
        ch = truth.chainage_m[np.isfinite(truth.chainage_m)]
        if ch.size:
            distance_km = max(distance_km, float(ch[-1] - ch[0]) / 1e3)
    return RunAlarms(
        name=name,
        distance_km=distance_km,
        truth_friction=friction,
        truth_nadal=nadal_limit(flange, friction),
        onboard_nadal=flange_climb_limit(params.vehicle, params.estimator.safety),
        quiet=not truth_eps,
        truth_episodes=tuple(truth_eps),
        published_episodes=tuple(pub_eps),
        detections=tuple(detections),
        spurious=tuple(spurious),
        truth_levels=t_levels,
        published_levels=p_levels,
        t_s=times,
    )


# -- summary over runs ------------------------------------------------------------------


@dataclass(frozen=True)
class CriterionScore:
    """One criterion group over a set of runs."""

    name: str
    truth_warn: int  # truth WARN episodes (level >= WARN)
    detected_warn: int
    truth_error: int
    detected_error: int  # raised as ERROR at all
    error_in_time: int  # ... within the duration rule + 0.1 s
    latency_warn_s: tuple[float, ...]
    latency_error_s: tuple[float, ...]
    quiet_km: float  # km of runs whose truth stays below WARN
    false_warn: int  # published WARN episodes on those runs
    false_error: int
    spurious_warn: int  # on all runs
    spurious_error: int

    def per_km(self, count: int) -> float:
        return count / self.quiet_km if self.quiet_km > 0 else math.nan


def criterion_scores(runs: Sequence[RunAlarms]) -> list[CriterionScore]:
    out = []
    for gname, cols in CRITERION_GROUPS.items():
        cs = set(cols)
        dets = [d for r in runs for d in r.detections if d.episode.criterion in cs]
        warn = [d for d in dets if d.episode.level == WARN]
        err = [d for d in dets if d.episode.level == ERROR]
        quiet = [r for r in runs if r.quiet]
        false = [e for r in quiet for e in r.published_episodes if e.criterion in cs]
        spur = [e for r in runs for e in r.spurious if e.criterion in cs]
        out.append(
            CriterionScore(
                name=gname,
                truth_warn=len(warn),
                detected_warn=sum(d.detected for d in warn),
                truth_error=len(err),
                detected_error=sum(d.detected for d in err),
                error_in_time=sum(d.in_time for d in err),
                latency_warn_s=tuple(d.latency_s for d in warn if d.detected),
                latency_error_s=tuple(d.latency_s for d in err if d.detected),
                quiet_km=sum(r.distance_km for r in quiet),
                false_warn=sum(e.level == WARN for e in false),
                false_error=sum(e.level == ERROR for e in false),
                spurious_warn=sum(e.level == WARN for e in spur),
                spurious_error=sum(e.level == ERROR for e in spur),
            )
        )
    return out


def _frac(k: int, n: int) -> str:
    return f"{k}/{n}" if n else "-"


def _lat(x: Sequence[float]) -> str:
    if not x:
        return "-"
    a = np.asarray(x)
    return f"{np.median(a):+.2f} / {np.max(a):+.2f}"


def score_table(scores: Sequence[CriterionScore], runs: Sequence[RunAlarms]) -> str:
    """The per-criterion table of the report."""
    quiet = [r for r in runs if r.quiet]
    km = sum(r.distance_km for r in quiet)
    lines = [
        f"{len(runs)} run(s); {len(quiet)} with the truth below WARN throughout ({km:.2f} km); "
        "latency = published level - truth crossing [s], median / max",
        f"  {'criterion':<36} {'WARN recall':>11} {'ERROR recall':>12} {'in time':>8} "
        f"{'latency WARN':>15} {'latency ERROR':>15} {'false WARN/km':>13} {'false ERROR/km':>14} "
        f"{'spurious W/E':>12}",
    ]
    for s in scores:
        lines.append(
            f"  {s.name:<36} {_frac(s.detected_warn, s.truth_warn):>11} "
            f"{_frac(s.detected_error, s.truth_error):>12} "
            f"{_frac(s.error_in_time, s.truth_error):>8} {_lat(s.latency_warn_s):>15} "
            f"{_lat(s.latency_error_s):>15} {s.per_km(s.false_warn):>13.2f} "
            f"{s.per_km(s.false_error):>14.2f} {s.spurious_warn:>5d}/{s.spurious_error:<6d}"
        )
    return "\n".join(lines)


def run_table(runs: Sequence[RunAlarms]) -> str:
    """Per run: friction, Nadal limits, truth and published episodes, misses."""
    lines = [
        f"  {'run':<34} {'mu':>5} {'Nadal true/onboard':>18} {'truth W/E':>10} "
        f"{'published W/E':>13} {'missed W/E':>10} {'late E':>6}  missed episodes",
    ]
    for r in runs:
        tw = sum(e.level == WARN for e in r.truth_episodes)
        te = sum(e.level == ERROR for e in r.truth_episodes)
        pw = sum(e.level == WARN for e in r.published_episodes)
        pe = sum(e.level == ERROR for e in r.published_episodes)
        mw = sum(not d.detected and d.episode.level == WARN for d in r.detections)
        me = sum(not d.detected and d.episode.level == ERROR for d in r.detections)
        late = sum(d.detected and not d.in_time for d in r.detections)
        missed = [
            f"{d.episode.wheelset} {d.episode.criterion.label} {LEVEL_NAMES[d.episode.level]} "
            f"@{d.episode.start_s:.2f}s"
            for d in r.detections
            if not d.in_time
        ]
        more = f" (+{len(missed) - 4})" if len(missed) > 4 else ""
        lines.append(
            f"  {r.name:<34} {r.truth_friction:>5.2f} {r.truth_nadal:>8.3f} / {r.onboard_nadal:<7.3f} "
            f"{tw:>4d}/{te:<5d} {pw:>6d}/{pe:<6d} {mw:>4d}/{me:<5d} {late:>6d}  "
            + "; ".join(missed[:4])
            + more
        )
    return "\n".join(lines)


@dataclass(frozen=True)
class AlarmGoals:
    """The issue's alarm goals over a set of runs; None where nothing was there to judge."""

    error_in_time: bool | None  # every truth ERROR raised as ERROR within rule + 0.1 s
    warn_detected: bool | None  # every truth WARN at least as WARN
    no_false_error: bool | None  # no ERROR on a run whose truth stays below WARN
    detail: dict[str, str]


def alarm_goals(runs: Sequence[RunAlarms]) -> AlarmGoals:
    dets = [d for r in runs for d in r.detections]
    err = [d for d in dets if d.episode.level == ERROR]
    warn = [d for d in dets if d.episode.level == WARN]
    quiet = [r for r in runs if r.quiet]
    false_err = [r.name for r in quiet if any(e.level == ERROR for e in r.published_episodes)]
    detail: dict[str, Any] = {
        "error_in_time": f"{sum(d.in_time for d in err)}/{len(err)}",
        "warn_detected": f"{sum(d.detected for d in warn)}/{len(warn)}",
        "no_false_error": f"{len(false_err)}/{len(quiet)} quiet runs with an ERROR",
    }
    return AlarmGoals(
        error_in_time=all(d.in_time for d in err) if err else None,
        warn_detected=all(d.detected for d in warn) if warn else None,
        no_false_error=not false_err if quiet else None,
        detail=detail,
    )
