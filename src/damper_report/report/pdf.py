"""The trip PDF (reportlab platypus): the verdict on page 1, then the stabilisation diagram,
the spectra, the modes, the hypotheses laid out as Table 4 of the seed paper, the comfort
checks and the settings. Shows the ``TripResult``; computes nothing of its own."""

from __future__ import annotations

import io
from dataclasses import asdict
from functools import lru_cache
from pathlib import Path
from xml.sax.saxutils import escape

from matplotlib import get_data_path
from reportlab.lib import colors
from reportlab.lib.enums import TA_CENTER
from reportlab.lib.pagesizes import A4, letter
from reportlab.lib.styles import ParagraphStyle
from reportlab.lib.units import cm
from reportlab.pdfbase import pdfmetrics
from reportlab.pdfbase.ttfonts import TTFont
from reportlab.platypus import (
    CondPageBreak, Flowable, Image, KeepTogether, PageBreak, Paragraph, SimpleDocTemplate,
    Spacer, Table, TableStyle,
)

from ..analysis import TripResult
from . import plots
from .template import Template
from .words import (
    SEVERITY_ORDER, action_text, comfort_summary, hypothesis_words, meta_rows, parameter_label,
    verdict_severity, verdict_text,
)

MARGIN = 2 * cm
FONT, BOLD = "DejaVuSans", "DejaVuSans-Bold"
"""A font with the Greek letters of the method (ε ζ σ φ δ Ω ξ), shipped with matplotlib."""
PAGE_SIZES = {"A4": A4, "letter": letter}


@lru_cache(maxsize=1)
def _register_fonts() -> None:
    folder = Path(get_data_path()) / "fonts" / "ttf"
    pdfmetrics.registerFont(TTFont(FONT, str(folder / "DejaVuSans.ttf")))
    pdfmetrics.registerFont(TTFont(BOLD, str(folder / "DejaVuSans-Bold.ttf")))
    pdfmetrics.registerFontFamily(FONT, normal=FONT, bold=BOLD, italic=FONT, boldItalic=BOLD)


class _Styles:
    """Paragraph styles of one template."""

    def __init__(self, t: Template) -> None:
        size, c = t.font_size, t.colours
        self.body = ParagraphStyle("body", fontName=FONT, fontSize=size, leading=size * 1.35,
                                   textColor=colors.HexColor(c.text), spaceAfter=2)
        self.small = ParagraphStyle("small", self.body, fontSize=size - 1.5,
                                    leading=(size - 1.5) * 1.3, textColor=colors.HexColor(c.muted))
        self.cell = ParagraphStyle("cell", self.body, fontSize=size - 1, leading=(size - 1) * 1.25,
                                   spaceAfter=0)
        self.head = ParagraphStyle("head", self.cell, fontName=BOLD)
        self.title = ParagraphStyle("title", self.body, fontName=BOLD, fontSize=size + 8,
                                    leading=(size + 8) * 1.25, textColor=colors.HexColor(c.primary))
        self.h2 = ParagraphStyle("h2", self.body, fontName=BOLD, fontSize=size + 3,
                                 leading=(size + 3) * 1.3, spaceBefore=10, spaceAfter=4,
                                 textColor=colors.HexColor(c.primary))

    def verdict(self, colour: colors.Color) -> ParagraphStyle:
        size = self.body.fontSize + 8
        return ParagraphStyle("verdict", self.body, fontName=BOLD, fontSize=size,
                              leading=size * 1.3, alignment=TA_CENTER, textColor=colour,
                              spaceAfter=6)


def _p(text: str, style: ParagraphStyle) -> Paragraph:
    return Paragraph(escape(text), style)


def _labelled(label: str, text: str, style: ParagraphStyle) -> Paragraph:
    return Paragraph(f"<b>{escape(label)}:</b> {escape(text)}", style)


def _table(rows: list[list], t: Template, st: _Styles, widths=None, header_rows: int = 1,
           extra: list | None = None) -> Table:
    cells = [[c if isinstance(c, Flowable) else _p(str(c), st.head if i < header_rows else st.cell)
              for c in row] for i, row in enumerate(rows)]
    table = Table(cells, colWidths=widths, repeatRows=header_rows, hAlign="LEFT")
    table.setStyle(TableStyle([
        ("BACKGROUND", (0, 0), (-1, header_rows - 1), colors.HexColor(t.colours.header_fill)),
        ("GRID", (0, 0), (-1, -1), 0.3, colors.HexColor(t.colours.muted)),
        ("VALIGN", (0, 0), (-1, -1), "MIDDLE"),
        ("TOPPADDING", (0, 0), (-1, -1), 2), ("BOTTOMPADDING", (0, 0), (-1, -1), 2),
        *(extra or []),
    ]))
    return table


def _figure(fig, width: float) -> Image:
    w_in, h_in = fig.get_size_inches()
    return Image(io.BytesIO(plots.png(fig)), width=width, height=width * h_in / w_in)


def _header(r: TripResult, t: Template, st: _Styles, width: float) -> list[Flowable]:
    title = [_p(t.organisation, st.small), _p(t.texts.title, st.title), _p(t.texts.subtitle, st.small)]
    if t.logo is None:
        return title
    logo = Image(str(t.logo))
    scale = 1.6 * cm / logo.imageHeight
    logo.drawWidth, logo.drawHeight = logo.imageWidth * scale, logo.imageHeight * scale
    row = Table([[title, logo]], colWidths=[width - logo.drawWidth - 6, logo.drawWidth + 6])
    row.setStyle(TableStyle([("VALIGN", (0, 0), (-1, -1), "TOP"), ("ALIGN", (1, 0), (1, 0), "RIGHT"),
                             ("LEFTPADDING", (0, 0), (-1, -1), 0)]))
    return [row]


def _meta_table(r: TripResult, t: Template, st: _Styles, width: float) -> Table:
    rows = meta_rows(r, t)
    half = (len(rows) + 1) // 2
    left, right = rows[:half], rows[half:] + [("", "")] * (2 * half - len(rows))
    cells = [[Paragraph(f"<b>{escape(a)}</b>", st.cell), _p(b, st.cell),
              Paragraph(f"<b>{escape(c)}</b>", st.cell), _p(d, st.cell)]
             for (a, b), (c, d) in zip(left, right)]
    table = Table(cells, colWidths=[0.17 * width, 0.33 * width, 0.17 * width, 0.33 * width])
    table.setStyle(TableStyle([
        ("LINEBELOW", (0, 0), (-1, -1), 0.3, colors.HexColor(t.colours.header_fill)),
        ("VALIGN", (0, 0), (-1, -1), "TOP"),
        ("TOPPADDING", (0, 0), (-1, -1), 1.5), ("BOTTOMPADDING", (0, 0), (-1, -1), 1.5),
    ]))
    return table


def _verdict_box(r: TripResult, t: Template, st: _Styles, width: float) -> Table:
    a, texts = r.assessment, t.texts
    severity = verdict_severity(a)
    colour = colors.HexColor(getattr(t.colours.severity, severity))
    inner: list[Flowable] = [_p(texts.verdict.upper(), ParagraphStyle("k", st.small, alignment=TA_CENTER))]
    inner.append(_p(verdict_text(a, t), st.verdict(colour)))
    if r.conclusive:
        inner.append(_p(texts.degradation.format(percent=100.0 * (1.0 - a.epsilon)), st.body))
        inner.append(_labelled(texts.hypothesis, hypothesis_words(a, t=t), st.body))
    else:
        inner.append(_labelled(texts.reason, a.inconclusive_reason or "", st.body))
    for action in sorted(a.actions, key=lambda x: -SEVERITY_ORDER[x.severity]):
        c = getattr(t.colours.severity, action.severity)
        inner.append(Paragraph(
            f'<b>{escape(texts.action)}:</b> <font color="{c}"><b>'
            f"{escape(getattr(texts.severity, action.severity).upper())}</b></font> — "
            f"{escape(action_text(action, a, t))}", st.body))
    inner.append(_labelled(texts.comfort, comfort_summary(r.comfort, t), st.body))
    box = Table([[inner]], colWidths=[width])
    box.setStyle(TableStyle([
        ("BOX", (0, 0), (-1, -1), 2.5, colour),
        ("LEFTPADDING", (0, 0), (-1, -1), 12), ("RIGHTPADDING", (0, 0), (-1, -1), 12),
        ("TOPPADDING", (0, 0), (-1, -1), 8), ("BOTTOMPADDING", (0, 0), (-1, -1), 8),
    ]))
    return box


def _warnings(r: TripResult, t: Template, st: _Styles) -> list[Flowable]:
    found = list(dict.fromkeys((*r.warnings, *r.assessment.warnings)))
    if not found:
        return []
    return [_p(t.texts.warnings, st.h2), *(_p(f"• {t.say(w)}", st.body) for w in found)]


def _modes(r: TripResult, t: Template, st: _Styles) -> list[Flowable]:
    tx = t.texts
    excitation = dict(r.excitation)
    rows = [[tx.mode, f"{tx.frequency} (Hz)", f"{tx.spread} (Hz)", f"{tx.damping} (%)",
             f"{tx.spread} (%)", tx.n_poles, tx.orders, tx.excitation]]
    for m in r.identification.modes:
        factor = excitation.get(m.name)
        rows.append([t.mode_name(m.name), f"{m.frequency_hz:.3f}", f"{m.frequency_spread_hz:.3f}",
                     f"{100 * m.damping_ratio:.2f}", f"{100 * m.damping_spread:.2f}", m.n_poles,
                     f"{min(m.orders)}–{max(m.orders)}", "—" if factor is None else f"{factor:.2f}"])
    out: list[Flowable] = [_p(tx.section_modes, st.h2), _p(tx.text_modes, st.small), _table(rows, t, st)]
    if r.identification.missing:
        missing = [[tx.mode, f"{tx.band} (Hz)", tx.reason]] + [
            [t.mode_name(m.name), f"{m.low_hz:g}–{m.high_hz:g}", t.say(m.reason)]
            for m in r.identification.missing]
        out += [_p(tx.section_missing, st.h2), _table(missing, t, st, widths=[3 * cm, 3 * cm, None])]
    return out


def _hypotheses(r: TripResult, t: Template, st: _Styles, width: float) -> list[Flowable]:
    """Table 4 of the seed paper: a row per (mode, parameter), a column per hypothesis, then the
    mean X̄ and σ rows; the selected column highlighted."""
    a, tx = r.assessment, t.texts
    names = [h.name for h in a.hypotheses]
    keys = list(dict.fromkeys((e.mode, e.parameter) for h in a.hypotheses for e in h.estimates))
    value = {(e.mode, e.parameter): e.value for h in a.hypotheses for e in h.estimates}
    eps = {(h.name, e.mode, e.parameter): e.epsilon for h in a.hypotheses for e in h.estimates}
    head = [[tx.modal_shape, tx.parameter, "", tx.epsilon_head] + [""] * (len(names) - 1),
            ["", "", tx.value] + [t.hypothesis_symbol(n) for n in names]]
    body = [[t.mode_name(mode), parameter_label(parameter, t), f"{value[(mode, parameter)]:.3f}"]
            + [_num(eps.get((n, mode, parameter))) for n in names] for mode, parameter in keys]
    foot = [[tx.mean, "", ""] + [_num(h.mean) for h in a.hypotheses],
            [tx.std, "", ""] + [_num(h.std) for h in a.hypotheses]]
    rows = head + body + foot
    extra = [("SPAN", (0, 0), (0, 1)), ("SPAN", (1, 0), (2, 0)), ("SPAN", (3, 0), (-1, 0)),
             ("SPAN", (0, len(rows) - 2), (2, len(rows) - 2)), ("SPAN", (0, len(rows) - 1), (2, len(rows) - 1)),
             ("BACKGROUND", (0, len(rows) - 2), (-1, -1), colors.HexColor(t.colours.header_fill))]
    start = 2
    for mode in dict.fromkeys(m for m, _ in keys):
        n = sum(1 for m, _ in keys if m == mode)
        extra.append(("SPAN", (0, start), (0, start + n - 1)))
        start += n
    if a.selected is not None:
        col = 3 + names.index(a.selected)
        extra += [("BACKGROUND", (col, 1), (col, -1), colors.HexColor(t.colours.highlight)),
                  ("BOX", (col, 1), (col, -1), 1.5, colors.HexColor(t.colours.primary))]
    fixed = [0.2 * width, 0.24 * width, 0.14 * width]
    widths = fixed + [(width - sum(fixed)) / len(names)] * len(names)
    described = [_p(hypothesis_words(a, n, t), st.small) for n in names]
    return [_p(tx.section_hypotheses, st.h2), _p(tx.text_hypotheses, st.small),
            _table(rows, t, st, widths=widths, header_rows=2, extra=extra), Spacer(1, 4), *described]


def _num(x: float | None) -> str:
    return "—" if x is None else f"{x:.2f}"


def _comfort(r: TripResult, t: Template, st: _Styles, width: float) -> list[Flowable]:
    tx = t.texts
    if r.comfort is None:
        return [_p(tx.section_comfort, st.h2), _p(tx.comfort_none, st.body)]
    rows: list[list] = [[tx.check, tx.result, tx.unit, tx.grade, tx.limit]]
    for c in r.comfort.checks:
        grade = Paragraph(f'<font color="{getattr(t.colours.severity, c.severity)}"><b>'
                          f"{escape(t.say(c.grade))}</b></font>", st.cell)
        rows.append([t.say(c.name), f"{c.value:.3g}", c.unit, grade, t.say(c.limits)])
    widths = [0.2 * width, 0.12 * width, 0.1 * width, 0.16 * width, 0.42 * width]
    notes = [_p(f"• {t.say(n)}", st.small) for n in r.comfort.notes]
    return [_p(tx.section_comfort, st.h2), _table(rows, t, st, widths=widths), Spacer(1, 3), *notes]


def _channels(r: TripResult, t: Template, st: _Styles) -> list[Flowable]:
    tx = t.texts
    rows = [[tx.channel, tx.role, f"{tx.mean_channel} (m/s²)", f"{tx.std_channel} (m/s²)",
             f"{tx.rms} (m/s²)", f"{tx.peak} (m/s²)"]]
    rows += [[c.name, c.role or "—", f"{c.mean:.4f}", f"{c.std:.4f}", f"{c.rms:.4f}", f"{c.peak:.4f}"]
             for c in r.channels]
    return [_p(tx.section_channels, st.h2), _table(rows, t, st)]


def settings_rows(r: TripResult) -> list[tuple[str, str]]:
    """Every identification setting as ``(name, value)`` text (targets as bands in Hz)."""
    settings = asdict(r.identification.settings)
    targets = settings.pop("targets")
    rows = [(k, str(v)) for k, v in settings.items()]
    rows += [(f"targets.{x['name']}", f"{x['low_hz']:g}–{x['high_hz']:g} Hz"
              + (f", {x['shape']}" if x["shape"] else "")) for x in targets]
    return rows + [("identification fs_hz", f"{r.identification.fs_hz:g}")]


def _settings(r: TripResult, t: Template, st: _Styles, width: float) -> list[Flowable]:
    tx = t.texts
    rows = [[tx.setting, tx.value]] + [list(row) for row in settings_rows(r)]
    rows.append([tx.rules, f"{r.rules_name} (SHA-256 {r.rules_sha256})"])
    return [_p(tx.section_settings, st.h2), _p(tx.text_settings, st.small),
            _table(rows, t, st, widths=[0.3 * width, 0.7 * width])]


def trip_pdf(r: TripResult, t: Template) -> bytes:
    """The trip report as PDF bytes."""
    _register_fonts()
    page = PAGE_SIZES[t.page_size]
    width = page[0] - 2 * MARGIN
    st = _Styles(t)
    buffer = io.BytesIO()
    footer_text = " · ".join(x for x in (t.organisation, r.meta.vehicle, r.meta.car, r.meta.datetime) if x)

    def footer(canvas, doc) -> None:
        canvas.saveState()
        canvas.setFont(FONT, 7)
        canvas.setFillColor(colors.HexColor(t.colours.muted))
        canvas.drawString(MARGIN, 1.1 * cm, footer_text)
        canvas.drawRightString(page[0] - MARGIN, 1.1 * cm, f"{t.texts.page} {doc.page}")
        canvas.restoreState()

    doc = SimpleDocTemplate(buffer, pagesize=page, leftMargin=MARGIN, rightMargin=MARGIN,
                            topMargin=1.6 * cm, bottomMargin=1.8 * cm, title=t.texts.title,
                            author=t.organisation, subject=" ".join(x for x in (r.meta.vehicle, r.meta.car) if x),
                            creator=f"damper-report {r.tool_version}")
    ident = r.identification
    story: list[Flowable] = [
        *_header(r, t, st, width), Spacer(1, 8), _verdict_box(r, t, st, width), Spacer(1, 10),
        _meta_table(r, t, st, width), *_warnings(r, t, st), KeepTogether(_hypotheses(r, t, st, width)),
        PageBreak(),
        KeepTogether([_p(t.texts.section_diagram, st.h2), _p(t.texts.text_diagram, st.small),
                      _figure(plots.stabilisation_figure(ident, t), width)]),
        *_modes(r, t, st), CondPageBreak(9 * cm),
        KeepTogether([_p(t.texts.section_spectra, st.h2), _p(t.texts.text_spectra, st.small),
                      _figure(plots.spectra_figure(r.spectra.frequency_hz, r.spectra.psd,
                                                   [c.name for c in r.channels], ident, t), width)]),
        *_comfort(r, t, st, width), *_channels(r, t, st), *_settings(r, t, st, width),
    ]
    doc.build(story, onFirstPage=footer, onLaterPages=footer)
    return buffer.getvalue()
