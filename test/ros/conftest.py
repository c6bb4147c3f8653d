"""Fixtures of the ROS tests: an isolated DDS domain per test, nodes spun in threads."""

from __future__ import annotations

import itertools
import os
import threading
import time
import zlib
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from typing import Any

import pytest

# DDS discovery on the loopback interface only
os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")

_domains = itertools.count()


def next_domain_id() -> int:
    """A DDS domain for one test, among 100 .. 199: distinct per test within a run, also
    between the pytest-xdist workers of one run (each has its own residue class modulo the
    number of workers), spread by the run (xdist's run id, else the pid) across runs."""
    workers = int(os.environ.get("PYTEST_XDIST_WORKER_COUNT", "1"))
    worker = int(os.environ.get("PYTEST_XDIST_WORKER", "gw0").removeprefix("gw"))
    run = os.environ.get("PYTEST_XDIST_TESTRUNUID")
    seed = zlib.crc32(run.encode()) if run else os.getpid() * 7
    slots = 100 // workers
    return 100 + worker + workers * ((seed + next(_domains)) % slots)


def wait_for(
    condition: Callable[[], object],
    timeout_s: float,
    what: str | Callable[[], str],
    *,
    progress: Callable[[], object] | None = None,
) -> None:
    """Poll ``condition`` until true; fail naming ``what`` after the timeout.

    With ``progress`` (e.g. a count of messages received), the timeout runs from
    the last change of its value: a loaded machine that slows the test down but
    keeps it moving never fails it; a test that stopped moving fails after
    ``timeout_s``.
    """
    end = time.monotonic() + timeout_s
    seen = progress() if progress is not None else None
    while time.monotonic() < end:
        if condition():
            return
        time.sleep(0.01)
        if progress is not None:
            now = progress()
            if now != seen:
                seen, end = now, time.monotonic() + timeout_s
    pytest.fail(
        f"timed out: no progress for {timeout_s} s waiting for {what() if callable(what) else what}"
    )


def wait_until_settled(read: Callable[[], object], settle_s: float, timeout_s: float) -> None:
    """Wait until ``read()`` has kept its value for ``settle_s`` (fail after ``timeout_s``)."""
    end = time.monotonic() + timeout_s
    value, since = read(), time.monotonic()
    while time.monotonic() < end:
        time.sleep(0.05)
        now = read()
        if now != value:
            value, since = now, time.monotonic()
        elif time.monotonic() - since >= settle_s:
            return
    pytest.fail(f"still changing after {timeout_s} s: {value}")


@dataclass
class RosSession:
    context: Any
    domain_id: int
    executor: Any
    nodes: list[Any] = field(default_factory=list)
    thread: threading.Thread | None = None

    def add(self, node: Any) -> Any:
        self.nodes.append(node)
        self.executor.add_node(node)
        return node

    def start(self) -> None:
        self.thread = threading.Thread(target=self._spin, daemon=True)
        self.thread.start()

    def _spin(self) -> None:
        from rclpy._rclpy_pybind11 import RCLError
        from rclpy.executors import ExternalShutdownException

        try:
            while self.context.ok():
                self.executor.spin_once(timeout_sec=0.05)
        except ExternalShutdownException:
            pass
        except RCLError:
            if self.context.ok():  # the fixture's shutdown can land inside spin_once
                raise


@pytest.fixture
def ros() -> Iterator[RosSession]:
    import rclpy
    from rclpy.context import Context
    from rclpy.executors import SingleThreadedExecutor

    ctx = Context()
    domain = next_domain_id()
    rclpy.init(context=ctx, domain_id=domain)
    session = RosSession(ctx, domain, SingleThreadedExecutor(context=ctx))
    try:
        yield session
    finally:
        for node in reversed(session.nodes):
            session.executor.remove_node(node)
            node.destroy_node()
        ctx.try_shutdown()
        if session.thread is not None:
            session.thread.join(timeout=5.0)
