"""How a fleet month names its trips: by their path relative to the fleet folder (a store
may move with its folder; a report need not show where a disk is mounted)."""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import replace
from pathlib import Path

from ..errors import InputError
from .store import TripRow
from .trends import FleetMonth


def _prefix(root: Path) -> str:
    return root.resolve().as_posix().rstrip("/") + "/"


def shown_path(path: str, root: Path) -> str:
    """``path`` (absolute, POSIX form) relative to the folder ``root``; as is outside it."""
    prefix = _prefix(root)
    return path[len(prefix):] if path.startswith(prefix) else path


def relative_month(month: FleetMonth, root: Path) -> FleetMonth:
    """``month`` with every trip path relative to ``root``, also inside failure reasons."""
    prefix = _prefix(root)
    return replace(
        month,
        ranking=tuple(replace(r, path=shown_path(r.path, root)) for r in month.ranking),
        failures=tuple(replace(f, path=shown_path(f.path, root), reason=f.reason.replace(prefix, ""))
                       for f in month.failures),
        undated=tuple(shown_path(p, root) for p in month.undated))


def relative_rows(rows: Iterable[TripRow], root: Path) -> list[TripRow]:
    """The store rows with their paths relative to ``root``, also inside their reasons."""
    prefix = _prefix(root)
    return [replace(r, path=shown_path(r.path, root),
                    reason=None if r.reason is None else r.reason.replace(prefix, ""))
            for r in rows]


def latest_month(rows: Iterable[TripRow]) -> str | None:
    """The latest month (``YYYY-MM``) of any dated trip, or None."""
    return max((r.month for r in rows if r.month), default=None)


def check_month_has_trips(rows: Iterable[TripRow], month: str, folder: Path) -> None:
    """InputError unless a dated trip of the store ``rows`` falls in ``month``, naming the
    months that have some (the first and last two of more than six)."""
    months = sorted({r.month for r in rows if r.month})
    if month in months:
        return
    shown = months if len(months) <= 6 else [*months[:2], "…", *months[-2:]]
    found = f"months found: {', '.join(shown)}" if months else "no trip has a date"
    raise InputError(f"{folder}: no trips in {month}; {found}")
