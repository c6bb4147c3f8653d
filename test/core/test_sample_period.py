"""The sample period the filters are designed for (core/sample_period.py), by hand."""

from __future__ import annotations

from hypothesis import given
from hypothesis import strategies as st

from wr_force_monitor.core.sample_period import (
    PERIOD_INTERVALS,
    PERIOD_TOLERANCE,
    declared_period_ns,
    rate_hz,
    sample_period_ns,
)

MS = 1_000_000
DECLARED = declared_period_ns(100.0)


def regular(period_ns: int, n: int = PERIOD_INTERVALS + 1, t0: int = 5 * 10**18) -> list[int]:
    return [t0 + i * period_ns for i in range(n)]


def test_declared_period() -> None:
    assert DECLARED == 10 * MS
    assert declared_period_ns(10.0) == 100 * MS
    assert rate_hz(100 * MS) == 10.0


def test_a_rate_other_than_the_declared_is_measured() -> None:
    assert sample_period_ns(regular(100 * MS), DECLARED) == 100 * MS  # 10 Hz
    assert sample_period_ns(regular(40 * MS), DECLARED) == 40 * MS  # 25 Hz
    assert sample_period_ns(regular(5 * MS), DECLARED) == 5 * MS  # 200 Hz


def test_within_the_tolerance_the_declared_period_is_kept() -> None:
    assert sample_period_ns(regular(10 * MS + MS // 2), DECLARED) == DECLARED  # 5 % off
    assert sample_period_ns(regular(9 * MS), DECLARED) == DECLARED  # 10 % off: kept
    assert sample_period_ns(regular(9 * MS - 1), DECLARED) == 9 * MS - 1  # beyond it


def test_lost_samples_and_steps_back_do_not_change_the_median() -> None:
    stamps = regular(100 * MS, PERIOD_INTERVALS + 3)
    del stamps[3]  # one lost: an interval of 200 ms
    del stamps[7]
    stamps[10] = stamps[9] - 50 * MS  # a step back: not an interval
    assert sample_period_ns(stamps, DECLARED) == 100 * MS


def test_too_few_stamps_keep_the_declared_period() -> None:
    assert sample_period_ns(regular(100 * MS, PERIOD_INTERVALS), DECLARED) == DECLARED
    assert sample_period_ns([], DECLARED) == DECLARED
    assert sample_period_ns([7] * (PERIOD_INTERVALS + 1), DECLARED) == DECLARED  # no step


def test_only_the_first_stamps_count() -> None:
    stamps = regular(100 * MS) + regular(10 * MS, 50, t0=6 * 10**18)
    assert sample_period_ns(stamps, DECLARED) == 100 * MS


@given(
    period=st.integers(1 * MS, 1000 * MS),
    jitter=st.lists(
        st.integers(-MS // 20, MS // 20),
        min_size=PERIOD_INTERVALS + 1,
        max_size=PERIOD_INTERVALS + 1,
    ),
)
def test_jitter_of_a_few_percent_gives_the_period_within_it(period: int, jitter: list[int]) -> None:
    stamps = [t + j * period // MS for t, j in zip(regular(period), jitter, strict=True)]
    got = sample_period_ns(stamps, DECLARED)
    if got == DECLARED:
        assert abs(period - DECLARED) <= PERIOD_TOLERANCE * DECLARED + period // 5
    else:
        assert abs(got - period) <= period // 5
