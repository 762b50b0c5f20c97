"""The vehicle a recording names, read from its header and metadata alone (before the rules
that say how to read its columns are chosen). The table's columns are read later, once, by
``load.table_recording``."""

from __future__ import annotations

from pathlib import Path

from .metadata import _parse_meta
from .tables import Table


def table_vehicle(table: Table, path: str | Path) -> str | None:
    """The ``vehicle`` metadata of a recording's table, or None when it names none."""
    return _parse_meta(table, str(path)).trip.vehicle
