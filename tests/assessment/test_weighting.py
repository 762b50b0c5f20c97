"""Frequency weightings against the standards' tabulated values and on sampled sines."""

import numpy as np
import pytest

from damper_report.assessment.weighting import apply_weighting, weighting_magnitude
from damper_report.errors import InputError

F_TABLE = (0.5, 1.0, 2.0, 4.0, 5.0, 6.3, 8.0, 10.0, 16.0, 20.0)
TABLE = {  # railway-domain §3.1 reproduction table (3 decimals)
    "Wk": (0.418, 0.482, 0.531, 0.967, 1.039, 1.054, 1.036, 0.988, 0.769, 0.636),
    "Wd": (0.853, 1.011, 0.890, 0.512, 0.409, 0.323, 0.253, 0.202, 0.125, 0.100),
    "Wb_en12299": (0.335, 0.391, 0.437, 0.822, 0.957, 1.031, 1.056, 1.048, 0.918, 0.798),
    "Wb_iso2631_4": (0.334, 0.385, 0.417, 0.889, 1.025, 1.055, 1.025, 0.974, 0.810, 0.708),
    "Bz_sperling": (0.337, 0.489, 0.610, 0.773, 0.813, 0.775, 0.639, 0.493, 0.277, 0.214),
}


@pytest.mark.parametrize("name", sorted(TABLE))
def test_analogue_weighting_reproduces_table(name):
    mag = weighting_magnitude(name, np.array(F_TABLE))
    np.testing.assert_allclose(mag, TABLE[name], atol=0.0006)


@pytest.mark.parametrize(
    ("name", "f_hz", "expected"),
    [("Wk", 1.0, 0.482), ("Wk", 4.0, 0.967), ("Wk", 6.3, 1.054), ("Wk", 16.0, 0.768),
     ("Wd", 1.0, 1.011), ("Wd", 2.0, 0.890), ("Wd", 4.0, 0.512)],
)
def test_iso2631_tabulated_factors(name, f_hz, expected):
    # ISO 2631-1:1997 Table 3 (Wk 16 Hz is tabulated 0.768; the exact filter gives 0.7686).
    assert weighting_magnitude(name, f_hz) == pytest.approx(expected, abs=0.0011)


def test_sperling_filter_matches_closed_form():
    f = np.linspace(0.2, 30.0, 300)
    num = 1.911 * f**2 + (0.25 * f**2) ** 2
    den = (1 - 0.277 * f**2) ** 2 + (1.563 * f - 0.0368 * f**3) ** 2
    closed = 0.588 * np.sqrt(num / den)
    # the published 1.911 is 1.3824² rounded: agreement to 1e-5, not to machine precision
    np.testing.assert_allclose(weighting_magnitude("Bz_sperling", f), closed, rtol=1e-5)


def _sine_gain(name, f_hz, fs_hz, duration_s=37.3):
    """Amplitude ratio out/in of a sampled sine (not a whole number of cycles), mid-record."""
    t = np.arange(round(duration_s * fs_hz)) / fs_hz
    y = apply_weighting(name, np.sin(2 * np.pi * f_hz * t + 0.7), fs_hz)
    mid = y[round(5 * fs_hz) : -round(5 * fs_hz)]
    return np.sqrt(2 * np.mean(mid**2))


@pytest.mark.parametrize("fs_hz", [50.0, 100.0])
@pytest.mark.parametrize("name", ["Wb_en12299", "Wb_iso2631_4", "Wk", "Bz_sperling"])
def test_discrete_gain_matches_analogue_to_16_hz(name, fs_hz):
    for f_hz in (0.7, 1.5, 2.2, 4.0, 8.0, 10.3, 16.0):
        assert _sine_gain(name, f_hz, fs_hz) == pytest.approx(
            weighting_magnitude(name, f_hz), rel=0.01
        ), f_hz


def test_offset_is_rejected_like_dc():
    fs = 100.0
    t = np.arange(3000) / fs
    x = 0.2 * np.sin(2 * np.pi * 5.0 * t)
    with_offset = apply_weighting("Wb_en12299", x + 9.81, fs)
    np.testing.assert_allclose(with_offset, apply_weighting("Wb_en12299", x, fs), atol=1e-12)


def test_weighted_sine_keeps_phase_of_analogue_filter():
    fs, f = 200.0, 4.0
    t = np.arange(round(20 * fs)) / fs  # whole number of cycles: exact steady state
    y = apply_weighting("Wk", np.cos(2 * np.pi * f * t), fs)
    w = 2 * np.pi * f
    # Wk(s) evaluated by hand from the four factors at s = jω (ISO 2631-1 Annex A)
    s = 1j * w
    w1, w2, w3, w4, w5, w6 = (2 * np.pi * x for x in (0.4, 100.0, 12.5, 12.5, 2.37, 3.35))
    q1 = 1 / np.sqrt(2)
    h = (s**2 / (s**2 + w1 * s / q1 + w1**2)) * (w2**2 / (s**2 + w2 * s / q1 + w2**2))
    h *= (1 + s / w3) / (1 + s / (0.63 * w4) + s**2 / w4**2)
    h *= (w5 / w6) ** 2 * (1 + s / (0.91 * w5) + s**2 / w5**2)
    h /= 1 + s / (0.91 * w6) + s**2 / w6**2
    np.testing.assert_allclose(y, np.abs(h) * np.cos(w * t + np.angle(h)), atol=1e-9)


def test_unknown_weighting_names_the_choices():
    with pytest.raises(InputError, match="Wb_en12299"):
        weighting_magnitude("Wz", 1.0)
