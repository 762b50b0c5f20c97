"""The maximum-likelihood damper state of one hypothesis from its measured parameters.

Each measured parameter x_j (bounce frequency in Hz, damping in %, front/rear amplitude
ratio) is taken as normal about what the hypothesis predicts for it, with standard
uncertainty σ_j: the trip's own identification uncertainty and the model's scatter (from
calibration) in quadrature. A model predicts x_j = g_j(ε), the inverse of the rule's ε(x); an
expectation predicts a constant (a parameter the hypothesis holds steady, e.g. the ratio ≈ 1
when all four dampers wear alike). Then

    χ²(ε) = Σ_j ((x_j − g_j(ε)) / σ_j)²

is minimised over ε on a fine grid (refined by a parabola through the three best points);
ε̂ is the weighted least-squares (maximum-likelihood) state, its σ comes from the Fisher
information Σ_j (g_j′(ε̂)/σ_j)², and the Birge ratio R_B = √(χ²_min/ν), ν = n − 1, says whether
the parameters disagree more than their σ allow (then σ is scaled by R_B). The p-value of
χ²_min with ν degrees of freedom says whether the hypothesis describes the car at all.
``score`` = χ²_min + Σ ln(2π σ_j²) is −2 ln of the likelihood at ε̂, which compares hypotheses
on the same measured parameters.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy.special import gammaincc

from .regression import Curve

GRID_STEP = 0.0005
"""Step of the ε grid (fraction of ε10)."""
DERIVATIVE_STEP = 1e-4
"""Half step (in ε) of the central difference for g′(ε)."""


@dataclass(frozen=True)
class Term:
    """One measured parameter: ``value`` ± ``sigma`` in the rule file's units, explained by
    ``curve`` (x = curve.predict(ε)) or, without one, by the constant ``expected``."""

    name: str
    value: float
    sigma: float
    curve: Curve | None = None
    expected: float | None = None

    def predicted(self, epsilon: np.ndarray) -> np.ndarray:
        """What the hypothesis predicts for this parameter at each ε (NaN where it cannot)."""
        if self.curve is None:
            return np.full(np.shape(epsilon), float(self.expected))
        return self.curve.predict(epsilon)


@dataclass(frozen=True)
class Fit:
    """The maximum-likelihood state of one hypothesis. ``epsilon`` is None when no ε of the
    searched range is predicted by every model; ``edge`` says where the best ε sits when it
    is not inside: ``low`` or ``high`` end of the searched range, ``reach`` the end of what
    the models can predict (the data ask for more)."""

    epsilon: float | None
    fisher_sigma: float | None
    chi2: float
    dof: int
    log_norm: float
    edge: str | None = None

    @property
    def at_edge(self) -> bool:
        return self.edge is not None

    @property
    def birge(self) -> float | None:
        """√(χ²/ν); None with no degree of freedom."""
        return math.sqrt(self.chi2 / self.dof) if self.dof > 0 else None

    @property
    def sigma(self) -> float | None:
        """σ of ε, scaled by the Birge ratio when that exceeds 1."""
        if self.fisher_sigma is None:
            return None
        return self.fisher_sigma * max(1.0, self.birge or 1.0)

    @property
    def p_value(self) -> float:
        """P(χ²_ν ≥ χ²_min): small when the hypothesis cannot explain the parameters."""
        if self.dof <= 0 or not math.isfinite(self.chi2):
            return 1.0 if self.dof <= 0 else 0.0
        return float(gammaincc(self.dof / 2.0, self.chi2 / 2.0))

    @property
    def score(self) -> float:
        """−2 ln L at the best ε (lower is better)."""
        return self.chi2 + self.log_norm


def fit(terms: Sequence[Term], low: float, high: float) -> Fit:
    """The maximum-likelihood ε of ``terms`` searched in [``low``, ``high``]."""
    grid = np.arange(low, high + GRID_STEP / 2, GRID_STEP)
    chi2 = np.zeros(grid.size)
    for term in terms:
        chi2 += ((term.value - term.predicted(grid)) / term.sigma) ** 2
    chi2 = np.where(np.isfinite(chi2), chi2, np.inf)
    log_norm = float(sum(math.log(2 * math.pi * t.sigma ** 2) for t in terms))
    dof = len(terms) - 1
    best = int(np.argmin(chi2))
    if not np.isfinite(chi2[best]):
        return Fit(None, None, math.inf, dof, log_norm)
    eps, value = _refine(grid, chi2, best)
    fisher = 0.0
    for term in terms:
        if term.curve is not None:
            ends = term.predicted(np.array([eps - DERIVATIVE_STEP, eps + DERIVATIVE_STEP]))
            slope = (ends[1] - ends[0]) / (2 * DERIVATIVE_STEP)
            if np.isfinite(slope):
                fisher += (slope / term.sigma) ** 2
    sigma = 1.0 / math.sqrt(fisher) if fisher > 0 else None
    edge = ("low" if best == 0 else "high" if best == grid.size - 1 else
            "reach" if not np.all(np.isfinite(chi2[best - 1:best + 2])) else None)
    return Fit(eps, sigma, value, dof, log_norm, edge)


def _refine(grid: np.ndarray, chi2: np.ndarray, best: int) -> tuple[float, float]:
    """The minimum of the parabola through the grid minimum and its neighbours (the grid
    point itself at an edge or where the neighbours are not finite)."""
    if 0 < best < grid.size - 1 and np.all(np.isfinite(chi2[best - 1:best + 2])):
        left, mid, right = chi2[best - 1:best + 2]
        curvature = left - 2 * mid + right
        if curvature > 0:
            shift = 0.5 * (left - right) / curvature            # in grid steps, |shift| ≤ ½
            return (float(grid[best] + shift * GRID_STEP),
                    max(0.0, float(mid - 0.25 * (left - right) * shift)))
    return float(grid[best]), float(chi2[best])
