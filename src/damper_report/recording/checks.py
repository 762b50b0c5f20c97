"""Checks of a loaded recording: time base and sample rate, gaps, duration, flat and clipped
channels."""

from __future__ import annotations

import numpy as np

from ..errors import InputError
from .columns import _Column, _not_found, _numbers
from .tables import _Table
from .values import TIME_STEP_TOLERANCE, LoadSettings, Recording


def _sample_rate(table: _Table, time: _Column | None, fs_meta: float | None, name: str) -> float:
    """Sample rate (Hz) from the time column, checked against the metadata when both exist."""
    if time is None:
        if fs_meta is None:
            raise _not_found(table, name, "time, s; or give sample_rate_hz in the metadata")
        return fs_meta
    if time.unit and time.unit.strip().casefold() not in ("s", "sec"):
        raise InputError(f"{table.where}: time column '{time.name}' in '{time.unit}'; expected s")
    t = _numbers(table, time)
    if np.isnan(t).any():
        row = table.rows[np.flatnonzero(np.isnan(t))[0]]
        raise InputError(f"{table.where}: column '{time.name}', row {row}: time is empty")
    if t.size < 2:
        raise InputError(f"{table.where}: only {t.size} sample; cannot tell the sample rate")
    step = np.diff(t)
    back = np.flatnonzero(step <= 0)
    if back.size:
        i = back[0]
        raise InputError(
            f"{table.where}: column '{time.name}', row {table.rows[i + 1]}: time {t[i + 1]:g} s"
            f" does not increase (previous row {t[i]:g} s)"
        )
    mean_step = (t[-1] - t[0]) / (t.size - 1)
    off = np.flatnonzero(np.abs(step - mean_step) > TIME_STEP_TOLERANCE * mean_step)
    if off.size:
        i = off[0]
        raise InputError(
            f"{table.where}: column '{time.name}', row {table.rows[i + 1]}: irregular time step"
            f" {step[i]:.6g} s; expected {mean_step:.6g} s ± {TIME_STEP_TOLERANCE:.0%}"
            " (missing or repeated samples?)"
        )
    fs = 1.0 / mean_step
    if fs_meta is not None:
        if abs(fs - fs_meta) > TIME_STEP_TOLERANCE * fs_meta:
            raise InputError(
                f"{table.where}: time column gives {fs:.6g} Hz but metadata sample_rate_hz is"
                f" {fs_meta:g} Hz"
            )
        return fs_meta
    return fs


def _fill_gaps(
    table: _Table, column: _Column, x: np.ndarray, fs: float, max_gap_s: float
) -> np.ndarray:
    """Linearly interpolate NaN runs up to ``max_gap_s`` (s) inside the record; reject others."""
    missing = np.isnan(x)
    if not missing.any():
        return x
    where = f"{table.where}: column '{column.name}'"
    if missing.all():
        raise InputError(f"{where}: no values")
    edges = np.diff(np.concatenate(([0], missing.astype(np.int8), [0])))
    starts, ends = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)
    for start, end in zip(starts, ends):
        first, last = table.rows[start], table.rows[end - 1]
        rows = f"row {first}" if first == last else f"rows {first}–{last}"
        if start == 0 or end == x.size:
            raise InputError(f"{where}, {rows}: empty cells at the start or end of the record")
        gap_s = (end - start) / fs
        if gap_s > max_gap_s:
            raise InputError(
                f"{where}, {rows}: gap of {end - start} empty cells ({gap_s:.3g} s); gaps up to"
                f" {max_gap_s:g} s are interpolated"
            )
    filled = x.copy()
    filled[missing] = np.interp(np.flatnonzero(missing), np.flatnonzero(~missing), x[~missing])
    return filled


def _check(recording: Recording, where: str, settings: LoadSettings) -> None:
    """Sample rate, length, flat and clipped channels."""
    needed_fs = settings.min_fs_factor * settings.band_hz[1]
    if recording.fs_hz < needed_fs:
        raise InputError(
            f"{where}: sample rate {recording.fs_hz:g} Hz is too low for the band up to"
            f" {settings.band_hz[1]:g} Hz; at least {needed_fs:g} Hz is needed"
        )
    if recording.duration_s < settings.min_duration_s:
        raise InputError(
            f"{where}: record is {recording.duration_s:.1f} s long; at least"
            f" {settings.min_duration_s:g} s is needed"
        )
    x = recording.data
    std = x.std(axis=0)
    at_max = (x == x.max(axis=0)).mean(axis=0)
    at_min = (x == x.min(axis=0)).mean(axis=0)
    for j, name in enumerate(recording.channels):
        if std[j] < settings.flat_std:
            raise InputError(
                f"{where}: column '{name}' is flat (standard deviation {std[j]:.3g} m/s²):"
                " sensor dead or disconnected?"
            )
        clipped = max(at_max[j], at_min[j])
        if clipped > settings.clip_fraction:
            raise InputError(
                f"{where}: column '{name}' is clipped: {clipped:.1%} of the samples sit at its"
                f" extreme value (at most {settings.clip_fraction:.1%} allowed); sensor range"
                " too small?"
            )
