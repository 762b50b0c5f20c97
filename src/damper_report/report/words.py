"""The report's sentences from a ``TripResult`` and a ``Template``: shared by the PDF and the
workbook so that both say the same. Formatting only; every number comes from the result."""

from __future__ import annotations

from ..analysis import TripResult
from ..assessment.actions import Action
from ..assessment.comfort import ComfortResult
from ..assessment.hypotheses import Assessment
from .template import Template

SEVERITY_ORDER = {"ok": 0, "info": 1, "warning": 2, "alarm": 3}


def worst(severities) -> str:
    """The most severe of ``severities`` (``ok`` when there is none)."""
    return max(severities, key=SEVERITY_ORDER.__getitem__, default="ok")


def verdict_severity(a: Assessment) -> str:
    """``inconclusive`` without a verdict, else the most severe action's severity."""
    return "inconclusive" if a.selected is None else worst(x.severity for x in a.actions)


def verdict_text(a: Assessment, t: Template) -> str:
    """E.g. ``ε = 0.71 ε10 ± 0.09 (95.45 %)``; the inconclusive heading without a verdict."""
    if a.selected is None:
        return t.texts.inconclusive
    return t.texts.verdict_line.format(
        eps=a.epsilon, half_width=a.k * a.sigma, low=a.epsilon_low, high=a.epsilon_high,
        confidence=100.0 * a.confidence, k=a.k, hypothesis=t.hypothesis_symbol(a.selected),
    )


def hypothesis_words(a: Assessment, name: str | None = None, t: Template | None = None) -> str:
    """``ζ2 — the two leading dampers δ1, δ2`` for hypothesis ``name`` (default: the selected),
    in the template's words when it has them, else the rule file's description."""
    name = name or a.selected
    if name is None:
        return "—"
    h = a.hypothesis(name)
    words = t.hypotheses.get(name, h.description) if t is not None else h.description
    symbol = t.hypothesis_symbol(name) if t is not None else name
    return f"{symbol} — {words}"


def action_text(action: Action, a: Assessment, t: Template) -> str:
    """The action in the template's words when it has them (``{dampers}`` filled in from the
    selected hypothesis), else the rule file's message."""
    if action.action not in t.actions:
        return action.message
    dampers = "" if a.selected is None else ", ".join(f"δ{d}" for d in a.hypothesis(a.selected).dampers)
    return t.actions[action.action].format(dampers=dampers)


def comfort_summary(c: ComfortResult | None, t: Template) -> str:
    """The worst comfort grade and the graded indices in one line."""
    if c is None:
        return t.texts.comfort_none
    graded = [x for x in c.checks if x.unit != "%"][:5]
    parts = [f"{t.say(x.name)} {x.value:.2f}{(' ' + x.unit) if x.unit else ''}: {t.say(x.grade)}" for x in graded]
    return f"{getattr(t.texts.severity, worst(x.severity for x in c.checks))} — " + "; ".join(parts)


def meta_rows(r: TripResult, t: Template) -> list[tuple[str, str]]:
    """Label and value of every trip fact shown on the first page."""
    m, texts = r.meta, t.texts

    def given(value: object, unit: str = "") -> str:
        return texts.not_given if value is None or value == "" else f"{value}{unit}"

    return [
        (texts.vehicle, given(m.vehicle)),
        (texts.car, given(m.car)),
        (texts.datetime, given(m.datetime)),
        (texts.speed, given(None if m.speed_kmh is None else f"{m.speed_kmh:g}", " km/h")),
        (texts.load, given(m.load)),
        (texts.section, given(m.section)),
        (texts.direction, given(m.direction)),
        (texts.source, given(m.source)),
        (texts.duration, f"{r.duration_s:.0f} s"),
        (texts.sample_rate, f"{r.fs_hz:g} Hz"),
        (texts.rules, f"{r.rules_name} ({r.rules_sha256[:12]})"),
        (texts.tool_version, f"damper-report {r.tool_version}"),
    ]


def parameter_label(parameter: str, t: Template) -> str:
    """``Ω (Hz)``, ``ξ (%)`` or the amplitude-ratio label."""
    return getattr(t.texts, f"param_{parameter}")
