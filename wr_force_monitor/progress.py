"""Progress of long work on stderr: a tqdm bar on a terminal, plain periodic lines in a log.

A bar's carriage returns make a log file (``make demo > demo.log``, CI) a wall
of redraws; off a terminal :class:`Progress` writes one line every
``every_s`` seconds and one at the end instead::

    runs: 12/67 run (18 %), 3:05 elapsed, ~14:10 left
    runs: 67/67 run (100 %), 21:40 elapsed, done

``enabled`` False (``--no-progress``) shows none.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable, Iterable, Iterator, Sized
from typing import Any, TextIO, TypeVar

T = TypeVar("T")

#: Seconds between two plain progress lines.
LOG_EVERY_S = 10.0


def _clock(seconds: float) -> str:
    s = max(0, round(seconds))
    h, rest = divmod(s, 3600)
    m, s = divmod(rest, 60)
    return f"{h}:{m:02d}:{s:02d}" if h else f"{m}:{s:02d}"


class Progress:
    """``update(n)``, ``total`` settable, ``close()``; a context manager."""

    def __init__(
        self,
        total: float | None,
        desc: str,
        unit: str = "it",
        *,
        enabled: bool = True,
        stream: TextIO | None = None,
        every_s: float = LOG_EVERY_S,
        clock: Callable[[], float] = time.monotonic,
        scale_unit: bool = False,
    ) -> None:
        self.stream = stream if stream is not None else sys.stderr
        tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self.enabled = enabled
        self.total = total
        self.desc, self.unit, self.every_s, self._clock = desc, unit, every_s, clock
        self.n: float = 0.0
        self._bar: Any = None
        self._start = clock()
        self._last_line = self._start
        self._closed = False
        if self.enabled and tty:
            from tqdm import tqdm

            self._bar = tqdm(
                total=total, desc=desc, unit=unit, file=self.stream, unit_scale=scale_unit
            )

    # -- the bar ------------------------------------------------------------------
    def set_total(self, total: float) -> None:
        self.total = total
        if self._bar is not None:
            self._bar.total = total
            self._bar.refresh()

    def update(self, n: float = 1.0) -> None:
        self.n += n
        if self._bar is not None:
            self._bar.update(n)
        elif self.enabled:
            now = self._clock()
            if now - self._last_line >= self.every_s:
                self._last_line = now
                self._line(now, done=False)

    def update_to(self, done: float, total: float | None = None) -> None:
        """Callback form ``(done, total)`` (replay's, the message readers')."""
        if total is not None and total != self.total:
            self.set_total(total)
        self.update(done - self.n)

    def close(self) -> None:
        if self._closed:
            return
        self._closed = True
        if self._bar is not None:
            self._bar.close()
        elif self.enabled:
            self._line(self._clock(), done=True)

    def __enter__(self) -> Progress:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # -- plain lines --------------------------------------------------------------
    def _count(self, x: float) -> str:
        return f"{x:.0f}" if float(x).is_integer() else f"{x:.1f}"

    def _line(self, now: float, *, done: bool) -> None:
        elapsed = now - self._start
        text = f"{self.desc}: {self._count(self.n)}"
        if self.total:
            text += f"/{self._count(self.total)} {self.unit} ({100.0 * self.n / self.total:.0f} %)"
        else:
            text += f" {self.unit}"
        text += f", {_clock(elapsed)} elapsed"
        if done:
            text += ", done"
        elif self.total and self.n > 0:
            text += f", ~{_clock(elapsed * (self.total - self.n) / self.n)} left"
        print(text, file=self.stream, flush=True)


def progress_iter(
    items: Iterable[T],
    desc: str,
    unit: str = "it",
    *,
    enabled: bool = True,
    total: int | None = None,
    stream: TextIO | None = None,
) -> Iterator[T]:
    """``items``, with progress as they are consumed."""
    if total is None and isinstance(items, Sized):
        total = len(items)
    with Progress(total, desc, unit, enabled=enabled, stream=stream) as bar:
        for item in items:
            yield item
            bar.update(1)
