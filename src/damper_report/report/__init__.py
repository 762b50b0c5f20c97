"""Report output (PDF, Excel, plots). Shows results; never computes a verdict.

``render_trip_reports`` makes ``<stem>.pdf`` and ``<stem>.xlsx`` of one analysed trip (as
bytes, so that a caller can write them together with other files); ``write_trip_reports``
writes them.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

from ..atomic import write_all
from .template import Template, load_template

if TYPE_CHECKING:
    from ..analysis import TripResult


def render_trip_reports(
    result: TripResult,
    out_dir: str | Path,
    stem: str,
    *,
    pdf: bool = True,
    excel: bool = True,
    template: Template | str | Path | None = None,
) -> list[tuple[Path, bytes]]:
    """The trip PDF and/or workbook as ``(path in out_dir, bytes)``, nothing written;
    ``template`` is a loaded template, a shipped name or a file."""
    from .excel import trip_xlsx  # the writers' libraries load only when a report is made
    from .pdf import trip_pdf

    t = template if isinstance(template, Template) else load_template(template)
    out = Path(out_dir)
    return [(out / f"{stem}{suffix}", render(result, t))
            for wanted, suffix, render in ((pdf, ".pdf", trip_pdf), (excel, ".xlsx", trip_xlsx))
            if wanted]


def write_trip_reports(
    result: TripResult,
    out_dir: str | Path,
    stem: str,
    *,
    pdf: bool = True,
    excel: bool = True,
    template: Template | str | Path | None = None,
) -> list[Path]:
    """Write the trip PDF and/or workbook into ``out_dir``, both or neither (no half-written
    file after a failure or Ctrl-C); ``template`` as for ``render_trip_reports``. Returns the
    paths written."""
    return write_all(render_trip_reports(result, out_dir, stem, pdf=pdf, excel=excel,
                                         template=template))
