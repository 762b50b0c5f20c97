"""The trip workbook (openpyxl): Summary, Modes, Poles (with a native scatter chart of the
stabilisation diagram), Hypotheses, Comfort, Channels, Settings.

Every number is taken from the trip's JSON form (``analysis.trip_to_dict``), or for the
Hypotheses sheet (laid out as the PDF's table) from the same assessment rounded as the JSON
rounds it, so the workbook and the JSON always agree. Damping ratios are shown in % (JSON fraction × 100), which the
headers say; everything else is as in the JSON.
"""

from __future__ import annotations

import io
from datetime import datetime
from typing import Any

from openpyxl import Workbook
from openpyxl.chart import Reference, ScatterChart, Series
from openpyxl.styles import Alignment, Font

from ..analysis import TripResult, trip_to_dict
from ..assessment.hypotheses import Assessment, Check, Estimate
from ..jsonable import rounded
from .appendix import identification_settings
from .plots import CODES
from .sheets import DATETIME, F2, F3, F4, argb, fill, sheet, title_row
from .stretches import stretches_sheet
from .template import Template
from .words import (
    action_text, diagram_notes, expectation_text, hypothesis_words, inconclusive_reasons, meta_rows,
    parameter_label, parameter_rows, verdict_text, worn_text,
)

PERCENT = 100.0
"""Damping ratio: fraction in the JSON, % in the workbook."""
_MARKERS = {"s": "circle", "v": "triangle", "d": "square", "f": "diamond", "o": "dot"}


def _pct(x: float | None) -> float | None:
    """Fraction → % (× 100), without binary noise (12 significant digits: the JSON has 6)."""
    return None if x is None else float(f"{PERCENT * x:.12g}")


def _when(text: str | None) -> datetime | str | None:
    """The trip's date and time as an Excel date when it is ISO 8601, else as given."""
    try:
        return datetime.fromisoformat(text).replace(tzinfo=None) if text else None
    except ValueError:
        return text


def _summary(wb: Workbook, r: TripResult, d: dict, t: Template) -> None:
    """The trip's facts (speed, record length and date as numbers and a date) and the
    verdict."""
    tx, a, m = t.texts, d["assessment"], d["meta"]
    facts = {tx.datetime: (tx.datetime, _when(m["datetime"])),
             tx.duration: (f"{tx.duration} (s)", d["recording"]["duration_s"]),
             tx.sample_rate: (f"{tx.sample_rate} (Hz)", d["recording"]["fs_hz"])}
    if m["speed_kmh"] is not None:   # else the speed range of the stretches used, as text
        facts[tx.speed] = (f"{tx.speed} (km/h)", m["speed_kmh"])
    rows: list[list[Any]] = [list(facts.get(label, (label, value))) for label, value in meta_rows(r, t)]
    rows += [
        [tx.verdict, verdict_text(r.assessment, t)],
        [tx.hypothesis, worn_text(r.assessment, t)],
        ["ε (ε₁₀)", a["epsilon"]], ["ε − kσ (ε₁₀)", a["epsilon_low"]],
        ["ε + kσ (ε₁₀)", a["epsilon_high"]], ["σ (ε₁₀)", a["sigma"]], ["k", a["k"]],
        [f"{tx.confidence} (%)", _pct(a["confidence"])],
    ]
    if d["reason"]:
        rows += [list(reason) for reason in inconclusive_reasons(r, t)]
    rows += [[f"{tx.action} ({getattr(tx.severity, x.severity)})", action_text(x, r.assessment, t)]
             for x in r.assessment.actions]
    rows += [[tx.warnings, t.say(w)] for w in dict.fromkeys((*d["warnings"], *a["warnings"]))]
    ws = sheet(wb, tx.sheets.summary, [tx.key, tx.value], rows, t, widths=[28, 90])
    title_row(ws, tx.title, t)
    for row in ws.iter_rows(min_row=3, min_col=2, max_col=2):
        for cell in row:
            if isinstance(cell.value, float):
                cell.number_format = F4
            elif isinstance(cell.value, datetime):
                cell.number_format = DATETIME
            cell.alignment = Alignment(wrap_text=True, vertical="top", horizontal="left")


def _modes(wb: Workbook, d: dict, t: Template) -> None:
    tx = t.texts
    excitation = d["excitation"]
    header = [tx.mode, f"{tx.frequency} (Hz)", f"{tx.spread} (Hz)", f"{tx.damping} (%)",
              f"{tx.spread} (%)", tx.n_poles, tx.orders, tx.excitation]
    rows = [[t.mode_name(m["name"]), m["frequency_hz"], m["frequency_spread_hz"],
             _pct(m["damping_ratio"]), _pct(m["damping_spread"]), m["n_poles"],
             ", ".join(str(o) for o in m["orders"]), excitation.get(m["name"])]
            for m in d["identification"]["modes"]]
    ws = sheet(wb, tx.sheets.modes, header, rows, t, formats={1: F4, 2: F4, 3: F3, 4: F3, 7: F2},
                widths=[16, 15, 13, 15, 12, 12, 30, 14])
    missing = d["identification"]["missing"]
    if missing:
        ws.append([])
        ws.append([tx.section_missing])
        ws.cell(ws.max_row, 1).font = Font(bold=True)
        ws.append([tx.mode, f"{tx.band} (Hz)", "", tx.reason])
        for m in missing:
            ws.append([t.mode_name(m["name"]), m["low_hz"], m["high_hz"], t.say(m["reason"])])


CHART_ROWS = 23
"""Rows the Poles sheet's chart covers from row 2: the diagram's notes start below it."""


def _poles(wb: Workbook, r: TripResult, d: dict, t: Template) -> None:
    """Every pole, grouped by stability code (s v d f o) so that each code is one series of
    the chart; order and frequency within a code; under the chart, which fit it shows when
    the modes come from different stretches (``diagram_notes``)."""
    tx = t.texts
    poles = sorted(d["identification"]["poles"],
                   key=lambda p: (CODES.index(p["code"]), p["order"], p["frequency_hz"]))
    rows = [[p["order"], p["frequency_hz"], _pct(p["damping_ratio"]), p["code"]] for p in poles]
    ws = sheet(wb, tx.sheets.poles, [tx.model_order, f"{tx.frequency} (Hz)", f"{tx.damping} (%)", tx.code],
                rows, t, formats={1: F4, 2: F3}, widths=[13, 15, 16, 8], autofilter=True)
    chart = ScatterChart()
    chart.title = tx.section_diagram
    chart.style = 13
    chart.x_axis.title = f"{tx.frequency} (Hz)"
    chart.y_axis.title = tx.model_order
    chart.x_axis.scaling.min, chart.x_axis.scaling.max = d["identification"]["settings"]["band_hz"]
    chart.x_axis.delete = chart.y_axis.delete = False
    chart.height, chart.width = 11, 20
    start = 2
    for code in CODES:
        n = sum(1 for p in poles if p["code"] == code)
        if n == 0:
            continue
        x = Reference(ws, min_col=2, min_row=start, max_row=start + n - 1)
        y = Reference(ws, min_col=1, min_row=start, max_row=start + n - 1)
        series = Series(y, x, title=f"{code}: {getattr(tx.codes, code)}")
        series.marker.symbol = _MARKERS[code]
        series.marker.size = 6 if code == "s" else 5
        colour = argb(getattr(t.colours.codes, code))
        series.marker.graphicalProperties.solidFill = colour
        series.marker.graphicalProperties.line.solidFill = colour
        series.graphicalProperties.line.noFill = True
        chart.series.append(series)
        start += n
    ws.add_chart(chart, "F2")
    for i, note in enumerate(diagram_notes(r, t)):
        ws.cell(2 + CHART_ROWS + i, 6, note)


BLOCK = 5
"""Columns per hypothesis in the Hypotheses sheet: ε, its σ, the expected value, its σ and
its χ² share."""


def _num(x: float | None) -> float | None:
    """A number as the JSON has it (6 significant digits; None when unknown or not finite)."""
    return None if x is None else rounded(x)


def _hypothesis_cells(cell: Estimate | Check | None) -> list[float | None]:
    """One row's cells of one hypothesis: an estimate's ε and σ, or an expectation's expected
    value, its σ (in the parameter's unit) and its χ² share."""
    if isinstance(cell, Estimate):
        return [_num(cell.epsilon), _num(cell.sigma), None, None, None]
    if isinstance(cell, Check):
        return [None, None, _num(cell.expected), _num(cell.sigma), _num(cell.chi2)]
    return [None] * BLOCK


def _hypothesis_summary(a: Assessment, t: Template) -> list[tuple[str, list[Any]]]:
    """The rows under the hypothesis table, a value per hypothesis: the likelihood fit's ε,
    σ, χ², degrees of freedom and relative probability, or the paper's mean, σ, number of
    estimates and expectation check."""
    tx, hyps = t.texts, a.hypotheses
    if a.method != "likelihood":
        rows = [(f"{tx.mean} (ε₁₀)", [_num(h.mean) for h in hyps]),
                (f"{tx.std} (ε₁₀)", [_num(h.std) for h in hyps]),
                (tx.estimates, [len(h.estimates) for h in hyps])]
        if any(h.checks for h in hyps):
            rows.append((tx.expectation, [expectation_text(h, t) for h in hyps]))
        return rows
    fits = [h.fit for h in hyps]
    return [(f"{tx.likelihood_epsilon} (ε₁₀)", [_num(h.mean) for h in hyps]),
            (f"{tx.likelihood_sigma} (ε₁₀)", [_num(h.std) for h in hyps]),
            ("χ²", [None if f is None or f.epsilon is None else _num(f.chi2) for f in fits]),
            (tx.dof, [None if f is None or f.epsilon is None else f.dof for f in fits]),
            (tx.probability, [_num(h.probability) for h in hyps])]


def _hypotheses(wb: Workbook, r: TripResult, t: Template) -> None:
    """The PDF's hypothesis table (Table 4 of the seed paper), rows in its order: per
    measured (mode, parameter) its value and the trip's σ, then per hypothesis the estimate ε
    and its σ, or the expected value, its σ and its χ² share; below, under the hypotheses'
    symbols, their summary rows. The selected hypothesis' columns highlighted."""
    tx, a = t.texts, r.assessment
    names = [h.name for h in a.hypotheses]
    unit = tx.parameter_unit
    header = [tx.modal_shape, tx.parameter, f"{tx.value} ({unit})", f"σ ({unit})"]
    for n in names:
        symbol = t.hypothesis_symbol(n)
        header += [f"{symbol}: ε (ε₁₀)", f"{symbol}: σ (ε₁₀)", f"{symbol}: {tx.expected} ({unit})",
                   f"{symbol}: σ {tx.expected} ({unit})", f"{symbol}: {tx.chi2_share}"]
    rows: list[list[Any]] = []
    for p in parameter_rows(a):
        rows.append([t.mode_name(p.mode), parameter_label(p.parameter, t), _num(p.value),
                     _num(p.sigma)] + [x for c in p.cells for x in _hypothesis_cells(c)])
    pad = [None] * (BLOCK - 1)
    summary = [[label, None, None, None] + [x for v in values for x in (v, *pad)]
               for label, values in _hypothesis_summary(a, t)]
    symbols = [None, None, None, None] + [x for n in names for x in (t.hypothesis_symbol(n), *pad)]
    words = [tx.hypothesis, None, None, None] + [
        x for n in names for x in (hypothesis_words(a, n, t), *pad)]
    formats = {2: F4, 3: F4, **{4 + i: F3 for i in range(BLOCK * len(names))}}
    ws = sheet(wb, tx.sheets.hypotheses, header, [*rows, [], symbols, *summary, words], t,
               formats=formats, widths=[16, 28, 12, 12] + [11] * BLOCK * len(names))
    for cell in ws[len(rows) + 3]:
        cell.font = Font(bold=True)
    if a.selected is not None:
        first = 5 + BLOCK * names.index(a.selected)
        for column in range(first, first + BLOCK):
            for (cell,) in ws.iter_rows(min_row=1, min_col=column, max_col=column):
                cell.fill = fill(t.colours.highlight)
        ws.cell(1, first).value = f"{ws.cell(1, first).value} ({tx.selected})"
    for row in ws.iter_rows(min_row=ws.max_row - 1):
        for cell in row:
            cell.alignment = Alignment(wrap_text=True, vertical="top")


def _comfort(wb: Workbook, d: dict, t: Template) -> None:
    tx, c = t.texts, d["comfort"]
    checks = [] if c is None else c["checks"]
    rows = [[t.say(x["name"]), x["value"], x["unit"], t.say(x["grade"]), getattr(tx.severity, x["severity"]),
             t.say_within(x["limits"]), t.say(x["standard"]), t.say(x["note"])] for x in checks]
    if c is None:
        rows = [[tx.comfort_none]]
    ws = sheet(wb, tx.sheets.comfort, [tx.check, tx.result, tx.unit, tx.grade, tx.action, tx.limit,
                                         tx.standard, tx.note], rows, t, formats={1: F4},
                widths=[24, 11, 10, 20, 11, 50, 45, 60])
    for note in [] if c is None else c["notes"]:
        ws.append([t.say(note)])


def _channels(wb: Workbook, d: dict, t: Template) -> None:
    tx = t.texts
    rows = [[c["name"], c["role"], c["mean"], c["std"], c["rms"], c["peak"]]
            for c in d["recording"]["channels"]]
    sheet(wb, tx.sheets.channels, [tx.channel, tx.role, f"{tx.mean_channel} (m/s²)",
                                    f"{tx.std_channel} (m/s²)", f"{tx.rms} (m/s²)", f"{tx.peak} (m/s²)"],
           rows, t, formats={i: "0.00000" for i in range(2, 6)}, widths=[18, 12, 16, 16, 16, 16])


def _setting_value(value: Any, t: Template) -> Any:
    """A setting as a cell: numbers stay numbers, a band is ``low–high``, channels a list,
    a word of the rule file in the template's words."""
    tx = t.texts
    if isinstance(value, bool):
        return tx.word_yes if value else tx.word_no
    if value is None:
        return tx.all_channels
    if isinstance(value, tuple) and value and not isinstance(value[0], str):
        return f"{t.number(value[0], 'g')}–{t.number(value[1], 'g')}"
    if isinstance(value, tuple):
        return ", ".join(value)
    if isinstance(value, str):
        return t.say(value)
    return rounded(value) if isinstance(value, float) else value


def _settings(wb: Workbook, r: TripResult, d: dict, t: Template) -> None:
    """The identification settings under the rule file's keys, each with its unit; the
    rule set and the tool."""
    tx = t.texts
    rows: list[list[Any]] = [[s.key, _setting_value(s.value, t), s.unit]
                             for s in identification_settings(r, tx.identification_rate, t.mode_name)]
    rows += [[tx.rules, d["rules"]["name"], ""], ["SHA-256", d["rules"]["sha256"], ""],
             [tx.tool_version, d["tool_version"], ""], ["schema", d["schema"], ""]]
    sheet(wb, tx.sheets.settings, [tx.setting, tx.value, tx.unit], rows, t, widths=[44, 70, 8])


def trip_workbook(r: TripResult, t: Template) -> Workbook:
    """The trip workbook; every value as in ``trip_to_dict(r)`` (damping ×100 in %)."""
    d = trip_to_dict(r)
    wb = Workbook()
    wb.remove(wb.active)
    _summary(wb, r, d, t)
    _modes(wb, d, t)
    _poles(wb, r, d, t)
    _hypotheses(wb, r, t)
    _comfort(wb, d, t)
    _channels(wb, d, t)
    stretches_sheet(wb, r, d, t)
    _settings(wb, r, d, t)
    return wb


def trip_xlsx(r: TripResult, t: Template) -> bytes:
    """The trip workbook as .xlsx bytes."""
    buffer = io.BytesIO()
    trip_workbook(r, t).save(buffer)
    return buffer.getvalue()
