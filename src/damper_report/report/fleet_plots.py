"""Figures of the fleet report (matplotlib, Agg): ε per car with its ±kσ interval and the
thresholds, and each car's monthly trend with the prognosis of its replace crossing."""

from __future__ import annotations

import math
import textwrap
from datetime import date, timedelta

from matplotlib import dates as mdates
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from ..fleet.trends import CarTrend, FleetMonth
from .fleet_words import car_name, prognosis_text, severity_colour
from .plots import WIDTH_IN
from .template import Template

COLUMNS = 3
"""Small multiples per row of a trend figure."""
ROWS = 2
"""Rows of small multiples per trend figure (one figure per page block)."""
HORIZON_DAYS = 540
"""The trend axes show at most this far past the latest month (d)."""


def _figure(height_in: float) -> Figure:
    fig = Figure(figsize=(WIDTH_IN, height_in), layout="constrained", facecolor="white")
    FigureCanvasAgg(fig)
    return fig


def _thresholds(ax: Axes, month: FleetMonth, t: Template, labels: bool) -> None:
    s, f = month.settings, t.fleet
    ax.axhline(s.inspect_below, color=t.colours.severity.warning, ls="--", lw=1.0,
               label=f.inspect_line.format(threshold=s.inspect_below) if labels else None)
    ax.axhline(s.replace_below, color=t.colours.severity.alarm, ls="--", lw=1.0,
               label=f.replace_line.format(threshold=s.replace_below) if labels else None)


def epsilon_figure(month: FleetMonth, t: Template) -> Figure:
    """The latest ε of each car (ranking order, worst first) with its ε ± kσ interval as an
    error bar coloured by the action's severity, and the inspect and replace thresholds."""
    fig = _figure(3.0)
    ax = fig.add_subplot()
    names = [car_name(r.vehicle, r.car) for r in month.ranking]
    for x, rank in enumerate(month.ranking):
        if rank.epsilon is None:
            ax.annotate("—", (x, month.settings.replace_below), ha="center", va="bottom",
                        color=t.colours.muted)
            continue
        ax.errorbar([x], [rank.epsilon],
                    yerr=[[rank.epsilon - rank.epsilon_low], [rank.epsilon_high - rank.epsilon]],
                    fmt="o", ms=5, capsize=3, lw=1.2, color=severity_colour(rank.severity, t), zorder=3)
    _thresholds(ax, month, t, labels=True)
    ax.set_xticks(range(len(names)), names, rotation=90 if len(names) > 16 else 0, fontsize=7)
    ax.set_xlim(-0.6, max(len(names), 1) - 0.4)
    ax.set_ylabel(t.fleet.epsilon)
    ax.set_xlabel(t.fleet.car)
    ax.grid(True, axis="y", lw=0.3, alpha=0.5)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.22 if len(names) <= 16 else -0.4),
              ncol=2, fontsize=7, frameon=False)
    return fig


def _mid_month(month: str) -> date:
    year, number = (int(x) for x in month.split("-"))
    return date(year, number, 15)


def _trend_axes(ax: Axes, trend: CarTrend, month: FleetMonth, t: Template) -> None:
    k, p = month.settings.k, trend.prognosis
    when = [_mid_month(x.month) for x in trend.points]
    ax.errorbar(when, [x.epsilon for x in trend.points], yerr=[k * x.sigma for x in trend.points],
                fmt="o", ms=3.5, capsize=2, lw=1.0, color=t.colours.primary, zorder=3)
    _thresholds(ax, month, t, labels=False)
    first, last = min(when, default=_mid_month(month.month)), _mid_month(month.month)
    right = last + timedelta(days=20)
    if p.status == "crossing" and p.date is not None:
        crossing = date.fromisoformat(p.date)
        per_day = p.slope_per_year / 365.25
        start = first - timedelta(days=10)
        ax.plot([start, crossing], [p.threshold + per_day * (start - crossing).days, p.threshold],
                ls="--", lw=0.9, color=t.colours.muted, zorder=2)
        low = date.fromisoformat(p.date_low) if p.date_low else crossing
        high = date.fromisoformat(p.date_high) if p.date_high else crossing
        alarm = t.colours.severity.alarm
        ax.plot([low, high], [p.threshold] * 2, marker="|", ms=6, lw=1.6, color=alarm, zorder=4)
        ax.plot([crossing], [p.threshold], marker="D", ms=4, color=alarm, zorder=5)
        right = min(max(right, high + timedelta(days=10)), last + timedelta(days=HORIZON_DAYS))
    left = first - timedelta(days=25)
    ax.set_xlim(left, right)
    ax.xaxis.set_major_locator(mdates.MonthLocator(interval=max(1, round((right - left).days / 90))))
    ax.xaxis.set_major_formatter(mdates.DateFormatter("%Y-%m"))
    ax.tick_params(labelsize=6)
    ax.grid(True, lw=0.3, alpha=0.5)
    ax.set_title(car_name(trend.vehicle, trend.car), fontsize=8, fontweight="bold", loc="left")
    ax.text(0.02, 0.03, textwrap.fill(prognosis_text(p, month, t), 40), transform=ax.transAxes,
            fontsize=5.5, va="bottom", color=t.colours.text,
            bbox=dict(facecolor="white", alpha=0.8, lw=0, pad=1))


def trend_figures(month: FleetMonth, t: Template) -> list[Figure]:
    """Small multiples of every car's trend (ranking order), ``COLUMNS`` × ``ROWS`` per
    figure, sharing the ε axis."""
    trends = list(month.trends)
    lows = [x.epsilon - month.settings.k * x.sigma for tr in trends for x in tr.points]
    highs = [x.epsilon + month.settings.k * x.sigma for tr in trends for x in tr.points]
    y_low = min([month.settings.replace_below, *lows]) - 0.08
    y_high = max([1.0, *highs]) + 0.05
    figures = []
    per_figure = COLUMNS * ROWS
    for start in range(0, len(trends), per_figure):
        chunk = trends[start:start + per_figure]
        rows = math.ceil(len(chunk) / COLUMNS)
        fig = _figure(2.0 * rows + 0.2)
        axes = fig.subplots(rows, COLUMNS, sharey=True, squeeze=False).ravel()
        for ax, trend in zip(axes, chunk):
            _trend_axes(ax, trend, month, t)
            ax.set_ylim(y_low, y_high)
        for ax in axes[len(chunk):]:
            ax.set_visible(False)
        for ax in axes[::COLUMNS]:
            ax.set_ylabel(t.fleet.epsilon, fontsize=7)
        figures.append(fig)
    return figures
