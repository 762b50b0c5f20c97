"""Building blocks shared by the trip and fleet workbooks (openpyxl): header rows, fills,
number formats, widths, a title row."""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from typing import Any

from openpyxl import Workbook
from openpyxl.styles import Alignment, Font, PatternFill
from openpyxl.utils import get_column_letter
from openpyxl.worksheet.worksheet import Worksheet

from .template import Template

F3, F2, F4 = "0.000", "0.00", "0.0000"
"""Number formats: 3, 2 and 4 decimals."""
DATETIME = "yyyy-mm-dd hh:mm:ss"


def argb(colour: str) -> str:
    """'#rrggbb' → 'RRGGBB' as openpyxl wants it."""
    return colour.lstrip("#").upper()


def fill(colour: str) -> PatternFill:
    return PatternFill("solid", fgColor=argb(colour))


def sheet(wb: Workbook, title: str, header: Sequence[str], rows: Iterable[Sequence[Any]],
          t: Template, formats: Mapping[int, str] | None = None, widths: Sequence[int] | None = None,
          autofilter: bool = False) -> Worksheet:
    """A sheet with a bold, filled, frozen header row, number formats by column (0-based) and
    column widths (characters)."""
    ws = wb.create_sheet(title)
    ws.append(list(header))
    for row in rows:
        ws.append(list(row))
    head_font, head_fill = Font(bold=True), fill(t.colours.header_fill)
    for cell in ws[1]:
        cell.font, cell.fill = head_font, head_fill
        cell.alignment = Alignment(wrap_text=True, vertical="center")
    ws.freeze_panes = "A2"
    for col, fmt in (formats or {}).items():
        for (cell,) in ws.iter_rows(min_row=2, min_col=col + 1, max_col=col + 1):
            cell.number_format = fmt
    for i, name in enumerate(header):
        width = widths[i] if widths else max(10, min(40, len(str(name)) + 2))
        ws.column_dimensions[get_column_letter(i + 1)].width = width
    if autofilter and ws.max_row > 1:
        ws.auto_filter.ref = ws.dimensions
    return ws


def title_row(ws: Worksheet, title: str, t: Template) -> None:
    """Insert ``title`` as row 1 (bold, large, primary colour) above the header, which stays
    frozen."""
    ws.insert_rows(1)
    ws["A1"] = title
    ws["A1"].font = Font(bold=True, size=14, color=argb(t.colours.primary))
    ws.freeze_panes = "A3"
