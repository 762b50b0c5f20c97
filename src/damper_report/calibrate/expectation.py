"""Expected values for parameters a hypothesis cannot invert: a (hypothesis, mode, parameter)
whose fit is left out but whose identified values are steady across ε (e.g. the car-body
amplitude ratio ≈ 1 when all four dampers wear alike) still says something — a trip far from
that value is not this hypothesis.

"Steady" compares the spread of the per-state means with the scatter of the runs at one
state: the standard deviation of the state means must not exceed the pooled within-state
standard deviation (ε explains no more of the variance than the runs' scatter does). This is
an effect size, not a significance test, so it does not tighten as seeds are added. It needs
at least two runs at some state; a table of one run per state gives no expectation.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .scatter import extra_scatter


@dataclass(frozen=True)
class Steadiness:
    """The statistics behind a decision, in the parameter's units (Hz, %, ratio):
    ``between`` = std of the per-state means, ``within`` = pooled within-state std (None
    with one run per state), ``std`` = std of every run; the expectation is ``mean`` ±
    ``tolerance`` (None when not steady)."""

    mean: float
    std: float
    between: float
    within: float | None
    tolerance: float | None
    scatter: float | None = None
    """Std of the runs about ``mean`` beyond their identification σ (None when not steady)."""

    @property
    def steady(self) -> bool:
        return self.tolerance is not None

    def note(self) -> str:
        """Why there is or is not an expectation, for the calibration summary."""
        if self.within is None:
            return "one run per state: steadiness unknown, no expectation"
        if not self.steady:
            return (f"not steady (state means std {self.between:.3g} > runs std "
                    f"{self.within:.3g}): no expectation")
        return f"steady: expect {self.mean:.4g} ± {self.tolerance:.2g}"


def steadiness(x: np.ndarray, eps: np.ndarray, k: float,
               sigma: np.ndarray | None = None) -> Steadiness:
    """Judge the identified values ``x`` at damper states ``eps``; the expectation (when
    steady) is mean ± ``k`` × std of all runs, and its scatter beyond the runs' identification
    ``sigma`` (NaN = unknown; ``fitting.extra_scatter``). ``x`` must hold at least two values."""
    states = np.unique(eps)
    groups = [x[eps == s] for s in states]
    means = np.array([g.mean() for g in groups])
    dof = sum(g.size - 1 for g in groups)
    within = (float(np.sqrt(sum(((g - g.mean()) ** 2).sum() for g in groups) / dof))
              if dof > 0 else None)
    between = float(means.std(ddof=1)) if means.size >= 2 else 0.0
    std = float(x.std(ddof=1))
    steady = within is not None and between <= within and std > 0
    sigma = np.full(x.size, np.nan) if sigma is None else sigma
    scatter = extra_scatter(x - x.mean(), sigma, 1) if steady else None
    return Steadiness(float(x.mean()), std, between, within, k * std if steady else None,
                      scatter)
