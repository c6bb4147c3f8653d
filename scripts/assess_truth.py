"""EN 14363 99.85 % Y/Q of a simulated run: the estimate (as `assess` gives it) beside the truth.

Both go through the same processing (core.en14363: 20 Hz low-pass, 2 m sliding
means, percentiles per section, sections from the estimator's curvature), so
the difference is the estimator's alone.

Usage: ``python scripts/assess_truth.py RUN.mcap [--params FILE.yaml]``
(default: the package's config/ita_tram.yaml)
"""

from __future__ import annotations

import argparse
import math

from wr_force_monitor.config.files import DEFAULT_PARAMS, config_path
from wr_force_monitor.config.params import load_params
from wr_force_monitor.core.en14363 import RunForces, assess_estimate, assess_run, run_limits
from wr_force_monitor.evaluation.runs import load_mcap_run
from wr_force_monitor.offline.run import estimate_recording


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run")
    ap.add_argument("--params", default=None)
    args = ap.parse_args()
    path = args.params or str(config_path(DEFAULT_PARAMS))
    params = load_params(path)
    run = load_mcap_run(args.run, params)
    estimates = estimate_recording(params, run.recording)
    safety = params.estimator.safety
    print(f"{args.run} with {path}: 99.85 % of the 2 m means of Y/Q, estimate vs truth")
    print(f"{'wheelset':<9}{'section':<12}{'wheel':<7}{'estimate':>9}{'truth':>9}{'diff %':>8}")
    for wid, e in estimates.items():
        ws = params.vehicle.wheelset(wid)
        curvature = run.recording.signals[wid].curvature
        est = assess_estimate(e, curvature, ws, safety)
        t = run.truth[wid]
        forces = RunForces(
            t_s=e.t_s,
            distance_m=e.distance_m,
            curvature=curvature,
            H=t.H,
            Y_L=t.Y_L,
            Y_R=t.Y_R,
            Q_L=t.Q_L,
            Q_R=t.Q_R,
        )
        limits = run_limits(ws.static_wheel_load_left_n, ws.static_wheel_load_right_n, safety)
        tru = assess_run(wid, forces, limits, safety)
        for se, st in zip(est.sections, tru.sections, strict=True):
            for qe, qt in zip(se.quantities, st.quantities, strict=True):
                if qe.name not in ("yq_L", "yq_R"):
                    continue
                a, b = qe.p99_85, qt.p99_85
                diff = (
                    "-" if not (a and b and math.isfinite(a) and b) else f"{100 * (a - b) / b:+.1f}"
                )
                print(f"{wid:<9}{se.kind:<12}{qe.name[-1]:<7}{a:>9.4f}{b:>9.4f}{diff:>8}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
