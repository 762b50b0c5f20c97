"""The trip PDF (reportlab platypus): the verdict on page 1, then the stabilisation diagram,
the spectra, the modes, the hypotheses laid out as Table 4 of the seed paper, the comfort
checks and the settings. Shows the ``TripResult``; computes nothing of its own."""

from __future__ import annotations

from reportlab.lib import colors
from reportlab.lib.enums import TA_CENTER
from reportlab.lib.styles import ParagraphStyle
from reportlab.lib.units import cm
from reportlab.platypus import (
    CondPageBreak, Flowable, KeepTogether, Paragraph, Spacer, Table, TableStyle,
)

from ..analysis import TripResult
from ..assessment.actions import SEVERITIES
from ..assessment.hypotheses import HypothesisResult
from . import plots, stretches
from .appendix import identification_settings, setting_text
from .layout import (
    Styles, build, coloured, figure, header, labelled, markup, para, table, text_width,
)
from .template import Template
from .words import (
    action_text, cell_text, comfort_summary, diagram_notes, expectation_text, hypothesis_words,
    inconclusive_reasons, meta_rows, parameter_label, parameter_rows, summary_rows, trip_time,
    value_text, verdict_severity, verdict_text, worn_text,
)


def _meta_table(r: TripResult, t: Template, st: Styles, width: float) -> Table:
    rows = meta_rows(r, t)
    half = (len(rows) + 1) // 2
    left, right = rows[:half], rows[half:] + [("", "")] * (2 * half - len(rows))
    cells = [[Paragraph(f"<b>{markup(a)}</b>", st.cell), para(b, st.cell),
              Paragraph(f"<b>{markup(c)}</b>", st.cell), para(d, st.cell)]
             for (a, b), (c, d) in zip(left, right)]
    grid = Table(cells, colWidths=[0.17 * width, 0.33 * width, 0.17 * width, 0.33 * width])
    grid.setStyle(TableStyle([
        ("LINEBELOW", (0, 0), (-1, -1), 0.3, colors.HexColor(t.colours.header_fill)),
        ("VALIGN", (0, 0), (-1, -1), "TOP"),
        ("TOPPADDING", (0, 0), (-1, -1), 1.5), ("BOTTOMPADDING", (0, 0), (-1, -1), 1.5),
    ]))
    return grid


def _verdict_box(r: TripResult, t: Template, st: Styles, width: float) -> Table:
    a, texts = r.assessment, t.texts
    severity = verdict_severity(a)
    colour = colors.HexColor(getattr(t.colours.severity, severity))
    inner: list[Flowable] = [para(texts.verdict.upper(), ParagraphStyle("k", st.small, alignment=TA_CENTER))]
    inner.append(para(verdict_text(a, t), st.verdict(colour)))
    if r.conclusive:
        if a.state == "worn" and a.epsilon < 1.0:
            inner.append(para(t.fill(texts.degradation, percent=100.0 * (1.0 - a.epsilon)), st.body))
        inner.append(labelled(texts.hypothesis, worn_text(a, t), st.body))
    else:
        inner += [labelled(label, text, st.body) for label, text in inconclusive_reasons(r, t)]
    for action in sorted(a.actions, key=lambda x: -SEVERITIES.index(x.severity)):
        c = getattr(t.colours.severity, action.severity)
        inner.append(Paragraph(
            f'<b>{markup(texts.action)}:</b> <font color="{c}"><b>'
            f"{markup(getattr(texts.severity, action.severity).upper())}</b></font> — "
            f"{markup(action_text(action, a, t))}", st.body))
    inner.append(labelled(texts.comfort, comfort_summary(r.comfort, t), st.body))
    box = Table([[inner]], colWidths=[width])
    box.setStyle(TableStyle([
        ("BOX", (0, 0), (-1, -1), 2.5, colour),
        ("LEFTPADDING", (0, 0), (-1, -1), 12), ("RIGHTPADDING", (0, 0), (-1, -1), 12),
        ("TOPPADDING", (0, 0), (-1, -1), 8), ("BOTTOMPADDING", (0, 0), (-1, -1), 8),
    ]))
    return box


def _warnings(r: TripResult, t: Template, st: Styles) -> list[Flowable]:
    found = list(dict.fromkeys((*r.warnings, *r.assessment.warnings)))
    if not found:
        return []
    return [para(t.texts.warnings, st.h2), *(para(f"• {t.say(w)}", st.body) for w in found)]


def _modes(r: TripResult, t: Template, st: Styles) -> list[Flowable]:
    tx = t.texts
    excitation = dict(r.excitation)
    rows = [[tx.mode, f"{tx.frequency} (Hz)", f"{tx.spread} (Hz)", f"{tx.damping} (%)",
             f"{tx.spread} (%)", tx.n_poles, tx.orders, tx.excitation]]
    n = t.number
    for m in r.identification.modes:
        factor = excitation.get(m.name)
        rows.append([t.mode_name(m.name), n(m.frequency_hz, ".3f"), n(m.frequency_spread_hz, ".3f"),
                     n(100 * m.damping_ratio, ".2f"), n(100 * m.damping_spread, ".2f"), m.n_poles,
                     f"{min(m.orders)}–{max(m.orders)}", "—" if factor is None else n(factor, ".2f")])
    out: list[Flowable] = [para(tx.section_modes, st.h2), para(tx.text_modes, st.intro), table(rows, t, st),
                           para(tx.modes_note, st.small)]
    if r.identification.missing:
        missing = [[tx.mode, f"{tx.band} (Hz)", tx.reason]] + [
            [t.mode_name(m.name), f"{n(m.low_hz, 'g')}–{n(m.high_hz, 'g')}", t.say(m.reason)]
            for m in r.identification.missing]
        out += [para(tx.section_missing, st.h2), table(missing, t, st, widths=[3 * cm, 3 * cm, None])]
    return out


def _hypotheses(r: TripResult, t: Template, st: Styles, width: float) -> list[Flowable]:
    """Table 4 of the seed paper: a row per measured (mode, parameter) with its value (± the
    trip's σ), a column per hypothesis with each estimate or expectation, then the
    hypotheses' summary rows (mean and σ, or the likelihood fit); the selected column
    highlighted."""
    a, tx = r.assessment, t.texts
    names = [h.name for h in a.hypotheses]
    if not names:   # rules refused for this car: nothing was evaluated (page 1 says why)
        return []
    params = parameter_rows(a)
    head = [[tx.modal_shape, tx.parameter, "", tx.epsilon_head] + [""] * (len(names) - 1),
            ["", "", tx.value] + [t.hypothesis_symbol(n) for n in names]]
    body = [[t.mode_name(p.mode), parameter_label(p.parameter, t), value_text(p, t)]
            + [cell_text(c, t) for c in p.cells] for p in params]
    foot = [[label, "", ""] + cells for label, cells in summary_rows(a, t)]
    if a.method == "paper" and any(h.checks for h in a.hypotheses):
        foot[-1] = foot[-1][:3] + [_check_cell(h, t, st) for h in a.hypotheses]
    rows = head + body + foot
    first_foot = len(rows) - len(foot)
    extra = [("SPAN", (0, 0), (0, 1)), ("SPAN", (1, 0), (2, 0)), ("SPAN", (3, 0), (-1, 0)),
             *(("SPAN", (0, i), (2, i)) for i in range(first_foot, len(rows))),
             ("BACKGROUND", (0, first_foot), (-1, -1), colors.HexColor(t.colours.header_fill))]
    start = 2
    for mode in dict.fromkeys(p.mode for p in params):
        n = sum(1 for p in params if p.mode == mode)
        extra.append(("SPAN", (0, start), (0, start + n - 1)))
        start += n
    if a.selected is not None:
        col = 3 + names.index(a.selected)
        extra += [("BACKGROUND", (col, 1), (col, -1), colors.HexColor(t.colours.highlight)),
                  ("BOX", (col, 1), (col, -1), 1.5, colors.HexColor(t.colours.primary))]
    fixed = [0.16 * width, 0.2 * width, 0.16 * width]
    widths = fixed + [(width - sum(fixed)) / len(names)] * len(names)
    described = [para(hypothesis_words(a, n, t) + (f" — {expectation_text(h, t)}" if h.refused else ""),
                      st.small) for n, h in zip(names, a.hypotheses)]
    intro = tx.text_hypotheses_likelihood if a.method == "likelihood" else tx.text_hypotheses
    flagged = any(e.out_of_range for h in a.hypotheses for e in h.estimates)
    return [para(tx.section_hypotheses, st.h2), para(intro, st.intro),
            table(rows, t, st, widths=widths, header_rows=2, extra=extra), Spacer(1, 4),
            *([para(tx.out_of_range, st.small)] if flagged else []), para(tx.mode_names_note, st.small),
            *described]


def _check_cell(h: HypothesisResult, t: Template, st: Styles) -> Paragraph:
    """The hypothesis' expectation status; a refusal in the alarm colour (its reason is
    listed under the table)."""
    if h.refused:
        return coloured(t.texts.check_refused, t.colours.severity.alarm, st.cell)
    return para(expectation_text(h, t), st.cell)


def _comfort(r: TripResult, t: Template, st: Styles, width: float) -> list[Flowable]:
    tx = t.texts
    if r.comfort is None:
        return [para(tx.section_comfort, st.h2), para(tx.comfort_none, st.body)]
    rows: list[list] = [[tx.check, tx.result, tx.unit, tx.grade, tx.limit]]
    for c in r.comfort.checks:
        grade = coloured(t.say(c.grade), getattr(t.colours.severity, c.severity), st.cell)
        rows.append([t.say(c.name), t.number(c.value, ".3g"), c.unit, grade, t.say_within(c.limits)])
    widths = [0.17 * width, 0.09 * width, None, 0.18 * width, 0.49 * width]
    flagged = [f"{t.say(c.name)}: {t.say(c.note)}" for c in r.comfort.checks
               if c.grade == "above limit" and c.note]     # the figure behind the limit
    notes = [para(f"• {text}", st.small) for text in (*flagged, *map(t.say, r.comfort.notes))]
    return [para(tx.section_comfort, st.h2), table(rows, t, st, widths=widths), Spacer(1, 3), *notes]


def _channels(r: TripResult, t: Template, st: Styles) -> list[Flowable]:
    tx = t.texts
    rows = [[tx.channel, tx.role, f"{tx.mean_channel} (m/s²)", f"{tx.std_channel} (m/s²)",
             f"{tx.rms} (m/s²)", f"{tx.peak} (m/s²)"]]
    n = t.number
    rows += [[c.name, t.say(c.role) if c.role else "—", n(c.mean, ".4f"), n(c.std, ".4f"),
              n(c.rms, ".4f"), n(c.peak, ".4f")] for c in r.channels]
    return [para(tx.section_channels, st.h2), table(rows, t, st)]


def _settings(r: TripResult, t: Template, st: Styles, width: float) -> list[Flowable]:
    """The identification settings in two columns of (rule-file key, value with its unit),
    then the rule set."""
    tx = t.texts
    shown = [(s.key, setting_text(s, lambda v: t.number(v, "g"), tx.word_yes, tx.word_no,
                                  tx.all_channels, t.say))
             for s in identification_settings(r, tx.identification_rate, t.mode_name)]
    half = (len(shown) + 1) // 2
    left, right = shown[:half], shown[half:] + [("", "")] * (2 * half - len(shown))
    rows = [[tx.setting, tx.value, tx.setting, tx.value]]
    rows += [[a, b, c, d] for (a, b), (c, d) in zip(left, right)]
    return [para(tx.section_settings, st.h2), para(tx.text_settings, st.intro),
            labelled(tx.rules, f"{r.rules_name}, SHA-256 {r.rules_sha256}", st.intro),
            table(rows, t, st, widths=[0.31 * width, 0.19 * width, 0.31 * width, 0.19 * width])]


def trip_pdf(r: TripResult, t: Template) -> bytes:
    """The trip report as PDF bytes."""
    width = text_width(t)
    st = Styles(t)
    ident = r.identification
    story: list[Flowable] = [
        *header(t.texts.title, t.texts.subtitle, t, st, width), Spacer(1, 8),
        _verdict_box(r, t, st, width), Spacer(1, 10),
        _meta_table(r, t, st, width), *_warnings(r, t, st), KeepTogether(_hypotheses(r, t, st, width)),
        KeepTogether([para(t.texts.section_diagram, st.h2), para(t.texts.text_diagram, st.intro),
                      *(para(note, st.intro) for note in diagram_notes(r, t)),
                      figure(plots.stabilisation_figure(ident, t), width, t)]),
        *_modes(r, t, st), CondPageBreak(9 * cm),
        KeepTogether([para(t.texts.section_spectra, st.h2), para(t.texts.text_spectra, st.intro),
                      figure(plots.spectra_figure(r.spectra.frequency_hz, r.spectra.psd,
                                                  [c.name for c in r.channels], ident, t), width, t)]),
        *stretches.pdf_section(r, t, st, width),
        *_comfort(r, t, st, width), *_channels(r, t, st), *_settings(r, t, st, width),
    ]
    return build(story, t, title=t.texts.title,
                 subject=" ".join(x for x in (r.meta.vehicle, r.meta.car) if x),
                 footer=" · ".join(x for x in (t.organisation, r.meta.vehicle, r.meta.car,
                                               r.meta.datetime and trip_time(r.meta.datetime)) if x),
                 creator=f"damper-report {r.tool_version}")
