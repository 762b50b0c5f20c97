"""From identified modes to a verdict (seed paper §8): ε per regression model, mean and sample σ
per hypothesis, the hypothesis with the least σ, ε = X̄ ± k·σ, and the maintenance actions.

Documented behaviour:

- A model is evaluated only when its mode was identified (and, for ``ratio`` models, when the
  amplitude ratio is known); the others are listed in ``HypothesisResult.missing`` and in the
  warnings. A hypothesis with fewer than ``decision.min_estimates`` estimates is not chosen; when
  none is left the assessment is inconclusive (``inconclusive_reason``, no ε).
- Ties: hypotheses whose σ is within ``decision.tie_tolerance`` of the least σ tie; with
  ``tie: first`` the first in file order is chosen (and a warning names the others), with
  ``tie: inconclusive`` there is no verdict.
- An estimate outside [0, 1] is kept as computed (never clipped) and flagged ``out_of_range``.
- Expectations (``expect`` of a hypothesis: value ± tolerance of a parameter it has no model
  for, e.g. the amplitude ratio ≈ 1 under "all four"): a measured value outside refuses the
  hypothesis — it keeps its estimates and σ but is not chosen, and a warning names the failed
  check. A parameter that was not measured (no ``carbody_trail`` → no ratio; mode not
  identified) cannot be checked: the check is recorded as ``not_checked``, warned about, and
  does not refuse. The least σ decides among the hypotheses that are not refused; when every
  hypothesis with enough estimates is refused, there is no verdict.

ε, X̄, σ are fractions of the nominal ε10; damping is converted to % for the rule's models.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from ..jsonable import plain
from ..oma.values import Identification
from .actions import Action, Value, evaluate_actions
from .regression import Curve
from .ruleset import RuleSet

SYMBOLS = {"frequency": "Ω", "damping": "ξ", "ratio": "r"}


@dataclass(frozen=True)
class ModalValues:
    """An identified mode: frequency (Hz), damping ratio (fraction), leading/trailing car-body
    amplitude ratio (None when not measured)."""

    frequency_hz: float
    damping_ratio: float
    ratio: float | None = None

    def parameter(self, name: str) -> float | None:
        """The value a rule's ``parameter`` reads, in the rule file's units (Hz, %, ratio)."""
        return {"frequency": self.frequency_hz, "damping": 100.0 * self.damping_ratio,
                "ratio": self.ratio}[name]


@dataclass(frozen=True)
class Estimate:
    """ε from one model: ``value`` of the modal parameter in ``unit`` (Hz, %, '')."""

    hypothesis: str
    mode: str
    parameter: str
    value: float
    unit: str
    model: Curve
    epsilon: float
    out_of_range: bool


@dataclass(frozen=True)
class Check:
    """An expectation of a hypothesis against the measurement, in ``unit`` (Hz, %, '');
    ``measured`` None when the parameter was not measured."""

    hypothesis: str
    mode: str
    parameter: str
    expected: float
    tolerance: float
    unit: str
    measured: float | None

    @property
    def status(self) -> str:
        """``held`` (|measured − expected| ≤ tolerance), ``failed`` or ``not_checked``."""
        if self.measured is None:
            return "not_checked"
        return "held" if abs(self.measured - self.expected) <= self.tolerance else "failed"

    def describe(self) -> str:
        """A checked expectation in words, e.g. ``bounce.ratio = 1.24 outside the expected
        1.008 ± 0.035``."""
        unit = f" {self.unit}" if self.unit else ""
        where = "within" if self.status == "held" else "outside"
        return (f"{self.mode}.{self.parameter} = {self.measured:.4g}{unit} {where} the expected "
                f"{self.expected:.4g} ± {self.tolerance:.2g}{unit}")


@dataclass(frozen=True)
class HypothesisResult:
    """Estimates of one hypothesis, their mean and sample σ (None below two estimates), the
    models that could not be evaluated (``mode.parameter``) and its expectation checks."""

    name: str
    description: str
    dampers: tuple[int, ...]
    estimates: tuple[Estimate, ...]
    mean: float | None
    std: float | None
    n: int
    missing: tuple[str, ...]
    checks: tuple[Check, ...]

    @property
    def refused(self) -> bool:
        """True when a measured value contradicts one of its expectations."""
        return any(c.status == "failed" for c in self.checks)


@dataclass(frozen=True)
class Assessment:
    """The verdict: ε = ``epsilon`` ± k·``sigma`` under hypothesis ``selected`` (all None when
    inconclusive) with ``confidence`` (fraction), and the actions that apply."""

    hypotheses: tuple[HypothesisResult, ...]
    selected: str | None
    epsilon: float | None
    epsilon_low: float | None
    epsilon_high: float | None
    sigma: float | None
    k: float
    confidence: float
    actions: tuple[Action, ...]
    inconclusive_reason: str | None
    warnings: tuple[str, ...]

    def hypothesis(self, name: str) -> HypothesisResult:
        return next(h for h in self.hypotheses if h.name == name)


def observed_from_identification(
    ident: Identification, shape_channels: tuple[int, int] | None
) -> dict[str, ModalValues]:
    """Named modes of an identification; ``ratio`` = |φ_lead|/|φ_trail| of the two car-body
    channels ``shape_channels`` (data-channel indices, leading first), None without them."""
    out = {}
    for name, mode in ident.named.items():
        ratio = None
        if shape_channels is not None:
            lead, trail = (abs(mode.shape[ident.settings.shape_position(i)])
                           for i in shape_channels)
            ratio = float(lead / trail) if trail > 0 else None
        out[name] = ModalValues(mode.frequency_hz, mode.damping_ratio, ratio)
    return out


def _evaluate(name: str, rules: RuleSet, observed: Mapping[str, ModalValues]) -> HypothesisResult:
    hyp = rules.hypotheses[name]
    estimates, missing = [], []
    for model in hyp.models:
        mode = observed.get(model.mode)
        x = None if mode is None else mode.parameter(model.parameter)
        if x is None:
            missing.append(f"{model.mode}.{model.parameter}")
            continue
        eps = model.curve.evaluate(x)
        estimates.append(Estimate(name, model.mode, model.parameter, x, model.unit, model.curve,
                                  eps, not 0.0 <= eps <= 1.0))
    checks = []
    for rule in hyp.expect:
        mode = observed.get(rule.mode)
        checks.append(Check(name, rule.mode, rule.parameter, rule.value, rule.tolerance,
                            rule.unit, None if mode is None else mode.parameter(rule.parameter)))
    values = np.array([e.epsilon for e in estimates])
    return HypothesisResult(
        name, hyp.description, hyp.dampers, tuple(estimates),
        float(values.mean()) if values.size else None,
        float(values.std(ddof=1)) if values.size >= 2 else None,
        int(values.size), tuple(missing), tuple(checks),
    )


def _select(results: Sequence[HypothesisResult], rules: RuleSet) -> tuple[HypothesisResult | None, str | None, list[str]]:
    """The chosen hypothesis, or the reason there is none; warnings."""
    decision = rules.decision
    enough = [h for h in results if h.n >= decision.min_estimates]
    if not enough:
        most = max(h.n for h in results)
        return None, (f"fewer than {decision.min_estimates} estimates for every hypothesis "
                      f"(at most {most})"), []
    usable = [h for h in enough if not h.refused]
    if not usable:
        failed = "; ".join(f"{c.hypothesis}: {c.describe()}" for h in enough for c in h.checks
                           if c.status == "failed")
        return None, (f"every hypothesis with {decision.min_estimates}+ estimates is refused by "
                      f"its expectations ({failed})"), []
    least = min(h.std for h in usable)
    tied = [h for h in usable if h.std - least <= decision.tie_tolerance]
    if len(tied) == 1:
        return tied[0], None, []
    names = ", ".join(h.name for h in tied)
    if decision.tie == "inconclusive":
        return None, f"hypotheses {names} tie on σ = {least:.3f}", []
    return tied[0], None, [f"hypotheses {names} tie on σ = {least:.3f}; chose {tied[0].name} (first)"]


def assess(
    observed: Mapping[str, ModalValues],
    rules: RuleSet,
    extra_values: Mapping[str, float] | None = None,
    unavailable: Mapping[str, str] | None = None,
) -> Assessment:
    """The verdict for the modes ``observed`` (name → ModalValues) under ``rules``;
    ``extra_values`` (dotted name → value, e.g. ``comfort.nmv_z``) feed the action rules;
    ``unavailable`` says why a mode of the rules is not observed (default: not identified)."""
    results = tuple(_evaluate(name, rules, observed) for name in rules.hypotheses)
    why = unavailable or {}
    warnings = [f"mode {m!r} {why.get(m, 'not identified')}"
                for m in rules.identification.modes if m not in observed]
    warnings += [f"{h.name}: {', '.join(h.missing)} not evaluated" for h in results if h.missing]
    warnings += [f"{h.name}: expected {', '.join(c.mode + '.' + c.parameter for c in unchecked)} "
                 f"not checked (not measured)"
                 for h in results if (unchecked := [c for c in h.checks if c.status == "not_checked"])]
    warnings += [f"{c.hypothesis} refused: {c.describe()}"
                 for h in results for c in h.checks if c.status == "failed"]
    warnings += [f"{e.hypothesis}: ε from {e.mode}.{e.parameter} = {e.value:g} {e.unit} is "
                 f"{e.epsilon:.3f}, outside [0, 1]"
                 for h in results for e in h.estimates if e.out_of_range]
    chosen, reason, tie_warnings = _select(results, rules)
    warnings += tie_warnings
    absent = [f"{m} {why.get(m, 'not identified')}" for m in rules.identification.modes
              if m not in observed]
    if reason is not None and absent:
        reason += f"; modes: {', '.join(absent)}"
    k = rules.decision.k
    eps = sigma = low = high = None
    if chosen is not None:
        eps, sigma = chosen.mean, chosen.std
        low, high = eps - k * sigma, eps + k * sigma
    values: dict[str, Value] = {
        "epsilon": eps, "epsilon_low": low, "epsilon_high": high, "sigma": sigma,
        "hypothesis": None if chosen is None else chosen.name, "inconclusive": chosen is None,
    }
    for name, mode in observed.items():
        for parameter in SYMBOLS:
            values[f"{name}.{parameter}"] = mode.parameter(parameter)
    values.update({"thresholds.inspect": rules.thresholds.inspect,
                   "thresholds.replace": rules.thresholds.replace})
    values.update(extra_values or {})
    dampers = "" if chosen is None else ", ".join(f"δ{d}" for d in chosen.dampers)
    actions = evaluate_actions(rules.action_rules, values, dampers)
    return Assessment(results, None if chosen is None else chosen.name, eps, low, high, sigma, k,
                      rules.decision.confidence, actions, reason, tuple(warnings))


def _curve_dict(curve: Curve, parameter: str) -> dict:
    fields = {k: (list(v) if isinstance(v, tuple) else v) for k, v in vars(curve).items()}
    return {"form": type(curve).__name__.lower(), **fields, "formula": curve.formula(SYMBOLS[parameter])}


def assessment_to_dict(a: Assessment) -> dict:
    """JSON-ready, deterministic form of an assessment (ε as a fraction of the nominal ε10;
    floats to ``jsonable.DIGITS`` significant digits)."""
    return plain({
        "hypotheses": {
            h.name: {
                "description": h.description,
                "dampers": list(h.dampers),
                "estimates": [
                    {"mode": e.mode, "parameter": e.parameter, "value": e.value, "unit": e.unit,
                     "model": _curve_dict(e.model, e.parameter), "epsilon": e.epsilon,
                     "out_of_range": e.out_of_range}
                    for e in h.estimates
                ],
                "mean": h.mean,
                "std": h.std,
                "n": h.n,
                "missing": list(h.missing),
                "expectations": [
                    {"mode": c.mode, "parameter": c.parameter, "expected": c.expected,
                     "tolerance": c.tolerance, "unit": c.unit, "measured": c.measured,
                     "status": c.status}
                    for c in h.checks
                ],
                "refused": h.refused,
            }
            for h in a.hypotheses
        },
        "selected": a.selected,
        "epsilon": a.epsilon,
        "epsilon_low": a.epsilon_low,
        "epsilon_high": a.epsilon_high,
        "sigma": a.sigma,
        "k": a.k,
        "confidence": a.confidence,
        "actions": [{"action": x.action, "severity": x.severity, "message": x.message} for x in a.actions],
        "warnings": list(a.warnings),
        "inconclusive_reason": a.inconclusive_reason,
        "epsilon_unit": "fraction of nominal ε10",
    })
