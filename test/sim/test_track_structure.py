"""Track flexibility: hand-worked beam equivalents, the contact reaction, static settlement."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from wr_force_monitor.errors import ConfigError
from wr_force_monitor.sim.runner import prepare
from wr_force_monitor.sim.scenario import parse_scenario
from wr_force_monitor.sim.track_structure import (
    continuous_equivalent,
    discrete_equivalent,
    read_track_file,
    track_structure,
)

VEHICLE = Path(__file__).resolve().parents[2] / "config" / "ita_tram_reference_model.yaml"


def test_ballasted_line_reduces_to_the_hand_worked_equivalent() -> None:
    # module docstring: kappa = (1/2.25e8 + 1/2.0e7)^-1 / 0.55 = 3.340e7 N/m^2
    v = track_structure("ballasted").vertical  # type: ignore[union-attr]
    kappa = 1.0 / (1.0 / 2.25e8 + 1.0 / 2.0e7) / 0.55
    assert kappa == pytest.approx(3.340e7, rel=1e-3)
    assert v.beta_1_per_m == pytest.approx((kappa / (4 * 6.756e6)) ** 0.25)
    assert v.beta_1_per_m == pytest.approx(1.0544, abs=1e-4)
    assert v.point_stiffness_n_per_m == pytest.approx(6.335e7, rel=1e-3)
    assert v.rail_mass_kg == pytest.approx(85.4, abs=0.05)
    assert v.sleeper_mass_kg == pytest.approx(439.7, abs=0.05)
    n = 2 / (1.0544 * 0.55)  # 3.449 rail seats share the load
    assert v.upper_stiffness_n_per_m == pytest.approx(n * 2.25e8, rel=1e-3)
    # the two co-moving layers in series are the beam's static stiffness exactly
    series = 1 / (1 / v.upper_stiffness_n_per_m + 1 / v.lower_stiffness_n_per_m)
    assert series == pytest.approx(v.point_stiffness_n_per_m, rel=1e-12)
    # loss factor -> viscous at the pad's own frequency: c = eta k / sqrt(k / m_r)
    k = v.upper_stiffness_n_per_m
    assert v.upper_damping_n_s_per_m == pytest.approx(0.25 * k / np.sqrt(k / v.rail_mass_kg))


def test_embedded_track_is_one_continuous_layer() -> None:
    s = track_structure("embedded")
    assert s is not None and not s.has_sleeper
    v = s.vertical
    beta = (1.8e7 / (4 * 6.8e6)) ** 0.25
    assert v.beta_1_per_m == pytest.approx(beta)
    assert v.point_stiffness_n_per_m == pytest.approx(2 * 1.8e7 / beta)  # 39.9 kN/mm
    assert v.rail_mass_kg == pytest.approx(60.0 * 1.5 / beta)
    assert track_structure("rigid") is None
    with pytest.raises(ConfigError, match=r"track.structure = 'cobbles' must be one of"):
        track_structure("cobbles")


@settings(max_examples=40, deadline=None)
@given(
    k_f=st.floats(1e6, 1e9),
    ei=st.floats(1e5, 1e8),
    a=st.floats(0.3, 1.0),
    ratio=st.floats(0.01, 100.0),
)
def test_discrete_and_continuous_supports_agree_when_smeared(
    k_f: float, ei: float, a: float, ratio: float
) -> None:
    # rail seats of series stiffness k_f a every a metres = a continuous foundation k_f
    pad = k_f * a * (1 + ratio)
    ballast = k_f * a * (1 + 1 / ratio)
    d = discrete_equivalent(
        mass_kg_per_m=60.0,
        bending_stiffness_n_m2=ei,
        spacing_m=a,
        pad_n_per_m=pad,
        pad_loss_factor=0.2,
        sleeper_mass_kg=100.0,
        ballast_n_per_m=ballast,
        ballast_loss_factor=0.5,
    )
    c = continuous_equivalent(
        mass_kg_per_m=60.0, bending_stiffness_n_m2=ei, modulus_n_per_m2=k_f, loss_factor=0.2
    )
    assert d.point_stiffness_n_per_m == pytest.approx(c.point_stiffness_n_per_m, rel=1e-9)
    assert d.rail_mass_kg == pytest.approx(c.rail_mass_kg, rel=1e-9)
    assert d.point_stiffness_n_per_m == pytest.approx(8 * ei * d.beta_1_per_m**3, rel=1e-9)


def test_contact_reaction_on_the_track_by_virtual_work() -> None:
    s = track_structure("ballasted")
    assert s is not None
    td = s.dynamics(0.75, 0.37)
    assert td.names[:3] == ("rail_y", "rail_z", "rail_roll") and td.n == 6
    g = np.array([[1200.0, 50000.0, -300.0, 7.0, 40.0]])  # F_y, F_z, M_x, M_y, M_z on a wheelset
    f = g @ td.S
    np.testing.assert_allclose(f[0, :3], [-1200.0, -50000.0, 0.37 * 1200.0 + 300.0])
    np.testing.assert_allclose(f[0, 3:], 0.0)
    # rail roll and vertical: two rails each with the per-rail stiffness at +-b
    k = s.vertical.upper_stiffness_n_per_m
    assert td.stiffness[1, 1] == pytest.approx(2 * k)
    assert td.stiffness[2, 2] == pytest.approx(2 * 0.75**2 * k)
    np.testing.assert_allclose(td.stiffness, td.stiffness.T)
    assert np.all(np.linalg.eigvalsh(td.stiffness) > 0)


@pytest.mark.parametrize("structure", ["ballasted", "embedded"])
def test_rails_settle_under_the_static_wheel_loads(structure: str) -> None:
    data = {
        "name": "static",
        "speed_kmh": 10.0,
        "track": {"tangent": True, "lead_in_m": 20.0, "run_out_m": 0.0, "structure": structure},
        "topology": "one_bogie",
    }
    sim = prepare(parse_scenario(data, "static", ""), VEHICLE, duration_s=0.1)
    s = track_structure(structure)
    assert s is not None and sim.state.track_q is not None
    q0 = 18946.0 + 1100 * 9.81 / 2  # static wheel load of an end bogie
    rail_z = sim.state.track_q[:, 1]
    print(f"\n{structure}: rail settles {-rail_z[0] * 1e3:.3f} mm under {q0:.0f} N")
    np.testing.assert_allclose(-rail_z, q0 / s.vertical.point_stiffness_n_per_m, rtol=2e-3)
    np.testing.assert_allclose(sim.state.track_q[:, [0, 2]], 0.0, atol=1e-7)


def test_track_file_errors_name_the_structure_and_the_key(tmp_path: Path) -> None:
    p = tmp_path / "tracks.yaml"
    p.write_text(
        "slab:\n  rail: {mass_kg_per_m: -1, bending_stiffness_vertical_n_m2: 1e6,"
        " bending_stiffness_lateral_n_m2: 1e6}\n"
        "  support: {kind: continuous, vertical_n_per_m2: 1e7, vertical_loss_factor: 0.2,"
        " lateral_n_per_m2: 1e7, lateral_loss_factor: 0.2, colour: red}\n"
    )
    with pytest.raises(ConfigError) as info:
        read_track_file(p)
    text = str(info.value)
    assert f"{p}: slab.rail.mass_kg_per_m = -1 must be > 0" in text
    assert f"{p}: slab.support.colour is not a known parameter" in text
