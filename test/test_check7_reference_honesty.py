"""Check 7 of the reference model: the uncorrected onboard estimate disagrees
with the truth in curves by more than the corrected one.

If the reference model lacked the physics the onboard balance neglects, the
plain balance would already be exact and calibration could not improve it.
Short tram runs through four curves are simulated, the corrections and the
creep distribution are fitted on them per wheelset, and a fifth, held-out
run is compared before and after (RMSE in the curve section, every wheelset).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml

from wr_force_monitor.config.params import load_params
from wr_force_monitor.evaluation.calibration import calibrate
from wr_force_monitor.evaluation.compare import evaluate_run
from wr_force_monitor.evaluation.runs import load_mcap_run
from wr_force_monitor.sim.recording import simulate
from wr_force_monitor.sim.scenario import parse_scenario

ROOT = Path(__file__).resolve().parents[1]
VEHICLE = ROOT / "config" / "ita_tram_reference_model.yaml"
PARAMS = ROOT / "config" / "ita_tram_paper.yaml"


def _scenario(name: str, speed_kmh: float, radius_m: float, cant_mm: float):  # type: ignore[no-untyped-def]
    data = {
        "name": name,
        "speed_kmh": speed_kmh,
        "track": {
            "lead_in_m": 5.0,
            "transition_m": 10.0,
            "arc_m": 30.0,
            "radius_m": radius_m,
            "hand": "left",
            "cant_mm": cant_mm,
            "run_out_m": 5.0,
        },
        "friction": 0.32,
        "irregularities": {"quality": "none", "seed": 1},
        "sensors": {"rate_hz": 100, "noise": False},
    }
    return parse_scenario(data, f"<{name}>", yaml.safe_dump(data))


@pytest.mark.slow
def test_corrected_estimate_is_closer_to_the_truth_in_curves(tmp_path: Path) -> None:
    params = load_params(PARAMS)
    grid = [("c1", 15, 100, 0), ("c2", 25, 100, 0), ("c3", 15, 200, 40), ("c4", 25, 200, 40)]
    runs = []
    for name, v, r, h in [*grid, ("held_out", 20, 150, 20)]:
        out = tmp_path / f"{name}.mcap"
        simulate(_scenario(name, v, r, h), VEHICLE, out, progress=False)
        runs.append(load_mcap_run(out, params))
    result = calibrate(runs[:4], params, per_wheelset=True, distribution_model="creep")
    held = runs[4]
    before = evaluate_run(held, params).metrics["uncorrected"]
    after = evaluate_run(held, result.params).metrics["corrected"]
    report = []
    for q in ("Q_outer", "Q_inner", "Y_outer", "Y_inner"):
        b = np.mean([before[w][q]["curve"].rmse_n for w in before])
        a = np.mean([after[w][q]["curve"].rmse_n for w in after])
        report.append(f"{q}: curve RMSE uncorrected {b:.0f} N, corrected {a:.0f} N")
        assert a < 0.7 * b, report[-1]
    print("\n".join(report))
