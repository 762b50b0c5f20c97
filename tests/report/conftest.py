"""A TripResult through the real pipeline (simulate → analyse) on a synthetic two-mode signal:
car-body bounce 1.53 Hz / 2.9 % and pitch 2.18 Hz / 2.2 % (the seed paper's case study), and
an inconclusive one whose modes lie outside the rule file's bands."""

from __future__ import annotations

import numpy as np
import pytest

from damper_report.analysis import TripResult, analyse
from damper_report.assessment.ruleset import load_rules
from damper_report.recording import Recording, TripMeta
from damper_report.simulate.mdof import simulate_modes

CHANNELS = ("carbody_lead", "carbody_trail", "bogie_lead", "axlebox_lead")
ROLES = ("carbody", "carbody", "bogie", "axlebox")
SHAPES = np.array([[1.0, 1.0], [1.0, -1.0], [0.3, 0.25], [0.2, 0.2]])
"""Bounce in phase, pitch out of phase on the two car-body channels."""
META = TripMeta(vehicle="MAN-07", car="M1", datetime="2024-03-05T08:12:00", speed_kmh=80.0,
                load="AW0", section="Niquía–Itagüí", direction="south", source="trip_0305.xlsx")


def _rules():
    """The paper's rules with a verdict whatever the width of its interval: these tests are
    about the reports' layout (the paper method's σ of 2-4 estimates is often wide)."""
    rules = load_rules()
    return rules.model_copy(update={"decision": rules.decision.model_copy(
        update={"max_width": 5.0})})


def _trip(frequency_hz, damping_ratio, seed: int) -> TripResult:
    rec = simulate_modes(frequency_hz, damping_ratio, SHAPES, duration_s=600.0, fs_hz=100.0, seed=seed)
    recording = Recording(CHANNELS, ROLES, 0.05 * rec.data, rec.fs_hz, META)
    return analyse(recording, _rules())


@pytest.fixture(scope="session")
def trip() -> TripResult:
    result = _trip([1.53, 2.18], [0.029, 0.022], seed=1)
    assert result.conclusive
    return result


@pytest.fixture(scope="session")
def inconclusive_trip() -> TripResult:
    result = _trip([0.8, 2.8], [0.03, 0.03], seed=2)
    assert not result.conclusive
    return result


@pytest.fixture(scope="session")
def sample_trip() -> TripResult:
    """The README's sample trip under the sample vehicle's rules (method likelihood, with
    expectations)."""
    from pathlib import Path

    from damper_report.analysis import analyse_file

    root = Path(__file__).resolve().parents[2]
    return analyse_file(root / "samples" / "trip.xlsx", load_rules("sample-vehicle"))


@pytest.fixture(scope="session")
def service_trip() -> TripResult:
    """The README's service trip (a speed channel, no speed in its metadata)."""
    from pathlib import Path

    from damper_report.analysis import analyse_file

    root = Path(__file__).resolve().parents[2]
    return analyse_file(root / "samples" / "service.parquet", load_rules("sample-vehicle"))
