"""Session-wide fixtures: simulated trips of the packaged vehicle, made once; and the
budget of the property-based (fuzz) tests: the ``ci`` profile by default, a larger one with
``HYPOTHESIS_PROFILE=thorough`` (results in benchmarks/README.md)."""

from __future__ import annotations

import os

import pytest
from hypothesis import HealthCheck, settings

settings.register_profile("ci", max_examples=60, deadline=None, database=None,
                          derandomize=True, suppress_health_check=[HealthCheck.too_slow])
settings.register_profile("thorough", max_examples=3000, deadline=None, database=None,
                          suppress_health_check=[HealthCheck.too_slow])
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))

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
