"""The monthly fleet PDF (reportlab platypus), in the trip report's look: the summary and
the ranking on page 1, then ε per car, each car's trend with its prognosis, the trips that
could not be analysed and the fleet settings. Shows the ``FleetMonth``; computes nothing."""

from __future__ import annotations

from dataclasses import asdict

from reportlab.lib import colors
from reportlab.lib.enums import TA_CENTER
from reportlab.lib.styles import ParagraphStyle
from reportlab.lib.units import cm
from reportlab.platypus import CondPageBreak, Flowable, KeepTogether, Spacer, Table, TableStyle

from .. import __version__
from ..fleet.trends import FleetMonth
from . import fleet_plots
from .fleet_words import (
    RULE_KEYS, Descriptions, action_name, car_name, change_text, interval_text, number, prognosis_text,
    rank_hypothesis, rank_warnings, severity_colour, severity_name, summary_rows,
)
from .layout import Styles, build, coloured, figure, header, para, table, text_width
from .template import Template
from .words import trip_time


def _tiles(month: FleetMonth, t: Template, st: Styles, width: float) -> Table:
    """One coloured tile per state (cars of that severity), then the month's counts."""
    big = ParagraphStyle("tile", st.body, fontSize=st.body.fontSize + 10,
                         leading=(st.body.fontSize + 10) * 1.2, alignment=TA_CENTER)
    label = ParagraphStyle("tile_label", st.small, alignment=TA_CENTER, textColor=st.body.textColor)
    states = month.summary.cars_by_severity
    counts = summary_rows(month, t)
    cells, style = [], [("VALIGN", (0, 0), (-1, -1), "MIDDLE"),
                        ("TOPPADDING", (0, 0), (-1, -1), 4), ("BOTTOMPADDING", (0, 0), (-1, -1), 4)]
    for i, (severity, n) in enumerate(states):
        colour = getattr(t.colours.severity, severity)
        cells.append([coloured(str(n), colour, big), para(severity_name(severity, t), label)])
        style.append(("BOX", (i, 0), (i, 0), 2.0, colors.HexColor(colour)))
    for j, (text, n) in enumerate(counts, start=len(states)):
        cells.append([para(str(n), big), para(text, label)])
        style.append(("BOX", (j, 0), (j, 0), 0.5, colors.HexColor(t.colours.muted)))
    state_width = min(0.1 * width, 0.4 * width / max(len(states), 1))
    count_width = (width - state_width * len(states)) / len(counts)
    grid = Table([cells], colWidths=[state_width] * len(states) + [count_width] * len(counts))
    grid.setStyle(TableStyle(style))
    return grid


def _summary(month: FleetMonth, t: Template, st: Styles, width: float) -> list[Flowable]:
    f = t.fleet
    actions = [[f.action, f.cars]] + [[action_name(a, t), n] for a, n in month.summary.cars_by_action]
    return [para(f"{f.section_summary} — {f.month} {month.month}", st.h2), para(f.cars_by_state, st.small),
            _tiles(month, t, st, width), Spacer(1, 6), para(f.cars_by_action, st.small),
            table(actions, t, st, widths=[0.45 * width, 0.12 * width])]


def _ranking(month: FleetMonth, known: Descriptions, t: Template, st: Styles,
             width: float) -> list[Flowable]:
    """The ranking table, ε and action in the colour of the action's severity (decided on
    the interval); a car with warnings marked ``*``, its warnings listed under the table."""
    f = t.fleet
    rows: list[list] = [[f.rank, f.car, f.latest_trip, f.epsilon, f.interval, f.hypothesis,
                         f.action, f.change]]
    said = [rank_warnings(r, t) for r in month.ranking]
    for i, (r, warned) in enumerate(zip(month.ranking, said), start=1):
        colour = severity_colour(r.severity, t)
        action = coloured(action_name(r.action, t), colour, st.cell) if r.action else para("—", st.cell)
        rows.append([str(i), car_name(r.vehicle, r.car) + (" *" if warned else ""),
                     trip_time(r.datetime), coloured(number(r.epsilon, t), colour, st.cell),
                     interval_text(r, t), rank_hypothesis(r, known, t), action, change_text(r, t)])
    fractions = (0.05, 0.1, 0.13, 0.075, 0.115, 0.2, 0.2, 0.13)
    notes = [para(f"* {car_name(r.vehicle, r.car)}: {warned}", st.small)
             for r, warned in zip(month.ranking, said) if warned]
    return [para(f.section_ranking, st.h2), para(f.text_ranking, st.small),
            table(rows, t, st, widths=[x * width for x in fractions]), Spacer(1, 3), *notes]


def _trends(month: FleetMonth, t: Template, st: Styles, width: float) -> list[Flowable]:
    f = t.fleet
    out: list[Flowable] = [CondPageBreak(8 * cm), para(f.section_trends, st.h2),
                           para(f.text_trends, st.small)]
    out += [figure(fig, width, t) for fig in fleet_plots.trend_figures(month, t)]
    rows = [[f.car, f.prognosis]] + [[car_name(tr.vehicle, tr.car), prognosis_text(tr.prognosis, month, t)]
                                     for tr in month.trends]
    return out + [Spacer(1, 4), table(rows, t, st, widths=[0.2 * width, 0.8 * width])]


def _failures(month: FleetMonth, t: Template, st: Styles, width: float) -> list[Flowable]:
    f = t.fleet
    if month.failures:
        rows = [[f.file, f.reason]] + [[para(x.path, st.small), t.say(x.reason)]
                                      for x in month.failures]
        listed: Flowable = table(rows, t, st, widths=[0.4 * width, 0.6 * width])
    else:
        listed = para(f.no_failures, st.body)
    out: list[Flowable] = [KeepTogether([para(f.section_failures, st.h2), listed])]
    if month.undated:
        out.append(KeepTogether([
            para(f.undated, st.h2),
            table([[f.file]] + [[para(p, st.small)] for p in month.undated], t, st, widths=[width])]))
    return out


def _settings(month: FleetMonth, t: Template, st: Styles, width: float) -> list[Flowable]:
    rows = [[t.texts.setting, t.texts.value]] + [[RULE_KEYS[k], t.number(v, "g")]
                                                 for k, v in asdict(month.settings).items()]
    return [para(t.fleet.settings, st.h2), table(rows, t, st, widths=[0.3 * width, 0.2 * width])]


def fleet_pdf(month: FleetMonth, t: Template, known: Descriptions | None = None) -> bytes:
    """The fleet report of ``month`` as PDF bytes; ``known`` gives the rule file's words for
    the hypotheses of the ranked trips (``fleet_words.descriptions``)."""
    width = text_width(t)
    st = Styles(t)
    f = t.fleet
    story: list[Flowable] = [
        *header(f.title, f.subtitle, t, st, width), Spacer(1, 4),
        *_summary(month, t, st, width), *_ranking(month, known or {}, t, st, width),
        CondPageBreak(9 * cm),
        KeepTogether([para(f.section_chart, st.h2), para(f.text_chart, st.small),
                      figure(fleet_plots.epsilon_figure(month, t), width, t)]),
        *_trends(month, t, st, width), *_failures(month, t, st, width),
        *_settings(month, t, st, width),
    ]
    return build(story, t, title=f"{f.title} {month.month}", subject=f"{f.month} {month.month}",
                 footer=" · ".join((t.organisation, f"{f.month} {month.month}")),
                 creator=f"damper-report {__version__}")
