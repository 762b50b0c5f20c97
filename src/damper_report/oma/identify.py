"""``identify``: from an ambient record to the modes of a band (no files, no rules)."""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from dataclasses import dataclass, fields, replace

import numpy as np

from damper_report.errors import InconclusiveError, InputError
from damper_report.oma import derive, partners
from damper_report.oma.correlation import CorrelationSums, next_sums, random_decrement_sums
from damper_report.oma.era import era_poles, supports
from damper_report.oma.preprocess import decimated_segments, detrend
from damper_report.oma.spectrum import first_singular_value
from damper_report.oma.stabilisation import (diagram, diagram_of_poles, followed,
                                             no_mode_reason, one_per_band, pick_modes)
from damper_report.oma.uncertainty import MATCH_MAC, replicate_poles, with_replicates
from damper_report.oma.values import (Diagram, Identification, Missing, Mode, OmaSettings, Pole,
                                      SubBand)

MIN_RECORD_PERIODS = 10
"""A record must last this many periods of the band's lower edge (a derived window, at most
a tenth of the record, then spans one at least); it also bounds the decimation factor, so
that the anti-alias filter and the decimated record stay within the record's size."""
MIN_LAGS = 8
"""Fewest lags (at the decimated rate) an IRF window may span."""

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


def _check(x: np.ndarray, fs_hz: float, s: OmaSettings,
           segments: tuple[tuple[int, int], ...]) -> None:
    """One clear line for every input that cannot be analysed."""
    if x.ndim != 2 or x.shape[0] == 0 or x.shape[1] == 0:
        raise InputError(f"data must be a (n_samples, n_channels) array, got shape {x.shape}")
    ends = [end for segment in segments for end in segment]
    if not segments or ends != sorted(ends) or any(a >= b for a, b in segments) \
            or ends[0] < 0 or ends[-1] > x.shape[0]:
        raise InputError(f"segments {[list(g) for g in segments][:4]}: expected (start, stop) "
                         f"sample pairs in rising order, not overlapping, within 0–{x.shape[0]}")
    for start, stop in segments:
        finite = np.isfinite(x[start:stop])
        if not finite.all():
            row, channel = np.argwhere(~finite)[0]
            raise InputError(f"data has a missing or non-finite value at row {start + row}, "
                             f"channel {channel}")
    if not fs_hz > 0:
        raise InputError(f"sample rate must be positive, got {fs_hz} Hz")
    low, high = s.band_hz
    if not 0 < low < high < fs_hz / 2:
        raise InputError(f"band {low}–{high} Hz must satisfy 0 < low < high < fs/2 = "
                         f"{fs_hz / 2:g} Hz")
    duration = sum(b - a for a, b in segments) / fs_hz
    if duration * low < MIN_RECORD_PERIODS:
        raise InputError(f"band {low:g}–{high:g} Hz: the record of {duration:.1f} s holds "
                         f"{duration * low:.3g} periods of its lower edge, at least "
                         f"{MIN_RECORD_PERIODS} expected (a record of "
                         f"{MIN_RECORD_PERIODS / low:.4g} s, or a higher lower edge)")
    if not 2 <= s.order_min <= (s.order_max or s.order_min) or s.order_step < 1:
        raise InputError(f"model orders {s.order_min}–{s.order_max} step {s.order_step}: "
                         "expected 2 <= order_min <= order_max and order_step >= 1")
    n_ch = x.shape[1]
    if not ((s.irf_length_s is None or s.irf_length_s > 0) and s.irf_start_s >= 0
            and s.irf_cycles > 0):
        raise InputError(f"irf_length_s = {s.irf_length_s} s, irf_cycles = {s.irf_cycles:g} and "
                         f"irf_start_s = {s.irf_start_s:g} s: expected a length and cycles > 0 "
                         "and a start >= 0")
    if not (s.estimate_cycles >= 0 and (s.estimate_length_s is None or s.estimate_length_s > 0)):
        raise InputError(f"estimate_cycles = {s.estimate_cycles:g}, estimate_length_s = "
                         f"{s.estimate_length_s}: expected cycles >= 0 and a length > 0")
    if not s.sub_band_ratio > 1:
        raise InputError(f"sub_band_ratio = {s.sub_band_ratio:g}: expected a ratio above 1")
    for sub in s.sub_bands or ():
        if not low <= sub.band_hz[0] <= sub.core_hz[0] < sub.core_hz[1] <= sub.band_hz[1] <= high:
            raise InputError(f"sub-band {list(sub.band_hz)} Hz with core {list(sub.core_hz)} Hz: "
                             f"expected the core inside the fit, both inside {low:g}–{high:g} Hz")
        if sub.order_max is not None and sub.order_max < s.order_min:
            raise InputError(f"sub-band {list(sub.band_hz)} Hz: order_max {sub.order_max} is "
                             f"below order_min = {s.order_min}")
    if s.sub_bands is not None and not derive.cores_tile(s.sub_bands, s.band_hz):
        raise InputError(f"sub-band cores {[list(b.core_hz) for b in s.sub_bands]} Hz: expected "
                         f"them to tile {low:g}–{high:g} Hz in rising order, each starting "
                         "where the one before ends (a mode is kept from one core only)")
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


def _most_order(s: OmaSettings, n_lags: int, n_channels: int, fs_hz: float
                ) -> tuple[int, int]:
    """(highest supported order on the grid, number of impulse responses); an InputError
    when ``n_lags`` lags support no order from ``order_min`` on."""
    n_responses = (len(s.responses) if s.responses is not None else n_channels) * \
        len(s.references if s.references is not None else range(n_channels))
    most = derive.supported_order(n_lags, n_responses)
    if most < s.order_min:
        raise InputError(f"irf_length_s = {s.irf_length_s:g} s gives {n_lags} lags at "
                         f"{fs_hz:g} Hz: with {n_responses} impulse response(s) they support "
                         f"model orders up to {most}, below order_min = {s.order_min}; "
                         "lengthen irf_length_s or record more channels")
    return derive.on_grid(s, most), n_responses


@dataclass(frozen=True, eq=False)
class _Fit:
    """One band's LSCE diagram and modes, at ``settings`` (resolved) and ``fs_hz``."""

    poles: tuple[Pole, ...]
    modes: tuple[Mode, ...]
    missing: tuple[Missing, ...]
    settings: OmaSettings
    fs_hz: float
    notes: tuple[str, ...]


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


def _grown(irf: np.ndarray, fs: float, s: OmaSettings, most: int
           ) -> tuple[OmaSettings, tuple, str]:
    """The diagram with ``order_max`` grown over ``derive.order_steps`` until its modes equal
    those of its own orders up to the step before, or the support ``most`` is reached; and a
    note."""
    steps = list(dict.fromkeys(derive.on_grid(s, m) for m in derive.order_steps(s.order_min, most)))
    for lower, top in zip(steps[:-1] or [None], steps[1:] or steps):
        grown = replace(s, order_max=top)
        fit = diagram(irf, fs, grown)
        if lower is None:
            return grown, fit, (f"order_max {top} (derived): the most that the impulse "
                                "responses support")
        found = [m.frequency_hz for m in fit[1]]
        before = pick_modes(tuple(p for p in fit[0] if p.order <= lower),
                            replace(s, order_max=lower))[0]
        if derive.same_modes([m.frequency_hz for m in before], found, s.freq_tol):
            return grown, fit, f"order_max {top} (derived): {_unchanged(len(found), lower)}"
    return grown, fit, (f"order_max {top} (derived): the modes still changed, the impulse "
                        f"responses support no higher order (limit {derive.ORDER_LIMIT})")


def _unchanged(n_modes: int, lower: int) -> str:
    """Why the order grown stopped: the modes found the same up to order ``lower``."""
    if n_modes == 0:
        return f"no mode up to it, nor up to order {lower}"
    what = "the mode" if n_modes == 1 else f"the {n_modes} modes"
    return f"{what} did not change from order {lower}"


def _sums(y: list[np.ndarray], n_lags: int, s: OmaSettings, blocks: int) -> CorrelationSums:
    if s.irf_method == "next":
        return next_sums(y, n_lags, s.references, blocks)
    return random_decrement_sums(y, n_lags, s.rd_trigger_std, s.references, blocks)


def _fit_sums(sums: CorrelationSums, start: int, fs: float, s: OmaSettings, n_channels: int
              ) -> _Fit:
    """The diagram and modes of the impulse responses in ``sums`` over ``s.irf_length_s``
    from lag ``start``: orders grown or lowered to the support (no replicates: ``_fit`` adds
    those of the modes it keeps, ``_replicated``)."""
    notes = []
    n_lags = int(round(s.irf_length_s * fs))
    most, n_responses = _most_order(s, n_lags, n_channels, fs)
    irf = _window(sums.total(), start, n_lags, s)
    if s.order_max is None:
        s, (poles, modes, missing), note = _grown(irf, fs, s, most)
        notes.append(note)
    else:
        if most < s.order_max:
            notes.append(f"order_max lowered from {s.order_max} to {most}: {n_lags} lags of "
                         f"{n_responses} impulse response(s) support no higher model order")
            s = replace(s, order_max=most)
        poles, modes, missing = diagram(irf, fs, s)
    return _Fit(poles, modes, missing, s, fs, tuple(notes))


def _check_length(duration: float, n_samples: int, n_lags: int, s: OmaSettings,
                  fs_hz: float) -> None:
    """The record must be 4 windows long, the fitted window ``MIN_LAGS`` lags at ``fs_hz``."""
    window = s.irf_start_s + s.irf_length_s
    if round(s.irf_length_s * fs_hz) < MIN_LAGS:
        raise InputError(f"irf_length_s = {s.irf_length_s:g} s is "
                         f"{round(s.irf_length_s * fs_hz)} lags at the analysis rate of "
                         f"{fs_hz:.4g} Hz: at least {MIN_LAGS} expected (a longer window, or "
                         "a band with a higher upper edge)")
    if n_samples < 4 * n_lags:
        raise InputError(f"record of {duration:.1f} s is too short for irf_start_s + "
                         f"irf_length_s = {window:g} s: at least {4 * window:g} s expected")


def _fit(x: np.ndarray, fs_hz: float, s: OmaSettings, segments: tuple[tuple[int, int], ...],
         detrended: bool = False) -> tuple[_Fit, list[np.ndarray]]:
    """Identification of one band of the ``segments`` of ``x``, each detrended (unless
    ``detrended``) and decimated to the band; returns the fit (settings resolved) and the
    decimated segments. A derived window is ``irf_cycles`` periods of the band's lower edge
    (at most a tenth of the record); when every mode found then decays within
    ``derive.DECAY_TIMES`` decay times of a shorter window, the band is fitted again with
    that one (the tail beyond it is estimation noise). Last, the modes found are estimated
    again over the estimation window (``estimate_length_s``, derived from
    ``estimate_cycles``) when that is shorter, with ``partner_search`` the modes they hid
    are added (``_with_partners``), and with ``join_columns`` modes that the estimates made
    one are one (``_distinct``)."""
    ys, fs = decimated_segments(x, fs_hz, segments, s.band_hz[1], s.oversampling, s.decimate,
                                detrended)
    duration = sum(b - a for a, b in segments) / fs_hz
    n_samples = sum(y.shape[0] for y in ys)
    derived = s.irf_length_s is None
    if derived:
        length = derive.irf_length_s(s.band_hz[0], s.irf_cycles)
        cap = derive.rounded(duration / 10 - s.irf_start_s)
        note = f"{s.irf_cycles:g} periods of {s.band_hz[0]:.4g} Hz"
        if length > cap > 0:
            length, note = cap, f"a tenth of the {duration:.0f} s record"
        s = replace(s, irf_length_s=length)
    start, n_lags = int(round(s.irf_start_s * fs)), int(round(s.irf_length_s * fs))
    _check_length(duration, n_samples, start + n_lags, s, fs)
    blocks, block_notes = _blocks(s, n_samples, start + n_lags, fs)
    s = replace(s, uncertainty_blocks=blocks)
    sums = _sums(ys, start + n_lags, s, max(blocks, 1))
    fit = _fit_sums(sums, start, fs, s, x.shape[1])
    notes = fit.notes
    if derived:
        slowest = derive.slowest(fit.modes)
        if slowest is not None:
            shorter = derive.decay_window_s(*slowest)
            if shorter * derive.REFIT < length:
                refit = _fit_sums(sums, start, fs, replace(s, irf_length_s=shorter), x.shape[1])
                why = (f"{derive.DECAY_TIMES:g} decay times of the slowest mode found with "
                       f"{length:g} s ({slowest[0]:.4g} Hz, {100 * slowest[1]:.3g} %)")
                if _keeps_modes(fit, refit):
                    fit, note = refit, why
                else:
                    note += f"; not shortened to {shorter:g} s ({why}): that fit lost modes"
        notes = (f"irf_length_s {fit.settings.irf_length_s:g} s (derived): {note}", *fit.notes)
    estimate = s.estimate_length_s
    if estimate is None and derived and s.estimate_cycles:
        estimate = derive.irf_length_s(s.band_hz[0], s.estimate_cycles)
    if fit.modes and estimate is not None and estimate < fit.settings.irf_length_s:
        why = "" if s.estimate_length_s is not None else \
            f" (derived: {s.estimate_cycles:g} periods of {s.band_hz[0]:.4g} Hz)"
        fit, note = _estimated(fit, sums, start, estimate, why)
        notes = (*notes, note)
    if s.uncertainty_blocks:
        fit = _replicated(fit, sums, start)
    if s.partner_search and fit.modes:
        fit, note = _with_partners(fit, sums, start)
        notes = (*notes, note)
    if s.join_columns:
        fit = replace(fit, modes=_distinct(fit.modes, s))
    return replace(fit, notes=(*notes, *block_notes)), ys


def _pairs(modes: tuple[Mode, ...], others: tuple[Mode, ...], freq_tol: float
           ) -> list[int | None]:
    """For each of ``modes``, its own mode among ``others`` (``derive.estimate_pairs`` within
    each mode's ``derive.pairing_tol``), or None."""
    return derive.estimate_pairs([m.frequency_hz for m in modes],
                                 [m.frequency_hz for m in others],
                                 [derive.pairing_tol(m.damping_ratio, freq_tol) for m in modes])


def _keeps_modes(fit: _Fit, refit: _Fit) -> bool:
    """Whether every mode of ``fit`` has its own mode in ``refit`` (``_pairs``): a shorter
    window is taken only then."""
    return None not in _pairs(fit.modes, refit.modes, fit.settings.freq_tol)


def _estimated(fit: _Fit, sums: CorrelationSums, start: int, length_s: float, why: str
               ) -> tuple[_Fit, str]:
    """``fit`` with each mode that an ERA fit over ``length_s`` s (``_era_fit``) estimates
    taken from that fit, named as before; and a note. A window too short for that fit, or
    impulse responses too degenerate for it, leave the modes as they are and no estimation
    window in the settings (the partner search then uses the IRF window)."""
    s = replace(fit.settings, irf_length_s=length_s)
    try:
        estimates, ps, n_followed = _era_fit(sums, start, fit.fs_hz, s, fit.modes)
    except (InputError, np.linalg.LinAlgError) as unusable:
        return (replace(fit, settings=replace(fit.settings, estimate_length_s=None)),
                f"estimate_length_s {length_s:g} s{why} not used: {unusable}")
    modes = tuple(m if e is None else replace(e, name=m.name)
                  for m, e in zip(fit.modes, estimates))
    taken = sum(e is not None for e in estimates)
    how = f", {n_followed} followed through its poles" if n_followed else ""
    note = (f"estimate_length_s {length_s:g} s{why}: {taken} of {len(modes)} mode(s) from "
            f"this shorter window (ERA, orders {ps.order_min}–{ps.order_max}"
            f"{how})")
    return replace(fit, modes=modes, settings=replace(fit.settings,
                                                      estimate_length_s=length_s)), note


ESTIMATE_BLOCKS = 10
"""The ERA estimation fit runs to model order at least this many times the number of
references, in steps of it (the grid of the polyreference LSCE fit it replaced in 0.7.0, on
which its diagram rules were chosen)…"""
ESTIMATE_ORDER = 60
"""…and with few references to as many steps as reach this model order, both within what
the lags support."""
FOLLOW_DECAY = 0.5
"""A mode with no column of its own in the estimation diagram is followed through that
diagram's poles only when the window spans at least this many of its decay times
1/(ξω): over less the window barely sees the decay, and the damping of left-over poles is
not to be trusted (the shared shear frame's two lightly damped upper modes, 0.2–0.3 decay
times: +28 and +18 % against the SSI consensus, against +10 and −1 % unfollowed)."""


def _era_fit(sums: CorrelationSums, start: int, fs: float, s: OmaSettings,
             detected: tuple[Mode, ...]) -> tuple[list[Mode | None], OmaSettings, int]:
    """The estimate of each ``detected`` mode by ERA (``era.era_poles``) of the impulse
    responses in ``sums`` over ``s.irf_length_s`` from lag ``start``, at orders n_ref · p for
    p = 1 … ``ESTIMATE_BLOCKS`` or more (``ESTIMATE_ORDER``), within what the lags support
    (two data per unknown, ``(n_lags − p) · n_channels ≥ 2 p · n_ref``, as for the
    polyreference fit it replaced, and the Hankel matrix, ``era.supports``), the diagram rules of ``s`` over those orders
    (``_estimates``); replicates when asked. Also the settings of that diagram and how many
    estimates followed poles. Too few orders for a column of ``s.min_stable_poles`` stable
    poles: ``InputError``."""
    n_lags = int(round(s.irf_length_s * fs))
    irf = _window(sums.total(), start, n_lags, s)
    _, n_ch, n_ref = irf.shape
    top = min(derive.supported_order(n_lags, n_ch, n_ref),
              max(ESTIMATE_BLOCKS, -(-ESTIMATE_ORDER // n_ref)))
    while top > 0 and not supports(top * n_ref, n_lags, n_ch, n_ref):
        top -= 1
    if top <= s.min_stable_poles:
        raise InputError(f"{n_lags} lags of {n_ch} channel(s) support ERA orders up to "
                         f"{top * n_ref} ({top} step(s) of {n_ref} reference(s)), too few for "
                         f"a column of {s.min_stable_poles} stable poles")
    ps = replace(s, order_min=n_ref, order_max=top * n_ref, order_step=n_ref)

    def poles_of(responses: np.ndarray) -> list:
        return era_poles(responses, 1.0 / fs, list(ps.orders), s.band_hz, s.max_damping_ratio)
    poles, modes, _ = diagram_of_poles(poles_of(irf), ps)
    estimates, n_followed = _estimates(detected, modes, poles, ps)
    if s.uncertainty_blocks:
        done = iter(with_replicates([e for e in estimates if e is not None], [
            {p.order: p for p in poles_of(block)}
            for block in _replicate_irfs(sums, start, n_lags, s)], ps))
        estimates = [None if e is None else next(done) for e in estimates]
    return estimates, ps, n_followed


def _estimates(detected: tuple[Mode, ...], modes: tuple[Mode, ...], poles: tuple[Pole, ...],
               s: OmaSettings) -> tuple[list[Mode | None], int]:
    """For each ``detected`` mode, its own mode of the estimation diagram (``modes``, its
    ``poles``; ``_pairs``); else, when the window ``s.irf_length_s`` spans ``FOLLOW_DECAY``
    of its decay times, the mode of the poles that follow it (``stabilisation.followed``,
    as a replicate follows its mode) among those not in the column of another detected
    mode's estimate (a column that two close modes share, or that no detected mode pairs
    with, is free); else None. And how many were followed."""
    pairs = _pairs(detected, modes, s.freq_tol)
    out = [None if k is None else modes[k] for k in pairs]
    todo = [i for i, (m, k) in enumerate(zip(detected, pairs)) if k is None and
            s.irf_length_s * m.damping_ratio * 2 * np.pi * m.frequency_hz >= FOLLOW_DECAY]
    if not todo:
        return out, 0
    columns = {id(p) for k in pairs if k is not None for p in modes[k].poles}
    free = [p for p in poles if id(p) not in columns]
    follow = followed([detected[i] for i in todo], free,
                      [derive.pairing_tol(detected[i].damping_ratio, s.freq_tol) for i in todo],
                      MATCH_MAC, s.min_stable_poles)
    for i, mode in zip(todo, follow):
        out[i] = mode
    return out, sum(m is not None for m in follow)


def _window(correlations: np.ndarray, start: int, n_lags: int, s: OmaSettings) -> np.ndarray:
    """The impulse responses LSCE fits: ``n_lags`` lags of ``correlations`` from ``start``,
    of the response channels of ``s``."""
    responses = list(s.responses) if s.responses is not None else slice(None)
    return correlations[start:start + n_lags][:, responses]


def _with_partners(fit: _Fit, sums: CorrelationSums, start: int) -> tuple[_Fit, str]:
    """``fit`` with the modes its modes hid (``oma.partners``) in its core (a sub-band's
    ``energy_floor_hz``, widened by ``partners.BAND``), searched in the impulse responses of
    its estimation window (of its IRF window when it has none), with their replicates when
    ``fit`` has them; and a note."""
    s = fit.settings
    length = min(s.irf_length_s, s.estimate_length_s or s.irf_length_s)
    irf = _window(sums.total(), start, int(round(length * fit.fs_hz)), s)
    band = partners.search_band(s.energy_floor_hz or s.band_hz, s.band_hz)
    why = partners.why_not(irf.shape, fit.modes, s, band)
    if why is not None:
        return fit, f"partner search not run over {length:g} s: {why}"
    replicates = (lambda: list(_replicate_irfs(sums, start, irf.shape[0], s))
                  ) if s.uncertainty_blocks else None
    found = partners.search(irf, fit.fs_hz, fit.modes, s, band, replicates)
    if not found:
        return fit, f"partner search over {length:g} s: no mode hidden by another"
    modes = tuple(sorted((*fit.modes, *found), key=lambda m: m.frequency_hz))
    return replace(fit, modes=modes), (
        f"partner search over {length:g} s: " + "; ".join(
            f"{p.frequency_hz:.4g} Hz ({100 * p.damping_ratio:.3g} %) found with the "
            f"{p.beside_hz:.4g} Hz mode's shape projected out" for p in found))


def _replicated(fit: _Fit, sums: CorrelationSums, start: int) -> _Fit:
    """``fit`` with the jackknife replicates, over its own window and orders, of each mode
    that has none yet (the estimation fit brings those of the modes it gives): computed once,
    for the fit that is kept."""
    todo = tuple(m for m in fit.modes if m.replicates is None)
    if not todo:
        return fit
    s = fit.settings
    irfs = _replicate_irfs(sums, start, int(round(s.irf_length_s * fit.fs_hz)), s)
    done = iter(with_replicates(todo, replicate_poles(irfs, fit.fs_hz, s), s))
    return replace(fit, modes=tuple(next(done) if m.replicates is None else m
                                    for m in fit.modes))


def _replicate_irfs(sums: CorrelationSums, start: int, n_lags: int, s: OmaSettings
                    ) -> Iterator[np.ndarray]:
    """The impulse responses of each delete-one-block jackknife replicate (``_window``)."""
    return (_window(sums.without(b), start, n_lags, s) for b in range(sums.blocks))


def _spectrum(y: list[np.ndarray], fs: float, band_hz: tuple[float, float]
              ) -> tuple[np.ndarray, np.ndarray]:
    """The diagram's background spectrum, ``SPECTRUM_LINES`` lines across ``band_hz``."""
    resolution_hz = (band_hz[1] - band_hz[0]) / SPECTRUM_LINES
    return first_singular_value(y, fs, int(round(fs / resolution_hz)))


def _sub_fits(x: np.ndarray, fs_hz: float, s: OmaSettings, subs: tuple[SubBand, ...],
              segments: tuple[tuple[int, int], ...]
              ) -> tuple[list[_Fit], tuple[np.ndarray, np.ndarray], tuple[SubBand, ...]]:
    """Each sub-band fitted with its own window, orders and decimation, one after the other
    (one decimated record in memory at a time); the targets go to the sub-band whose core
    holds their band's centre. A whole record is detrended once for all of them. Returns the
    fits, the background spectrum of the whole band (from the highest sub-band's data) and
    the sub-bands resolved."""
    whole = segments == ((0, x.shape[0]),)
    if whole:
        x = detrend(x)
    fits, resolved = [], []
    for sub in subs:
        targets = tuple(t for t in s.targets
                        if sub.core_hz[0] <= (t.low_hz + t.high_hz) / 2 <= sub.core_hz[1])
        fit, y = _fit(x, fs_hz, replace(s, band_hz=sub.band_hz, irf_length_s=sub.irf_length_s,
                                        order_max=sub.order_max,
                                        estimate_length_s=sub.estimate_length_s,
                                        energy_floor_hz=sub.core_hz, targets=targets,
                                        sub_bands=None), segments, whole)
        if sub is subs[-1]:
            spectrum = _spectrum(y, fit.fs_hz, s.band_hz)
        del y
        fits.append(fit)
        resolved.append(replace(sub, irf_length_s=fit.settings.irf_length_s,
                                order_max=fit.settings.order_max,
                                estimate_length_s=fit.settings.estimate_length_s))
    return fits, spectrum, tuple(resolved)


def _merged(fits: list[_Fit], subs: tuple[SubBand, ...], s: OmaSettings
            ) -> tuple[tuple[Pole, ...], tuple[Mode, ...], tuple[Missing, ...]]:
    """The poles and modes of each sub-band's core, every named mode (wherever it lies), and
    no unnamed mode within ``s.freq_tol`` of a named one; with ``join_columns`` the modes
    also ``_distinct`` across the fits: the two fits that overlap at a core edge can each
    keep a mode near it, once on either side."""
    named = [m for f in fits for m in f.modes if m.name is not None]
    modes = named + [m for fit, sub in zip(fits, subs) for m in fit.modes
                     if m.name is None and sub.core_hz[0] <= m.frequency_hz <= sub.core_hz[1]
                     and all(abs(m.frequency_hz / n.frequency_hz - 1) > s.freq_tol
                             for n in named)]
    poles = tuple(p for fit, sub in zip(fits, subs) for p in fit.poles
                  if sub.core_hz[0] <= p.frequency_hz <= sub.core_hz[1])
    missing = tuple(m for f in fits for m in f.missing)
    if s.join_columns:
        return poles, _distinct(modes, s), missing
    return poles, tuple(sorted(modes, key=lambda m: m.frequency_hz)), missing


def _distinct(modes: Sequence[Mode], s: OmaSettings) -> tuple[Mode, ...]:
    """``modes`` by frequency, without each unnamed one that is one mode with a named one or
    with one of a larger column (more poles): ``stabilisation.one_per_band``, named modes
    first and never dropped. The estimation fit's values can make two modes of a diagram
    one, and two fits one mode."""
    ranked = sorted(modes, key=lambda m: (m.name is None, -m.n_poles))
    kept = [m for m, k in zip(ranked, one_per_band(list(ranked), s))
            if m.name is not None or k is not None]
    return tuple(sorted(kept, key=lambda m: m.frequency_hz))


def identify(data, fs_hz: float, band: tuple[float, float] | None = None,
             settings: OmaSettings | None = None,
             segments: Sequence[tuple[int, int]] | None = None, **overrides) -> Identification:
    """Modes of ``data`` (n_samples, n_channels), sampled at ``fs_hz`` Hz, inside ``band``
    (Hz; default ``settings.band_hz``), by NExT or random decrement and multi-channel LSCE
    over the stabilisation diagram; with ``uncertainty_blocks`` the jackknife replicates of
    every mode. ``segments``: the ``(start, stop)`` sample ranges of ``data`` to use (default
    the whole record), each detrended and decimated on its own, their correlation functions
    pooled and never taken across a join; the jackknife blocks are cut from them laid end to
    end. ``overrides`` replace fields of ``settings``. Settings left ``None`` follow the
    data (``oma.derive``); a band wider than ``sub_band_ratio`` with a derived window is
    fitted in overlapping sub-bands and merged, and each fit is searched for modes its modes
    hid (``partner_search``, ``oma.partners``). ``Identification.settings`` holds every value
    used, ``notes`` how each derived one was found."""
    s = _settings(settings, band, overrides)
    x = np.asarray(data)
    if not np.issubdtype(x.dtype, np.floating):
        x = x.astype(float)
    spans = ((0, x.shape[0] if x.ndim else 0),) if segments is None or x.ndim != 2 else tuple(
        (int(a), int(b)) for a, b in segments)
    _check(x, fs_hz, s, spans)
    try:
        return _identified(x, fs_hz, s, spans)
    except np.linalg.LinAlgError as exc:   # no input found that reaches it: a clear line anyway
        raise InconclusiveError(f"no identification: a numerical step of the fit failed ({exc}); "
                                "the impulse responses are degenerate (channels that copy one "
                                "another, constant or clipped signals?)") from exc


def _identified(x: np.ndarray, fs_hz: float, s: OmaSettings,
                spans: tuple[tuple[int, int], ...]) -> Identification:
    """``identify`` of checked data and settings."""
    joining = ()
    derived_names = derive.derived(s)
    if s.join_columns is None:
        s = replace(s, join_columns="irf_length_s" in derived_names)
        if s.join_columns:
            joining = ("join_columns on (derived: an IRF window is derived): pieces of one "
                       "column joined, one mode per half-power band and shape",)
    if s.partner_search is None:
        s = replace(s, partner_search=s.join_columns)
        if s.partner_search:
            joining = (*joining, "partner_search on (derived: as join_columns): modes hidden "
                       "by the modes found are looked for with each one's shape projected out "
                       "in turn")
    subs = s.sub_bands
    if "sub_bands" in derived_names:
        split = derive.split_band(s.band_hz, s.sub_band_ratio)
        if split is not None:     # each sub-band keeps the orders and window asked for
            subs = tuple(replace(b, order_max=s.order_max,
                                 estimate_length_s=s.estimate_length_s) for b in split)
    if subs is None:
        fit, y = _fit(x, fs_hz, s, spans)
        poles, modes, missing, s, fs, notes = (fit.poles, fit.modes, fit.missing, fit.settings,
                                               fit.fs_hz, fit.notes)
        spectrum = _spectrum(y, fs, s.band_hz)
        orders = tuple(s.orders)
    else:
        fits, spectrum, subs = _sub_fits(x, fs_hz, s, subs, spans)
        poles, modes, missing = _merged(fits, subs, s)
        s, fs = replace(s, sub_bands=subs), fits[-1].fs_hz
        notes = tuple(f"sub-band {sub.band_hz[0]:.3g}–{sub.band_hz[1]:.3g} Hz (modes kept in "
                      f"{sub.core_hz[0]:.3g}–{sub.core_hz[1]:.3g} Hz) at {f.fs_hz:.4g} Hz: "
                      + "; ".join(f.notes) for sub, f in zip(subs, fits))
        orders = tuple(sorted({n for f in fits for n in f.settings.orders}))
    return Identification(modes, missing, Diagram(poles, orders, *spectrum), s, fs,
                          (*notes, *joining), None if modes else no_mode_reason(poles, s),
                          derived_names)
