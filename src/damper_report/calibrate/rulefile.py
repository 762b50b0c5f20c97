"""The calibrated rule file: ``extends`` the base rules, replaces every hypothesis' models with
the fitted ones and its expectations with the steady left-out fits' (see ``expectation``),
and records where they came from (``provenance``)."""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import yaml

from ..assessment.regression import Forward, Polynomial
from ..assessment.ruleset import ExpectationRule, FitRecord, Provenance, RuleSet, packaged_rules_dir
from ..errors import InconclusiveError
from .fitting import FEWEST_STATES, ModelFit


def constant_keys(fits: Sequence[ModelFit]) -> set[tuple[str, str]]:
    """(mode, parameter) that some hypothesis gives the same in every run (left out of all)."""
    return {(f.mode, f.parameter) for f in fits if f.constant}


def _number(value: float) -> float:
    """``value`` with 10 significant digits (enough for polynomial coefficients)."""
    return float(f"{value:.10g}")


def model_entry(model: ModelFit) -> dict:
    """The rule file's entry of a fitted model (x in Hz, % or ratio)."""
    curve = model.fit.curve
    entry: dict = {"mode": model.mode, "parameter": model.parameter, "form": model.form}
    if isinstance(curve, Polynomial | Forward):
        entry["coefficients"] = [_number(c) for c in curve.coefficients]
        entry["domain"] = [_number(v) for v in curve.domain]
    else:
        entry["a"], entry["b"] = _number(curve.a), _number(curve.b)
    entry["r"] = round(model.r, 4)
    if model.scatter is not None:
        entry["scatter"] = _significant(model.scatter)
    return entry


def _significant(value: float) -> float:
    """``value`` with 3 significant digits (a scatter is known to a few per cent)."""
    return float(f"{value:.3g}")


def expectation_entry(model: ModelFit) -> ExpectationRule | None:
    """The rule file's ``expect`` entry of a left-out steady fit (value in Hz, % or ratio)."""
    if model.expected is None:
        return None
    value, tolerance, scatter = model.expected
    # 4 decimals, more when the tolerance is finer, so that rounding moves the value by at
    # most a twentieth of its tolerance
    decimals = max(4, 1 - math.floor(math.log10(tolerance)))
    return ExpectationRule(mode=model.mode, parameter=model.parameter,
                           value=round(value, decimals), tolerance=float(f"{tolerance:.2g}"),
                           scatter=None if scatter is None else _significant(scatter))


def fit_records(fits: Sequence[ModelFit]) -> tuple[FitRecord, ...]:
    return tuple(FitRecord(hypothesis=f.hypothesis, mode=f.mode, parameter=f.parameter,
                           form=f.form, r=None if f.r is None else round(f.r, 4), n=f.n,
                           used=f.used, note=f.note,
                           rms_epsilon=None if f.rms_epsilon is None else round(f.rms_epsilon, 4),
                           scatter=None if f.scatter is None else _significant(f.scatter),
                           id_sigma=None if f.id_sigma is None else _significant(f.id_sigma),
                           expect=expectation_entry(f))
                 for f in fits)


EXTRAPOLATION = 0.2
"""How far above the highest calibrated state (fraction of ε10) the rules still judge a car."""


def epsilon_range(provenance: Provenance) -> list[float]:
    """The ε range calibrated rules judge: from 0 (dampers removed, the paper's validation
    point) to ``EXTRAPOLATION`` above the highest state calibrated."""
    top = max(provenance.epsilons, default=1.0)
    return [0.0, round(top + EXTRAPOLATION, 6)]


def _extends(base: RuleSet, folder: Path | None) -> str:
    """How the new rules name their base: a packaged one by its name, another by its path
    relative to the new file's ``folder`` (so that both can move together), else absolute."""
    source = Path(base.source).resolve()
    if source.parent == packaged_rules_dir().resolve():
        return source.name
    if folder is None:
        return str(source)
    return Path(os.path.relpath(source, Path(folder).resolve())).as_posix()


def rules_yaml(base: RuleSet, fits: Sequence[ModelFit], provenance: Provenance, name: str,
               vehicle: str, vehicles: Sequence[str] = (), folder: Path | None = None) -> str:
    """The calibrated rule file as YAML text. InconclusiveError when a hypothesis of ``base``
    is left without any usable model (the parent's models would otherwise show through)."""
    for hyp_name in base.hypotheses:
        states = max((np.unique(f.epsilon).size for f in fits if f.hypothesis == hyp_name),
                     default=0)
        if states < FEWEST_STATES:
            raise InconclusiveError(
                f"calibration: hypothesis {hyp_name} was identified at {states} damper "
                f"state(s); at least {FEWEST_STATES} are needed (record or simulate it at more "
                "states)")
    hypotheses = {}
    constants = constant_keys(fits)
    for hyp_name, hyp in base.hypotheses.items():
        models = [model_entry(f) for f in fits if f.hypothesis == hyp_name and f.used]
        if not models:
            tried = [f for f in fits if f.hypothesis == hyp_name]
            constant = [f"{f.mode} {f.parameter}" for f in tried
                        if (f.mode, f.parameter) in constants]
            overflow = [f"{f.mode} {f.parameter} ({', '.join(f.unfitted)})" for f in tried
                        if f.fit is None and f.unfitted]
            why = ([f"{', '.join(constant)} left out: the same in every run of some "
                    f"hypothesis, no information about ε"] if constant else []) + (
                   [f"no form could be fitted to {', '.join(overflow)}: not finite on their "
                    f"values"] if overflow else [])
            raise InconclusiveError(
                f"calibration: hypothesis {hyp_name} has no model: none of its {len(tried)} "
                f"parameters has a significant trend with ε (forward) or |R| ≥ "
                f"{provenance.min_r:g} (the paper's forms)"
                + (f" ({'; '.join(why)})" if why else "")
                + "; add damper states or runs" + (", or give another --form" if overflow else ""))
        expect = [entry.model_dump() for f in fits
                  if f.hypothesis == hyp_name and (entry := expectation_entry(f)) is not None]
        hypotheses[hyp_name] = {"description": hyp.description, "dampers": list(hyp.dampers),
                                "models": models, "expect": expect}
    left_out = [f for f in fits if not f.used]
    header = [
        f"# Rules calibrated by {provenance.tool} on {provenance.date} from {provenance.source}",
        f"# ({', '.join(provenance.inputs) or 'no file'}). Units: frequency Hz, damping %,",
        "# ratio = leading/trailing car-body amplitude; ε is a fraction of the nominal ε10.",
        "# A `forward` model gives the parameter as a polynomial of ε (fitted with ε exact); it",
        "# is kept when its trend is significant, otherwise the parameter becomes an `expect`",
        "# entry (its mean). Each `scatter` is the std of the runs about the model beyond their",
        "# own identification σ; decision.method likelihood combines them (see the README).",
        "# Parameters left out as models:",
        *[f"#   {f.hypothesis} {f.mode} {f.parameter}: {f.note}" for f in left_out],
        "",
    ]
    top = {"extends": _extends(base, folder), "schema": 1, "name": name,
           "description": f"Calibrated for {vehicle} by the virtual test of the seed paper "
                          f"(regenerate with damper-report calibrate).",
           "vehicle": vehicle, "vehicles": list(vehicles)}
    body = [yaml.safe_dump(top, sort_keys=False, allow_unicode=True, width=100),
            yaml.safe_dump({"hypotheses": hypotheses}, sort_keys=False, allow_unicode=True,
                           width=100, default_flow_style=None),
            yaml.safe_dump({"decision": {"method": "likelihood",
                                         "epsilon_range": epsilon_range(provenance)}},
                           sort_keys=False, default_flow_style=None),
            yaml.safe_dump({"provenance": provenance.model_dump(mode="json")}, sort_keys=False,
                           allow_unicode=True, width=100, default_flow_style=None)]
    return "\n".join(header) + "\n".join(body)
