"""Eisenmann's relation (hand-worked) and one short run of the model against it."""

from __future__ import annotations

from pathlib import Path

import pytest

from wr_force_monitor.errors import ConfigError
from wr_force_monitor.sim.eisenmann import eisenmann_fraction, run_statistics

VEHICLE = Path(__file__).resolve().parents[2] / "config" / "ita_tram_reference_model.yaml"


def test_eisenmann_relation_by_hand() -> None:
    assert eisenmann_fraction("very_good", 30) == 0.1
    assert eisenmann_fraction("good", 60) == 0.2
    assert eisenmann_fraction("poor", 130) == pytest.approx(0.3 * (1 + 70 / 140))  # 0.45
    with pytest.raises(ConfigError, match=r"quality = 'qn1': Eisenmann's relation knows"):
        eisenmann_fraction("qn1", 30)
    with pytest.raises(ConfigError, match=r"speed_kmh = 250 must be in \(0, 200\]"):
        eisenmann_fraction("good", 250)


@pytest.mark.slow
def test_wheel_loads_scale_with_track_quality_and_stay_within_eisenmann() -> None:
    # one bogie, 20 km/h: good (D1 1.3 mm) and poor (2.6 mm) track. The spread of Q must
    # follow the irregularities (twice the sigma, about twice the spread) and stay within
    # Eisenmann's figures; docs/reference-model.md: the model is 3-5 x below them (the anchor
    # is missed, the reasons are there; full table: scripts/check_eisenmann.py)
    good = run_statistics(VEHICLE, "good", 20.0, seed=1, duration_s=8.0, topology="one_bogie")
    poor = run_statistics(VEHICLE, "poor", 20.0, seed=1, duration_s=8.0, topology="one_bogie")
    print(
        f"\none bogie, 20 km/h: std(Q)/Q0 good {good.mean_fraction:.3f}, poor "
        f"{poor.mean_fraction:.3f}; Eisenmann 0.2, 0.3"
    )
    assert 1.4 < poor.mean_fraction / good.mean_fraction < 2.8
    assert poor.mean_fraction < eisenmann_fraction("poor", 20.0)
    assert good.mean_fraction < eisenmann_fraction("good", 20.0)
    assert good.mean_fraction > 0.01  # the irregularities do load the wheels
    assert good.mean_n == pytest.approx(18946.0 + 1100 * 9.81 / 2, rel=0.03)
    # the model's spread is the bogie's quasi-static load transfer under the twist
    # (sim.eisenmann.twist_load_fraction, by hand on the same cross level): within 25 %
    for stats in (good, poor):
        assert 0.8 < stats.mean_fraction / stats.twist_fraction < 1.25
