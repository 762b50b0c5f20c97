"""Geometric (wheelbase) filtering of the track input to the car-body modes.

The four wheelsets meet the same vertical profile with time delays, so at speed V the input to
a car-body mode at frequency f is scaled by (half bogie distance l, half wheelbase a)

* bounce (``in_phase``):      |cos(π f 2l/V)| · |cos(π f 2a/V)|
* pitch  (``out_of_phase``):  |sin(π f 2l/V)| · |cos(π f 2a/V)|

A factor near 0 means the mode is hardly excited at that speed: OMA windows there are unreliable.
"""

from __future__ import annotations

import numpy as np

from damper_report.errors import InputError
from damper_report.oma.values import ShapeRule


def filter_factor(
    shape: ShapeRule,
    frequency_hz: float,
    speed_kmh: float,
    half_distance_m: float,
    half_wheelbase_m: float,
) -> float:
    """Geometric filter factor (0–1) of a car-body mode of ``shape`` at ``frequency_hz`` (Hz)
    for a run at ``speed_kmh`` (km/h), bogie centres ±``half_distance_m`` (m) from the car
    centre and axles ±``half_wheelbase_m`` (m) from each bogie centre."""
    if not (np.isfinite(speed_kmh) and speed_kmh > 0):
        raise InputError(f"speed must be a positive number of km/h, got {speed_kmh}")
    if shape not in ("in_phase", "out_of_phase"):
        raise InputError(f"mode shape {shape!r}: expected 'in_phase' or 'out_of_phase'")
    v = speed_kmh / 3.6
    bogies = np.pi * frequency_hz * 2 * half_distance_m / v
    axles = abs(np.cos(np.pi * frequency_hz * 2 * half_wheelbase_m / v))
    car = abs(np.cos(bogies)) if shape == "in_phase" else abs(np.sin(bogies))
    return float(car * axles)


def effective_factor(factors: list[float], weights: list[float]) -> float:
    """The geometric-filter factor of correlation functions pooled over stretches run at
    different speeds: the r.m.s. of each stretch's factor weighted by its length (a mode's
    share of the pooled correlation goes with the square of its input); one stretch: its
    factor."""
    if len(factors) == 1:
        return float(factors[0])
    f, w = np.asarray(factors, dtype=float), np.asarray(weights, dtype=float)
    return float(np.sqrt(np.sum(w * f**2) / np.sum(w)))
