"""Building blocks shared by the trip and fleet PDFs (reportlab platypus): the font, the
paragraph styles of a template, tables, figures, the title block and the page footer."""

from __future__ import annotations

import html
import io
import re
from collections.abc import Sequence
from xml.sax.saxutils import escape

from reportlab.graphics.shapes import Drawing
from reportlab.lib import colors
from reportlab.lib.enums import TA_CENTER
from reportlab.lib.pagesizes import A4, letter
from reportlab.lib.styles import ParagraphStyle
from reportlab.lib.units import cm
from reportlab.pdfbase.pdfmetrics import stringWidth
from reportlab.pdfgen.canvas import Canvas
from reportlab.platypus import (
    CondPageBreak, Flowable, Image, Paragraph, SimpleDocTemplate, Table, TableStyle,
)
from reportlab.platypus.doctemplate import LayoutError

from ..errors import InputError
from . import charts
from .fonts import BOLD, FONT, register_fonts
from .template import Template

MARGIN = 2 * cm
PAGE_SIZES = {"A4": A4, "letter": letter}
PADDING = 4
"""Space between a table cell's text and its left and right rules (pt)."""
MIN_ROWS = 4
"""A table split over two pages keeps at least this many rows on each (or moves whole)."""
HEADING_ROOM = 4.5 * cm
"""A section heading starts a new page when less than this is left below it: room for its
introduction and the first rows of its table."""


class Styles:
    """Paragraph styles of one template (registers the font on first use)."""

    def __init__(self, t: Template) -> None:
        register_fonts()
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
        self.intro = self.small
        """The text under a heading."""

    def verdict(self, colour: colors.Color) -> ParagraphStyle:
        size = self.body.fontSize + 8
        return ParagraphStyle("verdict", self.body, fontName=BOLD, fontSize=size,
                              leading=size * 1.3, alignment=TA_CENTER, textColor=colour,
                              spaceAfter=6)


_POWER = re.compile(r"\^([0-9.,¼½¾]+)")


def markup(text: str) -> str:
    """``text`` escaped for a paragraph, a unit's power raised (``m/s^1.75`` → m/s¹·⁷⁵ as
    superscript)."""
    return _POWER.sub(r"<super>\1</super>", escape(text))


def para(text: str, style: ParagraphStyle) -> Paragraph:
    """``text`` as a paragraph (no markup of its own)."""
    return Paragraph(markup(text), style)


def labelled(label: str, text: str, style: ParagraphStyle) -> Paragraph:
    """``label: text`` with the label in bold."""
    return Paragraph(f"<b>{markup(label)}:</b> {markup(text)}", style)


def coloured(text: str, colour: str, style: ParagraphStyle) -> Paragraph:
    """``text`` in bold in ``colour`` ('#rrggbb')."""
    return Paragraph(f'<font color="{colour}"><b>{markup(text)}</b></font>', style)


class _Table(Table):
    """A table that, split over two pages, leaves at least ``MIN_ROWS`` body rows on each
    page, or moves to the next page whole."""

    def split(self, availWidth, availHeight):
        parts = super().split(availWidth, availHeight)
        if len(parts) != 2:
            return parts
        body = len(self._cellvalues) - self.repeatRows
        first = len(parts[0]._cellvalues) - self.repeatRows
        if first < MIN_ROWS or body < 2 * MIN_ROWS:
            return []
        if body - first >= MIN_ROWS:
            return parts
        keep = len(self._cellvalues) - MIN_ROWS
        return super().split(availWidth, sum(self._rowHeights[:keep]) + 0.5)


def _widest_word(cell, style: ParagraphStyle) -> float:
    """Width (pt) of the longest word of a cell: the least its column can be without
    breaking a word (soft hyphens U+00AD are places where it may break)."""
    if isinstance(cell, Paragraph):
        text, font, size = html.unescape(re.sub(r"<[^>]+>", "", cell.text)), cell.style.fontName, cell.style.fontSize
    elif isinstance(cell, Flowable):
        return 0.0
    else:
        text, font, size = str(cell), style.fontName, style.fontSize
    return max((stringWidth(w, font, size) for w in re.split(r"[\s\xad]+", text) if w), default=0.0)


def _spanned(extra: Sequence, n_rows: int, n_cols: int) -> set[tuple[int, int]]:
    """The (row, column) of every cell inside a SPAN over more than one column."""
    out = set()
    for command in extra:
        if command[0] != "SPAN":
            continue
        (c0, r0), (c1, r1) = command[1], command[2]
        c0, c1 = c0 % n_cols, c1 % n_cols
        if c1 > c0:
            out |= {(r, c) for r in range(r0 % n_rows, r1 % n_rows + 1) for c in range(c0, c1 + 1)}
    return out


def fitted_widths(widths: Sequence[float | None] | None, needs: Sequence[float],
                  room: float) -> list[float]:
    """Column widths (pt) at least as wide as ``needs``: the given widths (``None`` shares
    what is left of ``room``; no widths: equal shares), a column that is too narrow widened
    with the spare width of the others and of ``room``, in proportion to their spare."""
    n = len(needs)
    given = list(widths) if widths is not None else [None] * n
    left = room - sum(w for w in given if w is not None)
    free = sum(1 for w in given if w is None)
    out = [w if w is not None else max(left, 0.0) / free for w in given]
    short = sum(max(0.0, need - w) for w, need in zip(out, needs))
    if short <= 0:
        return out
    spare = [max(0.0, w - need) for w, need in zip(out, needs)]
    outside = max(0.0, room - sum(out))
    total_spare = sum(spare) + outside
    if total_spare <= 0:
        return out
    take = min(1.0, short / total_spare)
    return [max(w, need) - s * take for w, need, s in zip(out, needs, spare)]


def table(rows: list[list], t: Template, st: Styles, widths=None, header_rows: int = 1,
          extra: list | None = None) -> Table:
    """A gridded table; cells that are not flowables become paragraphs (bold in the header).
    Each column is at least as wide as its longest word (``fitted_widths``): words wrap,
    never break."""
    extra = list(extra or [])
    cells = [[c if isinstance(c, Flowable) else para(str(c), st.head if i < header_rows else st.cell)
              for c in row] for i, row in enumerate(rows)]
    n_cols = max(len(row) for row in cells)
    spanned = _spanned(extra, len(cells), n_cols)
    needs = [max((_widest_word(row[j], st.cell) for i, row in enumerate(cells)
                  if j < len(row) and (i, j) not in spanned), default=0.0) + 2 * PADDING + 0.5
             for j in range(n_cols)]
    out = _Table(cells, colWidths=fitted_widths(widths, needs, text_width(t)),
                 repeatRows=header_rows, hAlign="LEFT")
    out.setStyle(TableStyle([
        ("BACKGROUND", (0, 0), (-1, header_rows - 1), colors.HexColor(t.colours.header_fill)),
        ("GRID", (0, 0), (-1, -1), 0.3, colors.HexColor(t.colours.muted)),
        ("VALIGN", (0, 0), (-1, -1), "MIDDLE"),
        ("TOPPADDING", (0, 0), (-1, -1), 2), ("BOTTOMPADDING", (0, 0), (-1, -1), 2),
        ("LEFTPADDING", (0, 0), (-1, -1), PADDING), ("RIGHTPADDING", (0, 0), (-1, -1), PADDING),
        *extra,
    ]))
    return out


def figure(chart: charts.Chart, width: float, t: Template) -> Drawing:
    """The chart drawn as vector shapes ``width`` points wide, numbers in the template's
    format."""
    return charts.draw(chart, width, lambda value, decimals: t.number(value, f".{decimals}f"))


def header(title: str, subtitle: str, t: Template, st: Styles, width: float) -> list[Flowable]:
    """Organisation, title and subtitle, with the template's logo at the right."""
    block = [para(t.organisation, st.small), para(title, st.title), para(subtitle, st.small)]
    if t.logo is None:
        return block
    logo = Image(str(t.logo))
    scale = 1.6 * cm / logo.imageHeight
    logo.drawWidth, logo.drawHeight = logo.imageWidth * scale, logo.imageHeight * scale
    row = Table([[block, logo]], colWidths=[width - logo.drawWidth - 6, logo.drawWidth + 6])
    row.setStyle(TableStyle([("VALIGN", (0, 0), (-1, -1), "TOP"), ("ALIGN", (1, 0), (1, 0), "RIGHT"),
                             ("LEFTPADDING", (0, 0), (-1, -1), 0)]))
    return [row]


def text_width(t: Template) -> float:
    """Width between the margins of the template's page (pt)."""
    return PAGE_SIZES[t.page_size][0] - 2 * MARGIN


def _headings_with_room(story: Sequence[Flowable]) -> list[Flowable]:
    """``story`` with a conditional page break before every section heading (style ``h2``),
    so that no heading is left at the foot of a page."""
    out: list[Flowable] = []
    for flowable in story:
        if isinstance(flowable, Paragraph) and flowable.style.name == "h2":
            out.append(CondPageBreak(HEADING_ROOM))
        out.append(flowable)
    return out


def build(story: Sequence[Flowable], t: Template, *, title: str, subject: str, footer: str,
          creator: str) -> bytes:
    """The PDF bytes of ``story`` on the template's page, ``footer`` and "page X of Y" at the
    foot of every page."""
    page = PAGE_SIZES[t.page_size]
    buffer = io.BytesIO()

    class FooterCanvas(Canvas):
        """Holds the pages back until the last, so that each footer says "page X of Y"."""

        def __init__(self, *args, **kwargs) -> None:
            super().__init__(*args, **kwargs)
            self._held: list[dict] = []

        def showPage(self) -> None:
            self._held.append(dict(self.__dict__))
            self._startPage()

        def save(self) -> None:
            for number, state in enumerate(self._held, start=1):
                self.__dict__.update(state)
                self.saveState()
                self.setFont(FONT, 7)
                self.setFillColor(colors.HexColor(t.colours.muted))
                self.drawString(MARGIN, 1.1 * cm, footer)
                self.drawRightString(page[0] - MARGIN, 1.1 * cm,
                                     t.fill(t.texts.page, page=number, pages=len(self._held)))
                self.restoreState()
                super().showPage()
            super().save()

    doc = SimpleDocTemplate(buffer, pagesize=page, leftMargin=MARGIN, rightMargin=MARGIN,
                            topMargin=1.6 * cm, bottomMargin=1.8 * cm, title=title,
                            author=t.organisation, subject=subject, creator=creator)
    try:
        doc.build(_headings_with_room(story), canvasmaker=FooterCanvas)
    except LayoutError:   # a text within its template's limits, or a long value, in one cell
        raise InputError("PDF report: a table cell is taller than a page; shorten the "
                         "template's longest texts, lower its font_size, or shorten the trip's "
                         "longest metadata values") from None
    return buffer.getvalue()
