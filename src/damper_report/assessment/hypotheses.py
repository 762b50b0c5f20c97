"""From identified modes to a verdict (seed paper §8): ε per hypothesis, the hypothesis that
explains the car, ε ± k·σ, whether dampers are worn, and the maintenance actions.

Two methods (``decision.method`` of the rule file):

- ``paper``: as the seed paper — every model gives an estimate ε(x), a hypothesis' ε is their
  mean and σ their sample standard deviation (ddof 1), the hypothesis with the least σ wins
  (``_select_paper``). Table 4 of the paper comes out to the digit. Its σ ignores how well the trip
  measured each parameter and how far each model scatters: use it for rules that carry no
  uncertainty, such as the paper's printed coefficients.
- ``likelihood``: every measured parameter (models and expectations) with its standard
  uncertainty — the trip's identification σ (jackknife) and the model's calibrated scatter in
  quadrature — gives the maximum-likelihood ε of each hypothesis, its σ from the fit (Birge-
  scaled), its χ² and p-value, and the hypotheses' relative probabilities (``likelihood``).

Both then keep the verdict fail-safe: no verdict when ε lies outside ``decision.epsilon_range``
(the rules were not made for this vehicle), when the interval is wider than
``decision.max_width``, or (likelihood) when the best hypothesis' χ² p-value is below
``decision.min_p_value``. A car whose whole interval lies at or above ``thresholds.inspect``
has no worn dampers, and no pair is named. The actions are decided on ε rounded to
``decision.digits``, the value the reports print.

ε, X̄, σ are fractions of the nominal ε10; damping is converted to % for the rule's models.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from typing import Literal

import numpy as np

from ..jsonable import plain
from ..oma.values import Identification, Mode
from . import likelihood
from .actions import Action, Value, evaluate_actions
from .regression import Curve
from .ruleset import RuleSet

SYMBOLS = {"frequency": "Ω", "damping": "ξ", "ratio": "r"}
State = Literal["worn", "not_worn", "inconclusive"]


@dataclass(frozen=True)
class ModalValues:
    """An identified mode: frequency (Hz), damping ratio (fraction), leading/trailing car-body
    amplitude ratio (None when not measured), and their standard uncertainties (same units;
    None when not estimated)."""

    frequency_hz: float
    damping_ratio: float
    ratio: float | None = None
    frequency_sigma_hz: float | None = None
    damping_sigma: float | None = None
    ratio_sigma: float | None = None

    def parameter(self, name: str) -> float | None:
        """The value a rule's ``parameter`` reads, in the rule file's units (Hz, %, ratio)."""
        return {"frequency": self.frequency_hz, "damping": 100.0 * self.damping_ratio,
                "ratio": self.ratio}[name]

    def sigma(self, name: str) -> float | None:
        """The standard uncertainty of ``parameter(name)``, in the same units."""
        return {"frequency": self.frequency_sigma_hz,
                "damping": None if self.damping_sigma is None else 100.0 * self.damping_sigma,
                "ratio": self.ratio_sigma}[name]


@dataclass(frozen=True)
class Estimate:
    """ε from one model: ``value`` ± ``value_sigma`` (the trip's identification σ) of the
    modal parameter in ``unit`` (Hz, %, ''), the model's ``scatter`` (same unit), and ``sigma``
    = √(value_sigma² + scatter²)·|dε/dx| in ε (None when a part is unknown)."""

    hypothesis: str
    mode: str
    parameter: str
    value: float
    unit: str
    model: Curve
    epsilon: float
    out_of_range: bool
    value_sigma: float | None = None
    scatter: float | None = None
    sigma: float | None = None


@dataclass(frozen=True)
class Check:
    """An expectation of a hypothesis against the measurement, in ``unit`` (Hz, %, '');
    ``measured`` None when the parameter was not measured. ``tolerance`` refuses (method
    paper); ``sigma`` (measurement and scatter in quadrature) weighs it in the fit (method
    likelihood, where ``chi2`` is its share of the hypothesis' χ²)."""

    hypothesis: str
    mode: str
    parameter: str
    expected: float
    tolerance: float | None
    unit: str
    measured: float | None
    sigma: float | None = None
    method: str = "paper"
    measured_sigma: float | None = None
    """The trip's identification σ of ``measured`` (same unit)."""

    @property
    def chi2(self) -> float | None:
        if self.measured is None or not self.sigma:
            return None
        return ((self.measured - self.expected) / self.sigma) ** 2

    @property
    def status(self) -> str:
        """``not_checked`` (not measured); paper: ``held`` (|measured − expected| ≤
        tolerance) or ``failed``; likelihood: ``fitted``."""
        if self.measured is None:
            return "not_checked"
        if self.method == "likelihood":
            return "fitted"
        return "held" if abs(self.measured - self.expected) <= self.tolerance else "failed"

    def describe(self) -> str:
        """A checked expectation in words, e.g. ``bounce.ratio = 1.24 outside the expected
        1.008 ± 0.035``."""
        unit = f" {self.unit}" if self.unit else ""
        if self.status == "fitted":
            return (f"{self.mode}.{self.parameter} = {self.measured:.4g}{unit}, expected "
                    f"{self.expected:.4g} ± {self.sigma:.2g}{unit} (χ² {self.chi2:.1f})")
        where = "within" if self.status == "held" else "outside"
        return (f"{self.mode}.{self.parameter} = {self.measured:.4g}{unit} {where} the expected "
                f"{self.expected:.4g} ± {self.tolerance:.2g}{unit}")


@dataclass(frozen=True)
class HypothesisResult:
    """One hypothesis: its estimates and expectation checks, ``mean`` (its ε: the mean of
    the estimates, or the maximum-likelihood ε) and ``std`` (its σ: the sample σ, or the
    fit's Birge-scaled σ), the models that could not be evaluated (``mode.parameter``), and
    for the likelihood method the fit and its relative ``probability``. ``not_finite``: the
    models whose ε at the measured value is not finite (an overflow): not estimates."""

    name: str
    description: str
    dampers: tuple[int, ...]
    estimates: tuple[Estimate, ...]
    mean: float | None
    std: float | None
    n: int
    missing: tuple[str, ...]
    checks: tuple[Check, ...]
    fit: likelihood.Fit | None = None
    probability: float | None = None
    not_finite: tuple[str, ...] = ()

    @property
    def refused(self) -> bool:
        """True when a measured value contradicts one of its expectations (method paper)."""
        return any(c.status == "failed" for c in self.checks)


@dataclass(frozen=True)
class Assessment:
    """The verdict: ε = ``epsilon`` ± k·``sigma`` under hypothesis ``selected`` (all None when
    inconclusive) with ``confidence`` (fraction); ``state`` worn, not_worn (the interval lies
    above the inspection threshold: no pair named) or inconclusive; ``dampers`` the worn
    dampers named; and the actions that apply. ``rules_mismatch``: no verdict because these
    rules do not describe this car (made for another vehicle, ε outside their range, no model
    reaching the values, a χ² beyond ``min_p_value``, every hypothesis refused by its
    expectations, no σ from any model), so that calibrating, not measuring again, is the fix;
    not at the range's upper end (the dampers may be that strong)."""

    method: str
    hypotheses: tuple[HypothesisResult, ...]
    selected: str | None
    epsilon: float | None
    epsilon_low: float | None
    epsilon_high: float | None
    sigma: float | None
    k: float
    confidence: float
    state: State
    dampers: tuple[int, ...]
    actions: tuple[Action, ...]
    inconclusive_reason: str | None
    warnings: tuple[str, ...]
    rules_mismatch: bool = False

    def hypothesis(self, name: str) -> HypothesisResult:
        return next(h for h in self.hypotheses if h.name == name)


def observed_from_identification(
    ident: Identification, shape_channels: tuple[int, int] | None
) -> dict[str, ModalValues]:
    """Named modes of an identification with their jackknife uncertainties; ``ratio`` =
    |φ_lead|/|φ_trail| of the two car-body channels ``shape_channels`` (data-channel indices,
    leading first), None without them."""
    out = {}
    for name, mode in ident.named.items():
        ratio = ratio_sigma = None
        if shape_channels is not None:
            lead, trail = (ident.settings.shape_position(i) for i in shape_channels)
            ratio = _ratio(mode.shape, lead, trail)
            ratio_sigma = _ratio_sigma(mode, lead, trail)
        out[name] = ModalValues(mode.frequency_hz, mode.damping_ratio, ratio,
                                mode.frequency_sigma_hz, mode.damping_sigma, ratio_sigma)
    return out


def _ratio(shape: np.ndarray, lead: int, trail: int) -> float | None:
    trail_amplitude = abs(shape[trail])
    return float(abs(shape[lead]) / trail_amplitude) if trail_amplitude > 0 else None


def _ratio_sigma(mode: Mode, lead: int, trail: int) -> float | None:
    rep = mode.replicates
    if rep is None or rep.found == 0:
        return None
    values = np.array([_ratio(s, lead, trail) or math.nan for s in rep.shapes])
    return rep.sigma(values)


def _term_sigma(value_sigma: float | None, scatter: float | None) -> float | None:
    if value_sigma is None or scatter is None:
        return None
    return math.hypot(value_sigma, scatter)


def _evaluate(name: str, rules: RuleSet, observed: Mapping[str, ModalValues]
              ) -> tuple[list[Estimate], list[str], list[Check], list[likelihood.Term], list[str]]:
    """Estimates, missing models, expectation checks, likelihood terms and the models whose ε
    is not finite (left out) of one hypothesis. Under ``likelihood`` a parameter whose
    uncertainty is unknown counts as missing."""
    hyp = rules.hypotheses[name]
    fitted = rules.decision.method == "likelihood"
    estimates, missing, checks, terms, not_finite = [], [], [], [], []
    for model in hyp.models:
        mode = observed.get(model.mode)
        key = f"{model.mode}.{model.parameter}"
        x = None if mode is None else mode.parameter(model.parameter)
        value_sigma = None if mode is None else mode.sigma(model.parameter)
        sigma = _term_sigma(value_sigma, model.scatter)
        if x is None or (fitted and not sigma):
            missing.append(key)
            continue
        with np.errstate(all="ignore"):  # an overflow is an ε that is not finite: left out
            eps = model.curve.evaluate(x)
            eps_sigma = None if sigma is None else sigma * abs(model.curve.slope(x))
        if not math.isfinite(eps):
            not_finite.append(key)
            continue
        estimates.append(Estimate(name, model.mode, model.parameter, x, model.unit, model.curve,
                                  eps, not 0.0 <= eps <= 1.0, value_sigma, model.scatter,
                                  eps_sigma))
        terms.append(likelihood.Term(key, x, sigma, curve=model.curve) if fitted else None)
    for rule in hyp.expect:
        mode = observed.get(rule.mode)
        x = None if mode is None else mode.parameter(rule.parameter)
        sigma = None if mode is None else _term_sigma(mode.sigma(rule.parameter), rule.scatter)
        measured = None if (x is None or (fitted and not sigma)) else x
        checks.append(Check(name, rule.mode, rule.parameter, rule.value, rule.tolerance,
                            rule.unit, measured, sigma, rules.decision.method,
                            None if mode is None else mode.sigma(rule.parameter)))
        if fitted and measured is not None:
            terms.append(likelihood.Term(f"{rule.mode}.{rule.parameter}", x, sigma,
                                         expected=rule.value))
    return estimates, missing, checks, [t for t in terms if t is not None], not_finite


def _paper_result(name: str, rules: RuleSet, observed: Mapping[str, ModalValues]
                  ) -> HypothesisResult:
    hyp = rules.hypotheses[name]
    estimates, missing, checks, _, not_finite = _evaluate(name, rules, observed)
    values = np.array([e.epsilon for e in estimates])
    with np.errstate(all="ignore"):  # finite estimates too large to average: σ not finite
        mean = float(values.mean()) if values.size else None
        std = float(values.std(ddof=1)) if values.size >= 2 else None
    return HypothesisResult(name, hyp.description, hyp.dampers, tuple(estimates), mean, std,
                            int(values.size), tuple(missing), tuple(checks),
                            not_finite=tuple(not_finite))


def _likelihood_result(name: str, rules: RuleSet, observed: Mapping[str, ModalValues]
                       ) -> HypothesisResult:
    hyp = rules.hypotheses[name]
    estimates, missing, checks, terms, not_finite = _evaluate(name, rules, observed)
    low, high = rules.decision.epsilon_range
    fit = likelihood.fit(terms, low, high) if estimates else None
    eps = None if fit is None else fit.epsilon
    sigma = None if fit is None else fit.sigma
    return HypothesisResult(name, hyp.description, hyp.dampers, tuple(estimates), eps, sigma,
                            len(estimates), tuple(missing), tuple(checks), fit,
                            not_finite=tuple(not_finite))


def _with_probabilities(results: Sequence[HypothesisResult], eligible: Sequence[str]
                        ) -> tuple[HypothesisResult, ...]:
    """Relative probabilities exp(−score/2), normalised over the ``eligible`` hypotheses
    (equal priors); the others get none."""
    scores = {h.name: h.fit.score for h in results
              if h.name in eligible and h.fit is not None and h.fit.epsilon is not None}
    if not scores:
        return tuple(results)
    best = min(scores.values())
    weights = {n: math.exp(-0.5 * (s - best)) for n, s in scores.items()}
    total = sum(weights.values())
    return tuple(replace(h, probability=weights[h.name] / total) if h.name in weights else h
                 for h in results)


def _paper_candidates(results: Sequence[HypothesisResult], rules: RuleSet
                      ) -> list[HypothesisResult]:
    """The hypotheses the paper's rule chooses among: enough estimates, not refused by an
    expectation, a finite sample σ."""
    return [h for h in results if h.n >= rules.decision.min_estimates and not h.refused
            and math.isfinite(h.std)]


def _select_paper(results: Sequence[HypothesisResult], rules: RuleSet
                  ) -> tuple[HypothesisResult | None, str | None, list[str]]:
    """The paper's rule: among ``_paper_candidates`` (not none: see ``_eligible``), the
    least sample σ (ties by ``decision.tie``)."""
    decision = rules.decision
    usable = _paper_candidates(results, rules)
    least = min(h.std for h in usable)
    tied = [h for h in usable if h.std - least <= decision.tie_tolerance]
    if len(tied) == 1:
        return tied[0], None, []
    names = ", ".join(h.name for h in tied)
    if decision.tie == "inconclusive":
        return None, f"hypotheses {names} tie on σ = {least:.3f}", []
    return tied[0], None, [f"hypotheses {names} tie on σ = {least:.3f}; chose {tied[0].name} (first)"]


def _select_likelihood(results: Sequence[HypothesisResult], rules: RuleSet
                       ) -> tuple[HypothesisResult | None, str | None, bool]:
    """The most probable hypothesis, unless its χ² says the rules do not describe the car;
    else why not, and whether that is the rules' misfit (not so when ε stands at the upper
    end of the rules' range: the dampers may just be that strong)."""
    usable = [h for h in results if h.probability]
    if not usable:
        return None, ("no hypothesis can explain the measured parameters (a value outside "
                      "every model's reach)"), True
    best = max(usable, key=lambda h: h.probability)
    fit = best.fit
    if fit.p_value < rules.decision.min_p_value:
        return None, (f"the rules do not describe this car: the best hypothesis {best.name} "
                      f"leaves χ² = {fit.chi2:.1f} for {fit.dof} degrees of freedom (p = "
                      f"{fit.p_value:.1g} < {rules.decision.min_p_value:g}); these rules were not "
                      f"calibrated for this vehicle or a sensor is wrong: check the sensors and "
                      f"run calibrate for this vehicle"), fit.edge != "high"
    if fit.edge == "high":
        return None, _at_top(best.name, fit.epsilon, rules), False
    if fit.edge == "reach":   # the lower end, ε = 0, is a physical bound
        return None, _outside(best.name, fit.epsilon, rules), True
    return best, None, False


def _outside(name: str, eps: float, rules: RuleSet) -> str:
    low, high = rules.decision.epsilon_range
    return (f"ε = {eps:.2f} under {name} is outside the range these rules hold for "
            f"({low:g}–{high:g} ε10): these rules were not calibrated for this vehicle; run "
            f"calibrate for it")


def _at_top(name: str, eps: float, rules: RuleSet) -> str:
    low, high = rules.decision.epsilon_range
    return (f"ε = {eps:.2f} under {name} is at the upper end of the range these rules hold for "
            f"({low:g}–{high:g} ε10), so no ε ± 2σ can be given: the dampers look at least that "
            f"strong, or these rules were not calibrated for this vehicle (run calibrate for it)")


def _eligible(results: Sequence[HypothesisResult], rules: RuleSet,
              observed: Mapping[str, ModalValues]) -> tuple[str, bool] | None:
    """The reason no hypothesis can be chosen at all and whether it is the rules' misfit, or
    None. The paper's sample σ needs ``min_estimates`` estimates (and a finite σ); a
    likelihood fit needs one model evaluated (the same data enter every hypothesis;
    ``max_width`` judges whether they say enough). A model whose ε is not finite is the
    rules' misfit, and the reason names it."""
    decision = rules.decision
    overflow = _not_finite(results)
    if decision.method == "likelihood":
        if any(h.n for h in results):
            return None
        if overflow:
            return f"no model could be evaluated{overflow}", True
        without = sorted({m for h in results for m in h.missing
                          if (mode := observed.get(m.partition(".")[0])) is not None
                          and mode.parameter(m.partition(".")[2]) is not None})
        if without:
            return (f"no model could be evaluated: {', '.join(without)} measured without the "
                    f"standard uncertainty the likelihood method needs (identification."
                    f"uncertainty, or σ given with assess --mode)"), False
        if not observed:
            return "no model could be evaluated: no mode of the rules was measured", False
        return ("no model could be evaluated: none of the parameters the models need was "
                f"measured ({', '.join(sorted({m for h in results for m in h.missing}))})"), False
    enough = [h for h in results if h.n >= decision.min_estimates]
    if not enough:
        most = max(h.n for h in results)
        return (f"fewer than {decision.min_estimates} estimates for every hypothesis "
                f"(at most {most}){overflow}"), bool(overflow)
    if all(h.refused for h in enough):
        failed = "; ".join(f"{c.hypothesis}: {c.describe()}" for h in enough for c in h.checks
                           if c.status == "failed")
        return (f"every hypothesis with {decision.min_estimates}+ estimates is refused by "
                f"its expectations ({failed})"), True
    if not _paper_candidates(results, rules):
        return ("no hypothesis left has a finite σ: its estimates are too large (the models "
                f"give no usable ε at these values){overflow}"), True
    return None


def _not_finite(results: Sequence[HypothesisResult]) -> str:
    """The models whose ε is not finite, as the end of a reason ('' when none)."""
    names = [f"{h.name} {m}" for h in results for m in h.not_finite]
    return (f"; ε not finite (the model overflows at the measured value) from "
            f"{', '.join(names)}") if names else ""


def shown_probability(p: float) -> float:
    """``p`` rounded down to two decimals, as the reports print it: a printed 0.90 is never
    below 0.9 (a reader compares it with ``decision.min_probability``)."""
    return math.floor(p * 100 + 1e-9) / 100


def _odds(hypotheses: Sequence[HypothesisResult]) -> str:
    return ", ".join(f"{h.name} {shown_probability(h.probability):.2f}" for h in hypotheses)


def clear_choice(chosen: HypothesisResult, rules: RuleSet) -> bool:
    """Whether ``chosen`` stands alone: its probability reaches ``decision.min_probability``
    (or the method gives none)."""
    return chosen.probability is None or chosen.probability >= rules.decision.min_probability


def plausible(results: Sequence[HypothesisResult], rules: RuleSet) -> list[HypothesisResult]:
    """The hypotheses with a probability of at least 1 − ``decision.min_probability``."""
    floor = 1.0 - rules.decision.min_probability
    return [h for h in results if (h.probability or 0.0) >= floor]


def _averaged(chosen: HypothesisResult, results: Sequence[HypothesisResult], rules: RuleSet
              ) -> tuple[float, float | None, list[str]]:
    """ε, σ and a note. The chosen hypothesis' own ε and σ when its probability reaches
    ``decision.min_probability`` (and under the paper method: no probabilities); otherwise
    averaged over the plausible hypotheses by their probabilities (law of total variance:
    σ² = Σ P (σ_h² + (ε_h − ε̄)²)), so that an uncertain choice widens σ. Hypotheses below
    the plausibility floor are left out: their ε may sit at the end of the range with a σ
    that says nothing (the likelihood is flat there)."""
    if clear_choice(chosen, rules):
        return chosen.mean, chosen.std, []
    weighted = [h for h in plausible(results, rules) if h.mean is not None and h.std is not None]
    if len(weighted) < 2:
        return chosen.mean, chosen.std, []
    total = sum(h.probability for h in weighted)
    mean = sum(h.probability * h.mean for h in weighted) / total
    variance = sum(h.probability * (h.std ** 2 + (h.mean - mean) ** 2) for h in weighted) / total
    return mean, math.sqrt(variance), [f"ε and σ averaged over the plausible hypotheses "
                                       f"({_odds(weighted)})"]


def _verdict_check(name: str, eps: float, sigma: float | None, rules: RuleSet,
                   averaged: bool = False) -> tuple[str, bool] | None:
    """Why a chosen hypothesis (or the ``averaged`` plausible ones) still gives no verdict
    (range, width) and whether that is the rules' fault, or None."""
    low, high = rules.decision.epsilon_range
    if not low <= eps <= high:
        return _outside(name, eps, rules), True
    if sigma is None:
        return f"no σ of ε under {name}: no model constrains ε", True
    width = 2 * rules.decision.k * sigma
    if width > rules.decision.max_width:
        where = "(averaged over the plausible hypotheses)" if averaged else f"under {name}"
        return (f"ε = {eps:.2f} ± {rules.decision.k * sigma:.2f} {where}: the interval is "
                f"wider than decision.max_width {rules.decision.max_width:g}; too uncertain to "
                f"decide — record a longer trip or pool more trips"), False
    return None


def _named_dampers(chosen: HypothesisResult, results: Sequence[HypothesisResult],
                   rules: RuleSet) -> tuple[tuple[int, ...], list[str]]:
    """The dampers to name: the chosen hypothesis', or — when its probability is below
    ``decision.min_probability`` — those of every hypothesis above the complement."""
    if clear_choice(chosen, rules):
        return chosen.dampers, []
    candidates = plausible(results, rules)
    dampers = tuple(sorted({d for h in candidates for d in h.dampers}))
    return dampers, [f"which dampers are worn is uncertain ({_odds(candidates)}): "
                     f"{', '.join(f'δ{d}' for d in dampers)} named"]


def _warnings(results: Sequence[HypothesisResult], rules: RuleSet,
              observed: Mapping[str, ModalValues], why: Mapping[str, str]) -> list[str]:
    warnings = [f"mode {m!r} {why.get(m, 'not identified')}"
                for m in rules.identification.modes if m not in observed]
    warnings += [f"{h.name}: {', '.join(h.missing)} not evaluated" for h in results if h.missing]
    warnings += [f"{h.name}: ε from {', '.join(h.not_finite)} is not finite at the measured "
                 f"value (the model overflows): not used" for h in results if h.not_finite]
    warnings += [f"{h.name}: expected {', '.join(c.mode + '.' + c.parameter for c in unchecked)} "
                 f"not checked (not measured)"
                 for h in results if (unchecked := [c for c in h.checks if c.status == "not_checked"])]
    warnings += [f"{c.hypothesis} refused: {c.describe()}"
                 for h in results for c in h.checks if c.status == "failed"]
    if rules.decision.method == "paper":
        warnings += [f"{e.hypothesis}: ε from {e.mode}.{e.parameter} = {e.value:.4g}"
                     f"{' ' + e.unit if e.unit else ''} is {e.epsilon:.2f}, outside [0, 1]"
                     for h in results for e in h.estimates if e.out_of_range]
    return warnings


def assess(
    observed: Mapping[str, ModalValues],
    rules: RuleSet,
    extra_values: Mapping[str, float] | None = None,
    unavailable: Mapping[str, str] | None = None,
    refuse: str | None = None,
) -> Assessment:
    """The verdict for the modes ``observed`` (name → ModalValues) under ``rules``;
    ``extra_values`` (dotted name → value, e.g. ``comfort.nmv_z``) feed the action rules;
    ``unavailable`` says why a mode of the rules is not observed (default: not identified);
    ``refuse`` is a reason to give no verdict whatever the rules say (e.g. the rules were not
    made for this vehicle)."""
    decision = rules.decision
    why = unavailable or {}
    build = _likelihood_result if decision.method == "likelihood" else _paper_result
    # refused: rules never meant for this car are not evaluated (no table, no warnings of theirs)
    results = () if refuse else tuple(build(name, rules, observed) for name in rules.hypotheses)
    warnings = _warnings(results, rules, observed, why)
    reason, mismatch = (refuse, True) if refuse else \
        _eligible(results, rules, observed) or (None, False)
    chosen = None
    if reason is None:
        if decision.method == "likelihood":
            results = _with_probabilities(results, [h.name for h in results if h.n])
            chosen, reason, mismatch = _select_likelihood(results, rules)
        else:
            chosen, reason, more = _select_paper(results, rules)
            warnings += more
    eps = sigma = None
    if chosen is not None:
        eps, sigma, more = _averaged(chosen, results, rules)
        warnings += more
        if decision.method == "paper" and sigma is not None \
                and round(decision.k * sigma, decision.digits) == 0:
            warnings.append(f"{chosen.name}: its {chosen.n} estimates agree to the digit, so the "
                            "paper's σ (their spread) is 0; it is not a statistical uncertainty "
                            "of ε")
        reason, mismatch = _verdict_check(chosen.name, eps, sigma, rules,
                                          averaged=bool(more)) or (None, False)
        chosen = None if reason is not None else chosen
    absent = [f"{m} {why.get(m, 'not identified')}" for m in rules.identification.modes
              if m not in observed]
    if reason is not None and absent:
        reason += f"; modes: {', '.join(absent)}"
    k = decision.k
    low = high = None
    state: State = "inconclusive"
    dampers: tuple[int, ...] = ()
    if chosen is None:
        eps = sigma = None
    else:   # ε ≥ 0 is physical (dampers removed): the interval stops there
        low, high = max(eps - k * sigma, decision.epsilon_range[0]), eps + k * sigma
        if round(low, decision.digits) >= rules.thresholds.inspect:
            state = "not_worn"
        else:
            state = "worn"
            dampers, more = _named_dampers(chosen, results, rules)
            warnings += more
    actions = evaluate_actions(rules.action_rules, _action_values(
        observed, rules, extra_values, chosen, eps, low, high, sigma, mismatch),
        ", ".join(f"δ{d}" for d in dampers))
    return Assessment(decision.method, results, None if chosen is None else chosen.name, eps,
                      low, high, sigma, k, decision.confidence, state, dampers, actions, reason,
                      tuple(warnings), mismatch)


def _action_values(observed: Mapping[str, ModalValues], rules: RuleSet,
                   extra: Mapping[str, float] | None, chosen: HypothesisResult | None,
                   eps: float | None, low: float | None, high: float | None,
                   sigma: float | None, mismatch: bool) -> dict[str, Value]:
    """The named values the action rules read; ε, its bounds and σ rounded to
    ``decision.digits`` as the reports print them."""
    digits = rules.decision.digits
    shown = {name: None if v is None else round(v, digits)
             for name, v in (("epsilon", eps), ("epsilon_low", low), ("epsilon_high", high),
                             ("sigma", sigma))}
    values: dict[str, Value] = {**shown, "hypothesis": None if chosen is None else chosen.name,
                                "inconclusive": chosen is None, "rules_mismatch": mismatch}
    for name, mode in observed.items():
        for parameter in SYMBOLS:
            values[f"{name}.{parameter}"] = mode.parameter(parameter)
    values.update({"thresholds.inspect": rules.thresholds.inspect,
                   "thresholds.replace": rules.thresholds.replace})
    values.update(extra or {})
    return values


def _curve_dict(curve: Curve, parameter: str) -> dict:
    fields = {k: (list(v) if isinstance(v, tuple) else v) for k, v in vars(curve).items()}
    return {"form": type(curve).__name__.lower(), **fields, "formula": curve.formula(SYMBOLS[parameter])}


def _fit_dict(h: HypothesisResult) -> dict | None:
    f = h.fit
    if f is None:
        return None
    return {"chi2": f.chi2 if math.isfinite(f.chi2) else None, "dof": f.dof, "birge": f.birge,
            "p_value": f.p_value, "fisher_sigma": f.fisher_sigma, "score": f.score
            if math.isfinite(f.score) else None, "edge": f.edge,
            "probability": h.probability}


def assessment_to_dict(a: Assessment) -> dict:
    """JSON-ready, deterministic form of an assessment (ε as a fraction of the nominal ε10;
    floats to ``jsonable.DIGITS`` significant digits)."""
    return plain({
        "method": a.method,
        "hypotheses": {
            h.name: {
                "description": h.description,
                "dampers": list(h.dampers),
                "estimates": [
                    {"mode": e.mode, "parameter": e.parameter, "value": e.value, "unit": e.unit,
                     "value_sigma": e.value_sigma, "scatter": e.scatter,
                     "model": _curve_dict(e.model, e.parameter), "epsilon": e.epsilon,
                     "epsilon_sigma": e.sigma, "out_of_range": e.out_of_range}
                    for e in h.estimates
                ],
                "mean": h.mean,
                "std": h.std,
                "n": h.n,
                "missing": list(h.missing),
                "expectations": [
                    {"mode": c.mode, "parameter": c.parameter, "expected": c.expected,
                     "tolerance": c.tolerance, "sigma": c.sigma, "unit": c.unit,
                     "measured": c.measured, "chi2": c.chi2, "status": c.status}
                    for c in h.checks
                ],
                "refused": h.refused,
                "fit": _fit_dict(h),
            }
            for h in a.hypotheses
        },
        "selected": a.selected,
        "state": a.state,
        "dampers": list(a.dampers),
        "epsilon": a.epsilon,
        "epsilon_low": a.epsilon_low,
        "epsilon_high": a.epsilon_high,
        "sigma": a.sigma,
        "k": a.k,
        "confidence": a.confidence,
        "actions": [{"action": x.action, "severity": x.severity, "message": x.message} for x in a.actions],
        "warnings": list(a.warnings),
        "inconclusive_reason": a.inconclusive_reason,
        "rules_mismatch": a.rules_mismatch,
        "epsilon_unit": "fraction of nominal ε10",
    })
