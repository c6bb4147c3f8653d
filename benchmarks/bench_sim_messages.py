"""Speed of the reference model's message writing alone (sim/messages.py), blocks in memory.

A tram run (S1, ``--duration`` simulated seconds) is integrated once; its
blocks are then written again and again by ``MessageWriter``: to a bag that
keeps nothing (the encoding alone) and to a real ``BagWriter`` (zstd, as
``simulate`` writes). With ``--baseline TREE`` (a checkout of another commit,
e.g. ``git worktree add /tmp/base <rev>``), that tree's ``sim/messages.py`` is
loaded beside this one, timed interleaved on the same blocks, and the two
writers' messages are checked byte-equal. Prints the median of ``--repeats``.

    .venv/bin/python benchmarks/bench_sim_messages.py [--baseline TREE] [--repeats 7]
"""

from __future__ import annotations

import argparse
import importlib.util
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path
from types import ModuleType
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
os.environ.setdefault("AMENT_PREFIX_PATH", sys.prefix)

from wr_force_monitor.bag.writer import BagWriter  # noqa: E402
from wr_force_monitor.sim import messages  # noqa: E402
from wr_force_monitor.sim.runner import prepare, run_blocks  # noqa: E402
from wr_force_monitor.sim.scenario import load_scenario  # noqa: E402

VEHICLE = ROOT / "config" / "ita_tram_reference_model.yaml"


class KeepNothing:
    """A bag that only counts (the encoding alone), or keeps the batches (``keep``)."""

    def __init__(self, keep: bool = False) -> None:
        self.keep = keep
        self.batches: list[list[bytes]] = []

    def write_serialized_batch(
        self, topics: Any, types: Any, index: Any, datas: Any, t: Any
    ) -> None:
        if self.keep:
            self.batches.append(list(datas))


def load_baseline(tree: Path) -> ModuleType:
    path = tree / "wr_force_monitor" / "sim" / "messages.py"
    spec = importlib.util.spec_from_file_location("baseline_sim_messages", path)
    if spec is None or spec.loader is None:
        raise SystemExit(f"no {path}")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--baseline", type=Path, default=None, metavar="TREE")
    parser.add_argument("--duration", type=float, default=2.0, metavar="S")
    parser.add_argument("--repeats", type=int, default=7)
    args = parser.parse_args()
    sim = prepare(
        load_scenario(ROOT / "config" / "scenarios" / "S1.yaml"), VEHICLE, duration_s=args.duration
    )
    blocks = list(run_blocks(sim))
    writers: dict[str, ModuleType] = {"this tree": messages}
    if args.baseline is not None:
        writers = {"baseline": load_baseline(args.baseline), **writers}
    kept = {}
    for label, module in writers.items():  # warm-up, and the bytes each one writes
        bag = KeepNothing(keep=True)
        mw = module.MessageWriter(bag, sim)
        for block in blocks:
            mw.write_block(block)
        kept[label] = bag.batches
    if len(kept) == 2:
        a, b = kept.values()
        assert a == b, "the two writers' messages differ"
    n_msgs = sum(len(batch) for batch in next(iter(kept.values())))
    times: dict[str, dict[str, list[float]]] = {
        k: {"setup": [], "encode": [], "mcap": []} for k in writers
    }
    with tempfile.TemporaryDirectory() as tmp:
        for _ in range(args.repeats):
            for label, module in writers.items():  # interleaved: the same load for both
                t0 = time.perf_counter()
                mw = module.MessageWriter(KeepNothing(), sim)
                t1 = time.perf_counter()
                for block in blocks:
                    mw.write_block(block)
                t2 = time.perf_counter()
                with BagWriter(
                    Path(tmp) / "run.mcap", compression="zstd", chunk_size=1 << 20
                ) as bag:
                    mw = module.MessageWriter(bag, sim)
                    t3 = time.perf_counter()
                    for block in blocks:
                        mw.write_block(block)
                t4 = time.perf_counter()
                times[label]["setup"].append(t1 - t0)
                times[label]["encode"].append(t2 - t1)
                times[label]["mcap"].append(t4 - t3)
    load = os.getloadavg()[0]
    print(
        f"S1 tram, {sim.duration_s:.1f} s simulated, {n_msgs} messages, {args.repeats} repeats, "
        f"load {load:.1f}; medians [ms]"
    )
    print(f"{'writer':12s} {'setup':>8s} {'encode':>8s} {'+ MCAP':>8s} {'us/msg':>7s}")
    med = {k: {p: statistics.median(v) * 1e3 for p, v in d.items()} for k, d in times.items()}
    for label, m in med.items():
        print(
            f"{label:12s} {m['setup']:8.1f} {m['encode']:8.1f} {m['mcap']:8.1f} "
            f"{m['encode'] * 1e3 / n_msgs:7.2f}"
        )
    if len(med) == 2:
        base, ours = med["baseline"], med["this tree"]
        print("ratio this/baseline: " + ", ".join(f"{p} {ours[p] / base[p]:.2f}" for p in base))
    return 0


if __name__ == "__main__":
    sys.exit(main())
