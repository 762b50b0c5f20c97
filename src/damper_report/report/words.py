"""The report's sentences from a ``TripResult`` and a ``Template``: shared by the PDF and the
workbook so that both say the same. Formatting only; every number comes from the result."""

from __future__ import annotations

import math
from dataclasses import dataclass
from datetime import datetime
from typing import TYPE_CHECKING

from ..assessment.actions import SEVERITIES, Action
from ..assessment.hypotheses import (Assessment, Check, Estimate, HypothesisResult,
                                     shown_probability)
from .template import Template

if TYPE_CHECKING:  # for annotations only: the fleet's words load no analysis
    from ..analysis import TripResult
    from ..assessment.comfort import ComfortResult

def worst(severities) -> str:
    """The most severe of ``severities`` (``ok`` when there is none)."""
    return max(severities, key=SEVERITIES.index, default="ok")


def verdict_severity(a: Assessment) -> str:
    """``inconclusive`` without a verdict, else the most severe action's severity."""
    return "inconclusive" if a.selected is None else worst(x.severity for x in a.actions)


def verdict_text(a: Assessment, t: Template) -> str:
    """E.g. ``ε = 0.71 ε10 ± 0.09 (95.45 %)``; the inconclusive heading without a verdict."""
    if a.selected is None:
        return t.texts.inconclusive
    return t.fill(
        t.texts.verdict_line, eps=a.epsilon, half_width=a.k * a.sigma, low=a.epsilon_low, high=a.epsilon_high,
        confidence=100.0 * a.confidence, k=a.k, hypothesis=t.hypothesis_symbol(a.selected),
    )


def dampers_text(dampers: tuple[int, ...]) -> str:
    """``δ1, δ2``."""
    return ", ".join(f"δ{d}" for d in dampers)


def worn_text(a: Assessment, t: Template) -> str:
    """What the verdict says of the dampers: no worn dampers, or the hypothesis (and the
    dampers named when the pair is uncertain); ``—`` without a verdict."""
    if a.state == "not_worn":
        return t.texts.no_worn
    if a.selected is None:
        return "—"
    words = hypothesis_words(a, t=t)
    if a.dampers != a.hypothesis(a.selected).dampers:
        words += f" — {t.texts.dampers_named}: {dampers_text(a.dampers)}"
    return words


@dataclass(frozen=True)
class ParameterRow:
    """One measured parameter of the hypothesis table: its value ± identification σ (None
    when not estimated), and per hypothesis its estimate or its expectation (None if
    neither)."""

    mode: str
    parameter: str
    value: float
    sigma: float | None
    unit: str
    cells: tuple[Estimate | Check | None, ...]


def parameter_rows(a: Assessment) -> list[ParameterRow]:
    """The rows of the hypothesis table (the seed paper's Table 4), the rows of one mode
    together, in the order the hypotheses name them."""
    keys: list[tuple[str, str]] = []
    found: dict[tuple[str, str], tuple[float, float | None, str]] = {}
    for h in a.hypotheses:
        for e in h.estimates:
            found.setdefault((e.mode, e.parameter), (e.value, e.value_sigma, e.unit))
        for c in h.checks:
            if c.measured is not None:
                found.setdefault((c.mode, c.parameter), (c.measured, c.measured_sigma, c.unit))
        for key in [(e.mode, e.parameter) for e in h.estimates] + \
                [(c.mode, c.parameter) for c in h.checks if c.measured is not None]:
            if key not in keys:
                keys.append(key)
    modes = list(dict.fromkeys(m for m, _ in keys))
    keys.sort(key=lambda key: modes.index(key[0]))
    rows = []
    for mode, parameter in keys:
        cells = tuple(
            next((e for e in h.estimates if (e.mode, e.parameter) == (mode, parameter)), None)
            or next((c for c in h.checks if (c.mode, c.parameter) == (mode, parameter)
                     and c.measured is not None), None)
            for h in a.hypotheses)
        value, sigma, unit = found[(mode, parameter)]
        sigma = sigma if sigma is not None else next(
            (e.value_sigma for h in a.hypotheses for e in h.estimates
             if (e.mode, e.parameter) == (mode, parameter) and e.value_sigma is not None), None)
        rows.append(ParameterRow(mode, parameter, value, sigma, unit, cells))
    return rows


def cell_text(cell: Estimate | Check | None, t: Template) -> str:
    """An estimate as ``0.54`` (``0.54 ± 0.07`` with its σ; ``*`` outside [0, 1]); an
    expectation as ``≈ 0.989`` (with its χ² share under the likelihood method)."""
    n = t.number
    if cell is None:
        return "—"
    if isinstance(cell, Check):
        chi2 = cell.chi2
        return f"≈ {n(cell.expected, '.3g')}" + ("" if chi2 is None else f" (χ² {n(chi2, '.1f')})")
    if not math.isfinite(cell.epsilon):
        return "—*"
    text = n(cell.epsilon, ".2f") + ("*" if cell.out_of_range else "")
    return text if cell.sigma is None or not math.isfinite(cell.sigma) else f"{text} ± {n(cell.sigma, '.2f')}"


def value_text(row: ParameterRow, t: Template) -> str:
    """The measured value, with its identification σ when known."""
    spec = {"frequency": ".3f", "damping": ".2f", "ratio": ".3f"}[row.parameter]
    text = t.number(row.value, spec)
    return text if row.sigma is None else f"{text} ± {t.number(row.sigma, spec)}"


def summary_rows(a: Assessment, t: Template) -> list[tuple[str, list[str]]]:
    """The rows under the hypothesis table: the paper's mean X̄ and σ (and the expectation
    checks), or the likelihood fit's ε, σ, χ²/ν and relative probability."""
    tx = t.texts
    def num(x: float | None) -> str:
        return "—" if x is None else t.number(x, ".2f")

    if a.method != "likelihood":
        rows = [(tx.mean, [num(h.mean) for h in a.hypotheses]),
                (tx.std, [num(h.std) for h in a.hypotheses])]
        if any(h.checks for h in a.hypotheses):
            rows.append((tx.expectation, [expectation_text(h, t) for h in a.hypotheses]))
        return rows
    fits = [h.fit for h in a.hypotheses]
    return [
        (tx.likelihood_epsilon, [num(h.mean) for h in a.hypotheses]),
        (tx.likelihood_sigma, [num(h.std) for h in a.hypotheses]),
        (tx.chi2, ["—" if f is None or f.epsilon is None else f"{t.number(f.chi2, '.1f')} / {f.dof}"
                   for f in fits]),
        (tx.probability, [num(None if h.probability is None else shown_probability(h.probability))
                          for h in a.hypotheses]),
    ]


def hypothesis_label(name: str, description: str | None, t: Template | None = None) -> str:
    """``ζ2 — the two leading dampers δ1, δ2``: the template's symbol and words for ``name``
    when it has them, else ``description`` (the rule file's); the symbol alone without either."""
    words = t.hypotheses.get(name, description) if t is not None else description
    symbol = t.hypothesis_symbol(name) if t is not None else name
    return symbol if words is None else f"{symbol} — {words}"


def hypothesis_words(a: Assessment, name: str | None = None, t: Template | None = None) -> str:
    """``hypothesis_label`` of hypothesis ``name`` (default: the selected) of ``a``."""
    name = name or a.selected
    if name is None:
        return "—"
    return hypothesis_label(name, a.hypothesis(name).description, t)


def check_text(c: Check, t: Template) -> str:
    """A failed expectation in the template's words (``bounce φ2 amplitude ratio … = 1.24
    outside the expected 1.008 ± 0.035``)."""
    unit = f" {c.unit}" if c.unit else ""
    return t.fill(
        t.texts.check_line, mode=t.mode_name(c.mode), parameter=parameter_name(c.parameter, t), measured=c.measured,
        expected=c.expected, tolerance=c.tolerance, unit=unit)


def expectation_text(h: HypothesisResult, t: Template) -> str:
    """``refused: <each failed check>``, ``held``, ``not checked (not measured)`` or ``—``
    when the hypothesis has no expectations."""
    failed = [c for c in h.checks if c.status == "failed"]
    if failed:
        return f"{t.texts.check_refused}: " + "; ".join(check_text(c, t) for c in failed)
    if any(c.status == "not_checked" for c in h.checks):
        return t.texts.check_not_checked
    return t.texts.check_held if h.checks else "—"


def inconclusive_reasons(r: TripResult, t: Template) -> list[tuple[str, str]]:
    """Why there is no verdict, as (label, text): the assessment's reason, then each named
    mode not identified with its band and reason."""
    n = t.number
    return [(t.texts.reason, t.say(r.inconclusive_reason or ""))] + [
        (t.texts.section_missing,
         f"{t.mode_name(m.name)} ({n(m.low_hz, 'g')}–{n(m.high_hz, 'g')} Hz): {t.say(m.reason)}")
        for m in r.identification.missing]


def action_text(action: Action, a: Assessment, t: Template) -> str:
    """The action in the template's words when it has them (``{dampers}`` filled in from the
    selected hypothesis), else the rule file's message."""
    if action.action not in t.actions:
        return action.message
    return t.actions[action.action].format(dampers=dampers_text(a.dampers))


def comfort_summary(c: ComfortResult | None, t: Template) -> str:
    """The worst comfort grade and the graded indices in one line."""
    if c is None:
        return t.texts.comfort_none
    graded = [x for x in c.checks if x.unit != "%"][:5]
    parts = [f"{t.say(x.name)} {t.number(x.value, '.2f')}{(' ' + x.unit) if x.unit else ''}: "
             f"{t.say(x.grade)}" for x in graded]
    return f"{getattr(t.texts.severity, worst(x.severity for x in c.checks))} — " + "; ".join(parts)


def trip_time(text: str | None) -> str:
    """``2026-11-23 11:00`` of an ISO 8601 date-time (seconds and UTC offset when it has
    them; as given when it is not one), ``—`` without."""
    if not text:
        return "—"
    try:
        when = datetime.fromisoformat(text)
    except ValueError:
        return text
    shown = when.strftime("%Y-%m-%d %H:%M" + (":%S" if when.second else ""))
    return shown + ("" if when.utcoffset() is None else when.strftime(" UTC%z"))


def speed_text(r: TripResult, t: Template) -> str | None:
    """The trip's speed: the metadata's, else the range of the steady stretches used (a
    recording with a speed channel); None when neither is known."""
    if r.meta.speed_kmh is not None:
        return f"{t.number(r.meta.speed_kmh, 'g')} km/h"
    used = [s for s in r.stretches if s.used] if r.speed_profile is not None else []
    if not used:
        return None
    return t.fill(t.texts.speed_used, low=min(s.min_speed_kmh for s in used),
                  high=max(s.max_speed_kmh for s in used))


def meta_rows(r: TripResult, t: Template) -> list[tuple[str, str]]:
    """Label and value of every trip fact shown on the first page."""
    m, texts = r.meta, t.texts

    def given(value: object, unit: str = "") -> str:
        return texts.not_given if value is None or value == "" else f"{value}{unit}"

    return [
        (texts.vehicle, given(m.vehicle)),
        (texts.car, given(m.car)),
        (texts.datetime, given(m.datetime and trip_time(m.datetime))),
        (texts.speed, given(speed_text(r, t))),
        (texts.load, given(m.load)),
        (texts.section, given(m.section)),
        (texts.direction, given(m.direction)),
        (texts.source, given(m.source)),
        (texts.duration, f"{t.number(r.duration_s, '.0f')} s"),
        (texts.sample_rate, f"{t.number(r.fs_hz, 'g')} Hz"),
        (texts.rules, f"{r.rules_name} ({r.rules_sha256[:12]})"),
        (texts.tool_version, f"damper-report {r.tool_version}"),
    ]


def parameter_label(parameter: str, t: Template) -> str:
    """``Ω (Hz)``, ``ξ (%)`` or the amplitude-ratio label."""
    return getattr(t.texts, f"param_{parameter}")


def parameter_name(parameter: str, t: Template) -> str:
    """The parameter's label without its unit (``Ω``, ``ξ``, ``amplitude ratio lead/trail``)."""
    return parameter_label(parameter, t).split(" (")[0]


def diagram_notes(r: TripResult, t: Template) -> list[str]:
    """Under the stabilisation diagram, when the named modes come from fits over different
    stretches: which fit the diagram shows, and where each other mode comes from."""
    def fill(text: str, fit) -> str:
        return t.fill(text, modes=", ".join(map(t.mode_name, fit.modes)), n=fit.stretches,
                      seconds=fit.duration_s, start=fit.settings.irf_start_s)

    return [fill(t.texts.diagram_fit if f.diagram else t.texts.other_fit, f)
            for f in sorted(r.fits, key=lambda f: not f.diagram)]
