"""Shared known-truth records for the OMA tests (simulated once per session)."""

import numpy as np
import pytest

from damper_report.simulate.mdof import simulate_modes

# three well-separated modes seen by four sensors; channels 0 and 1 move in phase in the
# first two modes and in opposition in the third
FREQ_HZ = [1.0, 1.6, 2.4]
DAMPING = [0.03, 0.025, 0.02]
SHAPES = np.array([[1.0, 1.0, 1.0], [1.0, 0.6, -1.0], [0.4, 1.0, -0.3], [0.2, 0.5, 0.8]])


@pytest.fixture(scope="session")
def ten_minute_records():
    """Four independent 10-minute records of the same structure."""
    return [simulate_modes(FREQ_HZ, DAMPING, SHAPES, duration_s=600.0, fs_hz=100.0, seed=seed)
            for seed in range(4)]


@pytest.fixture(scope="session")
def ten_minutes(ten_minute_records):
    return ten_minute_records[0]


@pytest.fixture(scope="session")
def five_minutes():
    return simulate_modes(FREQ_HZ, DAMPING, SHAPES, duration_s=300.0, fs_hz=100.0, seed=5)
