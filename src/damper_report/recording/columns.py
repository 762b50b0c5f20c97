"""Columns of a recording table: names, unit suffixes and numeric values."""

from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np
import pandas as pd

from ..errors import InputError
from .tables import _cell_text, _Table

_MISSING = {"", "nan", "na", "n/a", "null", "none"}
_HEADER = re.compile(r"^(?P<name>.*?)\s*(?:[\[(]\s*(?P<unit>[^\])]*?)\s*[\])])?$")


@dataclass(frozen=True)
class _Column:
    """A file column: position, name without unit suffix, the suffix's unit if any."""

    index: int
    name: str
    unit: str | None


def _columns(table: _Table) -> dict[str, list[_Column]]:
    """Columns by case-folded name (unit suffix removed)."""
    found: dict[str, list[_Column]] = {}
    for i, header in enumerate(table.headers):
        match = _HEADER.match(header)
        name, unit = match["name"], match["unit"]
        if name:
            found.setdefault(name.casefold(), []).append(_Column(i, name, unit))
    return found


def _find(table: _Table, columns: dict[str, list[_Column]], name: str, what: str) -> _Column | None:
    matches = columns.get(name.casefold(), [])
    if len(matches) > 1:
        raise InputError(f"{table.where}: column '{name}' ({what}) appears {len(matches)} times")
    return matches[0] if matches else None


def _not_found(table: _Table, name: str, what: str) -> InputError:
    found = ", ".join(f"'{h}'" for h in table.headers if h) or "none"
    return InputError(f"{table.where}: no column '{name}' ({what}); columns found: {found}")


def _numbers(table: _Table, column: _Column) -> np.ndarray:
    """A column as floats (NaN where empty); a cell that is not a number is an error."""
    cells = table.cells[column.index]
    if pd.api.types.is_numeric_dtype(cells) and not pd.api.types.is_bool_dtype(cells):
        return cells.to_numpy(dtype=float, na_value=np.nan)
    values = pd.to_numeric(cells, errors="coerce").to_numpy(dtype=float, na_value=np.nan)
    for i in np.flatnonzero(np.isnan(values) & cells.notna().to_numpy()):
        text = _cell_text(cells.iloc[i])
        if text.casefold() in _MISSING:
            continue
        try:
            values[i] = float(text.replace(table.decimal, ".") if table.decimal != "." else text)
        except ValueError:
            raise InputError(
                f"{table.where}: column '{column.name}', row {table.rows[i]}: expected a number,"
                f" found '{text}'"
            ) from None
    return values


def _is_numeric(table: _Table, column: _Column) -> bool:
    """Whether any cell of the column is a number (for ``all_channels``)."""
    cells = table.cells[column.index]
    if pd.api.types.is_numeric_dtype(cells):
        return bool(cells.notna().any()) and not pd.api.types.is_bool_dtype(cells)
    text = cells.dropna().astype(str).str.strip()
    if table.decimal != ".":
        text = text.str.replace(table.decimal, ".", regex=False)
    return bool(pd.to_numeric(text, errors="coerce").notna().any())
