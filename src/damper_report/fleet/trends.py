"""The month of a fleet from store rows: summary, ranking, trends, prognosis, failures.

A car's verdict of a month is the joint estimate over all its trips of the month: their
modal parameters pooled (``assessment.pooling``: the trips' likelihoods multiply, the models'
scatter stays whole) and assessed once with the car's rules — the trips since a change of the
car, when the trips disagree; ranking, chart, summary and workbook all show that one verdict,
and its actions are decided on the value printed. The trend is the car's monthly verdicts;
the prognosis never dates a crossing in the past (already crossed: now).

Pure functions over ``TripRow`` values; ε is a fraction of the nominal ε10. Trip times are
days since 1970-01-01 (UTC; a date-time without zone is taken as UTC).
"""

from __future__ import annotations

import json
import math
import re
from collections import Counter
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, replace
from datetime import datetime, timedelta, timezone
from typing import Literal

import numpy as np

from ..analysis import JSON_SCHEMA as TRIP_SCHEMA
from ..assessment.actions import EXTRA_NAMES, SEVERITIES, most_severe
from ..assessment.hypotheses import (Assessment, ModalValues, assess, clear_choice,
                                     plausible)
from ..assessment.pooling import pool_observed
from ..assessment.ruleset import RuleSet
from ..errors import InputError
from ..jsonable import plain
from .store import TripRow

JSON_SCHEMA = "damper-report/fleet@1"
_MONTH = re.compile(r"^\d{4}-(0[1-9]|1[0-2])$")
_EPOCH = datetime(1970, 1, 1, tzinfo=timezone.utc)


@dataclass(frozen=True)
class FleetSettings:
    """Fleet thresholds on ε (fractions of ε10), the history a prognosis needs (months), the
    coverage factor ``k`` of its interval, and the smallest trip σ used as a weight: a trip σ
    comes from 2-4 estimates and can be near 0 by chance."""

    replace_below: float = 0.6
    inspect_below: float = 0.8
    min_months: int = 3
    k: float = 2.0
    sigma_floor: float = 0.05
    digits: int = 2
    """Decimals of ε as printed; the band is decided on ε so rounded."""


def fleet_settings(rules: RuleSet) -> FleetSettings:
    """The fleet settings a rule file gives: its ε thresholds, prognosis and coverage k."""
    return FleetSettings(replace_below=rules.thresholds.replace,
                         inspect_below=rules.thresholds.inspect,
                         min_months=rules.prognosis.min_months, k=rules.decision.k,
                         sigma_floor=rules.prognosis.sigma_floor, digits=rules.decision.digits)


@dataclass(frozen=True)
class Summary:
    """Counts of the month. A car's state is the most severe action of its month verdict."""

    trips: int
    """Trips of the month analysed (conclusive or not)."""
    inconclusive: int
    failed: int
    """Trips that could not be analysed (of the month, or of unknown date)."""
    cars: int
    cars_by_severity: tuple[tuple[str, int], ...]
    """(severity, cars), most severe first; severities without cars are left out."""
    cars_by_action: tuple[tuple[str, int], ...]
    """(action, cars), by action name."""


@dataclass(frozen=True)
class CarRank:
    """A car's place in the month: its verdict pooled over the month's trips (ε, ε ± kσ with
    the rule file's k), the most severe of its actions, and how many trips it pooled."""

    vehicle: str
    car: str
    path: str
    datetime: str | None
    epsilon: float | None
    epsilon_low: float | None
    epsilon_high: float | None
    sigma: float | None
    hypothesis: str | None
    action: str | None
    severity: str | None
    band: Literal["replace", "inspect", "ok", "unknown"]
    """ε against ``FleetSettings.replace_below`` / ``inspect_below``."""
    delta_epsilon: float | None
    """ε minus the latest ε of ``previous_month``; ``None`` when the car is new (no
    ``previous_month``) or has no verdict this month."""
    previous_month: str | None
    """The latest earlier month with a verdict for this car."""
    state: str = "inconclusive"
    """worn, not_worn or inconclusive (see ``assessment.hypotheses``)."""
    trips: int = 0
    """Trips of the month pooled into the verdict."""
    reason: str | None = None
    """Why there is no verdict, or None."""
    warnings: tuple[str, ...] = ()
    dampers: tuple[int, ...] = ()
    """The worn dampers the verdict names (every plausible hypothesis' when uncertain)."""
    plausible: tuple[str, ...] = ()
    """When which dampers are worn is uncertain: every hypothesis still plausible, the most
    probable first (``hypothesis`` is the first); empty when the worn pair is certain."""


@dataclass(frozen=True)
class MonthPoint:
    """A car's pooled verdict of one month: ε and its σ, from ``trips`` trips whose mean date
    is ``day`` (days since 1970-01-01)."""

    month: str
    trips: int
    epsilon: float
    sigma: float
    day: float


@dataclass(frozen=True)
class Prognosis:
    """When ε will cross ``threshold``: weighted least squares of the trip ε over time."""

    status: Literal["crossing", "crossed", "not_enough_history", "no_falling_trend"]
    threshold: float
    months: int
    trips: int
    slope_per_year: float | None
    slope_sigma_per_year: float | None
    date: str | None
    """ISO date of the crossing (``None`` when there is none or beyond year 9999)."""
    date_low: str | None
    date_high: str | None
    """The crossing date ± k σ (from the fit's covariance)."""
    message: str


@dataclass(frozen=True)
class CarTrend:
    vehicle: str
    car: str
    points: tuple[MonthPoint, ...]
    prognosis: Prognosis


@dataclass(frozen=True)
class Failure:
    path: str
    month: str | None
    reason: str


@dataclass(frozen=True)
class FleetMonth:
    """Everything the fleet report of a month shows."""

    month: str
    settings: FleetSettings
    summary: Summary
    ranking: tuple[CarRank, ...]
    """Worst first: lowest ε, then lowest ε − kσ; cars without a verdict last."""
    trends: tuple[CarTrend, ...]
    """Every car of the ranking, in ranking order, over the months up to this one."""
    failures: tuple[Failure, ...]
    undated: tuple[str, ...]
    """Trips analysed but without a usable date: in no month."""


def check_month(text: str) -> str:
    """``text`` if it is a month ``YYYY-MM``, else an InputError."""
    if not _MONTH.match(text):
        raise InputError(f"--month {text!r}: expected a month as YYYY-MM, e.g. 2026-11")
    return text


def trip_days(text: str) -> float:
    """Days since 1970-01-01 UTC of an ISO 8601 date-time (no zone = UTC)."""
    when = datetime.fromisoformat(text)
    if when.tzinfo is None:
        when = when.replace(tzinfo=timezone.utc)
    return (when - _EPOCH).total_seconds() / 86400.0


def _iso_date(days: float) -> str | None:
    try:
        return (_EPOCH + timedelta(days=float(days))).date().isoformat()
    except OverflowError:
        return None


def _wls(t: np.ndarray, y: np.ndarray, sigma: np.ndarray, degree: int
         ) -> tuple[np.ndarray, np.ndarray]:
    """Polynomial fit of ``degree`` weighted by 1/σ²: coefficients (constant first) and their
    covariance, scaled up by the reduced χ² when the scatter exceeds the σ."""
    x = np.vander(t, degree + 1, increasing=True)
    w = 1.0 / sigma**2
    cov = np.linalg.inv(x.T @ (w[:, None] * x))
    coef = cov @ (x.T @ (w * y))
    dof = len(y) - degree - 1
    if dof > 0:
        cov = cov * max(1.0, float(np.sum(w * (y - x @ coef) ** 2)) / dof)
    return coef, cov


def _latest(rows: Iterable[TripRow]) -> TripRow | None:
    return max(rows, key=lambda r: (trip_days(r.datetime), r.path), default=None)


def _conclusive(rows: Iterable[TripRow]) -> list[TripRow]:
    return [r for r in rows if r.status == "ok" and r.epsilon is not None]


def _band(epsilon: float | None, s: FleetSettings) -> str:
    if epsilon is None:
        return "unknown"
    return "replace" if epsilon < s.replace_below else (
        "inspect" if epsilon < s.inspect_below else "ok")


RulesFor = Callable[[TripRow], RuleSet | None]
"""The rules a stored trip was analysed with (None when they are not at hand)."""


def _document(row: TripRow) -> dict | None:
    return None if row.trip_json is None else json.loads(row.trip_json)


_MODAL_FIELDS = tuple(ModalValues.__dataclass_fields__)


def _number(value: object) -> float | None:
    return float(value) if isinstance(value, int | float) and math.isfinite(value) else None


def _observed(doc: dict) -> dict[str, ModalValues]:
    """The modal values a stored trip was assessed on; a mode whose frequency or damping is
    not a number (a damaged or foreign store row) is left out, unknown fields ignored."""
    out = {}
    for name, values in (doc.get("observed") or {}).items():
        fields = {f: _number(values.get(f)) for f in _MODAL_FIELDS} if isinstance(values, dict) else {}
        if fields.get("frequency_hz") is not None and fields.get("damping_ratio") is not None:
            out[name] = ModalValues(**fields)
    return out


def _since_the_change(trips: Sequence[tuple[TripRow, dict]]
                      ) -> tuple[list[tuple[TripRow, dict]], str | None]:
    """The latest trips that agree with one another: from the latest back, each earlier trip
    is added while the trips still agree (``pooling``); the first that does not marks a change
    of the car (a repair, a failure) or a faulty trip, and the month's verdict is that of the
    trips since — with a warning that says so."""
    ordered = sorted(trips, key=lambda pair: (trip_days(pair[0].datetime), pair[0].path),
                     reverse=True)
    kept = ordered[:1]
    for pair in ordered[1:]:
        if pool_observed([_observed(d) for _, d in [*kept, pair]]).warnings:
            return kept, (f"the trips up to {pair[0].datetime} disagree with the {len(kept)} "
                          f"later one(s): the car changed during the month (repair, failure?) "
                          f"or a trip is faulty; the month's verdict is that of the trips since "
                          f"{kept[-1][0].datetime}")
        kept.append(pair)
    return kept, None


def _worst_comfort(docs: Sequence[dict]) -> dict[str, float]:
    """The worst (largest) of every comfort index over the trips, for the action rules."""
    out: dict[str, float] = {}
    for doc in docs:
        comfort = doc.get("comfort") or {}
        for name in (n for n in EXTRA_NAMES if n.startswith("comfort.")):
            value = comfort.get(name.removeprefix("comfort."))
            if isinstance(value, int | float):
                out[name] = max(value, out.get(name, value))
    return out


@dataclass(frozen=True)
class MonthVerdict:
    """A car's verdict of one month, pooled over ``trips`` trips."""

    assessment: Assessment
    trips: int
    warnings: tuple[str, ...]
    latest: TripRow
    rules: RuleSet


def month_verdict(rows: Sequence[TripRow], rules_for: RulesFor | None) -> MonthVerdict | None:
    """The pooled verdict of one car's analysed trips of a month under the rules of its
    latest trip (trips analysed with other rules, or stored by another version, left out;
    trips before a change of the car left out, see ``_since_the_change``); None without
    stored trips or rules at hand."""
    analysed = [(r, d) for r in rows if r.status != "failed" and (d := _document(r))
                and d.get("schema") == TRIP_SCHEMA]
    if not analysed or rules_for is None:
        return None
    latest, doc = max(analysed, key=lambda pair: (trip_days(pair[0].datetime), pair[0].path))
    rules = rules_for(latest)
    if rules is None:
        return None
    same = [(r, d) for r, d in analysed if d["rules"]["sha256"] == doc["rules"]["sha256"]]
    since, change = _since_the_change(same)
    pooled = pool_observed([_observed(d) for _, d in since])
    a = assess(pooled.values, rules, _worst_comfort([d for _, d in since]),
               refuse=doc.get("refused"))
    return MonthVerdict(a, len(since), (*([change] if change else []), *pooled.warnings),
                        latest, rules)


def _from_verdict(v: MonthVerdict) -> CarRank:
    """The car's place in the month from its verdict (the band by its own rules)."""
    s = fleet_settings(v.rules)
    a, top = v.assessment, most_severe(v.assessment.actions)
    eps = None if a.epsilon is None else round(a.epsilon, s.digits)
    worn = a.selected if a.state == "worn" else None
    return CarRank(v.latest.vehicle, v.latest.car, v.latest.path, v.latest.datetime, a.epsilon,
                   a.epsilon_low, a.epsilon_high, a.sigma, worn,
                   None if top is None else top.action, None if top is None else top.severity,
                   _band(eps, s), None, None, a.state, v.trips, a.inconclusive_reason,
                   (*a.warnings, *v.warnings), a.dampers if worn else (),
                   plausible_hypotheses(a, v.rules))


def plausible_hypotheses(a: Assessment, rules: RuleSet) -> tuple[str, ...]:
    """The hypotheses whose dampers the verdict names when the worn pair is uncertain (the
    selected one below ``decision.min_probability``: every one with at least the
    complement), the most probable first; empty when the pair is certain or none is worn."""
    chosen = a.hypothesis(a.selected) if a.state == "worn" else None
    if chosen is None or clear_choice(chosen, rules):
        return ()
    found = plausible(a.hypotheses, rules)
    return tuple(h.name for h in sorted(found, key=lambda h: -(h.probability or 0.0)))


def _from_latest(car_rows: Sequence[TripRow], s: FleetSettings) -> CarRank:
    """Without the rules at hand: the latest conclusive trip's own verdict."""
    shown = _latest(_conclusive(car_rows)) or _latest(car_rows)
    state = "inconclusive" if shown.epsilon is None else "worn"
    return CarRank(shown.vehicle, shown.car, shown.path, shown.datetime, shown.epsilon,
                   shown.epsilon_low, shown.epsilon_high, shown.sigma, shown.hypothesis,
                   shown.action, shown.severity, _band(shown.epsilon, s), None, None, state, 1,
                   shown.reason)


def _rank(car_rows: Sequence[TripRow], earlier: Sequence[TripRow], s: FleetSettings,
          rules_for: RulesFor | None) -> CarRank:
    verdict = month_verdict(car_rows, rules_for)
    rank = _from_latest(car_rows, s) if verdict is None else _from_verdict(verdict)
    months = sorted({r.month for r in earlier}, reverse=True)
    for month in months:
        before = [r for r in earlier if r.month == month]
        previous = month_verdict(before, rules_for)
        eps = (previous.assessment.epsilon if previous is not None
               else getattr(_latest(_conclusive(before)), "epsilon", None))
        if eps is not None:
            delta = None if rank.epsilon is None else rank.epsilon - eps
            return replace(rank, delta_epsilon=delta, previous_month=month)
    return rank


def _sigmas(rows: Sequence[TripRow], s: FleetSettings) -> np.ndarray:
    return np.maximum([r.sigma or 0.0 for r in rows], s.sigma_floor)


def _points(rows: Sequence[TripRow], s: FleetSettings, rules_for: RulesFor | None
            ) -> tuple[MonthPoint, ...]:
    """Each month's pooled verdict (or, without the rules, the weighted mean of its trips)."""
    points = []
    for month in sorted({r.month for r in rows}):
        of_month = [r for r in rows if r.month == month]
        verdict = month_verdict(of_month, rules_for)
        if verdict is not None:
            a = verdict.assessment
            if a.epsilon is not None:
                day = float(np.mean([trip_days(r.datetime) for r in of_month
                                     if r.status != "failed"]))
                points.append(MonthPoint(month, verdict.trips, a.epsilon, a.sigma, day))
            continue
        done = _conclusive(of_month)
        if done:
            eps = np.array([r.epsilon for r in done])
            coef, cov = _wls(np.zeros(len(eps)), eps, _sigmas(done, s), 0)
            day = float(np.mean([trip_days(r.datetime) for r in done]))
            points.append(MonthPoint(month, len(done), float(coef[0]),
                                     float(np.sqrt(cov[0, 0])), day))
    return tuple(points)


def prognosis(points: Sequence[MonthPoint], s: FleetSettings) -> Prognosis:
    """Crossing of ``s.replace_below`` by the weighted linear trend of one car's ``points``
    (its months' verdicts, or its trips): "now" when the latest point is already below it or
    the trend crossed already (never a date in the past); "not enough history" below
    ``s.min_months`` months; no date unless the trend falls by more than ``s.k`` σ of its
    slope."""
    months = len({p.month for p in points})
    trips = sum(p.trips for p in points)
    threshold = s.replace_below
    empty = dict(slope_per_year=None, slope_sigma_per_year=None, date=None, date_low=None,
                 date_high=None)
    latest = max(points, key=lambda p: p.day, default=None)
    if latest is not None and round(latest.epsilon, s.digits) < threshold:
        return Prognosis("crossed", threshold, months, trips, **empty,
                         message=f"ε is below {threshold:g} already: now")
    if months < s.min_months:
        return Prognosis("not_enough_history", threshold, months, trips, **empty,
                         message=f"not enough history: {months} month(s) with a verdict, "
                                 f"{s.min_months} needed")
    days = np.array([p.day for p in points])
    t0 = float(days.mean())
    sigma = np.maximum([p.sigma for p in points],
                       s.sigma_floor / np.sqrt([p.trips for p in points]))
    (a, b), cov = _wls(days - t0, np.array([p.epsilon for p in points]), sigma, 1)
    sb = float(np.sqrt(cov[1, 1]))
    per_year = dict(slope_per_year=float(b) * 365.25, slope_sigma_per_year=sb * 365.25)
    if b + s.k * sb >= 0:
        return Prognosis("no_falling_trend", threshold, months, trips, **per_year,
                         date=None, date_low=None, date_high=None,
                         message=f"no falling trend: ε changes {b * 365.25:+.3f} ± "
                                 f"{s.k * sb * 365.25:.3f} per year")
    g = (threshold - a) / b
    last = float(days.max())
    if t0 + g <= last:
        return Prognosis("crossed", threshold, months, trips, **per_year, date=None,
                         date_low=None, date_high=None,
                         message=f"ε is below {threshold:g} by its trend already: now")
    sigma_t = float(np.sqrt(cov[0, 0] + g * g * cov[1, 1] + 2 * g * cov[0, 1]) / abs(b))
    date, low, high = (_iso_date(t0 + g + d) for d in (0.0, -s.k * sigma_t, s.k * sigma_t))
    low = max(low, _iso_date(last)) if low is not None else None
    return Prognosis("crossing", threshold, months, trips, **per_year, date=date,
                     date_low=low, date_high=high,
                     message=f"ε reaches {threshold:g} about {date or 'after 9999'} "
                             f"({low or '?'} to {high or 'after 9999'}, ±{s.k:g}σ)")


def most_used_rules(rows: Iterable[TripRow], month: str, rules_for: RulesFor) -> RuleSet | None:
    """The rule set most trips of ``month`` were analysed with (its thresholds draw the fleet
    chart's lines; each car is banded by its own rules)."""
    used = Counter(r.trip_json and json.loads(r.trip_json)["rules"]["sha256"]
                   for r in rows if r.month == month and r.trip_json)
    for sha, _ in used.most_common():
        found = rules_for(next(r for r in rows if r.month == month and r.trip_json
                               and json.loads(r.trip_json)["rules"]["sha256"] == sha))
        if found is not None:
            return found
    return None


def _summary(states: Sequence[CarRank], month_rows: Sequence[TripRow], failed: int) -> Summary:
    by_severity = Counter(r.severity for r in states if r.severity)
    by_action = Counter(r.action for r in states if r.action)
    return Summary(
        trips=len(month_rows), inconclusive=sum(r.status == "inconclusive" for r in month_rows),
        failed=failed, cars=len(states),
        cars_by_severity=tuple((sev, by_severity[sev]) for sev in reversed(SEVERITIES) if by_severity[sev]),
        cars_by_action=tuple(sorted(by_action.items())),
    )


def _worst_first(rank: CarRank) -> tuple:
    missing = rank.epsilon is None
    return (missing, rank.epsilon or 0.0, rank.epsilon_low or 0.0, rank.vehicle, rank.car)


def fleet_month(rows: Iterable[TripRow], month: str,
                settings: FleetSettings = FleetSettings(),
                rules_for: RulesFor | None = None) -> FleetMonth:
    """The fleet report of ``month`` (``YYYY-MM``) from the store ``rows``; ``rules_for``
    gives the rules a trip was analysed with, for the pooled verdicts (without it, each car's
    latest trip stands for its month)."""
    month = check_month(month)
    rows = tuple(rows)
    dated = [r for r in rows if r.status != "failed" and r.month is not None]
    failures = tuple(Failure(r.path, r.month, r.reason or "") for r in rows
                     if r.status == "failed" and r.month in (month, None))
    cars: dict[tuple[str, str], list[TripRow]] = {}
    for r in dated:
        if r.month <= month:
            cars.setdefault((r.vehicle, r.car), []).append(r)
    ranking, states, trends = [], [], {}
    for key, history in cars.items():
        of_month = [r for r in history if r.month == month]
        if not of_month:
            continue
        rank = _rank(of_month, [r for r in history if r.month < month], settings, rules_for)
        ranking.append(rank)
        states.append(rank)
        points = _points(history, settings, rules_for)
        trends[key] = CarTrend(*key, points, prognosis(points, settings))
    ranking.sort(key=_worst_first)
    month_rows = [r for r in dated if r.month == month]
    return FleetMonth(
        month=month, settings=settings, summary=_summary(states, month_rows, len(failures)),
        ranking=tuple(ranking), trends=tuple(trends[(r.vehicle, r.car)] for r in ranking),
        failures=failures,
        undated=tuple(r.path for r in rows if r.status != "failed" and r.month is None),
    )


def fleet_to_dict(month: FleetMonth) -> dict:
    """The documented JSON of a fleet month (``JSON_SCHEMA``): deterministic, floats rounded;
    ε as a fraction of ε10, slopes in ε per year, dates ISO 8601."""
    body = plain(month)
    summary = month.summary
    body["summary"].update(cars_by_severity=dict(summary.cars_by_severity),
                           cars_by_action=dict(summary.cars_by_action))
    return {"schema": JSON_SCHEMA, **body}
