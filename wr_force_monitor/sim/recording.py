"""Record a reference run: the integrated samples streamed to an MCAP recording.

:func:`simulate` prepares a run (:mod:`wr_force_monitor.sim.runner`), writes its
blocks as they come (topics of docs/interface.md plus truth topics, encoded by
:mod:`wr_force_monitor.sim.messages`), so a killed run leaves a readable file up
to its last chunk, and ends with a ``run_end`` metadata record (completed, or
stopped and why). Integrating and recording are separate modules: the
integrator never imports bag/, and nothing here is imported back by it.
"""

from __future__ import annotations

import platform
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from wr_force_monitor import __version__
from wr_force_monitor.bag.writer import BagWriter
from wr_force_monitor.progress import Progress
from wr_force_monitor.sim.messages import MessageWriter
from wr_force_monitor.sim.runner import RunStop, SampleBlock, Simulation, prepare, run_blocks
from wr_force_monitor.sim.scenario import Scenario
from wr_force_monitor.sim.vehicle_model import reference_blocks


@dataclass
class RunSummary:
    """What :func:`simulate` did: simulated and wall seconds, step, samples and messages
    written, the peaks of the true forces [N] and, for a run that stopped early, why."""

    scenario: str
    output_path: str | None
    simulated_s: float
    wall_s: float
    step_s: float
    samples: int
    messages: int = 0
    peaks: dict[str, float] = field(default_factory=dict)
    stop: RunStop | None = None

    @property
    def real_time_factor(self) -> float:
        return self.simulated_s / self.wall_s if self.wall_s > 0 else float("inf")


def versions() -> dict[str, str]:
    """The ``versions`` metadata record (part of a simulated run's fingerprint)."""
    import scipy

    return {
        "wr_force_monitor": __version__,
        "python": platform.python_version(),
        "numpy": np.__version__,
        "scipy": scipy.__version__,
        "model": "wr_force_monitor.sim reference model (docs/reference-model.md)",
    }


def simulate(
    scenario: Scenario,
    vehicle_path: str | Path,
    output_path: str | Path,
    progress: bool = True,
    duration_s: float | None = None,
) -> RunSummary:
    """Simulate ``scenario`` and write the recording ``output_path`` (MCAP)."""
    t0 = time.perf_counter()
    sim = prepare(scenario, vehicle_path, duration_s=duration_s)
    vehicle_text = reference_blocks(vehicle_path).canonical_text()
    metadata = {
        "scenario": {"name": scenario.name, "yaml": scenario.text, "source": scenario.source},
        "vehicle": {"path": str(vehicle_path), "yaml": vehicle_text, "topology": scenario.topology},
        "versions": versions(),
    }
    bar = Progress(round(sim.duration_s, 3), scenario.name, "sim s", enabled=progress)
    peaks: dict[str, float] = {}
    samples = 0
    with BagWriter(output_path, compression="zstd", chunk_size=1 << 20, metadata=metadata) as bag:
        mw = MessageWriter(bag, sim)
        try:
            for block in run_blocks(sim, bar.update if progress else None):
                mw.write_block(block)
                samples += block.t.shape[0]
                _update_peaks(peaks, sim, block)
        finally:
            bar.close()
        messages = mw.count
        bag.add_metadata("run_end", _run_end(sim))
    wall = time.perf_counter() - t0
    return RunSummary(
        scenario=scenario.name,
        output_path=str(output_path),
        simulated_s=sim.state.t if sim.stop is not None else sim.duration_s,
        wall_s=wall,
        step_s=sim.integrator.dt,
        samples=samples,
        messages=messages,
        peaks=peaks,
        stop=sim.stop,
    )


def _run_end(sim: Simulation) -> dict[str, str]:
    """The ``run_end`` metadata record: completed, or stopped and why."""
    stop = sim.stop
    if stop is None:
        return {"status": "completed", "simulated_s": f"{sim.duration_s:.6f}"}
    return {
        "status": "stopped",
        "reason": stop.reason,
        "wheelset": stop.wheelset,
        "side": stop.side,
        "time_s": f"{stop.time_s:.6f}",
        "chainage_m": f"{stop.chainage_m:.3f}",
        "message": stop.message,
    }


def _update_peaks(peaks: dict[str, float], sim: Simulation, block: SampleBlock) -> None:
    for name in ("Q_left", "Q_right", "Y_left", "Y_right"):
        cols = [i for i, n in enumerate(sim.truth_names) if n.endswith("." + name)]
        val = float(np.max(np.abs(block.truth[:, cols]))) if block.truth.size else 0.0
        peaks[f"max_abs_{name}_n"] = max(peaks.get(f"max_abs_{name}_n", 0.0), val)
