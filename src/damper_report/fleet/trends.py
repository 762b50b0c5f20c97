"""The month of a fleet from store rows: summary, ranking, trends, prognosis, failures.

Pure functions over ``TripRow`` values; ε is a fraction of the nominal ε10. Trip times are
days since 1970-01-01 (UTC; a date-time without zone is taken as UTC).
"""

from __future__ import annotations

import re
from collections import Counter
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from datetime import datetime, timedelta, timezone
from typing import Literal

import numpy as np

from ..assessment.actions import SEVERITIES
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


def fleet_settings(rules: RuleSet) -> FleetSettings:
    """The fleet settings a rule file gives: its ε thresholds, prognosis and coverage k."""
    return FleetSettings(replace_below=rules.thresholds.replace,
                         inspect_below=rules.thresholds.inspect,
                         min_months=rules.prognosis.min_months, k=rules.decision.k,
                         sigma_floor=rules.prognosis.sigma_floor)


@dataclass(frozen=True)
class Summary:
    """Counts of the month. A car's state is the most severe action of its latest trip."""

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
    """A car's place in the month: its latest verdict (ε, ε ± kσ with the rule file's k)."""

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


@dataclass(frozen=True)
class MonthPoint:
    """Weighted mean ε of a car's conclusive trips of one month and its σ."""

    month: str
    trips: int
    epsilon: float
    sigma: float


@dataclass(frozen=True)
class Prognosis:
    """When ε will cross ``threshold``: weighted least squares of the trip ε over time."""

    status: Literal["crossing", "not_enough_history", "no_falling_trend"]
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


def _rank(car_rows: Sequence[TripRow], earlier: Sequence[TripRow], s: FleetSettings) -> CarRank:
    shown = _latest(_conclusive(car_rows)) or _latest(car_rows)
    before = _conclusive(earlier)
    previous_month = max((r.month for r in before), default=None)
    delta = None
    if previous_month is not None and shown.epsilon is not None:
        last = _latest(r for r in before if r.month == previous_month)
        delta = shown.epsilon - last.epsilon
    return CarRank(shown.vehicle, shown.car, shown.path, shown.datetime, shown.epsilon,
                   shown.epsilon_low, shown.epsilon_high, shown.sigma, shown.hypothesis,
                   shown.action, shown.severity, _band(shown.epsilon, s), delta, previous_month)


def _sigmas(rows: Sequence[TripRow], s: FleetSettings) -> np.ndarray:
    return np.maximum([r.sigma or 0.0 for r in rows], s.sigma_floor)


def _points(rows: Sequence[TripRow], s: FleetSettings) -> tuple[MonthPoint, ...]:
    points = []
    for month in sorted({r.month for r in rows}):
        of_month = [r for r in rows if r.month == month]
        eps = np.array([r.epsilon for r in of_month])
        coef, cov = _wls(np.zeros(len(eps)), eps, _sigmas(of_month, s), 0)
        points.append(MonthPoint(month, len(of_month), float(coef[0]), float(np.sqrt(cov[0, 0]))))
    return tuple(points)


def prognosis(rows: Sequence[TripRow], s: FleetSettings) -> Prognosis:
    """Crossing of ``s.replace_below`` by the linear trend of the conclusive trips ``rows``
    of one car; "not enough history" below ``s.min_months`` months, and no date unless the
    trend falls by more than ``s.k`` σ of its slope."""
    rows = _conclusive(rows)
    months = len({r.month for r in rows})
    threshold = s.replace_below
    if months < s.min_months:
        return Prognosis("not_enough_history", threshold, months, len(rows), None, None, None,
                         None, None, f"not enough history: {months} month(s) with a verdict, "
                         f"{s.min_months} needed")
    days = np.array([trip_days(r.datetime) for r in rows])
    t0 = float(days.mean())
    (a, b), cov = _wls(days - t0, np.array([r.epsilon for r in rows]), _sigmas(rows, s), 1)
    sb = float(np.sqrt(cov[1, 1]))
    per_year = dict(slope_per_year=float(b) * 365.25, slope_sigma_per_year=sb * 365.25)
    if b + s.k * sb >= 0:
        return Prognosis("no_falling_trend", threshold, months, len(rows), **per_year,
                         date=None, date_low=None, date_high=None,
                         message=f"no falling trend: ε changes {b * 365.25:+.3f} ± "
                         f"{s.k * sb * 365.25:.3f} per year")
    g = (threshold - a) / b
    sigma_t = float(np.sqrt(cov[0, 0] + g * g * cov[1, 1] + 2 * g * cov[0, 1]) / abs(b))
    date, low, high = (_iso_date(t0 + g + d) for d in (0.0, -s.k * sigma_t, s.k * sigma_t))
    return Prognosis("crossing", threshold, months, len(rows), **per_year, date=date,
                     date_low=low, date_high=high,
                     message=f"ε reaches {threshold:g} about {date or 'after 9999'} "
                     f"({low or '?'} to {high or 'after 9999'}, ±{s.k:g}σ)")


def _summary(states: Sequence[TripRow], month_rows: Sequence[TripRow], failed: int) -> Summary:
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
                settings: FleetSettings = FleetSettings()) -> FleetMonth:
    """The fleet report of ``month`` (``YYYY-MM``) from the store ``rows``."""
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
        ranking.append(_rank(of_month, [r for r in history if r.month < month], settings))
        states.append(_latest(of_month))
        trends[key] = CarTrend(*key, _points(_conclusive(history), settings), prognosis(history, settings))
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
