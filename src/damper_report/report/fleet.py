"""The monthly fleet reports: ``fleet-<month>.pdf`` and ``fleet-<month>.xlsx``, written
atomically from a ``FleetMonth`` and the store rows it came from."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from ..atomic import write_all
from ..fleet.store import TripRow
from ..fleet.trends import FleetMonth
from .fleet_excel import fleet_xlsx
from .fleet_pdf import fleet_pdf
from .fleet_words import descriptions
from .template import Template, load_template


def render_fleet_reports(
    month: FleetMonth,
    out_dir: str | Path,
    *,
    trips: Sequence[TripRow] = (),
    pdf: bool = True,
    excel: bool = True,
    template: Template | str | Path | None = None,
) -> list[tuple[Path, bytes]]:
    """``fleet-<month>.pdf`` and/or ``.xlsx`` as ``(path in out_dir, bytes)``, nothing
    written. ``trips`` are the store rows (``RunReport.store``): they give the rule file's
    words for the ranked hypotheses and the workbook's Trips sheet; without them the
    hypotheses are shown by symbol and the Trips sheet is empty. ``template`` is a loaded
    template, a shipped name or a file."""
    t = template if isinstance(template, Template) else load_template(template)
    known = descriptions(month, trips)
    out = Path(out_dir)
    return [(out / f"fleet-{month.month}{suffix}", data())
            for wanted, suffix, data in ((pdf, ".pdf", lambda: fleet_pdf(month, t, known)),
                                         (excel, ".xlsx",
                                          lambda: fleet_xlsx(month, t, known, trips)))
            if wanted]


def write_fleet_reports(
    month: FleetMonth,
    out_dir: str | Path,
    *,
    trips: Sequence[TripRow] = (),
    pdf: bool = True,
    excel: bool = True,
    template: Template | str | Path | None = None,
) -> list[Path]:
    """Write ``fleet-<month>.pdf`` and/or ``.xlsx`` into ``out_dir``, both or neither (no
    half file after a failure or Ctrl-C); arguments as for ``render_fleet_reports``. Returns
    the paths written."""
    return write_all(render_fleet_reports(month, out_dir, trips=trips, pdf=pdf, excel=excel,
                                          template=template))
