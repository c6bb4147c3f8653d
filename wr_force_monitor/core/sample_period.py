"""The sample period the estimator's filters are designed for, measured from the stamps.

Every filter of the estimator is a discrete steady-state Kalman filter designed
for one sample period ``dt`` (:mod:`wr_force_monitor.core.conditioning`): the
deflection-rate filter, the onboard curvature and cant filters, and the
sensor-offset windows counted in samples. Designed for 100 Hz and fed 10 Hz
samples, each of them runs ten times slower in time than intended; the cant
estimate then lags a curve entry by seconds and the split of H follows a wrong
cant deficiency (demo of 24e6fc3, validation run V_rate10_R150_V20_h30_L, ws1:
Y_outer RMSE in the curve 917 N with the 100 Hz design, 217 N with the 10 Hz one).

The rule, the same in replay (:func:`wr_force_monitor.offline.inputs.load_recording`)
and in the live node (:class:`wr_force_monitor.live.pipeline.WheelsetPipeline`), so
that both design the same filters:

- the wheelset's period is measured as the median of the positive intervals between
  its first ``PERIOD_INTERVALS + 1`` sample stamps (the deflection stamps, which set
  the wheelset's time axis); a median, so a lost sample or a jittery stamp among
  them does not change it;
- when the measurement is within ``PERIOD_TOLERANCE`` of the declared
  ``inputs.nominal_rate_hz``, the declared period is kept (stamp jitter then changes
  nothing, and a file calibrated at its declared rate gives the numbers it gave);
  otherwise the measured period is used;
- a wheelset with fewer stamps (a recording shorter than ``PERIOD_INTERVALS + 1``
  samples) keeps the declared period. The live node holds its first
  ``PERIOD_INTERVALS + 1`` samples until the period is known (0.17 s at 100 Hz,
  1.7 s at 10 Hz after start), then estimates them in order.
"""

from __future__ import annotations

from collections.abc import Sequence
from itertools import pairwise

#: Intervals measured before the filters are designed (17 samples).
PERIOD_INTERVALS = 16
#: Relative difference from the declared period below which the declared one is kept.
PERIOD_TOLERANCE = 0.1


def declared_period_ns(nominal_rate_hz: float) -> int:
    """The period of ``inputs.nominal_rate_hz`` [ns]."""
    return round(1e9 / nominal_rate_hz)


def sample_period_ns(first_stamps_ns: Sequence[int], declared_ns: int) -> int:
    """The period [ns] the filters are designed for, from the first stamps of a wheelset.

    Only the first ``PERIOD_INTERVALS + 1`` stamps are looked at; with fewer, or no
    positive interval among them, the declared period.
    """
    stamps = [int(s) for s in first_stamps_ns[: PERIOD_INTERVALS + 1]]
    if len(stamps) < PERIOD_INTERVALS + 1:
        return declared_ns
    steps = sorted(b - a for a, b in pairwise(stamps) if b > a)
    if not steps:
        return declared_ns
    measured = steps[(len(steps) - 1) // 2]  # the lower median: an integer number of ns
    if abs(measured - declared_ns) <= PERIOD_TOLERANCE * declared_ns:
        return declared_ns
    return measured


def rate_hz(period_ns: int) -> float:
    """The sample rate of a period [Hz]."""
    return 1e9 / period_ns
