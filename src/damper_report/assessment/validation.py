"""Validation of the regression rules against experimental modal analysis (seed paper §7,
Table 3): the frequency models of the all-dampers hypothesis, extrapolated to ε = 0 (dampers
removed), should give the EMA frequencies of the car with its dampers removed. A quadratic
model whose monotone domain ends at its vertex before reaching ε = 0 (the frequency stops
falling there, as a Maxwell damper's does) is read at its vertex.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from .regression import Curve, Polynomial
from .ruleset import RuleSet


@dataclass(frozen=True)
class EmaRow:
    """One mode: EMA frequency, the rules' frequency at ε = 0 (Hz) and their relative error (%)."""

    mode: str
    ema_hz: float
    oma_hz: float
    error_pct: float


def validate_against_ema(
    rules: RuleSet, ema: Mapping[str, float], hypothesis: str | None = None,
    only_modelled: bool = False,
) -> tuple[EmaRow, ...]:
    """Table 3 of the paper for ``ema`` (mode → EMA frequency, Hz). ``hypothesis`` defaults to
    the one with all four dampers (ζ1). InputError for a mode without a frequency model,
    unless ``only_modelled`` (then such a mode is left out of the table)."""
    name = hypothesis or next(
        (n for n, h in rules.hypotheses.items() if set(h.dampers) == {1, 2, 3, 4}), None)
    if name not in rules.hypotheses:
        raise InputError(f"{rules.source}: no hypothesis {name!r} with all four dampers to "
                         f"validate (have {', '.join(rules.hypotheses)})")
    models = {m.mode: m for m in rules.hypotheses[name].models if m.parameter == "frequency"}
    rows = []
    for mode, ema_hz in ema.items():
        if not ema_hz > 0:
            raise InputError(f"--ema {mode}={ema_hz:g}: expected a frequency above 0 Hz")
        if mode not in models and only_modelled:
            continue
        if mode not in models:
            raise InputError(f"--ema {mode}: hypothesis {name} of {rules.source} has no frequency "
                             f"model for mode {mode!r} (has {', '.join(models) or 'none'})")
        curve = models[mode].curve
        with np.errstate(divide="ignore"):
            try:
                oma_hz = float(curve.invert(0.0))
            except ValueError:
                oma_hz = _vertex(curve)
        if not math.isfinite(oma_hz):
            raise InputError(f"{rules.source}: hypotheses.{name} {mode} frequency model "
                             f"{curve.formula('Ω')} has no single frequency at ε = 0")
        rows.append(EmaRow(mode, float(ema_hz), oma_hz, 100.0 * abs(oma_hz - ema_hz) / ema_hz))
    return tuple(rows)


def _vertex(curve: Curve) -> float:
    """The vertex x of a quadratic that is an end of its domain, else NaN."""
    if not isinstance(curve, Polynomial) or curve.domain is None or len(curve.coefficients) != 3:
        return math.nan
    c0, c1, c2 = curve.coefficients
    if c2 == 0:
        return math.nan
    vertex = -c1 / (2 * c2)
    near = min(abs(vertex - end) for end in curve.domain)
    return vertex if near <= 1e-6 * max(1.0, abs(vertex)) else math.nan
