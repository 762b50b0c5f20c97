"""identify() with the rule file's defaults on simulated vehicle trips, against the eigen truth
of the vehicle model: the real use case (coloured, delayed track input; axle box and bogie
channels that carry the input rather than the car-body modes)."""

import numpy as np
import pytest

from damper_report.assessment.ruleset import load_rules
from damper_report.errors import InputError
from damper_report.oma import OmaSettings, identify
from damper_report.oma.derive import supported_order
from damper_report.oma.stabilisation import is_mode
from damper_report.oma.values import Pole
from damper_report.simulate.trip import simulate_trip, states_for
from damper_report.simulate.vehicle import eigen_modes, find_mode
from damper_report.simulate.vehiclefile import load_vehicle

RULES = load_rules(None)
VEHICLE = load_vehicle(None)


def _trip(hypothesis, epsilon, speed_kmh, seed, minutes=5.0):
    states = states_for(hypothesis, epsilon) if epsilon < 1 else (1.0, 1.0, 1.0, 1.0)
    modes = eigen_modes(VEHICLE, states)
    truth = {name: find_mode(modes, name) for name in ("bounce", "pitch")}
    return simulate_trip(VEHICLE, states, speed_kmh=speed_kmh, minutes=minutes, seed=seed), truth


def _identify(rec, columns=None):
    columns = list(range(len(rec.channels))) if columns is None else columns
    names = [rec.channels[c] for c in columns]
    return identify(rec.data[:, columns], rec.fs_hz, settings=RULES.oma_settings(names))


@pytest.mark.parametrize("hypothesis, epsilon, speed_kmh, seed", [
    ("zeta1", 1.0, 80.0, 0), ("zeta1", 0.3, 100.0, 1), ("zeta2", 0.5, 90.0, 0),
    ("zeta3", 0.2, 80.0, 1)])
def test_bounce_and_pitch_of_ten_minute_trips(hypothesis, epsilon, speed_kmh, seed):
    """Ten minutes, four sensors, at speeds where the track excites both modes: both found,
    frequency within 1 % and damping within 40 % of the eigen-analysis (one 10-minute record
    on Gaussian track scatters by ~0.3-0.5 % and ~10-15 %, 1 std: benchmarks/README.md)."""
    rec, truth = _trip(hypothesis, epsilon, speed_kmh, seed, minutes=10.0)
    ident = _identify(rec)
    assert not ident.missing, ident.missing
    for name, mode in truth.items():
        found = ident.mode(name)
        assert found.frequency_hz == pytest.approx(mode.frequency_hz, rel=0.01), name
        assert found.damping_ratio == pytest.approx(mode.damping_ratio, rel=0.40), name


def test_single_car_body_channel_works_with_defaults_and_says_the_order_was_capped():
    rec, truth = _trip("zeta1", 1.0, 80.0, seed=3, minutes=10.0)
    ident = _identify(rec, columns=[0])
    most = supported_order(50, 1)                        # 4 s at 12.5 Hz, one response
    assert ident.settings.order_max == most == 16
    assert max(ident.diagram.orders) == most
    assert ident.notes and "order_max lowered from 40 to 16" in ident.notes[0]
    for name, mode in truth.items():
        assert ident.mode(name).frequency_hz == pytest.approx(mode.frequency_hz, rel=0.01)


def test_supported_order_keeps_two_equations_per_unknown():
    for n_lags, n_resp in [(50, 1), (50, 8), (37, 3), (100, 2)]:
        most = supported_order(n_lags, n_resp)
        assert (n_lags - most) * n_resp >= 2 * most
        assert (n_lags - most - 1) * n_resp < 2 * (most + 1)


def test_too_few_lags_for_the_lowest_order_is_one_clear_line():
    rec, _ = _trip("zeta1", 1.0, 80.0, seed=0, minutes=2.0)
    with pytest.raises(InputError, match="support model orders up to 2, below order_min = 4") \
            as err:
        identify(rec.data[:, :1], rec.fs_hz, irf_length_s=0.6)
    assert "\n" not in str(err.value)


def _column(codes):
    return [Pole(8 + 2 * k, 2.0, 0.02, np.ones(2, complex), c) for k, c in enumerate(codes)]


def test_a_column_needs_fully_stable_poles_to_be_a_mode():
    s = OmaSettings(min_stable_poles=4, min_fully_stable=2, order_min=8, order_max=14)
    assert not is_mode(_column("vvvvvv"), s)              # damping never stable: noise
    assert not is_mode(_column("svvvvv"), s)
    assert is_mode(_column("svsv"), s)
    assert not is_mode(_column("sss"), s)                 # too few poles
    assert not is_mode(_column("svsv"), OmaSettings(order_min=8, order_max=40))  # ends early
