"""Random track irregularities set by a track-quality figure, as rail offsets.

What a track engineer states about a line is the standard deviation of the
longitudinal level and of the alignment in the EN 13848-1 wavelength band D1
(3 m < lambda <= 25 m), evaluated per rail over a stretch of track; EN 14363
(vehicle acceptance) and EN 13848-6 (quality classes) are written in those
terms. A realisation here is made to have exactly the figures of its quality
class (:data:`QUALITY_CLASSES`) over its length:

* **shape**: the one-sided "German" track spectra (low disturbance), the form of
  ORE/ERRI B176 (ORE Question B176, RP1, Utrecht 1989; tabulated e.g. in
  W. Zhai, *Vehicle-Track Coupled Dynamics*, Springer 2020, ch. 3, and
  Haigermoser et al., Vehicle System Dynamics 53(7), 2015), in the spatial
  angular frequency W [rad/m]::

      alignment, level:  S(W) = A W_c^2 / ((W^2 + W_r^2)(W^2 + W_c^2))
      cross level:       S(W) = (A_v / b^2) W_c^2 W^2 / ((W^2+W_r^2)(W^2+W_c^2)(W^2+W_s^2))
      gauge:             S(W) = A_g W_c^2 W^2 / ((W^2+W_r^2)(W^2+W_c^2)(W^2+W_s^2))

  with W_c = 0.8246, W_r = 0.0206, W_s = 0.4380 rad/m, b = 0.75 m,
  A_a, A_v, A_g = 2.119e-7, 4.032e-7, 0.532e-7 m rad (the cross-level spectrum
  is that of the angle; the height difference is 2 b times it);
* **band**: wavelengths 1 m to 70 m: D1 (3-25 m) and D2 (25-70 m) of EN 13848-1,
  and 1-3 m kept below D1, because at tram speeds (15-30 km/h) those waves
  excite the bogie and unsprung modes at 1.4-8 Hz and the wheel load through
  the track's flexibility, and a real track has them (measuring systems filter
  them out, the wheels do not); shorter, local features (welds, joints) are
  explicit features, not part of this random field; D3 (70-200 m) is left out:
  at these speeds it is quasi-static and only moves the vehicle as a whole;
* **amplitude**: the four fields are synthesised with seeded random phases
  (spectral representation by an inverse FFT on a 0.05 m grid), then the
  vertical pair (level and cross level) is scaled so that the D1 standard
  deviation of the two rails' longitudinal level (``v +- c/2``, root mean
  square over both rails) is the class's ``sigma_level``, and the lateral pair
  (alignment and gauge) so that the rails' alignment (``a +- g/2``) has
  ``sigma_alignment``; cross level and gauge keep their spectral ratio to level
  and alignment. The D1 filter is the ideal band 3-25 m (EN 13848-1 specifies
  the filter's corner wavelengths; its roll-off is not reproduced).

They are faded in and out over 10 m, and they move the rails, not the track
frames.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Final

import numpy as np
from numpy.typing import NDArray

from wr_force_monitor.errors import ConfigError

FloatArray = NDArray[np.float64]

_W_C: Final = 0.8246
_W_R: Final = 0.0206
_W_S: Final = 0.4380
_B_HALF: Final = 0.75

#: Spectral constants (A_alignment, A_level, A_gauge) [m rad] of the shape (ERRI low).
SPECTRUM_SHAPE: Final = (2.119e-7, 4.032e-7, 0.532e-7)


@dataclass(frozen=True)
class QualityClass:
    """Standard deviations in D1 (3-25 m) per rail [m] and where the figures come from."""

    sigma_level_m: float
    sigma_alignment_m: float
    basis: str


#: Track quality classes a scenario names (``irregularities.quality``), for V <= 80 km/h.
#: "poor" and "qn1" are EN 14363:2016's reference track qualities for the speed range
#: V <= 80 km/h (QN2: the poorest track of an on-track test; QN1: the usual limit of the
#: maintained track); "very_good" and "good" are assumed (newly tamped / well-maintained
#: track, about 0.3 and 0.55 of QN1).
QUALITY_CLASSES: Final[dict[str, QualityClass]] = {
    "very_good": QualityClass(0.7e-3, 0.45e-3, "assumed: newly tamped track, ~0.3 x QN1"),
    "good": QualityClass(1.3e-3, 0.85e-3, "assumed: well-maintained track, ~0.55 x QN1"),
    "qn1": QualityClass(2.3e-3, 1.5e-3, "EN 14363:2016 QN1, V <= 80 km/h"),
    "poor": QualityClass(2.6e-3, 1.8e-3, "EN 14363:2016 QN2, V <= 80 km/h"),
}

#: EN 13848-1 wavelength bands [m].
BAND_D1_M: Final = (3.0, 25.0)
BAND_D2_M: Final = (25.0, 70.0)
#: Wavelengths synthesised [m] (module docstring: D1, D2 and 1-3 m).
WAVELENGTH_MIN_M: Final = 1.0
WAVELENGTH_MAX_M: Final = 70.0
_GRID_STEP_M: Final = 0.05
_FADE_M: Final = 10.0


def psd_alignment_or_level(omega: FloatArray, a: float) -> FloatArray:
    """One-sided PSD of alignment or vertical level [m^2/(rad/m)]."""
    w2 = omega**2
    return np.asarray(a * _W_C**2 / ((w2 + _W_R**2) * (w2 + _W_C**2)), dtype=float)


def psd_cross_level_angle(omega: FloatArray, a_level: float) -> FloatArray:
    """One-sided PSD of the cross-level angle [rad^2/(rad/m)]."""
    w2 = omega**2
    return np.asarray(
        (a_level / _B_HALF**2) * _W_C**2 * w2 / ((w2 + _W_R**2) * (w2 + _W_C**2) * (w2 + _W_S**2)),
        dtype=float,
    )


def psd_gauge(omega: FloatArray, a_gauge: float) -> FloatArray:
    """One-sided PSD of the gauge deviation [m^2/(rad/m)]."""
    w2 = omega**2
    return np.asarray(
        a_gauge * _W_C**2 * w2 / ((w2 + _W_R**2) * (w2 + _W_C**2) * (w2 + _W_S**2)),
        dtype=float,
    )


def band_filter(field: FloatArray, step_m: float, band_m: tuple[float, float]) -> FloatArray:
    """The part of ``field`` (sampled every step_m) with wavelengths in (band_m[0], band_m[1]].

    Ideal (brick-wall) filter by FFT over the field's length.
    """
    n = field.shape[0]
    spec = np.fft.rfft(field)
    wavelength = np.full(spec.shape[0], np.inf)
    k = np.arange(1, spec.shape[0])
    wavelength[1:] = n * step_m / k
    keep = (wavelength > band_m[0]) & (wavelength <= band_m[1])
    return np.asarray(np.fft.irfft(np.where(keep, spec, 0.0), n), dtype=float)


@dataclass(frozen=True)
class RailOffsets:
    """Rail head offsets from the design position [m], track frame, per rail."""

    left_dy: FloatArray
    left_dz: FloatArray
    right_dy: FloatArray
    right_dz: FloatArray


def quality_class(name: str) -> QualityClass:
    if name not in QUALITY_CLASSES:
        raise ConfigError(
            f"irregularities.quality = {name!r} must be one of "
            f"{', '.join(['none', *QUALITY_CLASSES])}"
        )
    return QUALITY_CLASSES[name]


class Irregularities:
    """Seeded irregularity realisation on a chainage range; zero outside it.

    ``sigma_level_m`` / ``sigma_alignment_m`` override the class's figures;
    ``scale`` multiplies all four fields afterwards.
    """

    def __init__(
        self,
        quality: str,
        seed: int,
        s_start_m: float,
        s_end_m: float,
        scale: float = 1.0,
        sigma_level_m: float | None = None,
        sigma_alignment_m: float | None = None,
    ) -> None:
        cls = quality_class(quality)
        self.quality = quality
        self.sigma_level_m = cls.sigma_level_m if sigma_level_m is None else sigma_level_m
        self.sigma_alignment_m = (
            cls.sigma_alignment_m if sigma_alignment_m is None else sigma_alignment_m
        )
        a_a, a_v, a_g = SPECTRUM_SHAPE
        rng = np.random.default_rng(seed)
        self.s_grid: FloatArray = np.arange(s_start_m, s_end_m + _GRID_STEP_M, _GRID_STEP_M)
        n = self.s_grid.shape[0]
        # inverse FFT on a period of at least twice the range (and >= the longest wavelength)
        n_fft = int(2 ** np.ceil(np.log2(max(2 * n, WAVELENGTH_MAX_M / _GRID_STEP_M * 2))))
        dw = 2 * np.pi / (n_fft * _GRID_STEP_M)
        omega: FloatArray = dw * np.arange(n_fft // 2 + 1, dtype=np.float64)
        band = (omega >= 2 * np.pi / WAVELENGTH_MAX_M) & (omega <= 2 * np.pi / WAVELENGTH_MIN_M)
        d1 = (omega >= 2 * np.pi / BAND_D1_M[1]) & (omega < 2 * np.pi / BAND_D1_M[0])
        spectra = (
            psd_alignment_or_level(omega, a_a),
            psd_alignment_or_level(omega, a_v),
            psd_cross_level_angle(omega, a_v) * (2 * _B_HALF) ** 2,  # height difference
            psd_gauge(omega, a_g),
        )
        fields: list[FloatArray] = []
        fields_d1: list[FloatArray] = []
        for psd in spectra:
            amp = np.where(band, np.sqrt(2.0 * psd * dw), 0.0)
            phase = rng.uniform(0.0, 2 * np.pi, omega.shape[0])
            # x_n = sum_k amp_k cos(omega_k s_n + phase_k)
            spectrum = 0.5 * n_fft * amp * np.exp(1j * phase)
            fields.append(np.asarray(np.fft.irfft(spectrum, n_fft)[:n], dtype=np.float64))
            fields_d1.append(
                np.asarray(np.fft.irfft(np.where(d1, spectrum, 0.0), n_fft)[:n], dtype=np.float64)
            )
        a, v, c, g = fields
        a1, v1, c1, g1 = fields_d1
        inner = self._inner(s_start_m, s_end_m)
        k_vertical = self.sigma_level_m / _rail_rms(v1[inner], c1[inner])
        k_lateral = self.sigma_alignment_m / _rail_rms(a1[inner], g1[inner])
        # fade in and out over 10 m so the run starts and ends on design track
        fade = np.clip(
            np.minimum(self.s_grid - s_start_m, s_end_m - self.s_grid) / _FADE_M, 0.0, 1.0
        )
        self.alignment_m = scale * k_lateral * a * fade
        self.level_m = scale * k_vertical * v * fade
        self.cross_level_m = scale * k_vertical * c * fade
        self.gauge_m = scale * k_lateral * g * fade

    def _inner(self, s_start_m: float, s_end_m: float) -> NDArray[np.bool_]:
        inner = (self.s_grid >= s_start_m + _FADE_M) & (self.s_grid <= s_end_m - _FADE_M)
        if not np.any(inner):
            raise ConfigError(
                f"irregularities: the irregular stretch {s_start_m:.1f} .. {s_end_m:.1f} m must "
                f"be longer than its two {_FADE_M:.0f} m fades"
            )
        return inner

    def rail_level_m(self) -> tuple[FloatArray, FloatArray]:
        """Longitudinal level of the left and right rail [m] on the grid."""
        return self.level_m + self.cross_level_m / 2, self.level_m - self.cross_level_m / 2

    def rail_alignment_m(self) -> tuple[FloatArray, FloatArray]:
        """Alignment of the left and right rail [m] on the grid."""
        return self.alignment_m + self.gauge_m / 2, self.alignment_m - self.gauge_m / 2

    def rail_offsets(self, s: FloatArray) -> RailOffsets:
        """Offsets of each rail at chainage ``s``: gauge widens both rails outwards."""
        s = np.asarray(s, dtype=float)

        def at(f: FloatArray) -> FloatArray:
            return np.asarray(np.interp(s, self.s_grid, f, left=0.0, right=0.0), dtype=float)

        a, v, c, g = (
            at(self.alignment_m),
            at(self.level_m),
            at(self.cross_level_m),
            at(self.gauge_m),
        )
        return RailOffsets(
            left_dy=a + g / 2, left_dz=v + c / 2, right_dy=a - g / 2, right_dz=v - c / 2
        )


def _rail_rms(mean: FloatArray, difference: FloatArray) -> float:
    """RMS over both rails of the standard deviation of mean +- difference / 2."""
    left = np.std(mean + difference / 2)
    right = np.std(mean - difference / 2)
    return float(np.sqrt(0.5 * (left**2 + right**2)))


def no_offsets(n: int) -> RailOffsets:
    """Design track: all rail offsets zero for ``n`` wheelsets."""
    z = np.zeros(n)
    return RailOffsets(z, z, z, z)
