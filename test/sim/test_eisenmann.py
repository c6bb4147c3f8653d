"""Eisenmann's relation (hand-worked) and one short run of the model against it."""

from __future__ import annotations

from pathlib import Path

import pytest

from wr_force_monitor.errors import ConfigError
from wr_force_monitor.sim.eisenmann import eisenmann_fraction, run_statistics

VEHICLE = Path(__file__).resolve().parents[2] / "config" / "ita_tram.yaml"


def test_eisenmann_relation_by_hand() -> None:
    assert eisenmann_fraction("very_good", 30) == 0.1
    assert eisenmann_fraction("good", 60) == 0.2
    assert eisenmann_fraction("poor", 130) == pytest.approx(0.3 * (1 + 70 / 140))  # 0.45
    with pytest.raises(ConfigError, match=r"quality = 'qn1': Eisenmann's relation knows"):
        eisenmann_fraction("qn1", 30)
    with pytest.raises(ConfigError, match=r"speed_kmh = 250 must be in \(0, 200\]"):
        eisenmann_fraction("good", 250)


@pytest.mark.slow
def test_wheel_loads_on_good_track_are_near_eisenmann() -> None:
    # one bogie, good track (D1 sigma 1.3 mm / 0.85 mm), 20 km/h: Eisenmann says 0.2 Q0;
    # the model's figure (docs/reference-model.md, full table: scripts/check_eisenmann.py)
    # must stay within half to one and a half times it
    stats = run_statistics(VEHICLE, "good", 20.0, seed=1, duration_s=8.0, topology="one_bogie")
    anchor = eisenmann_fraction("good", 20.0)
    print(
        f"\ngood track, 20 km/h, one bogie: std(Q)/Q0 mean {stats.mean_fraction:.3f}, "
        f"largest {stats.std_fraction.max():.3f}; Eisenmann {anchor:.2f}"
    )
    assert 0.5 * anchor < stats.mean_fraction < 1.5 * anchor
    assert stats.mean_n == pytest.approx(18946.0 + 1100 * 9.81 / 2, rel=0.01)
