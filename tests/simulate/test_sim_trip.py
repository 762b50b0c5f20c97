"""Simulated trips: channels, duration, truth in the metadata, spectra and levels."""

import numpy as np
import pytest
from scipy import signal

from damper_report.errors import InputError
from damper_report.simulate.trip import hypothesis_of, simulate_trip, states_for
from damper_report.simulate.vehicle import eigen_modes, find_mode
from damper_report.simulate.vehiclefile import load_vehicle

VEHICLE = load_vehicle()


@pytest.fixture(scope="module")
def degraded():
    """10 minutes, leading two dampers at ε = 0.1."""
    return simulate_trip(VEHICLE, states_for("zeta2", 0.1), minutes=10, seed=4)


def test_channels_duration_and_meta(degraded):
    rec = degraded
    assert rec.channels == ("carbody_lead", "carbody_trail", "bogie_lead", "axlebox_lead")
    assert rec.roles == ("carbody", "carbody", "bogie", "axlebox")
    assert rec.fs_hz == 100.0 and rec.data.shape == (60_000, 4)
    assert rec.duration_s == pytest.approx(600.0)
    meta = rec.meta
    assert (meta.vehicle, meta.speed_kmh, meta.load) == (VEHICLE.name, 80.0, "AW0")
    assert meta.get("hypothesis") == "zeta2"
    assert float(meta.get("epsilon")) == 0.1
    assert meta.get("damper_states") == "0.1,0.1,1,1"
    assert (meta.get("seed"), meta.get("track")) == ("4", "erri_low")
    # reference note §1.5, leading two at ε = 0.1
    assert float(meta.get("bounce_frequency_hz")) == pytest.approx(1.5124, rel=1e-3)
    assert float(meta.get("pitch_frequency_hz")) == pytest.approx(2.1832, rel=1e-3)
    assert float(meta.get("bounce_damping_ratio")) == pytest.approx(0.02223, rel=2e-3)


def peak_hz(x, fs, band):
    f, p = signal.welch(x, fs, nperseg=8192)
    inside = (f > band[0]) & (f < band[1])
    return f[inside][np.argmax(p[inside])]


@pytest.mark.parametrize("hypothesis, eps", [("zeta1", 0.1), ("zeta1", 1.0)])
def test_carbody_spectrum_peaks_at_the_eigenfrequencies(hypothesis, eps):
    states = states_for(hypothesis, eps)
    rec = simulate_trip(VEHICLE, states, minutes=10, seed=2)
    modes = eigen_modes(VEHICLE, states)
    bounce, pitch = find_mode(modes, "bounce"), find_mode(modes, "pitch")
    # bounce shows in the sum of the two floor signals, pitch in their difference; a peak is
    # within half its half-power bandwidth (ζ f) of the eigenfrequency, plus the resolution
    lead, trail = rec.data[:, 0], rec.data[:, 1]
    for x, band, mode in ((lead + trail, (1.2, 1.9), bounce), (lead - trail, (1.9, 2.6), pitch)):
        tol = 0.012 + mode.damping_ratio * mode.frequency_hz
        assert peak_hz(x, rec.fs_hz, band) == pytest.approx(mode.frequency_hz, abs=tol)


def test_levels_match_the_reference_simulation():
    """rms (m/s²) of car body, bogie, axle box, nominal, ERRI low, 80 km/h: note §1.7."""
    rec = simulate_trip(VEHICLE, (1, 1, 1, 1), minutes=10, seed=5, noise_rms=0.0)
    rms = np.sqrt(np.mean(rec.data**2, axis=0))
    assert rms[[0, 2, 3]] == pytest.approx([0.480, 1.953, 0.584], rel=0.15)


def test_noise_is_added_and_seeded():
    quiet = simulate_trip(VEHICLE, (1, 1, 1, 1), minutes=1, seed=1, noise_rms=0.0)
    noisy = simulate_trip(VEHICLE, (1, 1, 1, 1), minutes=1, seed=1, noise_rms=0.05)
    again = simulate_trip(VEHICLE, (1, 1, 1, 1), minutes=1, seed=1, noise_rms=0.05)
    other = simulate_trip(VEHICLE, (1, 1, 1, 1), minutes=1, seed=2, noise_rms=0.05)
    assert np.array_equal(noisy.data, again.data)
    assert np.std(noisy.data - quiet.data) == pytest.approx(0.05, rel=0.05)
    assert not np.allclose(other.data, noisy.data)


def test_no_start_transient():
    """The track ramps in during the warm-up: the first minute is as strong as the rest."""
    rec = simulate_trip(VEHICLE, states_for("zeta1", 0.3), minutes=4, seed=3, noise_rms=0.0)
    first, rest = rec.data[:1000, 0], rec.data[6000:, 0]
    assert np.std(first) < 1.5 * np.std(rest)


@pytest.mark.parametrize("hypothesis, states", [
    ("zeta1", (0.3, 0.3, 0.3, 0.3)),
    ("zeta2", (0.3, 0.3, 1.0, 1.0)),
    ("zeta3", (1.0, 1.0, 0.3, 0.3)),
])
def test_states_for_and_back(hypothesis, states):
    assert states_for(hypothesis, 0.3) == states
    assert hypothesis_of(states) == (hypothesis, 0.3)


def test_other_patterns_match_no_hypothesis():
    assert hypothesis_of((1, 1, 1, 1)) is None
    assert hypothesis_of((0.5, 1, 1, 1)) is None
    nominal = simulate_trip(VEHICLE, (1, 1, 1, 1), minutes=0.5, seed=0)
    assert nominal.meta.get("hypothesis") is None and nominal.meta.get("epsilon") == "1"
    odd = simulate_trip(VEHICLE, (0.5, 1, 1, 0.5), minutes=0.5, seed=0)
    assert odd.meta.get("epsilon") is None and odd.meta.get("damper_states") == "0.5,1,1,0.5"


def test_bad_arguments_are_input_errors():
    with pytest.raises(InputError, match="zeta1, zeta2, zeta3"):
        states_for("zeta4", 0.5)
    with pytest.raises(InputError, match="speed_kmh"):
        simulate_trip(VEHICLE, (1, 1, 1, 1), speed_kmh=0)
    with pytest.raises(InputError, match="must be finite"):        # not a ValueError later
        simulate_trip(VEHICLE, (1, 1, 1, 1), minutes=float("nan"))
    from damper_report.simulate.service import simulate_service

    with pytest.raises(InputError, match="must be finite"):
        simulate_service(VEHICLE, (1, 1, 1, 1), fs_hz=float("inf"))
    with pytest.raises(InputError, match="unknown spectrum"):
        simulate_trip(VEHICLE, (1, 1, 1, 1), track="cobbles", minutes=0.1)
