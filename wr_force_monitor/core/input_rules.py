"""What makes an input sample acceptable: plausible values and a sane header stamp.

One home for the rules the live node applies message by message
(:mod:`wr_force_monitor.live.validation`) and replay applies to a recording's
topics (:func:`wr_force_monitor.offline.inputs.load_recording`), so that the two
drop the same samples (the limits and tolerances are parameters:
``plausibility.*``, ``inputs.future_stamp_tolerance_s``,
``inputs.clock_reset_after_s``). The checks, in this order:

1. **values** (``plausibility.*``):
   every used field finite (``non_finite``) and within its physical limit
   (``implausible``); the axle-box IMU's three axes are one reading of one
   sensor and are checked together. A bad sample is dropped whole: it never
   reaches a matcher, a filter or an output, and it leaves the stamp state
   alone (a corrupt packet's stamp is not trusted either);
2. **stamp** (:class:`StampOrder`): a zero stamp (an unset header) is refused
   (``zero_stamp``); a stamp more than ``inputs.future_stamp_tolerance_s``
   ahead of the receive clock is refused and not remembered
   (``future_stamp``), so one sample from a gateway whose clock jumped ahead
   cannot blind its topic; a stamp equal to / older than the newest accepted
   one is refused (``duplicate_stamp`` / ``stamp_backwards``), unless the
   topic's stamps have stayed behind for ``inputs.clock_reset_after_s`` of
   receive time, stamps increasing among themselves: the sender's clock was
   reset (a gateway reboot), and the topic follows the new clock from that
   message on (``clock_reset``).

Replay evaluates the same rules with the recording's log time (= the node's
receive time) in place of the clock.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

#: Refusals (the sample is dropped) and notes (it is kept), counted per input topic.
REFUSALS = (
    "malformed",
    "non_finite",
    "implausible",
    "joint_names",
    "zero_stamp",
    "future_stamp",
    "stamp_backwards",
    "duplicate_stamp",
)
#: lost: reported lost on the way by DDS; dropped: never taken by the node (the gaps in the
#: publisher's sequence numbers: overwritten in the node's input queue while it was behind,
#: or lost on the way), so dropped >= lost on a topic with one publisher
NOTES = ("negative_speed", "frame_id", "clock_reset", "lost", "dropped")
BAD_KINDS = REFUSALS + NOTES


@dataclass
class StampOrder:
    """The stamp rule of one input topic (receive times passed in)."""

    future_tolerance_ns: int
    reset_after_ns: int
    last_stamp_ns: int | None = None
    bad: Counter[str] = field(default_factory=Counter)
    #: True right after the message that followed a clock reset (the caller clears
    #: what it buffered on the old clock).
    just_reset: bool = False
    _behind_since_ns: int | None = None  # receive time of the first stamp behind, if behind
    _behind_last_ns: int = 0  # the newest of the stamps behind

    def accept(self, t_ns: int, now_ns: int) -> bool:
        """Whether the sample stamped ``t_ns`` received at ``now_ns`` is accepted."""
        # Hot path (every input message): the usual case is the first test that passes.
        last = self.last_stamp_ns
        self.just_reset = False
        if last is not None and t_ns > last and t_ns - now_ns <= self.future_tolerance_ns:
            self.last_stamp_ns = t_ns
            self._behind_since_ns = None
            return True
        if t_ns <= 0:
            self.bad["zero_stamp"] += 1
            return False
        if t_ns - now_ns > self.future_tolerance_ns:
            self.bad["future_stamp"] += 1
            return False
        if last is None:
            self.last_stamp_ns = t_ns
            return True
        # t_ns <= last: a repeat, a message overtaken on the way, or a clock reset
        since = self._behind_since_ns
        if since is None or t_ns <= self._behind_last_ns:
            self._behind_since_ns = since = now_ns  # (re)start: behind stamps must increase
        self._behind_last_ns = t_ns
        if now_ns - since >= self.reset_after_ns and t_ns < last:
            self.bad["clock_reset"] += 1
            self.last_stamp_ns = t_ns
            self._behind_since_ns = None
            self.just_reset = True
            return True
        self.bad["duplicate_stamp" if t_ns == last else "stamp_backwards"] += 1
        return False


def accepted_stamps(
    stamp_ns: npt.NDArray[np.int64],
    log_time_ns: npt.NDArray[np.int64],
    future_tolerance_s: float,
    reset_after_s: float,
) -> npt.NDArray[np.bool_]:
    """The rows :class:`StampOrder` accepts, in file (= receive) order.

    Vectorised when every stamp is positive, not in the future and newer than all
    before (a healthy recording); otherwise the rule is run row by row.
    """
    tol = round(future_tolerance_s * 1e9)
    n = stamp_ns.shape[0]
    if n == 0:
        return np.ones(0, dtype=bool)
    increasing = bool(np.all(stamp_ns[1:] > stamp_ns[:-1]))
    if increasing and stamp_ns[0] > 0 and bool(np.all(stamp_ns - log_time_ns <= tol)):
        return np.ones(n, dtype=bool)
    rule = StampOrder(tol, round(reset_after_s * 1e9))
    return np.fromiter(
        (rule.accept(int(t), int(r)) for t, r in zip(stamp_ns, log_time_ns, strict=True)),
        dtype=bool,
        count=n,
    )


def continuous_time_ns(stamp_ns: npt.NDArray[np.int64], period_ns: int) -> npt.NDArray[np.int64]:
    """Accepted stamps with each clock reset closed up: the step back becomes one period.

    The node's time axis across a clock reset (:class:`StampOrder`): time goes on
    from the last sample of the old clock, one nominal sample period later.
    """
    if stamp_ns.size < 2:
        return stamp_ns
    step = np.diff(stamp_ns)
    back = step <= 0
    if not bool(back.any()):
        return stamp_ns
    shift = np.zeros(stamp_ns.shape, dtype=np.int64)
    shift[1:] = np.cumsum(np.where(back, period_ns - step, 0))
    return stamp_ns + shift


def value_fault(values: tuple[float, ...], limit: float) -> str | None:
    """None if every value is within ``[-limit, limit]``; else the refusal's kind.

    (A comparison with NaN is false, so one chain of comparisons finds both faults.)
    """
    for v in values:
        if not -limit <= v <= limit:
            return "implausible" if v == v and abs(v) != float("inf") else "non_finite"
    return None


def plausible_rows(values: npt.NDArray[np.float64], limit: float) -> npt.NDArray[np.bool_]:
    """Rows of ``values`` (n, k) whose every value is within ``[-limit, limit]``."""
    within: npt.NDArray[np.bool_] = np.abs(values) <= limit
    return within if values.ndim == 1 else np.all(within, axis=1)
