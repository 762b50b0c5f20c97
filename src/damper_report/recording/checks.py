"""Checks of a loaded recording: time base and sample rate, gaps, plausible values, duration,
flat and clipped channels. Long arrays are checked in chunks, so that no check needs a copy of
a whole column."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ..errors import InputError
from .cells import Time
from .columns import _Column
from .values import TIME_STEP_TOLERANCE, LoadSettings, Recording

_CHUNK = 1 << 20
"""Samples per chunk of a chunked check."""
Rows = Callable[[int], int]
"""Data row index (0-based) → the row or line number the user sees."""


def _first(x: np.ndarray, test: Callable[[np.ndarray], np.ndarray]) -> int | None:
    """The first index where ``test`` holds for ``x``, or None; computed chunk by chunk."""
    for lo in range(0, x.size, _CHUNK):
        found = np.flatnonzero(test(x[lo:lo + _CHUNK]))
        if found.size:
            return lo + int(found[0])
    return None


def _sample_rate(where: str, time: _Column | None, t: Time | None, row: Rows,
                 fs_meta: float | None, name: str, not_found: Callable[[], InputError]) -> float:
    """Sample rate (Hz) from the time column (s), checked against the metadata when both
    exist."""
    if time is None:
        if fs_meta is None:
            raise not_found()
        return fs_meta
    if time.unit and time.unit.strip().casefold() not in ("s", "sec"):
        raise InputError(f"{where}: time column '{time.name}' in '{time.unit}'; expected s")
    if t.empty is not None:
        raise InputError(f"{where}: column '{time.name}', row {row(t.empty)}: time is empty")
    if t.size < 2:
        raise InputError(f"{where}: only {t.size} sample; cannot tell the sample rate")
    if t.back is not None:
        i, previous, current = t.back
        raise InputError(
            f"{where}: column '{time.name}', row {row(i)}: time {current:g} s"
            f" does not increase (previous row {previous:g} s)"
        )
    mean_step = (t.last - t.first) / (t.size - 1)
    i = _first(t.steps, lambda s: np.abs(s - mean_step) > TIME_STEP_TOLERANCE * mean_step)
    if i is not None:
        raise InputError(
            f"{where}: column '{time.name}', row {row(i + 1)}: irregular time step"
            f" {float(t.steps[i]):.6g} s; expected {mean_step:.6g} s ± {TIME_STEP_TOLERANCE:.0%}"
            " (missing or repeated samples?)"
        )
    fs = 1.0 / mean_step
    if fs_meta is not None:
        if abs(fs - fs_meta) > TIME_STEP_TOLERANCE * fs_meta:
            raise InputError(
                f"{where}: time column gives {fs:.6g} Hz but metadata sample_rate_hz is"
                f" {fs_meta:g} Hz"
            )
        return fs_meta
    return fs


def _fill_gaps(where: str, x: np.ndarray, row: Rows, fs: float, max_gap_s: float) -> str | None:
    """Linearly interpolate, in place, NaN runs (empty cells) up to ``max_gap_s`` (s) inside
    the record; reject others. ``where`` names the file and column. Returns what was
    interpolated (how many cells, from which row), None when nothing was."""
    if _first(x, np.isnan) is None:
        return None
    missing = np.isnan(x)
    if missing.all():
        raise InputError(f"{where}: no values")
    edges = np.diff(np.concatenate(([0], missing.astype(np.int8), [0])))
    starts, ends = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)
    for start, end in zip(starts, ends):
        if start == 0 or end == x.size or (end - start) / fs > max_gap_s:
            first, last = row(int(start)), row(int(end) - 1)
            rows = f"row {first}" if first == last else f"rows {first}–{last}"
            if start == 0 or end == x.size:
                raise InputError(f"{where}, {rows}: empty cells at the start or end of the record")
            raise InputError(
                f"{where}, {rows}: gap of {end - start} empty cells ({(end - start) / fs:.3g} s);"
                f" gaps up to {max_gap_s:g} s are interpolated"
            )
    x[missing] = np.interp(np.flatnonzero(missing), np.flatnonzero(~missing), x[~missing])
    count, first = int(np.count_nonzero(missing)), row(int(starts[0]))
    if count == 1:
        return f"1 empty cell interpolated linearly (row {first})"
    return f"{count} empty cells interpolated linearly (the first at row {first})"


def _check_range(where: str, x: np.ndarray, row: Rows, limit: float) -> None:
    """InputError at the first sample beyond ± ``limit`` (m/s²)."""
    i = _first(x, lambda part: np.abs(part) > limit)
    if i is not None:
        raise InputError(f"{where}, row {row(i)}: {float(x[i]):.6g} m/s² is beyond the plausible "
                         f"range ±{limit:g} m/s² (rule file: recording.max_abs_m_s2)")


def _std(x: np.ndarray) -> float:
    """Standard deviation of ``x``, accumulated in float64 chunk by chunk."""
    mean = sum(float(np.sum(x[lo:lo + _CHUNK], dtype=np.float64))
               for lo in range(0, x.size, _CHUNK)) / x.size
    square = sum(float(np.sum((x[lo:lo + _CHUNK].astype(np.float64) - mean) ** 2))
                 for lo in range(0, x.size, _CHUNK))
    return (square / x.size) ** 0.5


def _check(recording: Recording, where: str, settings: LoadSettings) -> None:
    """Sample rate, length, flat and clipped channels."""
    needed_fs = settings.min_fs_factor * settings.band_hz[1]
    if recording.fs_hz < needed_fs * (1 - 1e-6):   # a rate from time stamps: 11.999999 is 12
        raise InputError(
            f"{where}: sample rate {recording.fs_hz:g} Hz is too low for the band up to"
            f" {settings.band_hz[1]:g} Hz; at least {needed_fs:g} Hz is needed"
        )
    if recording.duration_s < settings.min_duration_s:
        raise InputError(
            f"{where}: record is {recording.duration_s:.1f} s long; at least"
            f" {settings.min_duration_s:g} s is needed"
        )
    for j, name in enumerate(recording.channels):
        x = recording.data[:, j]
        std = _std(x)
        if std < settings.flat_std:
            raise InputError(
                f"{where}: column '{name}' is flat (standard deviation {std:.3g} m/s²):"
                " sensor dead or disconnected?"
            )
        clipped = max(np.count_nonzero(x == x.max()), np.count_nonzero(x == x.min())) / x.size
        if clipped > settings.clip_fraction:
            raise InputError(
                f"{where}: column '{name}' is clipped: {clipped:.1%} of the samples sit at its"
                f" extreme value (at most {settings.clip_fraction:.1%} allowed); sensor range"
                " too small?"
            )
