"""Building blocks shared by the trip and fleet PDFs (reportlab platypus): the font, the
paragraph styles of a template, tables, figures, the title block and the page footer."""

from __future__ import annotations

import io
from collections.abc import Sequence
from xml.sax.saxutils import escape

from reportlab.graphics.shapes import Drawing
from reportlab.lib import colors
from reportlab.lib.enums import TA_CENTER
from reportlab.lib.pagesizes import A4, letter
from reportlab.lib.styles import ParagraphStyle
from reportlab.lib.units import cm
from reportlab.platypus import Flowable, Image, Paragraph, SimpleDocTemplate, Table, TableStyle

from . import charts
from .fonts import BOLD, FONT, register_fonts
from .template import Template

MARGIN = 2 * cm
PAGE_SIZES = {"A4": A4, "letter": letter}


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

    def verdict(self, colour: colors.Color) -> ParagraphStyle:
        size = self.body.fontSize + 8
        return ParagraphStyle("verdict", self.body, fontName=BOLD, fontSize=size,
                              leading=size * 1.3, alignment=TA_CENTER, textColor=colour,
                              spaceAfter=6)


def para(text: str, style: ParagraphStyle) -> Paragraph:
    """``text`` as a paragraph (escaped: no markup)."""
    return Paragraph(escape(text), style)


def labelled(label: str, text: str, style: ParagraphStyle) -> Paragraph:
    """``label: text`` with the label in bold."""
    return Paragraph(f"<b>{escape(label)}:</b> {escape(text)}", style)


def coloured(text: str, colour: str, style: ParagraphStyle) -> Paragraph:
    """``text`` in bold in ``colour`` ('#rrggbb')."""
    return Paragraph(f'<font color="{colour}"><b>{escape(text)}</b></font>', style)


def table(rows: list[list], t: Template, st: Styles, widths=None, header_rows: int = 1,
          extra: list | None = None) -> Table:
    """A gridded table; cells that are not flowables become paragraphs (bold in the header)."""
    cells = [[c if isinstance(c, Flowable) else para(str(c), st.head if i < header_rows else st.cell)
              for c in row] for i, row in enumerate(rows)]
    out = Table(cells, colWidths=widths, repeatRows=header_rows, hAlign="LEFT")
    out.setStyle(TableStyle([
        ("BACKGROUND", (0, 0), (-1, header_rows - 1), colors.HexColor(t.colours.header_fill)),
        ("GRID", (0, 0), (-1, -1), 0.3, colors.HexColor(t.colours.muted)),
        ("VALIGN", (0, 0), (-1, -1), "MIDDLE"),
        ("TOPPADDING", (0, 0), (-1, -1), 2), ("BOTTOMPADDING", (0, 0), (-1, -1), 2),
        *(extra or []),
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


def build(story: Sequence[Flowable], t: Template, *, title: str, subject: str, footer: str,
          creator: str) -> bytes:
    """The PDF bytes of ``story`` on the template's page, ``footer`` and the page number at
    the foot of every page."""
    page = PAGE_SIZES[t.page_size]
    buffer = io.BytesIO()

    def draw_footer(canvas, doc) -> None:
        canvas.saveState()
        canvas.setFont(FONT, 7)
        canvas.setFillColor(colors.HexColor(t.colours.muted))
        canvas.drawString(MARGIN, 1.1 * cm, footer)
        canvas.drawRightString(page[0] - MARGIN, 1.1 * cm, f"{t.texts.page} {doc.page}")
        canvas.restoreState()

    doc = SimpleDocTemplate(buffer, pagesize=page, leftMargin=MARGIN, rightMargin=MARGIN,
                            topMargin=1.6 * cm, bottomMargin=1.8 * cm, title=title,
                            author=t.organisation, subject=subject, creator=creator)
    doc.build(list(story), onFirstPage=draw_footer, onLaterPages=draw_footer)
    return buffer.getvalue()
