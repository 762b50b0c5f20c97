"""Session-wide fixtures: simulated trips of the packaged vehicle, made once."""

from __future__ import annotations

import pytest

from damper_report.recording import save_recording
from damper_report.simulate.trip import simulate_trip, states_for
from damper_report.simulate.vehiclefile import load_vehicle


@pytest.fixture(scope="session")
def vehicle():
    return load_vehicle(None)


@pytest.fixture(scope="session")
def worn_trip_csv(tmp_path_factory, vehicle):
    """A 5-minute trip at 80 km/h with all four dampers at ε = 0.6, as CSV."""
    rec = simulate_trip(vehicle, states_for("zeta1", 0.6), minutes=5, seed=11, car="07",
                        datetime="2026-11-03T08:00:00")
    path = tmp_path_factory.mktemp("trips") / "worn.csv"
    save_recording(rec, path, digits=7)
    return path
