"""The fleet report's words from a ``FleetMonth`` and a ``Template``: shared by the fleet PDF
and workbook so that both say the same. Formatting only; every number comes from the month."""

from __future__ import annotations

import json
from collections.abc import Iterable, Mapping

from ..fleet.store import TripRow
from ..fleet.trends import CarRank, FleetMonth, Prognosis
from .template import Template
from .words import dampers_text, hypothesis_label

RULE_KEYS = {"replace_below": "thresholds.replace", "inspect_below": "thresholds.inspect",
             "min_months": "prognosis.min_months", "k": "decision.k",
             "sigma_floor": "prognosis.sigma_floor", "digits": "decision.digits"}
"""The rule-file key of each fleet setting."""

Descriptions = Mapping[tuple[str, str], str]
"""(trip path, hypothesis name) → the rule file's description of the hypothesis."""


def descriptions(month: FleetMonth, trips: Iterable[TripRow]) -> dict[tuple[str, str], str]:
    """The rule file's hypothesis descriptions as stored with each ranked trip of ``month``."""
    ranked = {r.path for r in month.ranking}
    found = {}
    for row in trips:
        if row.path not in ranked or row.trip_json is None:
            continue
        hypotheses = json.loads(row.trip_json)["assessment"]["hypotheses"]
        found.update({(row.path, name): h["description"] for name, h in hypotheses.items()})
    return found


def month_trips(month: FleetMonth, trips: Iterable[TripRow]) -> list[TripRow]:
    """The store rows of ``month``'s trips and of its failures, by car, date and path."""
    failed = {f.path for f in month.failures}
    rows = [r for r in trips if r.month == month.month or r.path in failed]
    return sorted(rows, key=lambda r: (r.vehicle, r.car, r.datetime or "", r.path))


def car_name(vehicle: str, car: str) -> str:
    """``MAN-A 4``; the car alone without a vehicle."""
    return " ".join(part for part in (vehicle, car) if part)


def rank_hypothesis(rank: CarRank, known: Descriptions, t: Template) -> str:
    """The car's hypothesis in words (template words, else the rule file's); when which
    dampers are worn is uncertain, every plausible hypothesis and the dampers named; "no worn
    dampers" when none is worn; ``—`` without a verdict."""
    if rank.state == "not_worn":
        return t.texts.no_worn
    if rank.hypothesis is None:
        return "—"
    if rank.plausible:
        return t.fill(t.fleet.uncertain, dampers=dampers_text(rank.dampers),
                      hypotheses=", ".join(t.hypothesis_symbol(h) for h in rank.plausible))
    return hypothesis_label(rank.hypothesis, known.get((rank.path, rank.hypothesis)), t)


def rank_warnings(rank: CarRank, t: Template) -> str:
    """Why the car has no verdict, or — with one — its warnings, in the template's words, in
    one line (empty without)."""
    said = [rank.reason] if rank.epsilon is None and rank.reason else rank.warnings
    return "; ".join(t.say(w) for w in dict.fromkeys(said))


def action_name(action: str | None, t: Template) -> str:
    """The short name of a rule file's action in the template's words, ``—`` without."""
    if action is None:
        return "—"
    return t.fleet.actions.get(action, action.replace("_", " "))


def severity_name(severity: str | None, t: Template) -> str:
    return "—" if severity is None else getattr(t.texts.severity, severity)


def severity_colour(severity: str | None, t: Template) -> str:
    """The template's colour of ``severity`` ('#rrggbb'); the inconclusive one without."""
    return getattr(t.colours.severity, severity or "inconclusive")


def change_text(rank: CarRank, t: Template) -> str:
    """``-0.27 since 2026-10``, ``new`` for a car without an earlier verdict, else ``—``."""
    if rank.previous_month is None:
        return t.fleet.new
    if rank.delta_epsilon is None:
        return "—"
    return t.fill(t.fleet.change_line, delta=rank.delta_epsilon, month=rank.previous_month)


def prognosis_text(p: Prognosis, month: FleetMonth, t: Template) -> str:
    """The prognosis in the template's words."""
    f = t.fleet
    if p.status == "not_enough_history":
        return t.fill(f.not_enough_history, months=p.months, needed=month.settings.min_months)
    if p.status == "crossed":
        return t.fill(f.crossed, threshold=p.threshold)
    if p.status == "no_falling_trend":
        return t.fill(f.no_falling_trend, slope=p.slope_per_year,
                                         spread=month.settings.k * p.slope_sigma_per_year)
    return t.fill(f.crossing, threshold=p.threshold, date=p.date or f.no_date,
                             low=p.date_low or "—", high=p.date_high or f.no_date,
                             k=month.settings.k)


def number(value: float | None, t: Template, spec: str = ".2f") -> str:
    return "—" if value is None else t.number(value, spec)


def interval_text(rank: CarRank, t: Template) -> str:
    """``0.40 … 0.45``, ``—`` without a verdict."""
    if rank.epsilon_low is None or rank.epsilon_high is None:
        return "—"
    return f"{t.number(rank.epsilon_low)} … {t.number(rank.epsilon_high)}"


def summary_rows(month: FleetMonth, t: Template) -> list[tuple[str, int]]:
    """(label, count) of the month's headline numbers."""
    s, f = month.summary, t.fleet
    return [(f.cars, s.cars), (f.trips, s.trips), (f.inconclusive, s.inconclusive),
            (f.failed, s.failed)]
