"""Where a parameter file's coefficients come from (its ``provenance:`` block).

The correction and distribution coefficients belong to one vehicle: those
fitted on another vehicle model (the paper's, fitted to its SIMPACK model)
or on an earlier version of the vehicle block give wrong forces without any
other sign. ``calibrate`` (and the demo) write::

    provenance:
      coefficients: "calibrated"
      source: "wr-force-monitor 0.1.0 calibrate"
      vehicle_sha256: "..."        # of the vehicle block the coefficients were fitted with
      calibrated_on: ["G_R89_V15_h0", ...]

and a file of published coefficients says ``coefficients: "published"`` and
where they were published. :func:`coefficient_warning` is the sentence the
node, replay, assess and evaluate print when the coefficients were not
calibrated for the vehicle in the file (``None`` when they were).
"""

from __future__ import annotations

import hashlib
import os
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Final

import yaml

from wr_force_monitor.config.reader import Section
from wr_force_monitor.core.vehicle import VehicleParams

#: Name of the MCAP metadata record saying what an output file was made from.
PROVENANCE: Final = "wr_force_monitor"
CALIBRATED: Final = "calibrated"
PUBLISHED: Final = "published"
ORIGINS: Final = (CALIBRATED, PUBLISHED)


@dataclass(frozen=True)
class Provenance:
    coefficients: str  # one of ORIGINS
    source: str  # the tool that fitted them, or the publication
    vehicle_sha256: str = ""  # vehicle_sha256() of the vehicle block fitted with ("" if unknown)
    calibrated_on: tuple[str, ...] = ()  # the runs fitted on


def vehicle_sha256(vehicle: VehicleParams) -> str:
    """Hash of what of the vehicle block the estimator uses (its name aside)."""
    fields = asdict(vehicle)
    fields.pop("name", None)
    text = yaml.safe_dump(fields, sort_keys=True)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def read_provenance(sec: Section) -> Provenance | None:
    """The optional ``provenance`` section (``None`` when the file has none)."""
    if not sec.data:
        sec.finish()
        return None
    p = Provenance(
        coefficients=sec.string("coefficients", choices=ORIGINS),
        source=sec.string("source", ""),
        vehicle_sha256=sec.string("vehicle_sha256", ""),
        calibrated_on=tuple(sec.strings("calibrated_on", [])),
    )
    sec.finish()
    return p


def provenance_mapping(p: Provenance) -> dict[str, object]:
    """The block as written (an empty list is left out: ROS parameters cannot be empty arrays)."""
    out: dict[str, object] = {"coefficients": p.coefficients, "source": p.source}
    if p.vehicle_sha256:
        out["vehicle_sha256"] = p.vehicle_sha256
    if p.calibrated_on:
        out["calibrated_on"] = list(p.calibrated_on)
    return out


def file_sha256(path: str | os.PathLike[str]) -> str:
    """sha256 of a file's bytes ("" when it cannot be read, e.g. parameters from ROS)."""
    h = hashlib.sha256()
    try:
        with open(path, "rb") as f:
            for block in iter(lambda: f.read(1 << 20), b""):
                h.update(block)
    except OSError:
        return ""
    return h.hexdigest()


def output_provenance(
    command: str,
    params_source: str,
    provenance: Provenance | None,
    warning: str | None,
    **inputs: str,
) -> dict[str, str]:
    """What an output file was made from (MCAP metadata ``wr_force_monitor``; strings only)."""
    from wr_force_monitor import __version__

    return {
        "command": command,
        "version": __version__,
        "params": str(Path(params_source).resolve())
        if Path(params_source).is_file()
        else params_source,
        "params_sha256": file_sha256(params_source),
        "coefficients": provenance.coefficients if provenance is not None else "unknown",
        "coefficients_source": provenance.source if provenance is not None else "",
        "coefficient_warning": warning or "",
        **inputs,
    }


def coefficient_warning(
    provenance: Provenance | None, vehicle: VehicleParams, source: str
) -> str | None:
    """Why the coefficients of ``source`` may not fit its vehicle; None when calibrated for it."""
    name = vehicle.name or "the vehicle in the file"
    advice = (
        "calibrate them on runs of this vehicle (`wr-force-monitor calibrate`, docs/calibration.md)"
    )
    if provenance is None:
        return (
            f"{source}: the correction and distribution coefficients have no provenance block, "
            f"so nothing says they were calibrated for {name}; {advice}"
        )
    if provenance.coefficients == PUBLISHED:
        return (
            f"{source}: the correction and distribution coefficients are published ones "
            f"({provenance.source or 'source not given'}), not calibrated for {name}; {advice}"
        )
    if provenance.vehicle_sha256 and provenance.vehicle_sha256 != vehicle_sha256(vehicle):
        return (
            f"{source}: the coefficients were calibrated with another vehicle block than the "
            f"one in the file (provenance.vehicle_sha256 differs: the vehicle section changed "
            f"after calibration); calibrate again"
        )
    return None
