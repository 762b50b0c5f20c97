"""``identify``: from an ambient record to the modes of a band (no files, no rules)."""

from __future__ import annotations

from dataclasses import fields, replace

import numpy as np

from damper_report.errors import InputError
from damper_report.oma.correlation import next_irf, random_decrement
from damper_report.oma.lsce import physical_poles, regression
from damper_report.oma.preprocess import preprocess
from damper_report.oma.spectrum import first_singular_value
from damper_report.oma.stabilisation import coded_poles, pick_modes
from damper_report.oma.values import Diagram, Identification, OmaSettings

SPECTRUM_LINES = 100
"""Lines of the background spectrum inside the band (sets its Welch segment length)."""


def _settings(settings: OmaSettings | None, band: tuple[float, float] | None,
              overrides: dict) -> OmaSettings:
    settings = settings or OmaSettings()
    known = {f.name for f in fields(OmaSettings)}
    unknown = sorted(set(overrides) - known)
    if unknown:
        raise InputError(f"unknown OMA setting '{unknown[0]}': expected one of "
                         f"{', '.join(sorted(known))}")
    if band is not None:
        overrides = {**overrides, "band_hz": (float(band[0]), float(band[1]))}
    return replace(settings, **overrides)


def _check(x: np.ndarray, fs_hz: float, s: OmaSettings) -> None:
    """One clear line for every input that cannot be analysed."""
    if x.ndim != 2 or x.shape[0] == 0 or x.shape[1] == 0:
        raise InputError(f"data must be a (n_samples, n_channels) array, got shape {x.shape}")
    bad = np.argwhere(~np.isfinite(x))
    if bad.size:
        raise InputError(f"data has a missing or non-finite value at row {bad[0][0]}, "
                         f"channel {bad[0][1]}")
    if not fs_hz > 0:
        raise InputError(f"sample rate must be positive, got {fs_hz} Hz")
    low, high = s.band_hz
    if not 0 < low < high < fs_hz / 2:
        raise InputError(f"band {low}–{high} Hz must satisfy 0 < low < high < fs/2 = "
                         f"{fs_hz / 2:g} Hz")
    if not 2 <= s.order_min <= s.order_max or s.order_step < 1:
        raise InputError(f"model orders {s.order_min}–{s.order_max} step {s.order_step}: "
                         "expected 2 <= order_min <= order_max and order_step >= 1")
    n_ch = x.shape[1]
    for key, idx in (("references", s.references or ()), ("shape_channels",
                                                          s.shape_channels or ())):
        out = [i for i in idx if not 0 <= i < n_ch]
        if out:
            raise InputError(f"{key}: channel {out[0]} does not exist, the data has {n_ch} "
                             f"channels (0–{n_ch - 1})")
    if s.irf_method not in ("next", "rd"):
        raise InputError(f"irf_method '{s.irf_method}': expected 'next' or 'rd'")


def identify(data, fs_hz: float, band: tuple[float, float] | None = None,
             settings: OmaSettings | None = None, **overrides) -> Identification:
    """Modes of ``data`` (n_samples, n_channels), sampled at ``fs_hz`` Hz, inside ``band``
    (Hz; default ``settings.band_hz``), by NExT or random decrement and multi-channel LSCE
    over the stabilisation diagram. ``overrides`` replace fields of ``settings``."""
    s = _settings(settings, band, overrides)
    x = np.asarray(data, dtype=float)
    _check(x, fs_hz, s)
    y, fs = preprocess(x, fs_hz, s.band_hz[1], s.oversampling, s.decimate)
    n_lags = int(round(s.irf_length_s * fs))
    n_responses = x.shape[1] * len(s.references or range(x.shape[1]))
    if (n_lags - s.order_max) * n_responses < 2 * s.order_max:
        raise InputError(f"irf_length_s = {s.irf_length_s:g} s gives {n_lags} lags at {fs:g} Hz: "
                         f"too few for order_max = {s.order_max} with {n_responses} impulse "
                         "responses; lengthen irf_length_s or lower order_max")
    if y.shape[0] < 4 * n_lags:
        raise InputError(f"record of {x.shape[0] / fs_hz:.1f} s is too short for "
                         f"irf_length_s = {s.irf_length_s:g} s: at least "
                         f"{4 * s.irf_length_s:g} s expected")
    if s.irf_method == "next":
        irf = next_irf(y, n_lags, s.references)
    else:
        irf = random_decrement(y, n_lags, s.rd_trigger_std, s.references)
    reg = regression(irf, 1.0 / fs, s.order_max)
    orders = tuple(range(s.order_min, s.order_max + 1, s.order_step))
    poles = coded_poles([physical_poles(reg, n, s.band_hz, s.max_damping_ratio)
                         for n in orders], s)
    modes, missing = pick_modes(poles, s)
    resolution_hz = (s.band_hz[1] - s.band_hz[0]) / SPECTRUM_LINES
    spectrum_hz, spectrum = first_singular_value(y, fs, int(round(fs / resolution_hz)))
    return Identification(modes, missing, Diagram(poles, orders, spectrum_hz, spectrum), s, fs)
