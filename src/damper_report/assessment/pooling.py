"""The modal parameters of several trips of one car pooled into one measurement.

Over a month the dampers barely change, so the trips measure the same modal parameters with
independent identification errors: their likelihoods multiply, which for normal errors is
the inverse-variance weighted mean x̄ = Σ wᵢxᵢ / Σ wᵢ, wᵢ = 1/σᵢ², with σ(x̄) = 1/√Σ wᵢ. The
models' scatter is *not* pooled — it is the same for every trip of a car — so pooling the
parameters first and assessing once (``hypotheses.assess``) keeps it whole, where multiplying
the trips' ε likelihoods would shrink it as 1/√n.

The trips must agree: χ² = Σ wᵢ (xᵢ − x̄)² with n − 1 degrees of freedom. When χ²/(n − 1) > 1
σ(x̄) is scaled by the Birge ratio √(χ²/(n − 1)); when its p-value is below
``DISAGREE_P`` a warning says that the car changed during the month (a repair, a failure) or
that a trip is faulty. A parameter whose σ is unknown on some trip is the plain mean, σ unknown.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
from scipy.special import gammaincc

from .hypotheses import ModalValues

DISAGREE_P = 0.001
"""p-value of the trips' χ² below which they are said to disagree."""
FIELDS = (("frequency_hz", "frequency_sigma_hz", "frequency (Hz)"),
          ("damping_ratio", "damping_sigma", "damping ratio"),
          ("ratio", "ratio_sigma", "amplitude ratio"))


@dataclass(frozen=True)
class Pooled:
    """The pooled modal values (mode → ModalValues), the number of trips each mode came
    from, and warnings about trips that disagree."""

    values: dict[str, ModalValues]
    trips: dict[str, int]
    warnings: tuple[str, ...]


def _pool(x: np.ndarray, sigma: np.ndarray, what: str) -> tuple[float, float | None, str | None]:
    """Weighted mean, its (Birge-scaled) σ and a warning when the values disagree."""
    if np.any(~np.isfinite(sigma)) or np.any(sigma <= 0):
        return float(x.mean()), None, None
    w = 1.0 / sigma ** 2
    mean = float(np.sum(w * x) / np.sum(w))
    sd = 1.0 / math.sqrt(float(np.sum(w)))
    dof = x.size - 1
    if dof == 0:
        return mean, sd, None
    chi2 = float(np.sum(w * (x - mean) ** 2))
    sd *= max(1.0, math.sqrt(chi2 / dof))
    p = float(gammaincc(dof / 2.0, chi2 / 2.0))
    warning = (f"the trips disagree on {what} (χ² = {chi2:.1f} for {dof} degrees of freedom, "
               f"p = {p:.1g}): did the car change during the period (repair, failure), or is "
               f"a trip faulty?") if p < DISAGREE_P else None
    return mean, sd, warning


def pool_observed(trips: Sequence[Mapping[str, ModalValues]]) -> Pooled:
    """One measurement of every mode seen in ``trips`` (each: mode → ModalValues)."""
    values, counts, warnings = {}, {}, []
    names = dict.fromkeys(name for trip in trips for name in trip)
    for name in names:
        seen = [trip[name] for trip in trips if name in trip]
        fields = {}
        for value_field, sigma_field, what in FIELDS:
            pairs = [(getattr(v, value_field), getattr(v, sigma_field)) for v in seen
                     if getattr(v, value_field) is not None]
            if not pairs:
                fields[value_field], fields[sigma_field] = None, None
                continue
            x = np.array([p[0] for p in pairs], dtype=float)
            sigma = np.array([math.nan if p[1] is None else p[1] for p in pairs], dtype=float)
            mean, sd, warning = _pool(x, sigma, f"{name} {what}")
            fields[value_field], fields[sigma_field] = mean, sd
            if warning:
                warnings.append(warning)
        values[name] = ModalValues(**fields)
        counts[name] = len(seen)
    return Pooled(values, counts, tuple(warnings))
