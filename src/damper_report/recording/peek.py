"""The vehicle a recording names, read from its metadata alone (before the rules that say how
to read the rest are chosen)."""

from __future__ import annotations

import re
from pathlib import Path

from ..errors import InputError

PEEK_LINES = 1000
"""Most leading lines of a CSV searched for ``# key: value`` metadata."""
PEEK_BYTES = 1 << 20
"""Most bytes of a CSV read for them."""


def _key(text: str) -> str:
    return re.sub(r"\s+", "_", text.strip().casefold())


def _csv_vehicle(path: Path) -> str | None:
    with path.open("rb") as f:
        head = f.read(PEEK_BYTES)
    text = head.decode("utf-8-sig", errors="replace")
    for line in text.splitlines()[:PEEK_LINES]:
        stripped = line.strip()
        if not stripped:
            continue
        if not stripped.startswith("#"):
            return None
        key, sep, value = stripped.lstrip("#").partition(":")
        if sep and _key(key) == "vehicle":
            return value.strip() or None
    return None


def _xlsx_vehicle(path: Path) -> str | None:
    try:
        from python_calamine import CalamineWorkbook

        book = CalamineWorkbook.from_path(str(path))
        name = next((n for n in book.sheet_names if n.strip().casefold() == "meta"), None)
        if name is None:
            return None
        rows = book.get_sheet_by_name(name).to_python()
    except Exception:  # an unreadable workbook is reported by the reader proper
        return None
    for row in rows:
        if len(row) >= 2 and isinstance(row[0], str) and _key(row[0]) == "vehicle":
            value = str(row[1]).strip()
            return value or None
    return None


def read_vehicle(path: str | Path) -> str | None:
    """The ``vehicle`` metadata of a ``.csv`` or ``.xlsx`` recording, or None when it gives
    none (or cannot be read: the full reader then says why)."""
    path = Path(path)
    if not path.is_file():
        return None
    try:
        if path.suffix.lower() == ".csv":
            return _csv_vehicle(path)
        if path.suffix.lower() == ".xlsx":
            return _xlsx_vehicle(path)
    except OSError as exc:
        raise InputError(f"{path}: cannot be read ({exc.strerror or exc})") from None
    return None
