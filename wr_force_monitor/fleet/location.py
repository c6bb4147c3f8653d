"""Where on the line each sample of a recording was: chainage, direction, vehicle, day.

A recording says who and where through two optional sources, used in this order:

1. **A position topic** (default ``/track_position``), ``geometry_msgs/msg/PointStamped``:
   ``point.x`` is the chainage [m] of the vehicle's reference point (where
   wheelset positions are measured from) along the line, as the vehicle's
   positioning system reports it (balise + odometry, or GNSS matched to the
   line); ``y``, ``z`` are unused. Any rate: between messages the chainage
   follows the distance travelled (integrated speed), so a 1 Hz position is
   enough; outside the first and last message it is extrapolated along the
   distance. The direction is the sign of the chainage change over the run.
2. **The run metadata record** ``run`` (MCAP Metadata) with
   ``start_chainage_m`` (reference point at the first sample) and
   ``direction`` (``increasing`` or ``decreasing`` chainage); the chainage is
   then ``start + d (s - 0)`` for the reference point, ``s`` the distance
   travelled. The record's ``vehicle`` key names the vehicle in both cases.

Wheelset ``w`` (``position_m`` behind the reference point) is at
``c_ref - d position_m``. A recording with neither source is *not located*:
its results count per run (and per vehicle) but not on the map.

The day (period) of a recording is that of its first header stamp, UTC.
"""

from __future__ import annotations

import datetime as dt
import math
from dataclasses import dataclass
from typing import Final

import numpy as np
import numpy.typing as npt

from wr_force_monitor import interface
from wr_force_monitor.bag.series import PointArrays, TopicArrays
from wr_force_monitor.errors import InputDataError

FloatArray = npt.NDArray[np.float64]

#: MCAP metadata record with the run's vehicle and location, and its keys (interface.py).
RUN_METADATA: Final = interface.RUN_METADATA
VEHICLE_KEY: Final = interface.RUN_VEHICLE_KEY
START_CHAINAGE_KEY: Final = interface.RUN_START_CHAINAGE_KEY
DIRECTION_KEY: Final = interface.RUN_DIRECTION_KEY
DIRECTIONS: Final = interface.RUN_DIRECTIONS
UNKNOWN_VEHICLE: Final = "unknown"
UNKNOWN_DIRECTION: Final = "-"
POSITION_TOPIC: Final = "/track_position"
POSITION_TYPE: Final = "geometry_msgs/msg/PointStamped"
PERIODS: Final = ("day", "week", "month")


@dataclass(frozen=True)
class RunLocation:
    """How a recording is placed on the line."""

    vehicle: str
    direction: str  # one of DIRECTIONS, or UNKNOWN_DIRECTION when not located
    source: str  # "position topic", "run metadata" or "none"
    #: reference-point chainage as a function of the distance travelled: (distance, chainage)
    distance_m: FloatArray
    chainage_m: FloatArray

    @property
    def located(self) -> bool:
        return self.source != "none"

    @property
    def sign(self) -> float:
        return -1.0 if self.direction == "decreasing" else 1.0

    def chainage(self, distance_m: FloatArray, wheelset_position_m: float) -> FloatArray:
        """Chainage of a wheelset at each distance travelled (NaN when not located)."""
        s = np.asarray(distance_m, dtype=np.float64)
        if not self.located:
            return np.full(s.shape, np.nan)
        d = self.distance_m
        c = self.chainage_m
        ref = np.interp(s, d, c)
        # beyond the ends: along the distance, in the run's direction
        ref = np.where(s < d[0], c[0] - self.sign * (d[0] - s), ref)
        ref = np.where(s > d[-1], c[-1] + self.sign * (s - d[-1]), ref)
        return ref - self.sign * wheelset_position_m


def period_of(stamp_ns: int, period: str) -> str:
    """``2026-01-05`` (day), ``2026-W02`` (ISO week) or ``2026-01`` (month) of a UTC stamp."""
    day = dt.datetime.fromtimestamp(stamp_ns * 1e-9, tz=dt.UTC).date()
    if period == "day":
        return day.isoformat()
    if period == "week":
        year, week, _ = day.isocalendar()
        return f"{year}-W{week:02d}"
    if period == "month":
        return f"{day.year}-{day.month:02d}"
    raise InputDataError(f"period {period!r} must be one of {', '.join(PERIODS)}")


def _number(meta: dict[str, str], key: str, path: str) -> float:
    text = meta[key]
    try:
        value = float(text)
    except ValueError:
        raise InputDataError(
            f"{path}: metadata {RUN_METADATA}.{key} = {text!r} must be a number"
        ) from None
    if not math.isfinite(value):
        raise InputDataError(f"{path}: metadata {RUN_METADATA}.{key} = {text!r} must be finite")
    return value


def run_location(
    path: str,
    metadata: dict[str, dict[str, str]],
    position: TopicArrays | None,
    stamp_ns: npt.NDArray[np.int64],
    distance_m: FloatArray,
) -> RunLocation:
    """Place a run from its position topic or its ``run`` metadata (module docstring).

    ``stamp_ns``, ``distance_m``: the reference wheelset's header stamps and distance travelled.
    """
    meta = metadata.get(RUN_METADATA, {})
    vehicle = meta.get(VEHICLE_KEY, "").strip() or UNKNOWN_VEHICLE
    none = RunLocation(vehicle, UNKNOWN_DIRECTION, "none", np.zeros(0), np.zeros(0))
    if position is not None:
        if not isinstance(position, PointArrays):
            raise InputDataError(
                f"{path}: the position topic is {type(position).__name__}, expected {POSITION_TYPE}"
            )
        t = position.stamp_ns
        x = position.point[:, 0]
        ok = np.isfinite(x)
        if stamp_ns.size >= 2 and int(ok.sum()) >= 1:
            t, x = t[ok], x[ok]
            # distance travelled at each position message, from the wheelset's own axis
            s_at = np.interp(t.astype(np.float64), stamp_ns.astype(np.float64), distance_m)
            order = np.argsort(s_at, kind="stable")
            s_at, x = s_at[order], x[order]
            keep = np.concatenate([[True], np.diff(s_at) > 0.0])  # standstill: first message
            s_at, x = s_at[keep], x[keep]
            direction = "decreasing" if x[-1] < x[0] else "increasing"
            return RunLocation(vehicle, direction, "position topic", s_at, x)
    if START_CHAINAGE_KEY in meta:
        start = _number(meta, START_CHAINAGE_KEY, path)
        direction = meta.get(DIRECTION_KEY, "increasing").strip()
        if direction not in DIRECTIONS:
            raise InputDataError(
                f"{path}: metadata {RUN_METADATA}.{DIRECTION_KEY} = {direction!r} must be "
                f"one of {', '.join(DIRECTIONS)}"
            )
        return RunLocation(vehicle, direction, "run metadata", np.zeros(1), np.array([start]))
    return none


def location_bins(
    chainage_m: FloatArray, origin_m: float, bin_length_m: float, end_m: float = math.inf
) -> npt.NDArray[np.int64]:
    """Bin index ``floor((c - origin) / length)`` of each chainage; -1 outside [origin, end) or NaN."""
    c = np.asarray(chainage_m, dtype=np.float64)
    inside = np.isfinite(c) & (c >= origin_m) & (c < end_m)
    k = np.zeros(c.shape, dtype=np.int64)
    k[inside] = np.floor((c[inside] - origin_m) / bin_length_m).astype(np.int64)
    return np.where(inside, k, -1)
