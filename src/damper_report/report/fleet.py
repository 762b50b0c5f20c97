"""The monthly fleet reports: ``fleet-<month>.pdf`` and ``fleet-<month>.xlsx``, written
atomically from a ``FleetMonth`` and the store rows it came from."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from ..atomic import write_bytes
from ..fleet.store import TripRow
from ..fleet.trends import FleetMonth
from .fleet_excel import fleet_xlsx
from .fleet_pdf import fleet_pdf
from .fleet_words import descriptions
from .template import Template, load_template


def write_fleet_reports(
    month: FleetMonth,
    out_dir: str | Path,
    *,
    trips: Sequence[TripRow] = (),
    pdf: bool = True,
    excel: bool = True,
    template: Template | str | Path | None = None,
) -> list[Path]:
    """Write ``fleet-<month>.pdf`` and/or ``.xlsx`` into ``out_dir`` atomically (no half file
    after a failure or Ctrl-C). ``trips`` are the store rows (``RunReport.store``): they give
    the rule file's words for the ranked hypotheses and the workbook's Trips sheet; without
    them the hypotheses are shown by symbol and the Trips sheet is empty. ``template`` is a
    loaded template, a shipped name or a file. Returns the paths written."""
    t = template if isinstance(template, Template) else load_template(template)
    known = descriptions(month, trips)
    out = Path(out_dir)
    written = []
    for wanted, suffix, data in ((pdf, ".pdf", lambda: fleet_pdf(month, t, known)),
                                 (excel, ".xlsx", lambda: fleet_xlsx(month, t, known, trips))):
        if wanted:
            path = out / f"fleet-{month.month}{suffix}"
            write_bytes(path, data())
            written.append(path)
    return written
