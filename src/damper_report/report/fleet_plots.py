"""Figures of the fleet report, as vector ``charts``: ε per car with its ±kσ interval and the
thresholds, and each car's monthly trend with the prognosis of its replace crossing."""

from __future__ import annotations

import math
import textwrap
from datetime import date, timedelta

from ..fleet.trends import CarTrend, FleetMonth
from .charts import Axis, Chart, ErrorBar, Label, Panel, Points, Rule
from .fleet_words import car_name, prognosis_text, severity_colour
from .template import Template

COLUMNS = 3
"""Small multiples per row of a trend figure."""
ROWS = 2
"""Rows of small multiples per trend figure (one figure per page block)."""
HORIZON_DAYS = 540
"""The trend axes show at most this far past the latest month (d)."""
CAPTION_CHARACTERS = 44
"""Width of the prognosis written under each trend (characters)."""


def _thresholds(month: FleetMonth, t: Template) -> list[Rule]:
    s, f = month.settings, t.fleet
    return [Rule(s.inspect_below, t.colours.severity.warning,
                 label=t.fill(f.inspect_line, threshold=s.inspect_below)),
            Rule(s.replace_below, t.colours.severity.alarm,
                 label=t.fill(f.replace_line, threshold=s.replace_below))]


def _epsilon_range(month: FleetMonth, lows: list[float], highs: list[float]) -> tuple[float, float]:
    low = min([month.settings.replace_below, *lows])
    high = max([month.settings.inspect_below, *highs])
    pad = 0.06 * (high - low)
    return low - pad, high + pad


def epsilon_figure(month: FleetMonth, t: Template) -> Chart:
    """The month's ε of each car (ranking order, worst first) with its ε ± kσ interval as an
    error bar coloured by the action's severity, and the inspect and replace thresholds."""
    ranked = month.ranking
    with_verdict = [r for r in ranked if r.epsilon is not None]
    y_low, y_high = _epsilon_range(month, [r.epsilon_low for r in with_verdict],
                                   [r.epsilon_high for r in with_verdict])
    items: list = _thresholds(month, t)
    for x, rank in enumerate(ranked):
        if rank.epsilon is None:    # at the foot of the axis, in words: not read as a value
            items.append(Label(x, y_low + 0.05 * (y_high - y_low), t.fleet.bands.unknown,
                               t.colours.muted))
        else:
            items.append(ErrorBar(x, rank.epsilon, rank.epsilon_low, rank.epsilon_high,
                                  severity_colour(rank.severity, t)))
    ticks = tuple((float(x), car_name(r.vehicle, r.car)) for x, r in enumerate(ranked))
    panel = Panel(Axis(-0.6, max(len(ranked), 1) - 0.4, t.fleet.car, ticks=ticks,
                       vertical_ticks=len(ranked) > 16),
                  Axis(y_low, y_high, t.fleet.epsilon), tuple(items), grid_x=False)
    return Chart((panel,), height=150, font_size=t.font_size - 1.5, text=t.colours.text,
                 legend_columns=2)


def _mid_month(month: str) -> date:
    year, number = (int(x) for x in month.split("-"))
    return date(year, number, 15)


def _month_ticks(left: date, right: date) -> tuple[tuple[float, str], ...]:
    """The first of every month (or of every n-th, for long spans) between the two dates."""
    step = max(1, round((right - left).days / 90))
    ticks, day = [], date(left.year, left.month, 1)
    while day <= right:
        if day >= left and (day.year * 12 + day.month) % step == 0:
            ticks.append((float(day.toordinal()), day.strftime("%Y-%m")))
        day = date(day.year + day.month // 12, day.month % 12 + 1, 1)
    return tuple(ticks)


def _trend_panel(trend: CarTrend, month: FleetMonth, t: Template, y_range: tuple[float, float],
                 first_column: bool) -> Panel:
    k, p = month.settings.k, trend.prognosis
    when = [_mid_month(x.month) for x in trend.points]
    items: list = _thresholds(month, t)
    items += [ErrorBar(day.toordinal(), x.epsilon, x.epsilon - k * x.sigma, x.epsilon + k * x.sigma,
                       t.colours.primary, size=3.5) for day, x in zip(when, trend.points)]
    first, last = min(when, default=_mid_month(month.month)), _mid_month(month.month)
    right = last + timedelta(days=20)
    if p.status == "crossing" and p.date is not None:
        crossing = date.fromisoformat(p.date)
        per_day = p.slope_per_year / 365.25
        start = first - timedelta(days=10)
        items.append(Points([start.toordinal(), crossing.toordinal()],
                            [p.threshold + per_day * (start - crossing).days, p.threshold],
                            t.colours.muted, marker=None, line=0.9, dash=(3.0, 2.0)))
        low = date.fromisoformat(p.date_low) if p.date_low else crossing
        high = date.fromisoformat(p.date_high) if p.date_high else crossing
        alarm = t.colours.severity.alarm
        items.append(Points([low.toordinal(), high.toordinal()], [p.threshold] * 2, alarm,
                            marker=None, line=1.6))
        items.append(Points([crossing.toordinal()], [p.threshold], alarm, "diamond", 4.5))
        right = min(max(right, high + timedelta(days=10)), last + timedelta(days=HORIZON_DAYS))
    left = first - timedelta(days=25)
    caption = "\n".join(textwrap.wrap(prognosis_text(p, month, t), CAPTION_CHARACTERS)[:3])
    return Panel(Axis(left.toordinal(), right.toordinal(), ticks=_month_ticks(left, right)),
                 Axis(*y_range, t.fleet.epsilon if first_column else ""), tuple(items),
                 title=car_name(trend.vehicle, trend.car), caption=caption)


def trend_figures(month: FleetMonth, t: Template) -> list[Chart]:
    """Small multiples of every car's trend (ranking order), ``COLUMNS`` × ``ROWS`` per
    figure, on one ε scale, each with its prognosis written under it."""
    trends = list(month.trends)
    k = month.settings.k
    y_range = _epsilon_range(month, [x.epsilon - k * x.sigma for tr in trends for x in tr.points],
                             [x.epsilon + k * x.sigma for tr in trends for x in tr.points])
    per_figure = COLUMNS * ROWS
    charts = []
    for start in range(0, len(trends), per_figure):
        chunk = trends[start:start + per_figure]
        panels = tuple(_trend_panel(tr, month, t, y_range, i % COLUMNS == 0)
                       for i, tr in enumerate(chunk))
        charts.append(Chart(panels, height=95, columns=COLUMNS, font_size=t.font_size - 2.5,
                            text=t.colours.text, legend_columns=2))
    return charts
