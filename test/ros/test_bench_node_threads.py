"""bench_node.py's CPU by thread: the node process's threads told apart by kind."""

from __future__ import annotations

import importlib.util
import os
import threading
from pathlib import Path
from types import ModuleType

ROOT = Path(__file__).resolve().parents[2]


def bench_node() -> ModuleType:
    spec = importlib.util.spec_from_file_location(
        "bench_node", ROOT / "benchmarks" / "bench_node.py"
    )
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_thread_kinds() -> None:
    kind = bench_node().thread_kind
    assert kind(100, 100, "python") == "main"
    assert kind(100, 101, "dds.shm.7002") == "dds"
    assert kind(100, 102, "dds.ev.0") == "dds"
    assert kind(100, 103, "python") == "python"  # the recorder's writer, the services
    assert kind(100, 104, "wr-force-monito") == "python"


def test_a_python_thread_is_counted_apart_from_the_main_thread() -> None:
    bn = bench_node()
    stop = threading.Event()
    ready = threading.Event()
    seen: dict[str, float] = {}

    def work() -> None:
        x = 0
        for i in range(3_000_000):  # CPU in this thread only (a fixed amount of work)
            x += i
        seen.update(bn.thread_cpu_seconds(os.getpid()))
        ready.set()
        stop.wait()

    t = threading.Thread(target=work)
    t.start()
    ready.wait()
    stop.set()
    t.join()
    assert set(seen) == {"main", "python", "dds"}
    assert seen["main"] > 0.0  # this process imported numpy
    assert seen["python"] > 0.0  # the loop above, not the main thread's
