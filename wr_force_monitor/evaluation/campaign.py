"""The demo's runs: calibration, validation and test runs, simulated once.

A :class:`RunSpec` names a run, its role (``calibration`` runs are fitted on,
``validation`` runs choose models and bases, ``test`` runs give the final
figures and nothing else), its condition class (evaluation/conditions.py) and
a fingerprint of everything that determines its recording (scenario text,
the reference model's vehicle blocks, the reference model's source files and
versions). :func:`ensure_runs` simulates a run only when ``runs/<name>.mcap``
is missing or its stored fingerprint differs.

The runs come from the campaign files ``config/campaign/{calibration,
validation,test}.yaml`` (evaluation/campaign_files.py, docs/evaluation.md);
``demo --quick`` uses a tiny built-in campaign of the same three roles.
"""

from __future__ import annotations

import functools
import hashlib
import os
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from wr_force_monitor.errors import InputDataError
from wr_force_monitor.evaluation.campaign_files import CAMPAIGN_ROLES, merge, read_campaign
from wr_force_monitor.progress import Progress

#: calibration: fitted on; validation: choices; test: the final figures only.
ROLES = CAMPAIGN_ROLES


@dataclass(frozen=True)
class RunSpec:
    name: str
    role: str  # one of ROLES
    condition: str  # key of conditions.CONDITIONS
    fingerprint: str  # sha256 of what determines the recording
    make: Callable[[Path], object]  # writes the recording to the given path (result unused)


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


#: The tiny campaign of ``demo --quick``: short track, one run of each role but calibration
#: (a smoke test of the pipeline, not a measurement).
QUICK_TRACK = {"lead_in_m": 5.0, "transition_m": 10.0, "arc_m": 15.0, "run_out_m": 5.0}
QUICK_CALIBRATION: tuple[tuple[str, float, float, float], ...] = (
    ("Q_R89_V20_h0", 20.0, 89.0, 0.0),
    ("Q_R300_V25_h52", 25.0, 300.0, 52.0),
    ("Q_R240_V15_h30", 15.0, 240.0, 30.0),
)
#: (name, role, condition, base scenario, changes)
QUICK_RUNS: tuple[tuple[str, str, str, str, dict[str, Any]], ...] = (
    (
        "QV_smooth_R150_V20_h30",
        "validation",
        "smooth",
        "S3",
        {"speed_kmh": 20, "track": {"radius_m": 150, "cant_mm": 30}, "sensors": {"noise": True}},
    ),
    (
        "QT_smooth_R130_V22_h20_R",
        "test",
        "smooth",
        "S3",
        {
            "speed_kmh": 22,
            "track": {"radius_m": 130, "cant_mm": 20, "hand": "right"},
            "sensors": {"noise": True, "seed": 5},
        },
    ),
)


def reference_vehicle_text(vehicle_path: Path) -> str:
    """What of the vehicle file (and the parameter file it names) the reference model reads.

    The estimator block's ``vehicle`` section and the model's own block, in a
    canonical form (for hashing): comments, the estimator's coefficients, limits
    and topics do not change a simulation and so do not invalidate simulated runs.
    """
    from wr_force_monitor.sim.vehicle_model import reference_blocks

    return reference_blocks(vehicle_path).canonical_text()


@functools.cache
def model_source_sha256() -> str:
    """sha256 over the reference model's source and data files (wr_force_monitor/sim/).

    Part of every run's fingerprint: a change of the model re-simulates the
    runs instead of reusing recordings of an older model.
    """
    import wr_force_monitor.sim as sim_pkg

    root = Path(sim_pkg.__file__).resolve().parent
    h = hashlib.sha256()
    for f in sorted(root.rglob("*")):
        if f.is_file() and f.suffix in (".py", ".yaml", ".csv", ".json", ".txt"):
            h.update(f.relative_to(root).as_posix().encode("utf-8"))
            h.update(b"\0")
            h.update(f.read_bytes())
    return h.hexdigest()


def simulator_available() -> bool:
    try:
        import wr_force_monitor.sim.recording
        import wr_force_monitor.sim.scenario  # noqa: F401
    except ImportError:
        return False
    return True


def _sim_spec(
    scenario: Any,
    role: str,
    condition: str,
    vehicle_path: Path,
    vehicle_text: str,
    progress: bool,
) -> RunSpec:
    from wr_force_monitor.sim.recording import simulate, versions

    version = repr(sorted(versions().items())) + model_source_sha256()
    make = functools.partial(simulate, scenario, vehicle_path, progress=progress)
    return RunSpec(
        name=scenario.name,
        role=role,
        condition=condition,
        fingerprint=fingerprint(scenario.text, vehicle_text, version),
        make=make,
    )


def _scenario_from(data: dict[str, Any], source: str) -> Any:
    from wr_force_monitor.sim.scenario import parse_scenario

    return parse_scenario(data, source, yaml.safe_dump(data, sort_keys=False))


def _quick_campaign(scenario_dir: Path) -> list[tuple[Any, str, str]]:
    paper: dict[str, dict[str, Any]] = {}
    for name in ("S1", "S3"):
        f = scenario_dir / f"{name}.yaml"
        if not f.exists():
            raise InputDataError(f"scenario file {f} is missing (demo --quick starts from it)")
        paper[name] = yaml.safe_load(f.read_text(encoding="utf-8"))
    out: list[tuple[Any, str, str]] = []
    for name, v, r, h in QUICK_CALIBRATION:
        data = merge(
            paper["S1"],
            {"name": name, "speed_kmh": v, "track": {**QUICK_TRACK, "radius_m": r, "cant_mm": h}},
        )
        out.append(
            (_scenario_from(data, f"demo --quick ({name})"), "calibration", "calibration_grid")
        )
    for name, role, condition, base, changes in QUICK_RUNS:
        data = merge(paper[base], {**changes, "name": name})
        data["track"] = {**data["track"], **QUICK_TRACK}
        out.append((_scenario_from(data, f"demo --quick ({name})"), role, condition))
    return out


def campaign_scenarios(campaign_dir: Path, scenario_dir: Path) -> list[tuple[Any, str, str]]:
    """(scenario, role, condition) of every run of a campaign folder, grids expanded.

    Every scenario problem of every run is reported at once (ConfigError).
    """
    from wr_force_monitor.errors import ConfigError
    from wr_force_monitor.sim.scenario import expand_grid

    files = read_campaign(campaign_dir, scenario_dir)
    out: list[tuple[Any, str, str]] = []
    problems: list[str] = []
    for role in ROLES:
        f = files[role]
        for grid in f.grids:
            out.extend((sc, role, "calibration_grid") for sc in expand_grid(grid))
        for run in f.runs:
            try:
                out.append((_scenario_from(run.data, run.source), role, run.condition))
            except ConfigError as exc:
                problems.append(str(exc))
    if problems:
        raise ConfigError("\n".join(problems))
    return out


def simulated_campaign(
    scenario_dir: Path,
    vehicle_path: Path,
    *,
    campaign_dir: Path | None = None,
    quick: bool = False,
    progress: bool = True,
) -> list[RunSpec]:
    """RunSpecs of the reference model: the campaign folder's runs (or the quick campaign)."""
    vehicle_text = reference_vehicle_text(vehicle_path)
    if quick:
        runs = _quick_campaign(scenario_dir)
    else:
        folder = campaign_dir if campaign_dir is not None else scenario_dir.parent / "campaign"
        runs = campaign_scenarios(folder, scenario_dir)
    return [
        _sim_spec(sc, role, condition, vehicle_path, vehicle_text, progress)
        for sc, role, condition in runs
    ]
