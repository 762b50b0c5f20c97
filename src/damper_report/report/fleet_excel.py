"""The monthly fleet workbook (openpyxl): Summary, Ranking (with a native chart of ε per car
and its ±kσ error bars), Trends (a row per car × month), Prognosis, Failures, Trips.

Every number of the month is taken from ``fleet.fleet_to_dict``, so the workbook and the JSON
always agree; ε is a fraction of ε10, slopes are ε10 per year, dates are Excel dates.
"""

from __future__ import annotations

import io
from collections.abc import Sequence
from datetime import date, datetime

from openpyxl import Workbook
from openpyxl.chart import BarChart, Reference
from openpyxl.chart.data_source import NumDataSource, NumRef
from openpyxl.chart.error_bar import ErrorBars
from openpyxl.styles import Font

from ..fleet.store import TripRow
from ..fleet.trends import FleetMonth, fleet_to_dict
from ..jsonable import rounded
from .fleet_words import (
    RULE_KEYS, Descriptions, action_name, month_trips, prognosis_text, rank_hypothesis,
    rank_warnings,
)
from .sheets import DATETIME, F3, argb, sheet, title_row
from .template import Template

DATE = "yyyy-mm-dd"


def _date(text: str | None) -> date | None:
    return None if text is None else date.fromisoformat(text)


def _datetime(text: str | None) -> datetime | str | None:
    """An ISO 8601 date-time as an Excel date (as given when it is not one)."""
    try:
        return None if text is None else datetime.fromisoformat(text).replace(tzinfo=None)
    except ValueError:
        return text


def _summary(wb: Workbook, d: dict, t: Template) -> None:
    f, s = t.fleet, d["summary"]
    rows: list[list] = [[f.month, d["month"]], [f.cars, s["cars"]], [f.trips, s["trips"]],
                        [f.inconclusive, s["inconclusive"]], [f.failed, s["failed"]]]
    rows += [[f"{f.cars}: {getattr(t.texts.severity, sev)}", n] for sev, n in s["cars_by_severity"].items()]
    rows += [[f"{f.cars}: {action_name(a, t)}", n] for a, n in s["cars_by_action"].items()]
    rows += [[f"{f.settings}: {RULE_KEYS[k]}", v] for k, v in d["settings"].items()]
    ws = sheet(wb, f.sheets.summary, [t.texts.key, t.texts.value], rows, t, widths=[48, 16])
    title_row(ws, f"{f.title} — {d['month']}", t)


def _chart(ws, n: int, t: Template) -> None:
    """Bars of ε per car (column E) with error bars to ε − kσ and ε + kσ (helper columns T, U
    as formulas of columns E-G, right of the table)."""
    ws["T1"], ws["U1"] = "ε + kσ − ε (chart)", "ε − (ε − kσ) (chart)"
    for row in range(2, n + 2):
        ws[f"T{row}"] = f'=IF(ISNUMBER(G{row}),G{row}-E{row},"")'
        ws[f"U{row}"] = f'=IF(ISNUMBER(F{row}),E{row}-F{row},"")'
    chart = BarChart()
    chart.type = "col"
    chart.title = t.fleet.section_chart
    chart.y_axis.title = t.fleet.epsilon
    chart.x_axis.title = t.fleet.car
    chart.x_axis.delete = chart.y_axis.delete = False
    chart.y_axis.scaling.min = 0
    chart.legend = None
    chart.height, chart.width = 9, 18
    chart.add_data(Reference(ws, min_col=5, min_row=1, max_row=n + 1), titles_from_data=True)
    chart.set_categories(Reference(ws, min_col=3, min_row=2, max_row=n + 1))
    series = chart.series[0]
    series.graphicalProperties.solidFill = argb(t.colours.primary)
    series.errBars = ErrorBars(
        errDir="y", errBarType="both", errValType="cust", noEndCap=False,
        plus=NumDataSource(numRef=NumRef(f=f"'{ws.title}'!$T$2:$T${n + 1}")),
        minus=NumDataSource(numRef=NumRef(f=f"'{ws.title}'!$U$2:$U${n + 1}")))
    ws.add_chart(chart, "B" + str(n + 4))


def _ranking(wb: Workbook, month: FleetMonth, d: dict, known: Descriptions, t: Template) -> None:
    f = t.fleet
    header = [f.rank, f.vehicle, f.car, f.latest_trip, f.epsilon, "ε − kσ (ε₁₀)", "ε + kσ (ε₁₀)",
              f.sigma, f"{f.hypothesis} (id)", f.hypothesis, f"{f.action} (id)", f.action, f.severity, f.band,
              f.change, f.previous_month, f.file, t.texts.warnings]
    rows = [[i, r["vehicle"], r["car"], _datetime(r["datetime"]), r["epsilon"], r["epsilon_low"],
             r["epsilon_high"], r["sigma"], r["hypothesis"], rank_hypothesis(rank, known, t),
             r["action"], action_name(r["action"], t),
             None if r["severity"] is None else getattr(t.texts.severity, r["severity"]),
             getattr(f.bands, r["band"]), r["delta_epsilon"], r["previous_month"], r["path"],
             rank_warnings(rank, t) or None]
            for i, (r, rank) in enumerate(zip(d["ranking"], month.ranking), start=1)]
    ws = sheet(wb, f.sheets.ranking, header, rows, t, formats={3: DATETIME, 4: F3, 5: F3, 6: F3, 7: F3, 14: "+0.000;-0.000;0.000"},
               widths=[5, 10, 8, 20, 9, 12, 12, 9, 10, 40, 18, 26, 11, 12, 11, 12, 60, 90], autofilter=True)
    for row, r in enumerate(d["ranking"], start=2):
        if r["severity"] is not None:
            font = Font(bold=True, color=argb(getattr(t.colours.severity, r["severity"])))
            ws.cell(row, 5).font = ws.cell(row, 12).font = font
    if rows:
        _chart(ws, len(rows), t)


def _trends(wb: Workbook, d: dict, t: Template) -> None:
    f = t.fleet
    rows = [[tr["vehicle"], tr["car"], p["month"], p["trips"], p["epsilon"], p["sigma"]]
            for tr in d["trends"] for p in tr["points"]]
    sheet(wb, f.sheets.trends, [f.vehicle, f.car, f.month, f.trips, f.epsilon, f.sigma], rows, t,
          formats={4: F3, 5: F3}, widths=[10, 8, 10, 10, 10, 10], autofilter=True)


def _prognosis(wb: Workbook, month: FleetMonth, d: dict, t: Template) -> None:
    f = t.fleet
    rows = []
    for tr, trend in zip(d["trends"], month.trends):
        p = tr["prognosis"]
        rows.append([tr["vehicle"], tr["car"], p["status"], p["threshold"], p["months"], p["trips"],
                     p["slope_per_year"], p["slope_sigma_per_year"], _date(p["date"]),
                     _date(p["date_low"]), _date(p["date_high"]),
                     prognosis_text(trend.prognosis, month, t)])
    sheet(wb, f.sheets.prognosis, [f.vehicle, f.car, f.status, f.threshold, f.months, f.trips,
                                   f.slope, f.slope_sigma, f.date, f.date_low, f.date_high, f.prognosis],
          rows, t, formats={3: F3, 6: "+0.000;-0.000;0.000", 7: F3, 8: DATE, 9: DATE, 10: DATE},
          widths=[10, 8, 18, 12, 9, 8, 14, 14, 13, 13, 13, 70], autofilter=True)


def _failures(wb: Workbook, d: dict, t: Template) -> None:
    f = t.fleet
    rows = [[x["path"], x["month"], t.say(x["reason"])] for x in d["failures"]]
    rows += [[path, None, f.undated] for path in d["undated"]]
    sheet(wb, f.sheets.failures, [f.file, f.month, f.reason], rows, t, widths=[70, 10, 90],
          autofilter=True)


def _trips(wb: Workbook, trips: Sequence[TripRow], t: Template) -> None:
    f = t.fleet
    def num(x: float | None) -> float | None:
        return None if x is None else rounded(x)

    rows = [[r.vehicle, r.car, _datetime(r.datetime), getattr(f.statuses, r.status), num(r.epsilon),
             num(r.epsilon_low), num(r.epsilon_high), num(r.sigma),
             r.hypothesis and t.hypothesis_symbol(r.hypothesis),
             action_name(r.action, t) if r.action else None,
             None if r.severity is None else getattr(t.texts.severity, r.severity),
             r.reason and t.say(r.reason),
             r.notes, r.path] for r in trips]
    sheet(wb, f.sheets.trips, [f.vehicle, f.car, f.date_axis, f.status, f.epsilon, "ε − kσ (ε₁₀)",
                               "ε + kσ (ε₁₀)", f.sigma, f.hypothesis, f.action, f.severity, f.reason,
                               f.notes, f.file], rows, t,
          formats={2: DATETIME, 4: F3, 5: F3, 6: F3, 7: F3},
          widths=[10, 8, 20, 16, 9, 12, 12, 9, 10, 24, 10, 60, 40, 60], autofilter=True)


def fleet_workbook(month: FleetMonth, t: Template, known: Descriptions | None = None,
                   trips: Sequence[TripRow] = ()) -> Workbook:
    """The fleet workbook of ``month``; every value of the month as in ``fleet_to_dict``;
    ``trips`` (the store rows) fill the Trips sheet with the month's trips and failures."""
    d = fleet_to_dict(month)
    wb = Workbook()
    wb.remove(wb.active)
    _summary(wb, d, t)
    _ranking(wb, month, d, known or {}, t)
    _trends(wb, d, t)
    _prognosis(wb, month, d, t)
    _failures(wb, d, t)
    _trips(wb, month_trips(month, trips), t)
    return wb


def fleet_xlsx(month: FleetMonth, t: Template, known: Descriptions | None = None,
               trips: Sequence[TripRow] = ()) -> bytes:
    """The fleet workbook as .xlsx bytes."""
    buffer = io.BytesIO()
    fleet_workbook(month, t, known, trips).save(buffer)
    return buffer.getvalue()
