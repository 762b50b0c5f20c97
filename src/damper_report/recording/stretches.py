"""Steady stretches of a recording, from its speed: where the car runs at a steady speed
for long enough, and what every other part of the record is (stopped, too slow,
accelerating, braking, steady too briefly).

The record is cut greedily, from its start, into the longest pieces whose speed stays within
± ``speed_tolerance_kmh`` of the piece's middle speed (the range max − min at most twice the
tolerance), on a grid of ``GRID_S``, less the grid steps at either end further than the
tolerance from the piece's median speed (the ends of the ramps into and out of it); a piece
of at least ``min_duration_s`` whose slowest sample is at least ``min_speed_kmh`` is a steady
stretch. Consecutive other pieces of the same
kind are merged (but not the pieces steady too briefly). A recording without a speed channel is one stretch (a constant-speed trip).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import InputError

GRID_S = 0.1
"""Resolution of the stretch ends (s): the speed is taken as its min and max over this."""
STOPPED_KMH = 1.0
"""A piece whose mean speed is below this (km/h) is a stop."""
RAMP_KMH_S = 1.0
"""A piece too short to be steady whose speed changes faster than this (km/h per s, about
0.3 m/s²) on average is accelerating or braking."""
REASONS = ("stopped", "slow", "accelerating", "braking", "short", "excitation")
"""Why a stretch is not used: a stop; below ``min_speed_kmh``; accelerating or braking
(``RAMP_KMH_S``); steady for less than ``min_duration_s``; no mode excited at its speed
(the analysis decides that, see ``analysis``)."""


@dataclass(frozen=True)
class StretchSettings:
    """What a steady stretch is (the rule file's ``stretches``)."""

    min_speed_kmh: float = 20.0
    speed_tolerance_kmh: float = 5.0
    min_duration_s: float = 20.0


@dataclass(frozen=True)
class Stretch:
    """A part of the record: samples ``start``–``stop`` (start s, length s), its speed
    (km/h: mean, min, max; None when unknown) and why it is not used (None: used; see
    ``REASONS``), with the modes its speed hardly excites (``weak``): not identified from it
    (``excitation``: none is)."""

    start: int
    stop: int
    start_s: float
    duration_s: float
    mean_speed_kmh: float | None
    min_speed_kmh: float | None
    max_speed_kmh: float | None
    reason: str | None = None
    weak: tuple[str, ...] = ()

    @property
    def used(self) -> bool:
        return self.reason is None


def whole_record(n_samples: int, fs_hz: float, speed_kmh: float | None) -> tuple[Stretch, ...]:
    """A constant-speed trip: the whole record is one stretch at ``speed_kmh`` (or unknown)."""
    return (Stretch(0, n_samples, 0.0, n_samples / fs_hz, speed_kmh, speed_kmh, speed_kmh),)


def stretches(speed_kmh: np.ndarray, fs_hz: float, settings: StretchSettings
              ) -> tuple[Stretch, ...]:
    """The record cut into stretches by its speed (km/h per sample); the steady ones have
    ``reason`` None, every other piece its kind (see the module)."""
    step = max(1, int(round(GRID_S * fs_hz)))
    starts = np.arange(0, speed_kmh.size, step)
    low = np.minimum.reduceat(speed_kmh, starts).astype(float)
    high = np.maximum.reduceat(speed_kmh, starts).astype(float)
    tol = settings.speed_tolerance_kmh
    edges = np.append(starts, speed_kmh.size)
    pieces, i = [], 0
    while i < starts.size:
        lo, hi, j = low[i], high[i], i + 1
        while j < starts.size and max(hi, high[j]) - min(lo, low[j]) <= 2 * tol:
            lo, hi, j = min(lo, low[j]), max(hi, high[j]), j + 1
        # a steady piece loses the ends of the ramps into and out of it: every grid step
        # kept lies within the tolerance of the piece's median speed
        middle = float(np.median(speed_kmh[edges[i]:edges[j]]))
        inside = np.flatnonzero((low[i:j] >= middle - tol) & (high[i:j] <= middle + tol))
        core = (i + inside[0], i + inside[-1] + 1) if inside.size else (i, j)
        for a, b in ((i, core[0]), core, (core[1], j)):
            if a < b:
                pieces.append(_piece(speed_kmh, int(edges[a]), int(edges[b]), fs_hz, settings))
        i = j
    return _merged(pieces, fs_hz)


def _piece(speed: np.ndarray, start: int, stop: int, fs_hz: float,
           settings: StretchSettings) -> Stretch:
    part = speed[start:stop].astype(np.float64)
    mean, low, high = float(part.mean()), float(part.min()), float(part.max())
    duration = (stop - start) / fs_hz
    if mean < STOPPED_KMH:
        reason = "stopped"
    elif low < settings.min_speed_kmh:
        reason = "slow"
    elif duration >= settings.min_duration_s:
        reason = None
    else:
        rate = float(part[-1] - part[0]) / duration
        reason = ("accelerating" if rate >= RAMP_KMH_S else
                  "braking" if rate <= -RAMP_KMH_S else "short")
    return Stretch(start, stop, start / fs_hz, duration, mean, low, high, reason)


def _merged(pieces: list[Stretch], fs_hz: float) -> tuple[Stretch, ...]:
    """Consecutive pieces of the same kind as one (speeds weighted by length); steady ones,
    and those steady too briefly, stay apart."""
    out: list[Stretch] = []
    for p in pieces:
        last = out[-1] if out else None
        if last is None or p.reason in (None, "short") or last.reason != p.reason:
            out.append(p)
            continue
        n0, n1 = last.stop - last.start, p.stop - p.start
        out[-1] = Stretch(last.start, p.stop, last.start_s, (p.stop - last.start) / fs_hz,
                          (last.mean_speed_kmh * n0 + p.mean_speed_kmh * n1) / (n0 + n1),
                          min(last.min_speed_kmh, p.min_speed_kmh),
                          max(last.max_speed_kmh, p.max_speed_kmh), p.reason)
    return tuple(out)


def check_steady(found: tuple[Stretch, ...], settings: StretchSettings, least_s: float,
                 where: str) -> tuple[Stretch, ...]:
    """The steady stretches of ``found``; InputError when there is none, saying what the
    longest steady running was, or when together they are shorter than ``least_s`` (s)."""
    steady = tuple(s for s in found if s.used)
    tol, slow = settings.speed_tolerance_kmh, settings.min_speed_kmh
    if not steady:
        top = max(s.max_speed_kmh for s in found)
        short = [s for s in found if s.reason == "short"]
        if short:
            longest = max(short, key=lambda s: s.duration_s)
            found_text = (f"the longest is {longest.duration_s:.1f} s (from "
                          f"{longest.start_s:.1f} s, at {longest.mean_speed_kmh:.0f} km/h)")
        elif top >= slow:
            found_text = f"above {slow:g} km/h the car only accelerates or brakes"
        else:
            found_text = f"the speed never reaches {slow:g} km/h (highest {top:.1f} km/h)"
        raise InputError(
            f"{where}: no steady stretch of at least {settings.min_duration_s:g} s with the "
            f"speed within ±{tol:g} km/h above {slow:g} km/h (rule file: stretches): "
            f"{found_text}")
    total = sum(s.duration_s for s in steady)
    if total < least_s:
        raise InputError(f"{where}: the {len(steady)} steady stretch(es) last {total:.1f} s in "
                         f"all; at least {least_s:g} s is needed (recording.min_duration_s)")
    return steady
