"""The vehicle speed of a recording from its speed column (km/h or m/s, by the column's unit
label) or from a distance (odometer) column differentiated: one value per sample, in km/h.

The sign of a speed (direction of travel) is dropped: the analysis needs how fast the car
runs, not which way.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ..errors import InputError, excerpt

MOTION_ROLES = ("speed", "distance")
"""Roles of the columns that give the vehicle's motion rather than a signal."""
MAX_SPEED_KMH = 500.0
"""Largest plausible speed (km/h); a sample beyond it is refused with its row."""
DISTANCE_WINDOW_S = 1.0
"""A distance column is differentiated over this window (s), centred: an odometer counts in
steps (pulses, centimetres), which a sample-to-sample difference would turn into noise."""
_SPEED_UNITS = {"km/h": 1.0, "kmh": 1.0, "kph": 1.0, "km/hr": 1.0, "km·h-1": 1.0,
                "km/h.": 1.0, "m/s": 3.6, "ms-1": 3.6, "m·s-1": 3.6, "mps": 3.6}
_DISTANCE_UNITS = {"m": 1.0, "km": 1000.0}
DEFAULT_UNITS = {"speed": "km/h", "distance": "m"}
"""Unit of a speed or distance column without a unit label."""


def unit_factor(role: str, unit: str | None, where: str) -> float:
    """Factor to km/h (speed) or m (distance) of a column's unit label (None: the default
    of ``DEFAULT_UNITS``); InputError for a unit that is neither."""
    table = _SPEED_UNITS if role == "speed" else _DISTANCE_UNITS
    if unit is None or not unit.strip():
        return table[DEFAULT_UNITS[role]]
    factor = table.get(unit.strip().replace(" ", "").casefold())
    if factor is None:
        expected = "km/h or m/s" if role == "speed" else "m or km"
        raise InputError(f"{where}: unknown {role} unit {excerpt(unit)}; expected {expected}")
    return factor


def speed_kmh(role: str, values: np.ndarray, factor: float, fs_hz: float, where: str,
              row: Callable[[int], int]) -> np.ndarray:
    """Speed (km/h, float32, one per sample) from a speed or distance column in its file
    units (``factor`` to km/h or m), checked against ``MAX_SPEED_KMH``."""
    x = np.asarray(values, dtype=np.float64) * factor
    x = from_distance(x, fs_hz) if role == "distance" else np.abs(x)
    beyond = np.flatnonzero(x > MAX_SPEED_KMH)
    if beyond.size:
        i = int(beyond[0])
        what = "speed" if role == "speed" else "speed from the distance column"
        raise InputError(f"{where}, row {row(i)}: {what} {x[i]:.1f} km/h is beyond the "
                         f"plausible {MAX_SPEED_KMH:g} km/h (wrong unit label?)")
    return x.astype(np.float32)


def from_distance(distance_m: np.ndarray, fs_hz: float) -> np.ndarray:
    """Speed (km/h) from a distance (m) sampled at ``fs_hz``: the centred difference over
    ``DISTANCE_WINDOW_S``, one-sided within half a window of either end."""
    d = np.asarray(distance_m, dtype=np.float64)
    h = min(max(1, int(round(DISTANCE_WINDOW_S * fs_hz / 2))), max((d.size - 1) // 2, 1))
    if d.size < 2:
        return np.zeros(d.size)
    v = np.empty(d.size)
    if d.size > 2 * h:
        v[h:-h] = (d[2 * h:] - d[:-2 * h]) * fs_hz / (2 * h)
        v[:h], v[-h:] = v[h], v[-h - 1]
    else:
        v[:] = (d[-1] - d[0]) * fs_hz / (d.size - 1)
    return np.abs(v) * 3.6
