"""The campaign files: calibration, validation and test runs (config/campaign/*.yaml).

Each file has one ``role`` (:data:`CAMPAIGN_ROLES`), optional ``grids`` (grid
files of the scenario folder, every run of each; calibration only),
``defaults`` merged into every run, and ``runs``: a ``name`` (unique over all
three files), the condition ``class`` (evaluation/conditions.py), the scenario
file it starts ``from`` (a stem in the scenario folder) and ``changes`` merged
into that file's mapping key by key. Every problem of every file is reported
at once, with its path (config.reader).

Only mappings are produced here; the reference model parses them
(:func:`wr_force_monitor.sim.scenario.parse_scenario`), so a wrong scenario key
is reported by the same rules as ``wr-force-monitor simulate``.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Final

from wr_force_monitor.config.reader import Problems, Section, load_yaml_mapping
from wr_force_monitor.errors import ConfigError
from wr_force_monitor.evaluation.conditions import CONDITIONS

#: The three roles, in order; the file of each is ``<role>.yaml``.
CAMPAIGN_ROLES: Final = ("calibration", "validation", "test")


@dataclass(frozen=True)
class CampaignRun:
    """One run of a campaign file: a scenario mapping and where it came from."""

    name: str
    role: str  # one of CAMPAIGN_ROLES
    condition: str  # key of conditions.CONDITIONS
    data: dict[str, Any]  # the scenario mapping (name set)
    source: str  # "<file>: runs[i] (name)"


@dataclass(frozen=True)
class CampaignFile:
    role: str
    path: Path
    grids: tuple[Path, ...]  # grid files (calibration only)
    runs: tuple[CampaignRun, ...]


def merge(base: dict[str, Any], changes: dict[str, Any]) -> dict[str, Any]:
    """``base`` with ``changes`` put in key by key (nested mappings merged, not replaced)."""
    out = copy.deepcopy(base)
    for k, v in changes.items():
        if isinstance(v, dict) and isinstance(out.get(k), dict):
            out[k] = merge(out[k], v)
        else:
            out[k] = copy.deepcopy(v)
    return out


def _mapping(sec: Section, key: str) -> dict[str, Any]:
    raw = sec.data.get(key, {})
    sec.used.add(key)
    if not isinstance(raw, dict):
        sec.problems.add(sec._key(key), f"= {raw!r} must be a mapping")
        return {}
    return raw


def read_campaign_file(path: Path, scenario_dir: Path, role: str) -> CampaignFile:
    """One campaign file; ConfigError lists every problem with its path."""
    data = load_yaml_mapping(path)
    problems = Problems(str(path))
    root = Section(data, "", problems)
    file_role = root.string("role", choices=CAMPAIGN_ROLES)
    if file_role and file_role != role:
        problems.add("role", f"= {file_role!r} must be {role!r} in {path.name}")
    grids: list[Path] = []
    for i, g in enumerate(root.strings("grids", [])):
        gp = scenario_dir / g
        if role != "calibration":
            problems.add(f"grids[{i}]", "only calibration runs may come from a grid")
        elif not gp.exists():
            problems.add(f"grids[{i}]", f"= {g!r}: no such grid file in {scenario_dir}")
        grids.append(gp)
    defaults = _mapping(root, "defaults")
    raw_runs = root.data.get("runs", [])
    root.used.add("runs")
    runs: list[CampaignRun] = []
    if not isinstance(raw_runs, list):
        problems.add("runs", "must be a list of runs")
        raw_runs = []
    bases: dict[str, dict[str, Any]] = {}
    for i, item in enumerate(raw_runs):
        where = f"runs[{i}]"
        if not isinstance(item, dict):
            problems.add(where, f"= {item!r} must be a mapping (name, class, from, changes)")
            continue
        sec = Section(item, where, problems)
        name = sec.string("name")
        condition = sec.string("class", choices=CONDITIONS)
        stem = sec.string("from")
        changes = _mapping(sec, "changes")
        sec.finish()
        if "name" in changes:
            problems.add(f"{where}.changes.name", "must not be set (the run's name is its name)")
        base_file = scenario_dir / f"{stem}.yaml"
        if stem and stem not in bases:
            if not base_file.exists():
                problems.add(f"{where}.from", f"= {stem!r}: no scenario file {base_file}")
                continue
            bases[stem] = load_yaml_mapping(base_file)
        if not (name and condition and stem):
            continue
        scenario = merge(merge(bases[stem], defaults), changes)
        scenario["name"] = name
        runs.append(CampaignRun(name, role, condition, scenario, f"{path.name}: {where} ({name})"))
    root.finish()
    problems.raise_if_any()
    return CampaignFile(role, path, tuple(grids), tuple(runs))


def read_campaign(campaign_dir: Path, scenario_dir: Path) -> dict[str, CampaignFile]:
    """The three files of a campaign folder, role -> file; names unique over all of them."""
    missing = [r for r in CAMPAIGN_ROLES if not (campaign_dir / f"{r}.yaml").exists()]
    if missing:
        raise ConfigError(
            f"campaign folder {campaign_dir}: missing {', '.join(m + '.yaml' for m in missing)} "
            f"(a campaign has the files {', '.join(r + '.yaml' for r in CAMPAIGN_ROLES)})"
        )
    files = {
        r: read_campaign_file(campaign_dir / f"{r}.yaml", scenario_dir, r) for r in CAMPAIGN_ROLES
    }
    seen: dict[str, str] = {}
    clashes: list[str] = []
    for f in files.values():
        for run in f.runs:
            if run.name in seen:
                clashes.append(f"{run.source}: name {run.name!r} is also {seen[run.name]}")
            seen[run.name] = run.source
    if clashes:
        raise ConfigError("\n".join(clashes))
    return files
