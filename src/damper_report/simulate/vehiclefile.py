"""Vehicle model files (YAML, SI units named in the keys), validated into ``Vehicle``.

A file may start with ``extends: other.yaml`` (found beside it, then among the packaged
vehicles) and give only what differs. Errors name the file, line and key path.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path

from damper_report.errors import InputError
from damper_report.simulate.vehicle import Vehicle
from damper_report.yamlfile import load_yaml_extending, validate

DEFAULT_VEHICLE = "paper_man"
"""The packaged default: the paper's MAN end car, preset ``paper_freq`` of the domain note."""


def packaged_vehicles() -> Path:
    """Folder of the packaged vehicle files."""
    return Path(str(resources.files("damper_report.simulate") / "vehicles"))


def packaged_vehicle(name: str) -> Path:
    """The packaged vehicle file ``name`` (``paper_man``, ``monotone``, ``paper_fit``)."""
    path = packaged_vehicles() / f"{name}.yaml"
    if not path.is_file():
        known = ", ".join(sorted(p.stem for p in packaged_vehicles().glob("*.yaml")))
        raise InputError(f"vehicle {name!r}: no such packaged vehicle; expected one of {known}")
    return path


def load_vehicle(path: str | Path | None = None) -> Vehicle:
    """The vehicle of ``path``, or the packaged default for ``None``; InputError naming
    ``file:line key.path`` for every problem (each number within its physical bounds, see
    ``vehicle.Mass`` …; the bogie centres on the car body)."""
    path = packaged_vehicle(DEFAULT_VEHICLE) if path is None else Path(path)
    data, lines = load_yaml_extending(path, (packaged_vehicles(),), InputError)
    vehicle = validate(Vehicle, data, path, lines, InputError)
    half_length = vehicle.carbody.length_m / 2
    if vehicle.half_bogie_distance_m > half_length:
        file, line = lines.where(("half_bogie_distance_m",))
        raise InputError(f"{file}:{line} half_bogie_distance_m: expected at most half the car "
                         f"body's length_m ({half_length:g} m), got "
                         f"{vehicle.half_bogie_distance_m:g}")
    return vehicle
