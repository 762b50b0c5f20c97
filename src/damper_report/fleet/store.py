"""The results store: one SQLite row per trip, schema-versioned, written in transactions.

A row is written in one transaction as soon as its trip is analysed, so an interrupted run
leaves every finished trip stored and no half row. ``PRAGMA user_version`` holds the schema
version; a store of another version is refused with one line.
"""

from __future__ import annotations

import json
import sqlite3
from collections.abc import Iterable
from dataclasses import astuple, dataclass, fields
from datetime import datetime
from pathlib import Path
from typing import Literal

from ..errors import InputError, excerpt

SCHEMA_VERSION = 1
Status = Literal["ok", "inconclusive", "failed"]
EXIT_CODES = {"ok": 0, "inconclusive": 1, "failed": 2}


@dataclass(frozen=True)
class TripRow:
    """What the fleet keeps of one trip. ε values are fractions of the nominal ε10;
    ``action``/``severity`` are the most severe action of the trip (first on ties)."""

    path: str
    """Absolute path of the trip file (POSIX form)."""
    content_sha256: str
    rules_sha256: str
    vehicle: str
    car: str
    notes: str | None
    """How the identity or date was completed, e.g. the car taken from the folder name."""
    datetime: str | None
    """Trip start, ISO 8601 as in the metadata."""
    month: str | None
    """``YYYY-MM`` of ``datetime``; ``None`` when the date is unknown."""
    status: Status
    reason: str | None
    """The one-line error (failed) or why no verdict (inconclusive)."""
    epsilon: float | None
    epsilon_low: float | None
    epsilon_high: float | None
    sigma: float | None
    hypothesis: str | None
    action: str | None
    severity: str | None
    trip_json: str | None
    """``analysis.trip_to_dict`` of the trip as compact JSON (``None`` when it failed)."""

    @property
    def exit_code(self) -> int:
        """0 ok, 1 inconclusive, 2 could not be read or analysed."""
        return EXIT_CODES[self.status]


_COLUMNS = tuple(f.name for f in fields(TripRow))
_TYPES = {"path": "TEXT PRIMARY KEY", "content_sha256": "TEXT NOT NULL",
          "rules_sha256": "TEXT NOT NULL", "vehicle": "TEXT NOT NULL", "car": "TEXT NOT NULL",
          "status": "TEXT NOT NULL CHECK (status IN ('ok', 'inconclusive', 'failed'))",
          "epsilon": "REAL", "epsilon_low": "REAL", "epsilon_high": "REAL", "sigma": "REAL"}
_CREATE = "CREATE TABLE trips ({})".format(
    ", ".join(f"{name} {_TYPES.get(name, 'TEXT')}" for name in _COLUMNS))


def open_store(path: str | Path) -> sqlite3.Connection:
    """Open (or create) the store at ``path``; close the connection when done."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    try:
        conn = sqlite3.connect(path)
    except sqlite3.OperationalError as exc:
        raise InputError(f"{path}: cannot open the results store (SQLite: {exc})") from None
    try:
        version = conn.execute("PRAGMA user_version").fetchone()[0]
        tables = {r[0] for r in conn.execute("SELECT name FROM sqlite_master WHERE type='table'")}
        if version == 0 and not tables:
            with conn:
                conn.execute(_CREATE)
                conn.execute(f"PRAGMA user_version = {SCHEMA_VERSION}")
        elif version != SCHEMA_VERSION or "trips" not in tables:
            raise InputError(f"{path}: results store of schema {version}, expected schema "
                             f"{SCHEMA_VERSION}; use another --store or delete this file")
        conn.execute("PRAGMA journal_mode = WAL")
    except sqlite3.OperationalError as exc:  # read-only, locked, full disk, a folder …
        conn.close()
        raise InputError(f"{path}: cannot use the results store (SQLite: {exc})") from None
    except sqlite3.DatabaseError as exc:
        conn.close()
        raise InputError(f"{path}: not a damper-report results store (SQLite: {exc})") from None
    except InputError:
        conn.close()
        raise
    return conn


def stored_keys(conn: sqlite3.Connection) -> dict[str, tuple[str, str]]:
    """Path → (content sha256, rules sha256) of every stored trip."""
    return {p: (c, r) for p, c, r in
            conn.execute("SELECT path, content_sha256, rules_sha256 FROM trips")}


def save_row(conn: sqlite3.Connection, row: TripRow) -> None:
    """Insert or replace the row of ``row.path`` in one transaction."""
    marks = ", ".join("?" * len(_COLUMNS))
    with conn:
        conn.execute(f"INSERT OR REPLACE INTO trips ({', '.join(_COLUMNS)}) VALUES ({marks})",
                     astuple(row))


def failed_paths(conn: sqlite3.Connection) -> set[str]:
    """Paths of the stored trips that failed."""
    return {p for (p,) in conn.execute("SELECT path FROM trips WHERE status = 'failed'")}


def forget_failed(conn: sqlite3.Connection, paths: Iterable[str]) -> None:
    """Delete the rows of ``paths`` that record a failure, in one transaction."""
    with conn:
        conn.executemany("DELETE FROM trips WHERE path = ? AND status = 'failed'",
                         [(p,) for p in paths])


def load_rows(conn: sqlite3.Connection) -> tuple[TripRow, ...]:
    """Every stored row, sorted by path, each ``_checked``."""
    query = f"SELECT {', '.join(_COLUMNS)} FROM trips ORDER BY path"
    return tuple(_checked(TripRow(*values)) for values in conn.execute(query))


def _checked(row: TripRow) -> TripRow:
    """``row`` unless a file edited or damaged outside the tool left it unusable: a date-time,
    month or trip JSON the reports cannot read (``sqlite3.DatabaseError`` naming the trip: the
    store is then refused as a whole, and rebuilt by deleting it; the table's own checks keep
    the status)."""
    try:
        if row.datetime is not None:
            datetime.fromisoformat(row.datetime)
        if row.month is not None:
            datetime.strptime(row.month, "%Y-%m")
        if row.trip_json is not None:
            trip = json.loads(row.trip_json)
            if not (isinstance(trip, dict) and isinstance(trip.get("assessment"), dict)
                    and isinstance(trip.get("rules"), dict)
                    and isinstance(trip["rules"].get("sha256"), str)):
                raise ValueError("a trip JSON without its assessment and rules")
    except (TypeError, ValueError, RecursionError) as exc:
        raise sqlite3.DatabaseError(f"the row of {row.path} is damaged ({excerpt(str(exc))}); "
                                    "delete the store to rebuild it from the trips") from None
    return row
