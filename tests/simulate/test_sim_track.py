"""Track spectra and realisations against the EN 13848 band rms of the reference note (§2.1)."""

import numpy as np
import pytest

from damper_report.errors import InputError
from damper_report.simulate.track import (EN13848_BANDS_M, band_rms, spectrum, synthesise,
                                          wheel_inputs)

# note §2.1, one-sided: spectrum → (D1 3–25 m, D2 25–70 m, 1–150 m) rms in mm
BAND_RMS_MM = {
    "erri_low": (0.984, 1.651, 2.865),
    "erri_high": (1.611, 2.702, 4.689),
    "fra4": (5.691, 9.654, 17.21),
    "fra5": (3.553, 6.027, 10.74),
    "fra6": (1.429, 2.424, 4.321),
}


@pytest.mark.parametrize("name", BAND_RMS_MM)
def test_band_rms_of_the_spectra(name):
    d1, d2, full = BAND_RMS_MM[name]
    spec = spectrum(name)
    assert 1e3 * band_rms(spec, EN13848_BANDS_M["D1"]) == pytest.approx(d1, rel=2e-3)
    assert 1e3 * band_rms(spec, EN13848_BANDS_M["D2"]) == pytest.approx(d2, rel=2e-3)
    assert 1e3 * band_rms(spec, (1.0, 150.0)) == pytest.approx(full, rel=2e-3)


def band_filtered(x, dx, wavelength_m):
    coef = np.fft.rfft(x)
    n_per_m = np.fft.rfftfreq(x.size, dx)
    low, high = wavelength_m
    coef[(n_per_m < 1 / high) | (n_per_m > 1 / low)] = 0
    return np.fft.irfft(coef, x.size)


def test_realisation_has_the_spectrum_rms_in_every_band():
    spec = spectrum("erri_low")
    profile = synthesise(spec, 20_000.0, np.random.default_rng(3))
    assert profile.length_m >= 20_000.0
    assert np.std(profile.r) == pytest.approx(band_rms(spec, (1.0, 150.0)), rel=0.05)
    for band in EN13848_BANDS_M.values():
        rms = np.std(band_filtered(profile.r, profile.dx_m, band))
        assert rms == pytest.approx(band_rms(spec, band), rel=0.05)
    outside = band_filtered(profile.r, profile.dx_m, (300.0, 1e6))
    assert np.std(outside) < 1e-12


def test_slope_and_curvature_are_derivatives_of_the_height():
    profile = synthesise(spectrum("fra6"), 2_000.0, np.random.default_rng(1))
    dx = profile.dx_m
    slope = np.gradient(profile.r, dx)[1:-1]
    curvature = np.gradient(profile.r1, dx)[1:-1]
    assert slope == pytest.approx(profile.r1[1:-1], abs=0.02 * np.std(profile.r1))
    assert curvature == pytest.approx(profile.r2[1:-1], abs=0.05 * np.std(profile.r2))


def test_same_seed_same_track():
    a = synthesise(spectrum("erri_low"), 1_000.0, np.random.default_rng(7))
    b = synthesise(spectrum("erri_low"), 1_000.0, np.random.default_rng(7))
    c = synthesise(spectrum("erri_low"), 1_000.0, np.random.default_rng(8))
    assert np.array_equal(a.r, b.r) and not np.allclose(a.r, c.r)


def test_trailing_wheelsets_see_the_profile_delayed():
    profile = synthesise(spectrum("erri_low"), 3_000.0, np.random.default_rng(0))
    speed = 80 / 3.6
    fs = 400.0
    t = np.arange(int(60 * fs)) / fs
    positions = np.array([9.5, 7.0, -7.0, -9.5])
    u = wheel_inputs(profile, positions, speed, t)
    delays = (positions[0] - positions) / speed
    assert delays == pytest.approx([0, 0.1125, 0.7425, 0.855])
    for i, delay in enumerate(delays):
        shift = int(round(delay * fs))
        assert u[shift:, i] == pytest.approx(u[: t.size - shift, 0], abs=1e-4 * np.std(u[:, 0]))
    # time derivatives: ṙ = V r', r̈ = V² r''
    rate = np.gradient(u[:, 0], 1 / fs)[1:-1]
    assert rate == pytest.approx(u[1:-1, 4], abs=0.02 * np.std(u[:, 4]))


def test_ramp_starts_the_track_from_zero():
    profile = synthesise(spectrum("erri_low"), 3_000.0, np.random.default_rng(0))
    t = np.arange(0, 30, 0.002)
    u = wheel_inputs(profile, np.array([1.0, -1.0]), 20.0, t, ramp_m=100.0)
    assert np.abs(u[0]).max() == 0.0
    plain = wheel_inputs(profile, np.array([1.0, -1.0]), 20.0, t)
    after = t > 6.0
    assert np.array_equal(u[after], plain[after])
    rate = np.gradient(u[:, 0], 0.002)[1:-1]
    assert rate == pytest.approx(u[1:-1, 2], abs=0.05 * np.std(u[:, 2]))


def test_unknown_spectrum_names_the_known_ones():
    with pytest.raises(InputError, match="erri_low.*fra6"):
        spectrum("erri_medium")
