"""``identify``: from an ambient record to the modes of a band (no files, no rules)."""

from __future__ import annotations

from dataclasses import fields, replace

import numpy as np

from damper_report.errors import InputError
from damper_report.oma.correlation import next_sums, random_decrement_sums
from damper_report.oma.lsce import physical_poles, regression
from damper_report.oma.preprocess import preprocess
from damper_report.oma.spectrum import first_singular_value
from damper_report.oma.stabilisation import coded_poles, pick_modes
from damper_report.oma.uncertainty import with_replicates
from damper_report.oma.values import Diagram, Identification, Missing, Mode, OmaSettings, Pole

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
    if not (s.irf_length_s > 0 and s.irf_start_s >= 0):
        raise InputError(f"irf_length_s = {s.irf_length_s:g} s and irf_start_s = "
                         f"{s.irf_start_s:g} s: expected a length > 0 and a start >= 0")
    if not s.column_codes or not set(s.column_codes) <= set("svdfo"):
        raise InputError(f"column_codes {list(s.column_codes)}: expected some of s, v, d, f, o")
    for key, idx in (("references", s.references or ()), ("responses", s.responses or ()),
                     ("shape_channels", s.shape_channels or ())):
        out = [i for i in idx if not 0 <= i < n_ch]
        if out:
            raise InputError(f"{key}: channel {out[0]} does not exist, the data has {n_ch} "
                             f"channels (0–{n_ch - 1})")
    if s.responses is not None and s.shape_channels is not None \
            and not set(s.shape_channels) <= set(s.responses):
        raise InputError(f"shape_channels {list(s.shape_channels)} must be among the responses "
                         f"{list(s.responses)}: a mode shape has entries for responses only")
    if s.irf_method not in ("next", "rd"):
        raise InputError(f"irf_method '{s.irf_method}': expected 'next' or 'rd'")
    if s.uncertainty_blocks == 1 or s.uncertainty_blocks < 0:
        raise InputError(f"uncertainty_blocks = {s.uncertainty_blocks}: expected 0 (no "
                         "uncertainty) or at least 2 blocks")
    if not 0 < s.min_replicates <= 1:
        raise InputError(f"min_replicates = {s.min_replicates:g}: expected a fraction in (0, 1]")


def supported_order(n_lags: int, n_responses: int) -> int:
    """Largest model order ``n`` whose recurrence fit has at least two equations per unknown:
    ``(n_lags − n) · n_responses ≥ 2 n``."""
    return n_lags * n_responses // (n_responses + 2)


def _supported_orders(s: OmaSettings, n_lags: int, n_channels: int, fs_hz: float
                      ) -> tuple[OmaSettings, tuple[str, ...]]:
    """``s`` with ``order_max`` lowered (on the order grid) to what ``n_lags`` lags of the
    impulse responses support, and a note saying so; an InputError below ``order_min``."""
    n_responses = (len(s.responses) if s.responses is not None else n_channels) * \
        len(s.references if s.references is not None else range(n_channels))
    most = supported_order(n_lags, n_responses)
    if most >= s.order_max:
        return s, ()
    if most < s.order_min:
        raise InputError(f"irf_length_s = {s.irf_length_s:g} s gives {n_lags} lags at "
                         f"{fs_hz:g} Hz: with {n_responses} impulse response(s) they support "
                         f"model orders up to {most}, below order_min = {s.order_min}; "
                         "lengthen irf_length_s or record more channels")
    capped = s.order_min + (most - s.order_min) // s.order_step * s.order_step
    note = (f"order_max lowered from {s.order_max} to {capped}: {n_lags} lags of "
            f"{n_responses} impulse response(s) support no higher model order")
    return replace(s, order_max=capped), (note,)


def _fit(irf: np.ndarray, fs: float, s: OmaSettings
         ) -> tuple[tuple[Pole, ...], tuple[Mode, ...], tuple[Missing, ...]]:
    """LSCE of the impulse responses ``irf`` (from the fit start on) over the model orders,
    the coded poles and the modes picked from their stable columns."""
    responses = list(s.responses) if s.responses is not None else slice(None)
    reg = regression(irf[:, responses], 1.0 / fs, s.order_max)
    orders = range(s.order_min, s.order_max + 1, s.order_step)
    poles = coded_poles([physical_poles(reg, n, s.band_hz, s.max_damping_ratio)
                         for n in orders], s)
    modes, missing = pick_modes(poles, s)
    return poles, modes, missing


BLOCK_LAGS = 2
"""A jackknife block spans at least this many times the fitted lags (fit start + length), so
that blocks are nearly independent."""


def _blocks(s: OmaSettings, n_samples: int, n_lags: int, fs: float) -> tuple[int, tuple[str, ...]]:
    """The jackknife blocks the record allows: ``uncertainty_blocks``, fewer (with a note)
    when blocks would be shorter than ``BLOCK_LAGS`` × the fitted lags, 0 below 2."""
    wanted = s.uncertainty_blocks
    if not wanted:
        return 0, ()
    most = n_samples // (BLOCK_LAGS * n_lags)
    if most >= wanted:
        return wanted, ()
    shortest = BLOCK_LAGS * n_lags / fs
    if most < 2:
        return 0, (f"no uncertainty: the record is too short for 2 jackknife blocks of at least "
                   f"{shortest:g} s",)
    return most, (f"uncertainty from {most} jackknife blocks instead of {wanted}: blocks are at "
                  f"least {shortest:g} s long",)


def identify(data, fs_hz: float, band: tuple[float, float] | None = None,
             settings: OmaSettings | None = None, **overrides) -> Identification:
    """Modes of ``data`` (n_samples, n_channels), sampled at ``fs_hz`` Hz, inside ``band``
    (Hz; default ``settings.band_hz``), by NExT or random decrement and multi-channel LSCE
    over the stabilisation diagram; with ``uncertainty_blocks`` the jackknife replicates of
    every mode. ``overrides`` replace fields of ``settings``."""
    s = _settings(settings, band, overrides)
    x = np.asarray(data, dtype=float)
    _check(x, fs_hz, s)
    y, fs = preprocess(x, fs_hz, s.band_hz[1], s.oversampling, s.decimate)
    start, n_lags = int(round(s.irf_start_s * fs)), int(round(s.irf_length_s * fs))
    if y.shape[0] < 4 * (start + n_lags):
        raise InputError(f"record of {x.shape[0] / fs_hz:.1f} s is too short for "
                         f"irf_start_s + irf_length_s = {s.irf_start_s + s.irf_length_s:g} s: "
                         f"at least {4 * (s.irf_start_s + s.irf_length_s):g} s expected")
    s, notes = _supported_orders(s, n_lags, x.shape[1], fs)
    blocks, note = _blocks(s, y.shape[0], start + n_lags, fs)
    notes += note
    if s.irf_method == "next":
        sums = next_sums(y, start + n_lags, s.references, max(blocks, 1))
    else:
        sums = random_decrement_sums(y, start + n_lags, s.rd_trigger_std, s.references,
                                     max(blocks, 1))
    poles, modes, missing = _fit(sums.total()[start:], fs, s)
    if blocks:
        orders = range(s.order_min, s.order_max + 1, s.order_step)
        responses = list(s.responses) if s.responses is not None else slice(None)
        replicates = []
        for b in range(blocks):
            reg = regression(sums.without(b)[start:][:, responses], 1.0 / fs, s.order_max)
            replicates.append({n: physical_poles(reg, n, s.band_hz, s.max_damping_ratio)
                               for n in orders})
        modes = with_replicates(modes, replicates, s)
    orders = tuple(range(s.order_min, s.order_max + 1, s.order_step))
    resolution_hz = (s.band_hz[1] - s.band_hz[0]) / SPECTRUM_LINES
    spectrum_hz, spectrum = first_singular_value(y, fs, int(round(fs / resolution_hz)))
    return Identification(modes, missing, Diagram(poles, orders, spectrum_hz, spectrum), s, fs,
                          notes)
