"""The scatter of calibration runs about what a model predicts, beyond the runs' own
identification uncertainty: the part of a parameter's spread that a single trip's σ does not
show (model error, curve error), which the likelihood method adds in quadrature."""

from __future__ import annotations

import numpy as np
from scipy import optimize


def rms_sigma(sigma: np.ndarray) -> float | None:
    """R.m.s. of the known identification σ (NaN = unknown), None when none is known."""
    known = sigma[np.isfinite(sigma)]
    return float(np.sqrt(np.mean(known ** 2))) if known.size else None


def extra_scatter(residual: np.ndarray, sigma: np.ndarray, terms: int) -> float | None:
    """The scatter s of ``residual`` (runs about a fitted curve with ``terms`` coefficients)
    beyond their identification ``sigma`` (NaN = unknown): the Paule–Mandel estimate, the s ≥ 0
    with Σ rᵢ²/(σᵢ² + s²) = n − p (0 when the σᵢ alone explain the residuals; without σ, the
    residual standard deviation), plus the curve's own estimation error, p/n of the mean
    variance of a run. A run exactly on the curve adds nothing to the sum, whether its σ is
    known or not. None with too few runs."""
    keep = np.isfinite(residual)
    r, sig = residual[keep], sigma[keep]
    dof = r.size - terms
    if dof <= 0:
        return None
    sig = np.where(np.isfinite(sig), sig, 0.0) if np.any(np.isfinite(sig)) else np.zeros(r.size)
    if not np.any(sig > 0):
        s2 = float(np.sum(r ** 2)) / dof
    else:
        def excess(s2: float) -> float:
            # a run on the curve adds nothing, even with an unknown σ (0/0 would be NaN);
            # one off it with an unknown σ makes the excess infinite at s² = 0
            squared, var = r ** 2, sig ** 2 + s2
            with np.errstate(divide="ignore"):
                terms = np.where(squared == 0, 0.0, squared / np.where(squared == 0, 1.0, var))
            return float(np.sum(terms)) - dof

        if excess(0.0) <= 0:
            s2 = 0.0
        else:
            high = float(np.sum(r ** 2))
            s2 = float(optimize.brentq(excess, 0.0, high)) if excess(high) < 0 else high
    curve = terms / r.size * float(np.mean(sig ** 2 + s2))
    return float(np.sqrt(s2 + curve))
