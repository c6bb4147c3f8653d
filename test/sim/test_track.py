"""Track layout and irregularities: hand-worked geometry, signs of docs/physics.md."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from wr_force_monitor.errors import ConfigError
from wr_force_monitor.sim.irregularities import (
    BAND_D1_M,
    QUALITY_CLASSES,
    SPECTRUM_SHAPE,
    Irregularities,
    band_filter,
    psd_alignment_or_level,
)
from wr_force_monitor.sim.track import (
    SECTION_ARC,
    SECTION_TANGENT,
    SECTION_TRANSITION,
    Track,
    TrackSection,
    curve_layout,
)


def layout(hand: str = "left", radius: float = 300.0, cant_mm: float = 52.0) -> Track:
    return curve_layout(
        lead_in_m=20.0,
        transition_m=25.0,
        arc_m=50.0,
        radius_m=radius,
        hand=hand,
        cant_mm=cant_mm,
        run_out_m=30.0,
    )


def test_curvature_and_cant_by_section() -> None:
    tr = layout()
    s = np.array([-5.0, 10.0, 20.0 + 12.5, 70.0, 95.0 + 12.5, 140.0, 200.0])
    # tangent, tangent, mid clothoid, arc, mid clothoid out, tangent, beyond the end
    np.testing.assert_allclose(
        tr.curvature(s), [0, 0, 0.5 / 300, 1 / 300, 0.5 / 300, 0, 0], atol=1e-15
    )
    # left curve: outer = right rail raised -> negative cant (docs/physics.md section 1)
    np.testing.assert_allclose(tr.cant_m(s), [0, 0, -0.026, -0.052, -0.026, 0, 0], atol=1e-15)
    assert tr.cant_angle(np.array([70.0]))[0] == pytest.approx(math.asin(-0.052 / 1.5))
    codes = tr.section_code(s)
    assert list(codes) == [
        SECTION_TANGENT,
        SECTION_TANGENT,
        SECTION_TRANSITION,
        SECTION_ARC,
        SECTION_TRANSITION,
        SECTION_TANGENT,
        SECTION_TANGENT,
    ]
    # clothoid: curvature rate kappa / L, cant angle rate (h / L) / (s0 cos phi)
    assert tr.curvature_rate(np.array([30.0]))[0] == pytest.approx(1 / 300 / 25)
    phi = tr.cant_angle(np.array([30.0]))[0]
    assert tr.cant_angle_rate(np.array([30.0]))[0] == pytest.approx(
        -0.052 / 25 / (1.5 * math.cos(phi))
    )


def test_right_hand_curve_mirrors_signs() -> None:
    left, right = layout("left"), layout("right")
    s = np.linspace(-10, 160, 341)
    np.testing.assert_allclose(right.curvature(s), -left.curvature(s))
    np.testing.assert_allclose(right.cant_m(s), -left.cant_m(s))
    np.testing.assert_allclose(right.heading(s), -left.heading(s), atol=1e-12)


def test_heading_is_the_integral_of_curvature() -> None:
    tr = layout(radius=89.0, cant_mm=0.0)
    # clothoid adds kappa L / 2, the arc kappa L
    end_arc = 20.0 + 25.0 + 50.0
    assert tr.heading(np.array([end_arc]))[0] == pytest.approx((25.0 / 2 + 50.0) / 89.0, rel=1e-9)
    assert tr.heading(np.array([200.0]))[0] == pytest.approx((25.0 + 50.0) / 89.0, rel=1e-9)


@settings(max_examples=25, deadline=None)
@given(chord=st.floats(1.0, 20.0), start=st.floats(46.0, 70.0))
def test_chord_in_an_arc_has_the_circle_versine(chord: float, start: float) -> None:
    tr = layout(radius=89.0)
    dx, dy, dpsi = tr.relative_pose(np.array([start]), np.array([start + chord]))
    R = 89.0
    end_in_arc = start + chord <= 95.0
    if end_in_arc:
        assert dx[0] == pytest.approx(R * math.sin(chord / R), abs=1e-6)
        assert dy[0] == pytest.approx(R * (1 - math.cos(chord / R)), abs=1e-6)
        assert dpsi[0] == pytest.approx(chord / R, abs=1e-9)
    else:
        assert dy[0] > 0.0  # still bends to the left


def test_bad_sections_are_refused() -> None:
    with pytest.raises(ConfigError, match=r"section 0 length_m = 0.0 must be > 0"):
        Track([TrackSection(SECTION_TANGENT, 0.0, 0, 0, 0, 0)])
    with pytest.raises(ConfigError, match=r"cant = 1.6 m must be smaller"):
        Track([TrackSection(SECTION_ARC, 10.0, 0.01, 0.01, 1.6, 1.6)])
    with pytest.raises(ConfigError, match=r"curve hand = 'up' must be one of left, right"):
        layout(hand="up")


def _rail_sigma(
    irr: Irregularities, lateral: bool, inner: np.ndarray, band: tuple[float, float]
) -> float:
    left, right = irr.rail_alignment_m() if lateral else irr.rail_level_m()
    step = float(irr.s_grid[1] - irr.s_grid[0])
    s = [np.std(band_filter(r[inner], step, band)) for r in (left, right)]
    return float(np.sqrt(0.5 * (s[0] ** 2 + s[1] ** 2)))


@pytest.mark.parametrize("quality", sorted(QUALITY_CLASSES))
def test_irregularities_have_their_class_figures_in_d1(quality: str) -> None:
    # an independent D1 filter (FFT over the stretch itself) measures the class's figures
    irr = Irregularities(quality, seed=3, s_start_m=0.0, s_end_m=600.0)
    inner = (irr.s_grid >= 10.0) & (irr.s_grid <= 590.0)
    cls = QUALITY_CLASSES[quality]
    level = _rail_sigma(irr, False, inner, BAND_D1_M)
    alignment = _rail_sigma(irr, True, inner, BAND_D1_M)
    print(
        f"\n{quality}: D1 sigma level {level * 1e3:.2f} mm (class {cls.sigma_level_m * 1e3:.2f}), "
        f"alignment {alignment * 1e3:.2f} mm (class {cls.sigma_alignment_m * 1e3:.2f})"
    )
    assert level == pytest.approx(cls.sigma_level_m, rel=0.05)
    assert alignment == pytest.approx(cls.sigma_alignment_m, rel=0.05)


def test_irregularities_are_seeded_and_keep_the_spectrum_shape_and_band() -> None:
    a = Irregularities("good", seed=3, s_start_m=0.0, s_end_m=1500.0)
    b = Irregularities("good", seed=3, s_start_m=0.0, s_end_m=1500.0)
    c = Irregularities("good", seed=4, s_start_m=0.0, s_end_m=1500.0)
    np.testing.assert_array_equal(a.alignment_m, b.alignment_m)
    assert not np.allclose(a.alignment_m, c.alignment_m)
    inner = (a.s_grid > 20) & (a.s_grid < 1480)  # away from the fades
    step = float(a.s_grid[1] - a.s_grid[0])
    # the split of the variance between two wavebands follows the ERRI B176 shape
    a_align, a_level, _ = SPECTRUM_SHAPE

    def expected(lo: float, hi: float) -> float:
        w = np.linspace(2 * np.pi / hi, 2 * np.pi / lo, 20001)
        return float(np.trapezoid(psd_alignment_or_level(w, a_align), w))

    for lo, hi in ((1.0, 3.0), (3.0, 10.0), (25.0, 70.0)):
        ratio = np.var(band_filter(a.alignment_m[inner], step, (lo, hi))) / np.var(
            band_filter(a.alignment_m[inner], step, (10.0, 25.0))
        )
        assert ratio == pytest.approx(expected(lo, hi) / expected(10.0, 25.0), rel=0.3)
    # nothing outside 1-70 m (D3 and beyond, and below 1 m, are not synthesised)
    total = np.var(a.level_m[inner])
    assert np.var(band_filter(a.level_m[inner], step, (100.0, 2000.0))) < 0.01 * total
    assert np.var(band_filter(a.level_m[inner], step, (0.1, 0.9))) < 0.01 * total
    # a track engineer's own figures override the class's
    own = Irregularities("good", 3, 0.0, 600.0, sigma_level_m=2.0e-3, sigma_alignment_m=1.0e-3)
    inner = (own.s_grid >= 10.0) & (own.s_grid <= 590.0)
    assert _rail_sigma(own, False, inner, BAND_D1_M) == pytest.approx(2.0e-3, rel=0.05)
    assert _rail_sigma(own, True, inner, BAND_D1_M) == pytest.approx(1.0e-3, rel=0.05)


def test_rail_offsets_split_gauge_and_cross_level() -> None:
    irr = Irregularities("poor", seed=1, s_start_m=0.0, s_end_m=200.0)
    s = np.linspace(15.0, 180.0, 50)
    off = irr.rail_offsets(s)
    g = np.interp(s, irr.s_grid, irr.gauge_m)
    c = np.interp(s, irr.s_grid, irr.cross_level_m)
    np.testing.assert_allclose(off.left_dy - off.right_dy, g, atol=1e-15)
    np.testing.assert_allclose(off.left_dz - off.right_dz, c, atol=1e-15)
    np.testing.assert_allclose(
        0.5 * (off.left_dy + off.right_dy), np.interp(s, irr.s_grid, irr.alignment_m), atol=1e-15
    )
    # design track outside the realisation and at its (faded) ends
    assert irr.rail_offsets(np.array([-5.0, 0.0])).left_dy.tolist() == [0.0, 0.0]


def test_unknown_irregularity_quality_is_refused() -> None:
    with pytest.raises(ConfigError, match=r"irregularities.quality = 'medium' must be one of"):
        Irregularities("medium", 0, 0.0, 100.0)
    with pytest.raises(ConfigError, match=r"must be longer than its two 10 m fades"):
        Irregularities("good", 0, 0.0, 15.0)
