"""Rebuild the samples, byte for byte: a trip (``trip.xlsx``, ``trip.csv``), half an hour of
service with its speed channel (``service.parquet``), a fleet month
(``fleet/``) and, with ``--calibrate``, the packaged rules ``sample-vehicle.yaml`` (with its
table and report under ``calibration/``).

Run from the repository: ``PYTHONPATH=src python samples/make_samples.py [--calibrate]``.

Every trip is the packaged vehicle (``vehicle.yaml``) at 80 km/h on ERRI low track (the
service day at the speeds of a metro line); the
simulated truth is in each file's metadata (hypothesis, epsilon, damper_states, seed).
"""

from __future__ import annotations

import argparse
import shutil
from pathlib import Path

from damper_report.assessment.ruleset import load_rules, packaged_rules_dir
from damper_report.atomic import content_sha256
from damper_report.calibrate import VirtualTest, calibrate, virtual_table, write_calibration
from damper_report.recording import save_recording
from damper_report.simulate.service import simulate_service
from damper_report.simulate.trip import simulate_trip, states_for
from damper_report.simulate.vehiclefile import load_vehicle

HERE = Path(__file__).resolve().parent
FLEET_CARS = {
    # car: (hypothesis, ε in November 2026)
    "1": ("zeta1", 1.0),
    "2": ("zeta1", 0.9),
    "3": ("zeta2", 0.5),
    "4": ("zeta1", 0.45),   # degrading: 0.85 in September, 0.65 in October
    "5": ("zeta3", 0.7),
    "6": ("zeta1", 0.8),
}
HISTORY = {"2026-09": 0.85, "2026-10": 0.65}
"""Earlier months of car 4 (zeta1)."""
FLEET_MINUTES = 3.0


def make_trip(vehicle) -> None:
    """A car with worn dampers: all four at ε = 0.6, 10 min at 100 Hz."""
    recording = simulate_trip(vehicle, states_for("zeta1", 0.6), minutes=10.0, seed=7,
                              vehicle_id="MAN-A", car="12", datetime="2026-11-05T08:30:00")
    save_recording(recording, HERE / "trip.xlsx")
    save_recording(recording, HERE / "trip.csv")


def make_service(vehicle) -> None:
    """Half an hour of service of the same car (all four dampers at ε = 0.6): stations every
    1–2 km, cruise 60–80 km/h, 40 Hz, with the speed channel, as Parquet (small)."""
    recording = simulate_service(vehicle, states_for("zeta1", 0.6), minutes=30.0, fs_hz=40.0,
                                 seed=7, vehicle_id="MAN-A", car="12",
                                 datetime="2026-11-06T07:00:00")
    save_recording(recording, HERE / "service.parquet")


def _fleet_trip(vehicle, folder: Path, car: str, hypothesis: str, eps: float, day: str,
                seed: int) -> None:
    recording = simulate_trip(vehicle, states_for(hypothesis, eps), minutes=FLEET_MINUTES,
                              seed=seed, vehicle_id="MAN-A", car=car,
                              datetime=f"{day}T{7 + int(car):02d}:00:00")
    save_recording(recording, folder / f"car{car}_{day}.csv", digits=7)


def make_fleet(vehicle) -> None:
    """Six cars × four trips in November 2026, and car 4's trips of September and October."""
    root = HERE / "fleet"
    shutil.rmtree(root, ignore_errors=True)
    seed = 1000
    for car, (hypothesis, eps) in FLEET_CARS.items():
        for day in ("2026-11-02", "2026-11-09", "2026-11-16", "2026-11-23"):
            seed += 1
            _fleet_trip(vehicle, root / "2026-11", car, hypothesis, eps, day, seed)
    for month, eps in HISTORY.items():
        for day in (f"{month}-07", f"{month}-21"):
            seed += 1
            _fleet_trip(vehicle, root / month, "4", "zeta1", eps, day, seed)


def make_rules(vehicle_file: Path, workers: int) -> None:
    """``calibrate`` of the packaged vehicle (3 seeds × 10 min), copied into the package."""
    base, vehicle = load_rules(), load_vehicle(vehicle_file)
    test = VirtualTest()
    table = virtual_table(vehicle, base, test, workers)
    result = calibrate(table, base, "vehicle", (str(vehicle_file.relative_to(HERE.parent)),),
                       test)
    out = HERE / "calibration" / "sample-vehicle.yaml"
    write_calibration(result, base, out, "sample-vehicle", vehicle.name, (vehicle.name, "MAN-A"))
    shutil.copyfile(out, packaged_rules_dir() / "sample-vehicle.yaml")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--calibrate", action="store_true",
                        help="also regenerate sample-vehicle.yaml (about a minute on 2 cores)")
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()
    vehicle_file = HERE / "vehicle.yaml"
    vehicle = load_vehicle(vehicle_file)
    make_trip(vehicle)
    make_service(vehicle)
    make_fleet(vehicle)
    if args.calibrate:
        make_rules(vehicle_file, args.workers)
    for path in sorted([*HERE.glob("trip.*"), HERE / "service.parquet"]):
        print(f"{path.name}  {content_sha256(path)[:16]}")


if __name__ == "__main__":
    main()
