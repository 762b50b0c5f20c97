"""The vehicle a recording names, read from its header and metadata alone (before the rules
that say how to read its columns are chosen). The readers read the columns only when asked,
with the same size guards as a full load."""

from __future__ import annotations

from pathlib import Path

from .metadata import _parse_meta
from .tables import read_table


def read_vehicle(path: str | Path, sheet: str | None = None) -> str | None:
    """The ``vehicle`` metadata of a recording, or None when it names none. A file that
    cannot be read raises the reader's own one-line InputError."""
    path = Path(path)
    return _parse_meta(read_table(path, sheet), str(path)).trip.vehicle
