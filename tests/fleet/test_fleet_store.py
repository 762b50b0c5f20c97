"""Trip discovery and the results store."""

from __future__ import annotations

import sqlite3

import pytest
from fleet_fixtures import row

from damper_report.errors import InputError
from damper_report.fleet import SCHEMA_VERSION, find_trips, load_rows, open_store
from damper_report.fleet.store import forget_failed, save_row, stored_keys


def test_discovery_is_recursive_and_skips_hidden_and_lock_files(tmp_path):
    for name in ("a/1.csv", "a/b/2.XLSX", "3.csv", ".git/4.csv", "a/.5.csv", "a/~$6.xlsx",
                 "a/7.txt", "a/8.xls"):
        (tmp_path / name).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / name).write_text("x")
    found = [p.relative_to(tmp_path.resolve()).as_posix() for p in find_trips(tmp_path)]
    assert found == ["3.csv", "a/1.csv", "a/b/2.XLSX"]
    with pytest.raises(InputError, match="not a folder"):
        find_trips(tmp_path / "3.csv")


def test_rows_round_trip_and_replace_by_path(tmp_path):
    conn = open_store(tmp_path / "fleet.db")
    first, failed = row("A", 0, 0.9), row("B", 0, None, status="failed")
    for r in (first, failed, row("A", 0, 0.5)):
        save_row(conn, r)
    assert load_rows(conn) == (row("A", 0, 0.5), failed)
    assert stored_keys(conn) == {first.path: ("c", "r"), failed.path: ("c", "r")}
    forget_failed(conn, [first.path, failed.path])
    assert load_rows(conn) == (row("A", 0, 0.5),)
    conn.close()
    reopened = open_store(tmp_path / "fleet.db")
    assert len(load_rows(reopened)) == 1
    assert reopened.execute("PRAGMA user_version").fetchone()[0] == SCHEMA_VERSION
    reopened.close()


def test_store_of_another_schema_or_not_a_store_is_refused(tmp_path):
    other = tmp_path / "other.db"
    with sqlite3.connect(other) as conn:
        conn.execute("CREATE TABLE trips (x)")
        conn.execute("PRAGMA user_version = 7")
    conn.close()
    with pytest.raises(InputError, match=r"other\.db: results store of schema 7, expected"):
        open_store(other)
    junk = tmp_path / "junk.db"
    junk.write_bytes(b"not sqlite at all" * 100)
    with pytest.raises(InputError, match=r"junk\.db: not a damper-report results store"):
        open_store(junk)

