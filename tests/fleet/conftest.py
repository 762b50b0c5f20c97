"""A small simulated fleet (made once per session): three cars over three months, one of them
degrading, plus a corrupt file and a too-short trip; and rules fitted to the simulator."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml

from damper_report.assessment.ruleset import load_rules, packaged_rules_dir
from damper_report.recording import save_recording
from damper_report.simulate.trip import simulate_trip, states_for
from damper_report.simulate.vehicle import eigen_modes, find_mode
from damper_report.simulate.vehiclefile import load_vehicle

VEHICLE = "T-9"
# car → [(trip date-time, ε of all four dampers)]
TRIPS = {
    "01": [("2026-09-08T08:00:00", 1.0), ("2026-10-06T08:00:00", 1.0),
           ("2026-11-03T08:00:00", 1.0)],
    "02": [("2026-09-08T09:00:00", 1.0), ("2026-10-06T09:00:00", 0.85),
           ("2026-11-03T09:00:00", 0.7)],
    "03": [("2026-11-04T08:00:00", 1.0), ("2026-11-18T08:00:00", 1.0)],
}
CORRUPT = "02/2026-11-10_broken.csv"
SHORT = "03/2026-11-20_short.csv"


def simulator_rules(path: Path, k: float = 2.0) -> Path:
    """The default rules with one hypothesis (all four dampers) whose bounce and pitch
    frequency models are straight lines fitted to the simulator's eigenfrequencies."""
    vehicle = load_vehicle(None)
    eps = np.linspace(0.3, 1.0, 8)
    models = []
    for mode in ("bounce", "pitch"):
        f = [find_mode(eigen_modes(vehicle, states_for("zeta1", e)), mode).frequency_hz
             for e in eps]
        a, b = np.polyfit(f, eps, 1)
        models.append({"mode": mode, "parameter": "frequency", "form": "linear",
                       "a": float(a), "b": float(b)})
    doc = yaml.safe_load((packaged_rules_dir() / "default.yaml").read_text(encoding="utf-8"))
    doc["name"] = "simulator"
    doc["identification"]["min_stable_poles"] = 2
    doc["decision"]["k"] = k
    doc["hypotheses"] = {"zeta1": {"description": "all four dampers", "dampers": [1, 2, 3, 4],
                                   "models": models}}
    path.write_text(yaml.safe_dump(doc, sort_keys=False, allow_unicode=True), encoding="utf-8")
    return path


@pytest.fixture(scope="session")
def rules_file(tmp_path_factory) -> Path:
    return simulator_rules(tmp_path_factory.mktemp("rules") / "simulator.yaml")


@pytest.fixture(scope="session")
def rules(rules_file):
    return load_rules(rules_file)


@pytest.fixture(scope="session")
def fleet_dir(tmp_path_factory) -> Path:
    """The fleet folder: <car>/<date>.csv, plus a hidden file and an Excel lock file."""
    root = tmp_path_factory.mktemp("fleet")
    vehicle = load_vehicle(None)
    seed = 0
    for car, trips in TRIPS.items():
        for when, eps in trips:
            seed += 1
            rec = simulate_trip(vehicle, states_for("zeta1", eps), minutes=3.0, seed=seed,
                                vehicle_id=VEHICLE, car=car, datetime=when)
            save_recording(rec, root / car / f"{when[:10]}.csv", digits=7)
    short = simulate_trip(vehicle, states_for("zeta1", 1.0), minutes=1.0, seed=99,
                          vehicle_id=VEHICLE, car="03", datetime="2026-11-20T08:00:00")
    save_recording(short, root / SHORT, digits=7)
    (root / CORRUPT).write_text("this is not a recording\n\x00\x01 garbage", encoding="utf-8")
    (root / "01" / ".hidden.csv").write_text("ignored", encoding="utf-8")
    (root / "01" / "~$2026-09-08.xlsx").write_text("ignored", encoding="utf-8")
    return root
