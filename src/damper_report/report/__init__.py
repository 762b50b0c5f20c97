"""Report output (PDF, Excel, plots). Shows results; never computes a verdict.

``write_trip_reports`` writes ``<stem>.pdf`` and ``<stem>.xlsx`` of one analysed trip.
"""

from __future__ import annotations

from pathlib import Path

from ..analysis import TripResult
from ..atomic import write_bytes
from .excel import trip_xlsx
from .pdf import trip_pdf
from .template import Template, load_template


def write_trip_reports(
    result: TripResult,
    out_dir: str | Path,
    stem: str,
    *,
    pdf: bool = True,
    excel: bool = True,
    template: Template | str | Path | None = None,
) -> list[Path]:
    """Write the trip PDF and/or workbook into ``out_dir`` atomically (no half-written file
    after a failure or Ctrl-C); ``template`` is a loaded template, a shipped name or a file.
    Returns the paths written."""
    t = template if isinstance(template, Template) else load_template(template)
    out = Path(out_dir)
    written = []
    for wanted, suffix, render in ((pdf, ".pdf", trip_pdf), (excel, ".xlsx", trip_xlsx)):
        if wanted:
            path = out / f"{stem}{suffix}"
            write_bytes(path, render(result, t))
            written.append(path)
    return written
