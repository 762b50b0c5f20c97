"""The speed profile and the stretches of a recording with a speed channel, for the trip
PDF (a figure with the used stretches shaded, a summary and a table) and the workbook (a
sheet). Shows the ``TripResult`` and its JSON; computes nothing of its own."""

from __future__ import annotations

from collections import Counter
from typing import Any

from openpyxl import Workbook
from reportlab.lib.units import cm
from reportlab.platypus import Flowable, KeepTogether

from ..analysis import TripResult
from ..recording.stretches import REASONS, Stretch
from .charts import Axis, Chart, Panel, Points, Span
from .layout import Styles, figure, para, table
from .sheets import F2, sheet
from .template import Template

USED_OPACITY = 0.8
"""Of the shading of the used stretches over white."""


def _modes(names, t: Template) -> str:
    return ", ".join(t.mode_name(n) for n in names)


def reason_text(s: Stretch, t: Template) -> str:
    """Why a stretch was not used, or the modes a used one was not used for ('' if none)."""
    tx = t.texts.stretches
    if s.reason == "excitation":
        return t.fill(tx.reasons.excitation, modes=_modes(s.weak, t))
    if s.reason is not None:
        return getattr(tx.reasons, s.reason)
    return t.fill(tx.weak, modes=_modes(s.weak, t)) if s.weak else ""


def summary_text(r: TripResult, t: Template) -> str:
    used = [s for s in r.stretches if s.used]
    steady = [s for s in r.stretches if _steady(s)]
    return t.fill(t.texts.stretches.summary, used=len(used), steady=len(steady),
                  used_s=sum(s.duration_s for s in used), total_s=r.duration_s)


def speed_figure(r: TripResult, t: Template) -> Chart:
    """Speed (km/h) over time (s), the used stretches shaded."""
    tx = t.texts.stretches
    used = [x for x in r.stretches if x.used]
    items: list = [Span(s.start_s, s.start_s + s.duration_s, t.colours.band, USED_OPACITY,
                        tx.used_label if i == 0 else None) for i, s in enumerate(used)]
    time_s, speed = r.speed_profile
    items.append(Points(time_s, speed, t.colours.primary, marker=None, line=0.7))
    top = max(float(max(speed, default=0.0)), 1.0) * 1.05
    panel = Panel(Axis(0.0, r.duration_s, tx.time_axis), Axis(0.0, top, tx.speed_axis),
                  tuple(items))
    return Chart((panel,), height=110, font_size=t.font_size - 1.5, text=t.colours.text)


def _speed_range(s: Stretch, t: Template) -> str:
    return f"{t.number(s.min_speed_kmh, '.1f')}–{t.number(s.max_speed_kmh, '.1f')}"


def others_text(r: TripResult, t: Template) -> str:
    """How many stretches were left out for each reason other than the track's excitation,
    in the order of ``recording.stretches.REASONS`` ('' when none)."""
    counts = Counter(s.reason for s in r.stretches if not _steady(s))
    if not counts:
        return ""
    reasons = t.texts.stretches.reasons
    return t.fill(t.texts.stretches.others, counts=", ".join(
        f"{n} {getattr(reasons, reason)}" for reason, n in sorted(
            counts.items(), key=lambda item: REASONS.index(item[0]))))


def _steady(s: Stretch) -> bool:
    """Steady running: used, or left out only because the speed did not excite a mode."""
    return s.used or s.reason == "excitation"


def pdf_section(r: TripResult, t: Template, st: Styles, width: float) -> list[Flowable]:
    """The speed profile, the summary, the table of the steady stretches and how many of the
    others were left out for each reason; nothing for a trip without a speed channel."""
    if r.speed_profile is None:
        return []
    tx = t.texts.stretches
    rows: list[list[Any]] = [[tx.start, tx.length, tx.mean_speed, tx.speed_range, tx.status, ""]]
    n = t.number
    rows += [[n(s.start_s, ".1f"), n(s.duration_s, ".1f"), n(s.mean_speed_kmh, ".1f"),
              _speed_range(s, t), tx.used if s.used else tx.refused, reason_text(s, t)]
             for s in r.stretches if _steady(s)]
    widths = [1.7 * cm, 1.7 * cm, 2.3 * cm, 2.7 * cm, 1.8 * cm, None]
    others = others_text(r, t)
    return [KeepTogether([para(tx.section, st.h2), para(tx.text, st.intro),
                          figure(speed_figure(r, t), width, t), para(summary_text(r, t), st.body)]),
            table(rows, t, st, widths=widths, extra=[("SPAN", (4, 0), (5, 0))]),
            *([para(others, st.small)] if others else [])]


def stretches_sheet(wb: Workbook, r: TripResult, d: dict, t: Template) -> None:
    """A sheet of the stretches, every number as in the JSON ``d``; none without a speed
    channel."""
    if d["speed_profile"] is None:
        return
    tx = t.texts.stretches
    rows = [[x["start_s"], x["duration_s"], x["mean_speed_kmh"], x["min_speed_kmh"],
             x["max_speed_kmh"], tx.used if x["used"] else tx.refused, reason_text(s, t)]
            for x, s in zip(d["stretches"], r.stretches)]
    ws = sheet(wb, tx.sheet, [tx.start, tx.length, tx.mean_speed, tx.min_speed, tx.max_speed,
                              tx.status, tx.why], rows, t,
               formats={0: F2, 1: F2, 2: F2, 3: F2, 4: F2}, widths=[11, 11, 14, 14, 14, 10, 60],
               autofilter=True)
    ws.append([])
    ws.append([summary_text(r, t)])
