"""Regression models from a modal table: per (hypothesis, mode, parameter) the form that fits
best, kept when it is monotone and its |R| reaches the rule file's ``calibration.min_r``.

With several runs (seeds, recordings) per damper state the fit goes through the mean of the
identified values at each state, as the paper's Table 2 has one value per state; R then judges
the trend, and ``rms_epsilon`` (the ε error of the single runs) their scatter. The model's
``scatter`` (x units) is what the single runs scatter about the curve beyond their own
identification uncertainty (``extra_scatter``). A fit left out
(no monotone form, or |R| too low) is judged for steadiness (see ``expectation``): steady
values become the hypothesis' expected value instead of a model.

"Best" is the highest adjusted R² of ε predicted against ε simulated (the same measure for
every form; adjusted so that the three-coefficient polynomial must earn its extra term). A
polynomial whose vertex lies inside the data's x range is not monotone there, so it cannot be
inverted and is not a candidate; linear, exponential and power forms are always monotone. R in
the rules and the provenance is √R² of ε (for a linear fit, the paper's √R²).
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np

from numpy.exceptions import RankWarning
from numpy.polynomial import Polynomial as _NpPolynomial
from scipy import special

from ..assessment.regression import (Curve, Exponential, Fit, Forward, Linear, Polynomial,
                                     Power, fit)
from .expectation import Steadiness, steadiness
from .scatter import extra_scatter, rms_sigma
from .table import Key, ModalTable

PARAMETERS = ("frequency", "damping", "ratio")
FEWEST_STATES = 3
"""A model needs its hypothesis identified at this many distinct damper states at least."""
CONSTANT_SPREAD = 1e-8
"""A parameter whose runs all lie within this fraction of their size of each other is
constant: it does not change with ε, so it carries no information about ε (and a spread that
small is below the 10 significant digits the rule file keeps of a model, and far below any
identification's precision). It is left out of the rules."""


def constant_value(x: np.ndarray) -> float | None:
    """The value of runs ``x`` that are all the same (within ``CONSTANT_SPREAD``), else None
    (also for fewer than two runs, which say nothing about a change)."""
    if x.size < 2:
        return None
    top = float(np.max(np.abs(x)))
    return float(np.mean(x)) if float(np.ptp(x)) <= CONSTANT_SPREAD * top else None


@dataclass(frozen=True)
class ModelFit:
    """The chosen fit of one (hypothesis, mode, parameter); ``fit`` None when no form could be
    fitted (``note`` says why); ``r`` = √R² of ε; ``used`` when |r| ≥ the threshold."""

    hypothesis: str
    mode: str
    parameter: str
    fit: Fit | None
    r: float | None
    n: int
    used: bool
    note: str
    x: np.ndarray
    epsilon: np.ndarray
    sigma: np.ndarray | None = None
    """The runs' identification σ (x units; NaN = unknown)."""
    rms_epsilon: float | None = None
    """R.m.s. of ε predicted from each single run against its true ε."""
    scatter: float | None = None
    """Std of the runs about the fitted curve beyond their identification σ (x units)."""
    id_sigma: float | None = None
    """R.m.s. of the runs' identification σ (x units), None when not known."""
    steadiness: Steadiness | None = None
    """For a left-out fit: whether its values are steady across ε (then an expectation)."""
    constant: bool = False
    """Every run gives the same value (``constant_value``): no information about ε, left out
    of the rules (of every hypothesis', as they compare on the same parameters)."""
    unfitted: tuple[str, ...] = ()
    """Forms that could not be fitted because they overflow on these values (``NOT_FINITE``);
    with ``fit`` None, no form was left."""

    @property
    def expected(self) -> tuple[float, float, float] | None:
        """(value, tolerance, scatter) the rules expect for a left-out steady fit, else None
        (also for a zero tolerance: a band of no width is no expectation)."""
        s = self.steadiness
        if s is None or not s.steady or not s.tolerance > 0:
            return None
        return s.mean, s.tolerance, s.scatter

    @property
    def describes(self) -> bool:
        """Whether the rules get a term for this fit: a model or an expectation."""
        return self.used or self.expected is not None

    @property
    def form(self) -> str | None:
        return None if self.fit is None else _form_name(self.fit.curve)


def _form_name(curve: Curve) -> str:
    return type(curve).__name__.lower()


def monotone_domain(curve: Polynomial, low: float, high: float) -> tuple[float, float] | None:
    """The x range around [low, high] on which the degree-2 ``curve`` is monotone (from its
    vertex to one data span beyond the data), or None when the vertex is inside [low, high]."""
    c = curve.coefficients
    if len(c) < 3 or c[2] == 0:
        return (max(0.0, low - (high - low)), high + (high - low))
    vertex = -c[1] / (2 * c[2])
    if vertex <= low:
        return (max(0.0, vertex), high + (high - low))
    if vertex >= high:
        return (max(0.0, low - (high - low)), vertex)
    return None


NOT_FINITE = "not finite"
"""Why a form that was fitted is no candidate: its coefficients, or its ε at the data, or x at
their ε, overflow (values packed too close together, or spread over too many orders of
magnitude, for the form)."""


def _parameters(curve: Curve) -> tuple[float, ...]:
    return curve.coefficients if isinstance(curve, Polynomial | Forward) else (curve.a, curve.b)


def finite_on(curve: Curve, x: np.ndarray, eps: np.ndarray) -> bool:
    """Whether ``curve`` can stand for the runs (x, ε): its coefficients finite (and a non-zero
    scale and rate for the forms that need one), ε(x) finite at every x, the squared ε errors
    finite, and x(ε) nowhere infinite (NaN is where a form never reaches, e.g. ε ≤ 0)."""
    if not all(np.isfinite(_parameters(curve))):
        return False
    if isinstance(curve, Exponential | Power) and not (curve.a > 0 and curve.b != 0):
        return False
    if isinstance(curve, Linear) and curve.a == 0:
        return False
    with np.errstate(all="ignore"):
        at_x = np.array([curve.evaluate(v) for v in x], dtype=float)
        squared = float(np.sum((at_x - eps) ** 2))
        at_eps = np.asarray(curve.predict(eps), dtype=float)
    return bool(np.all(np.isfinite(at_x)) and np.isfinite(squared)
                and not np.any(np.isinf(at_eps)))


def _scored(form: str, x: np.ndarray, eps: np.ndarray) -> tuple[Fit, float, float] | str | None:
    """The fit of ``form``, its R² and adjusted R² of ε; None when it cannot be fitted or
    is not monotone over the data, ``NOT_FINITE`` when it overflows (``finite_on``)."""
    try:
        with np.errstate(all="ignore"), warnings.catch_warnings():
            warnings.simplefilter("ignore", RankWarning)   # judged by R and finite_on instead
            result = fit(form, x, eps)
    except ValueError:
        return None
    curve = result.curve
    if not all(np.isfinite(_parameters(curve))):
        return NOT_FINITE
    if isinstance(curve, Polynomial):
        domain = monotone_domain(curve, float(x.min()), float(x.max()))
        if domain is None:
            return None
        curve = Polynomial(curve.coefficients, domain)
        result = Fit(curve, result.r, result.r2, result.n)
    if not finite_on(curve, x, eps):
        return NOT_FINITE
    predicted = np.array([curve.evaluate(v) for v in x])
    total = float(np.sum((eps - eps.mean()) ** 2))
    r2 = 1.0 - float(np.sum((eps - predicted) ** 2)) / total if total > 0 else 0.0
    if not np.isfinite(r2):
        return NOT_FINITE
    terms = 2 if form == "polynomial" else 1
    adjusted = 1.0 - (1.0 - r2) * (x.size - 1) / (x.size - terms - 1)
    return result, r2, adjusted


def ranked_fits(x: np.ndarray, eps: np.ndarray, forms: Sequence[str]
                ) -> tuple[list[tuple[Fit, float]], list[str]]:
    """The candidates of ``forms``, highest adjusted R² of ε first, each with its R = √R²;
    and the forms whose fit is not finite on these values."""
    scored, overflow = [], []
    for form in forms:
        s = _scored(form, x, eps)
        if s == NOT_FINITE:
            overflow.append(form)
        elif s is not None:
            scored.append(s)
    scored.sort(key=lambda s: -s[2])
    return [(chosen, float(np.sqrt(max(r2, 0.0)))) for chosen, r2, _ in scored], overflow


def best_fit(x: np.ndarray, eps: np.ndarray, forms: Sequence[str]) -> tuple[Fit, float] | None:
    """The candidate of ``forms`` with the highest adjusted R² of ε, and its R = √R² (None
    when no form gives a monotone, finite fit)."""
    ranked, _ = ranked_fits(x, eps, forms)
    return ranked[0] if ranked else None


def complete_parameters(fits: Sequence[ModelFit], expect_k: float) -> tuple[ModelFit, ...]:
    """``fits`` completed so that every hypothesis describes every parameter some hypothesis
    uses — the likelihood method compares hypotheses on the same measured parameters. A
    hypothesis lacking one gets a broad expectation (the mean of its runs ± their spread); a
    parameter some hypothesis has no runs of is left out of every hypothesis."""
    hypotheses = list(dict.fromkeys(f.hypothesis for f in fits))
    by_key: dict[Key, dict[str, ModelFit]] = {}
    for f in fits:
        by_key.setdefault((f.mode, f.parameter), {})[f.hypothesis] = f
    out = {}
    for key, per in by_key.items():
        used = any(f.describes for f in per.values())
        complete = used and all(h in per and per[h].x.size >= 2 and not per[h].constant
                                for h in hypotheses)
        for h, f in per.items():
            if used and not complete:
                f = replace(f, used=False, steadiness=None,
                            note=f.note if f.constant else
                            f"left out: {_lacking(key, per, hypotheses)} (hypotheses "
                            f"compare on the same parameters)")
            elif complete and not f.describes:
                f = _fallback(f, expect_k)
            out[(h, key)] = f
    return tuple(out[(f.hypothesis, (f.mode, f.parameter))] for f in fits)


def _lacking(key: Key, per: dict[str, ModelFit], hypotheses: Sequence[str]) -> str:
    """Which hypotheses cannot describe ``key`` and why: no runs of it, or a constant."""
    none = sorted(h for h in hypotheses if h not in per or per[h].x.size < 2)
    same = sorted(h for h in hypotheses if h in per and per[h].constant)
    parts = [f"{', '.join(none)} {'has' if len(none) == 1 else 'have'} no runs of {key[0]} "
             f"{key[1]}"] if none else []
    parts += [f"{', '.join(same)} {'gives' if len(same) == 1 else 'give'} the same {key[0]} "
              f"{key[1]} in every run, no information about ε"] if same else []
    return "; ".join(parts)


def _fallback(f: ModelFit, expect_k: float) -> ModelFit:
    """A term for a parameter another hypothesis uses: a broad expectation, the mean of the
    runs ± their spread. Not the weak curve: inverted, a curve of ε fitted on a parameter it
    hardly explains claims that the parameter swings widely with ε (regression dilution)."""
    sigma = np.full(f.x.size, np.nan) if f.sigma is None else f.sigma
    std = float(f.x.std(ddof=1))
    broad = Steadiness(float(f.x.mean()), std, std, None, expect_k * std,
                       extra_scatter(f.x - f.x.mean(), sigma, 1))
    return replace(f, used=False, steadiness=broad,
                   note=f"no usable trend; kept because another hypothesis uses this parameter: "
                        f"expect its mean {broad.mean:.4g} ± {broad.tolerance:.2g} (the spread "
                        f"of its runs)")


def fit_table(table: ModalTable, forms: Sequence[str], min_r: float,
              expect_k: float, trend_p: float = 0.001) -> tuple[ModelFit, ...]:
    """Every (hypothesis, mode, parameter) of ``table`` fitted (see the module docstring);
    a left-out steady one expects mean ± ``expect_k`` × the std of its runs."""
    out = []
    for hypothesis in table.hypotheses:
        for key in table.keys:
            out.append(_fit_one(table, hypothesis, key, forms, min_r, expect_k, trend_p))
    return tuple(out)


def model_scatter(curve: Curve, x: np.ndarray, eps: np.ndarray, sigma: np.ndarray
                  ) -> float | None:
    """The scatter of the runs ``x`` about ``curve`` beyond their identification ``sigma``
    (``extra_scatter`` of x − g(ε), g the model's inverse)."""
    terms = len(curve.coefficients) if isinstance(curve, Polynomial) else 2
    return extra_scatter(x - curve.predict(eps), sigma, terms)


def fit_forward(eps: np.ndarray, x: np.ndarray) -> tuple[Fit, float]:
    """x as a polynomial of ε by least squares over the runs: degree 2 when it is monotone
    over the calibrated ε and earns its term (higher adjusted R² of x), else degree 1; the
    fit, and the p-value of the degree-1 slope (is there a trend at all?)."""
    domain = (float(eps.min()), float(eps.max()))
    candidates = []
    for degree in (1, 2):
        if x.size <= degree + 1:
            continue
        coef = _NpPolynomial.fit(eps, x, degree).convert().coef
        coef = tuple(float(c) for c in coef) + (0.0,) * (degree + 1 - len(coef))
        curve = Forward(coef, domain)
        if degree == 2 and not curve.monotone():
            continue
        residual = x - curve.predict(eps)
        total = float(np.sum((x - x.mean()) ** 2))
        r2 = 1.0 - float(np.sum(residual ** 2)) / total if total > 0 else 0.0
        adjusted = 1.0 - (1.0 - r2) * (x.size - 1) / (x.size - degree - 1)
        candidates.append((adjusted, Fit(curve, float(np.sqrt(max(r2, 0.0))), r2, int(x.size))))
    best = max(candidates, key=lambda c: c[0])[1]
    line = candidates[0][1].curve.coefficients
    residual = x - (line[0] + line[1] * eps)
    dof = x.size - 2
    spread = float(np.sum((eps - eps.mean()) ** 2))
    se = float(np.sqrt(np.sum(residual ** 2) / dof / spread)) if dof > 0 and spread > 0 else 0.0
    p = float(2 * special.stdtr(dof, -abs(line[1]) / se)) if se > 0 else float(line[1] == 0)
    return best, p


def _fit_forward_one(hypothesis: str, key: Key, x: np.ndarray, eps: np.ndarray,
                     sigma: np.ndarray, trend_p: float, expect_k: float) -> ModelFit:
    """A forward model when the trend is significant, else a steady expectation."""
    mode, parameter = key
    id_sigma = rms_sigma(sigma)
    with np.errstate(all="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore", RankWarning)
        result, p = fit_forward(eps, x)
        single = np.array([result.curve.evaluate(v) for v in x])
        rms = float(np.sqrt(np.nanmean((single - eps) ** 2)))
        terms = len(result.curve.coefficients)
        scatter = extra_scatter(x - result.curve.predict(eps), sigma, terms)
    if not all(np.isfinite([*_parameters(result.curve), result.r, p, rms,
                            0.0 if scatter is None else scatter])):
        return ModelFit(hypothesis, mode, parameter, None, None, int(x.size), False,
                        f"forward cannot be fitted: {NOT_FINITE} on these values "
                        f"({_span(x)}); left out", x, eps, sigma, id_sigma=id_sigma,
                        unfitted=("forward",))
    if p < trend_p:
        return ModelFit(hypothesis, mode, parameter, result, result.r, int(x.size), True,
                        f"trend p = {p:.1g}", x, eps, sigma, rms, scatter, id_sigma)
    steady = steadiness(x, eps, expect_k, sigma)
    if not steady.steady:
        steady = replace(steady, tolerance=expect_k * steady.std,
                         scatter=extra_scatter(x - x.mean(), sigma, 1))
    return ModelFit(hypothesis, mode, parameter, result, result.r, int(x.size), False,
                    f"no significant trend (p = {p:.2g} ≥ {trend_p:g}): expect "
                    f"{steady.mean:.4g} ± {steady.tolerance:.2g}", x, eps, sigma, rms, scatter,
                    id_sigma, steady)


def _fit_one(table: ModalTable, hypothesis: str, key: Key, forms: Sequence[str],
             min_r: float, expect_k: float, trend_p: float = 0.001) -> ModelFit:
    x, eps, sigma = table.series(hypothesis, key)
    mode, parameter = key
    value = constant_value(x)
    if value is not None:
        return ModelFit(hypothesis, mode, parameter, None, None, int(x.size), False,
                        f"constant: {value:.6g} in every run, no information about ε; left out",
                        x, eps, sigma, id_sigma=rms_sigma(sigma), constant=True)
    if np.unique(eps).size < FEWEST_STATES:
        return ModelFit(hypothesis, mode, parameter, None, None, int(x.size), False,
                        f"identified at {np.unique(eps).size} damper states; at least "
                        f"{FEWEST_STATES} needed",
                        x, eps, sigma)
    if tuple(forms) == ("forward",):
        return _fit_forward_one(hypothesis, key, x, eps, sigma, trend_p, expect_k)
    states = np.unique(eps)
    means = np.array([x[eps == e].mean() for e in states])
    ranked, overflow = ranked_fits(means, states, forms)
    id_sigma = rms_sigma(sigma)
    for result, r in ranked:    # the best whose ε at every single run is finite, too
        if finite_on(result.curve, x, eps):
            with np.errstate(all="ignore"):
                scatter = model_scatter(result.curve, x, eps, sigma)
            if scatter is None or np.isfinite(scatter):
                break
        overflow.append(_form_name(result.curve))
    else:
        steady = steadiness(x, eps, expect_k, sigma)
        why = (f"{', '.join(overflow)} cannot be fitted: {NOT_FINITE} on these values "
               f"({_span(x)})" if overflow else f"no monotone fit among {', '.join(forms)}")
        return ModelFit(hypothesis, mode, parameter, None, None, int(x.size), False,
                        f"{why}; {steady.note()}", x, eps, sigma, id_sigma=id_sigma,
                        steadiness=steady, unfitted=tuple(overflow))
    used = r >= min_r
    steady = None if used else steadiness(x, eps, expect_k, sigma)
    note = "" if steady is None else f"|R| {r:.3f} < {min_r:g}: left out; {steady.note()}"
    single = np.array([result.curve.evaluate(v) for v in x])
    rms = float(np.sqrt(np.mean((single - eps) ** 2)))
    return ModelFit(hypothesis, mode, parameter, result, r, int(x.size), used, note, x, eps,
                    sigma, rms, scatter, id_sigma, steady)


def _span(x: np.ndarray) -> str:
    """The range of the runs' values, for a note."""
    return f"{float(x.min()):.7g} to {float(x.max()):.7g}"
