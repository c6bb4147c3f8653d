"""Force budget of a run (evaluation/force_budget.py): the onboard balance, table, CSV, figure."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pytest
import yaml

from wr_force_monitor.core.balance import wheelset_balance
from wr_force_monitor.core.suspension import PrimaryForces
from wr_force_monitor.errors import ConfigError
from wr_force_monitor.evaluation.force_budget import (
    ForceBudget,
    budget_table,
    largest_neglected,
    run_force_budget,
    wheelset_stats,
    write_csv,
)
from wr_force_monitor.evaluation.force_budget_plot import plot_force_budget
from wr_force_monitor.evaluation.plots import save
from wr_force_monitor.sim.force_budget import NEGLECTED, TARGETS, TERMS
from wr_force_monitor.sim.scenario import parse_scenario

ROOT = Path(__file__).resolve().parents[2]
VEHICLE = ROOT / "config" / "ita_tram_reference_model.yaml"


@pytest.fixture(scope="module")
def budget() -> ForceBudget:
    data = yaml.safe_load((ROOT / "config" / "scenarios" / "S3.yaml").read_text())
    data.update(
        {
            "topology": "one_bogie",
            "speed_kmh": 25,
            "track": {
                "lead_in_m": 1.0,
                "transition_m": 5.0,
                "arc_m": 20.0,
                "radius_m": 100.0,
                "hand": "left",
                "cant_mm": 40,
                "run_out_m": 5.0,
            },
            "irregularities": {"quality": "good", "seed": 2},
        }
    )
    sc = parse_scenario(data, "test", yaml.safe_dump(data))
    return run_force_budget(sc, VEHICLE, duration_s=2.5)


def test_kept_terms_are_what_core_balance_computes(budget: ForceBudget) -> None:
    """core.balance.wheelset_balance on the budget's spring forces and specific force."""
    k = {name: i for i, name in enumerate(TERMS)}
    m = 1100.0  # wheelset mass of the vehicle file
    lc, r0, ls = 1.5, 0.35, 2.0
    for i in range(len(budget.wheelsets)):
        t = budget.terms[:, i]
        fsy = t[:, k["spring_lateral"], 0] + t[:, k["damper_lateral"], 0]
        qv = t[:, k["spring_vertical"]] + t[:, k["damper_vertical"]]
        total, diff = qv[:, 1] + qv[:, 2], qv[:, 1] - qv[:, 2]  # Fz_L + Fz_R, (Ls/Lc)(Fz_L - Fz_R)
        fz_l = 0.5 * (total + diff * lc / ls)
        fz_r = 0.5 * (total - diff * lc / ls)
        spec = t[:, k["inertia_lateral"]] + t[:, k["curve_acceleration"]] + t[:, k["gravity"]]
        spec = spec + t[:, k["inertia_vertical"]]
        f_y = -spec[:, 0] / m
        f_z = (spec[:, 1] + spec[:, 2]) / m
        forces = PrimaryForces(Fz_L=fz_l, Fz_R=fz_r, Fy_L=0.5 * fsy, Fy_R=0.5 * fsy)
        bal = wheelset_balance(forces, f_y, f_z, m, r0, lc, ls)
        np.testing.assert_allclose(
            np.stack([bal.H, bal.Q_L, bal.Q_R], -1), budget.balance[:, i], rtol=0, atol=1e-6
        )


def test_balance_on_the_sensors_differs_from_the_model_forces_by_the_sensor_effects(
    budget: ForceBudget,
) -> None:
    """Noise-free sensors: the axle boxes roll with the wheelset (m g roll, tens of N)."""
    effect = np.abs(budget.sensor_effect)
    assert 0.1 < float(np.max(effect)) < 200.0
    np.testing.assert_allclose(budget.sensor_residual, budget.residual - budget.sensor_effect)


def test_residual_is_the_sum_of_the_neglected_terms(budget: ForceBudget) -> None:
    assert budget.closure() < 1e-6
    stats = wheelset_stats(budget, "ws1", "curve")
    res = stats["residual (truth - balance)"]
    assert res[1].rms > 50.0
    # R 100 m: the leading wheelset's contact points move outwards by centimetres
    assert stats["contact_shift"][1].rms > 300.0
    worst = largest_neglected(budget, "curve")
    assert [(w, t) for w, t, _, _ in worst] == [(w, t) for w in ("ws1", "ws2") for t in TARGETS]
    for wid, target, _name, rms in worst:
        j = TARGETS.index(target)
        assert rms == max(wheelset_stats(budget, wid, "curve")[n][j].rms for n in NEGLECTED)


def test_table_lists_every_term_per_wheelset(budget: ForceBudget) -> None:
    text = budget_table(budget, ["ws2"], "curve")
    assert "ws2 [N]" in text and "ws1 [N]" not in text
    for name in TERMS:
        assert f"\n{name} " in text
    assert "residual (truth - balance)" in text
    with pytest.raises(ConfigError, match=r"ws9.*ws1, ws2"):
        budget_table(budget, ["ws9"])
    with pytest.raises(ConfigError, match="section 'arc'"):
        wheelset_stats(budget, "ws1", "arc")


def test_csv_read_back_adds_up(budget: ForceBudget, tmp_path: Path) -> None:
    path = write_csv(budget, tmp_path / "b.csv")
    with path.open(newline="") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == budget.t.shape[0]
    for row in rows[::50]:
        for wid in budget.wheelsets:
            for target in TARGETS:
                total = sum(float(row[f"{wid}.{target}.{n}_n"]) for n in TERMS)
                assert total == pytest.approx(float(row[f"{wid}.{target}.truth_n"]), abs=0.01)
                sensed = float(row[f"{wid}.{target}.sensor_balance_n"])
                assert sensed == pytest.approx(
                    total - float(row[f"{wid}.{target}.residual_n"]), abs=200.0
                )


def test_figure_is_written(budget: ForceBudget, tmp_path: Path) -> None:
    out = save(plot_force_budget(budget, "ws2"), tmp_path / "budget.png")
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
