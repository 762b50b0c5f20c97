"""A small simulated fleet (made once per session): three cars, two of them over three months
and one degrading, plus a corrupt file and a too-short trip; and rules fitted to the simulator."""

from __future__ import annotations

from pathlib import Path

import pytest
from fleet_fixtures import CORRUPT, SHORT, TRIPS, VEHICLE, simulator_rules

from damper_report.assessment.ruleset import load_rules
from damper_report.recording import save_recording
from damper_report.simulate.trip import simulate_trip, states_for
from damper_report.simulate.vehiclefile import load_vehicle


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
