"""Progress: a bar on a terminal, plain periodic lines in a log, nothing when off."""

from __future__ import annotations

import io

from wr_force_monitor.progress import Progress, progress_iter


class FakeClock:
    def __init__(self) -> None:
        self.t = 0.0

    def __call__(self) -> float:
        return self.t


class Tty(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_in_a_log_one_plain_line_per_period_and_one_at_the_end() -> None:
    out, clock = io.StringIO(), FakeClock()
    bar = Progress(10, "runs", "run", stream=out, every_s=10.0, clock=clock)
    for _ in range(4):
        clock.t += 3.0  # 3, 6, 9, 12 s: a line only once 10 s have passed
        bar.update()
    clock.t = 20.0
    bar.update(6)  # 8 s after the last line: none
    bar.close()
    bar.close()  # once only
    assert out.getvalue().splitlines() == [
        "runs: 4/10 run (40 %), 0:12 elapsed, ~0:18 left",
        "runs: 10/10 run (100 %), 0:20 elapsed, done",
    ]
    assert "\r" not in out.getvalue()


def test_on_a_terminal_a_tqdm_bar() -> None:
    out = Tty()
    with Progress(3, "load", "run", stream=out) as bar:
        bar.update(3)
    assert "\r" in out.getvalue() and "3/3" in out.getvalue()


def test_off_prints_nothing_and_callbacks_follow_a_growing_total() -> None:
    out = io.StringIO()
    assert list(progress_iter([1, 2, 3], "x", stream=out, enabled=False)) == [1, 2, 3]
    assert out.getvalue() == ""
    clock = FakeClock()
    bar = Progress(None, "replay", "msg", stream=out, clock=clock)
    bar.update_to(50, 200)
    clock.t = 61.0
    bar.update_to(200, 200)
    bar.close()
    assert out.getvalue().splitlines() == [
        "replay: 200/200 msg (100 %), 1:01 elapsed, ~0:00 left",
        "replay: 200/200 msg (100 %), 1:01 elapsed, done",
    ]
