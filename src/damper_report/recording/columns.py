"""Columns of a recording table: names and unit suffixes."""

from __future__ import annotations

import re
from dataclasses import dataclass

from ..errors import InputError, excerpt
from .tables import Table

LISTED_COLUMNS = 20
"""Most columns a message lists (a header line may name thousands)."""
_HEADER = re.compile(r"^(?P<name>.*?)\s*(?:[\[(]\s*(?P<unit>[^\])]*?)\s*[\])])?$", re.S)


@dataclass(frozen=True)
class _Column:
    """A file column: position, name without unit suffix, the suffix's unit if any."""

    index: int
    name: str
    unit: str | None


def _columns(table: Table) -> dict[str, list[_Column]]:
    """Columns by case-folded name (unit suffix removed)."""
    found: dict[str, list[_Column]] = {}
    for i, header in enumerate(table.headers):
        match = _HEADER.match(header)
        name, unit = match["name"], match["unit"]
        if name:
            found.setdefault(name.casefold(), []).append(_Column(i, name, unit))
    return found


def column_key(name: str) -> str:
    """What a column ``name`` is found by: its name without unit suffix, case-folded."""
    return _HEADER.match(name)["name"].casefold()


def _named(columns: dict[str, list[_Column]], name: str) -> list[_Column]:
    """The columns called ``name``, with or without its unit suffix (``t [s]`` or ``t``)."""
    return columns.get(column_key(name), [])


def _find(table: Table, columns: dict[str, list[_Column]], name: str, what: str) -> _Column | None:
    """The one column called ``name`` (``_named``), or None."""
    matches = _named(columns, name)
    if len(matches) > 1:
        raise InputError(f"{table.where}: column '{name}' ({what}) appears {len(matches)} times")
    return matches[0] if matches else None


def _not_found(table: Table, name: str, what: str, key: str) -> InputError:
    """No column ``name`` for channel ``key`` (or ``time``): the columns there are, and how to
    map one."""
    named = [h for h in table.headers if h]
    found = ", ".join(excerpt(h) for h in named[:LISTED_COLUMNS]) or "none"
    if len(named) > LISTED_COLUMNS:
        found += f" and {len(named) - LISTED_COLUMNS} more"
    return InputError(f"{table.where}: no column '{name}' ({what}); columns found: {found}; "
                      f"give --channel {key}=COLUMN to read it from one of them")
