"""The demo's runs: the calibration grid, the paper's S1-S4 and held-out runs, simulated once.

A :class:`RunSpec` names a run, its role (``grid`` runs are calibrated on,
``paper`` and ``held_out`` runs are only evaluated), the category it tests
and a fingerprint of everything that determines its recording (scenario
text, vehicle file, model version). :func:`ensure_runs` simulates a run only
when ``runs/<name>.mcap`` is missing or its stored fingerprint differs.

Held-out runs (never used for calibration) probe robustness: sensor noise
and bias, track irregularities, and speed, radius, cant or friction outside
the calibration grid. They are derived from the paper's scenario files by
changing only the keys named in :data:`HELD_OUT`.
"""

from __future__ import annotations

import copy
import functools
import hashlib
import os
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from wr_force_monitor.errors import InputDataError
from wr_force_monitor.progress import Progress

ROLES = ("grid", "paper", "held_out")


@dataclass(frozen=True)
class RunSpec:
    name: str
    role: str  # one of ROLES
    category: str  # what the run tests ("calibration grid", "sensor noise + bias", ...)
    fingerprint: str  # sha256 of what determines the recording
    make: Callable[[Path], object]  # writes the recording to the given path (result unused)
    noisy: bool = False  # sensor noise on (the goals are judged on such held-out runs)


def fingerprint(*texts: str) -> str:
    h = hashlib.sha256()
    for t in texts:
        h.update(t.encode("utf-8"))
        h.update(b"\0")
    return h.hexdigest()


def ensure_runs(
    specs: Sequence[RunSpec],
    runs_dir: Path,
    *,
    fresh: bool = False,
    progress: bool = True,
    log: Callable[[str], None] = print,
    jobs: int = 1,
) -> dict[str, Path]:
    """Simulate what is missing or changed; name -> recording path.

    ``jobs`` > 1 simulates that many runs at once in worker processes (the
    ``make`` callables must then be picklable, as the reference model's are).
    """
    names = [s.name for s in specs]
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise InputDataError(f"run names {dup} are used twice")
    runs_dir.mkdir(parents=True, exist_ok=True)
    todo = []
    out: dict[str, Path] = {}
    for spec in specs:
        path = runs_dir / f"{spec.name}.mcap"
        stamp = runs_dir / f"{spec.name}.sha256"
        out[spec.name] = path
        current = stamp.read_text(encoding="utf-8").strip() if stamp.exists() else ""
        if fresh or not path.exists() or current != spec.fingerprint:
            todo.append(spec)
    reused = len(specs) - len(todo)
    if reused:
        log(f"reusing {reused} simulated run(s) in {runs_dir} (unchanged scenario hash)")
    if todo:
        log(f"simulating {len(todo)} run(s) into {runs_dir}")
    bar = Progress(len(todo), "runs", "run", enabled=progress and bool(todo))

    def finish(spec: RunSpec) -> None:
        path = out[spec.name]
        os.replace(path.with_suffix(".mcap.part"), path)
        (runs_dir / f"{spec.name}.sha256").write_text(spec.fingerprint + "\n", encoding="utf-8")
        bar.update(1)

    try:
        if jobs > 1 and len(todo) > 1:
            from concurrent.futures import ProcessPoolExecutor, as_completed

            with ProcessPoolExecutor(max_workers=jobs) as pool:
                futures = {
                    pool.submit(spec.make, out[spec.name].with_suffix(".mcap.part")): spec
                    for spec in todo
                }
                try:
                    for fut in as_completed(futures):
                        fut.result()
                        finish(futures[fut])
                except BaseException:
                    pool.shutdown(wait=True, cancel_futures=True)  # no new runs after a failure
                    raise
        else:
            for spec in todo:
                spec.make(out[spec.name].with_suffix(".mcap.part"))
                finish(spec)
    finally:
        bar.close()
    return out


# -- the reference model's scenarios ---------------------------------------------------


#: Held-out runs: (name, base scenario file, category, noisy, changes to its YAML mapping).
HELD_OUT: tuple[tuple[str, str, str, bool, dict[str, Any]], ...] = (
    (
        "HO_clean",
        "S3",
        "inside the grid range, noise-free",
        False,
        {"speed_kmh": 20, "track": {"radius_m": 150, "cant_mm": 30}},
    ),
    (
        "HO_noise",
        "S3",
        "inside the grid range, sensor noise",
        True,
        {"speed_kmh": 20, "track": {"radius_m": 150, "cant_mm": 30}, "sensors": {"noise": True}},
    ),
    (
        "HO_noise_bias",
        "S1",
        "sensor noise + bias",
        True,
        {
            "speed_kmh": 22,
            "track": {"radius_m": 260, "cant_mm": 45},
            "sensors": {
                "noise": True,
                "accelerometer": {"noise_std": 0.02, "bias": 0.05, "quantum": 0.0},
                "displacement": {"noise_std": 2.0e-5, "bias": 5.0e-5, "quantum": 1.0e-5},
            },
        },
    ),
    (
        "HO_irregular",
        "S4",
        "track irregularities (good track) + sensor noise",
        True,
        {
            "speed_kmh": 20,
            "track": {"radius_m": 120},
            "irregularities": {"quality": "good", "seed": 3},
            "sensors": {"noise": True},
        },
    ),
    ("OUT_speed", "S3", "speed outside the grid (32 km/h)", False, {"speed_kmh": 32}),
    (
        "OUT_radius",
        "S3",
        "radius outside the grid (500 m)",
        False,
        {"speed_kmh": 25, "track": {"radius_m": 500, "cant_mm": 20}},
    ),
    (
        "OUT_cant",
        "S1",
        "cant outside the grid (130 mm, cant excess)",
        False,
        {"speed_kmh": 20, "track": {"radius_m": 240, "cant_mm": 130}},
    ),
    ("OUT_friction", "S4", "friction outside the grid (0.20)", False, {"friction": 0.2}),
)

#: The tiny campaign of ``demo --quick``: short track, few runs (a smoke test of the pipeline).
QUICK_TRACK = {"lead_in_m": 5.0, "transition_m": 10.0, "arc_m": 15.0, "run_out_m": 5.0}
QUICK_GRID: tuple[tuple[str, float, float, float], ...] = (
    ("Q_R89_V20_h0", 20.0, 89.0, 0.0),
    ("Q_R300_V25_h52", 25.0, 300.0, 52.0),
    ("Q_R240_V15_h30", 15.0, 240.0, 30.0),
)
QUICK_HELD_OUT: tuple[str, str, str, bool, dict[str, Any]] = (
    "HO_noise",
    "S3",
    "inside the grid range, sensor noise",
    True,
    {"speed_kmh": 20, "track": {"radius_m": 150, "cant_mm": 30}, "sensors": {"noise": True}},
)


def _merge(base: dict[str, Any], changes: dict[str, Any]) -> dict[str, Any]:
    out = copy.deepcopy(base)
    for k, v in changes.items():
        if isinstance(v, dict) and isinstance(out.get(k), dict):
            out[k] = _merge(out[k], v)
        else:
            out[k] = copy.deepcopy(v)
    return out


def reference_vehicle_text(vehicle_path: Path) -> str:
    """What of the vehicle file (and the parameter file it names) the reference model reads.

    The estimator block's ``vehicle`` section and the model's own block, in a
    canonical form (for hashing): comments, the estimator's coefficients, limits
    and topics do not change a simulation and so do not invalidate simulated runs.
    """
    from wr_force_monitor.sim.vehicle_model import reference_blocks

    return reference_blocks(vehicle_path).canonical_text()


def simulator_available() -> bool:
    try:
        import wr_force_monitor.sim.runner
        import wr_force_monitor.sim.scenario  # noqa: F401
    except ImportError:
        return False
    return True


def _sim_spec(
    scenario: Any,
    role: str,
    category: str,
    noisy: bool,
    vehicle_path: Path,
    vehicle_text: str,
    progress: bool,
) -> RunSpec:
    from wr_force_monitor.sim.runner import simulate, versions

    version = repr(sorted(versions().items()))
    make = functools.partial(simulate, scenario, vehicle_path, progress=progress)
    return RunSpec(
        name=scenario.name,
        role=role,
        category=category,
        fingerprint=fingerprint(scenario.text, vehicle_text, version),
        make=make,
        noisy=noisy,
    )


def _scenario_from(data: dict[str, Any], source: str) -> Any:
    from wr_force_monitor.sim.scenario import parse_scenario

    return parse_scenario(data, source, yaml.safe_dump(data, sort_keys=False))


def simulated_campaign(
    scenario_dir: Path, vehicle_path: Path, *, quick: bool = False, progress: bool = True
) -> list[RunSpec]:
    """RunSpecs of the reference model: grid.yaml (or a built-in grid), S1-S4, held-out runs."""
    from wr_force_monitor.sim.scenario import expand_grid, load_scenario

    vehicle_text = reference_vehicle_text(vehicle_path)
    paper: dict[str, dict[str, Any]] = {}
    for name in ("S1", "S2", "S3", "S4"):
        f = scenario_dir / f"{name}.yaml"
        if not f.exists():
            raise InputDataError(f"scenario file {f} is missing (the demo needs S1-S4)")
        paper[name] = yaml.safe_load(f.read_text(encoding="utf-8"))
    specs: list[RunSpec] = []

    def add(sc: Any, role: str, category: str, noisy: bool = False) -> None:
        specs.append(_sim_spec(sc, role, category, noisy, vehicle_path, vehicle_text, progress))

    if quick:
        for name, v, r, h in QUICK_GRID:
            data = _merge(
                paper["S1"],
                {
                    "name": name,
                    "speed_kmh": v,
                    "track": {**QUICK_TRACK, "radius_m": r, "cant_mm": h},
                },
            )
            add(_scenario_from(data, f"demo --quick ({name})"), "grid", "calibration grid")
        name, base, category, noisy, changes = QUICK_HELD_OUT
        data = _merge(
            paper[base],
            {**changes, "name": name, "track": {**changes.get("track", {}), **QUICK_TRACK}},
        )
        add(_scenario_from(data, f"demo --quick ({name})"), "held_out", category, noisy)
        return specs
    grid_file = scenario_dir / "grid.yaml"
    if grid_file.exists():
        for sc in expand_grid(grid_file):
            add(sc, "grid", "calibration grid")
    else:
        for r, hs in ((89.0, (0.0,)), (240.0, (0.0, 40.0)), (300.0, (0.0, 52.0))):
            for v in (15.0, 20.0, 25.0):
                for h in hs:
                    name = f"G_R{r:g}_V{v:g}_h{h:g}"
                    data = _merge(
                        paper["S1"],
                        {"name": name, "speed_kmh": v, "track": {"radius_m": r, "cant_mm": h}},
                    )
                    add(_scenario_from(data, f"built-in grid ({name})"), "grid", "calibration grid")
    for name in ("S1", "S2", "S3", "S4"):
        add(load_scenario(scenario_dir / f"{name}.yaml"), "paper", "paper scenario (Table 2)")
    for name, base, category, noisy, changes in HELD_OUT:
        data = _merge(paper[base], {**changes, "name": name})
        add(_scenario_from(data, f"held-out ({name})"), "held_out", category, noisy)
    return specs
