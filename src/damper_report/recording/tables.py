"""Raw cells of a ``.csv`` or ``.xlsx`` recording: separator and decimal detection, workbook
reading (calamine, openpyxl fallback), encrypted and corrupt workbooks."""

from __future__ import annotations

import csv
import datetime as dt
import io
import re
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
import pandas as pd

from ..errors import InputError

_META_SHEET = "meta"
_OLE_SIGNATURE = b"\xd0\xcf\x11\xe0"
_ZIP_SIGNATURE = b"PK\x03\x04"


@dataclass(frozen=True)
class _Table:
    """Raw cells of a recording file before any interpretation."""

    where: str
    """How to name the place in messages: file, and sheet for a workbook."""
    headers: tuple[str, ...]
    cells: pd.DataFrame
    """One column per header, positional labels, one row per data row."""
    rows: np.ndarray
    """Row (line) number of each data row as the user sees it in Excel or an editor."""
    decimal: str
    meta: tuple[tuple[str, object], ...]
    meta_where: str
    """Where the metadata came from, for messages."""


def _read_table(path: Path, sheet: str | None) -> _Table:
    if path.is_dir():
        raise InputError(f"{path}: is a folder; expected a recording (.csv or .xlsx) — for a "
                         "folder of trips use 'damper-report fleet'")
    if not path.is_file():
        raise InputError(f"{path}: file not found")
    suffix = path.suffix.lower()
    if suffix == ".csv":
        return _read_csv(path)
    if suffix == ".xlsx":
        return _read_xlsx(path, sheet)
    raise InputError(f"{path}: unsupported file type '{path.suffix}'; expected .csv or .xlsx")


def _read_csv(path: Path) -> _Table:
    raw = path.read_bytes()
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError:
        text = raw.decode("cp1252", errors="replace")  # Excel "CSV" on Windows
    lines = text.splitlines()
    meta: list[tuple[str, object]] = []
    i = 0
    while i < len(lines) and (not lines[i].strip() or lines[i].lstrip().startswith("#")):
        key, sep, value = lines[i].lstrip().lstrip("#").partition(":")
        if sep and key.strip():
            meta.append((key.strip(), value.strip()))
        i += 1
    if i == len(lines):
        raise InputError(f"{path}: file is empty (no header row of column names)")
    header_line = lines[i]
    sep = max((",", ";", "\t"), key=header_line.count)
    data = [(n + 1, line) for n, line in enumerate(lines[i + 1 :], start=i + 1) if line.strip()]
    if not data:
        raise InputError(f"{path}: no data rows below the header (line {i + 1})")
    decimal = "," if sep != "," and re.search(r"\d,\d", data[0][1]) else "."
    headers = tuple(h.strip() for h in next(csv.reader([header_line], delimiter=sep)))
    try:
        cells = pd.read_csv(
            io.StringIO("\n".join(line for _, line in data)),
            sep=sep, decimal=decimal, header=None, names=range(len(headers)),
            skipinitialspace=True, index_col=False, low_memory=False,
        )
    except (pd.errors.ParserError, ValueError) as exc:
        raise InputError(f"{path}: cannot read the table: {_csv_error(exc, data)}") from None
    rows = np.array([n for n, _ in data])
    return _Table(str(path), headers, cells, rows, decimal, tuple(meta), str(path))


def _csv_error(exc: Exception, data: list[tuple[int, str]]) -> str:
    """pandas' tokeniser message with its line number turned into the file's line number."""
    message = " ".join(str(exc).split())
    found = re.search(r"Expected (\d+) fields in line (\d+), saw (\d+)", message)
    if not found:
        return message
    expected, line, saw = (int(g) for g in found.groups())
    return f"line {data[line - 1][0]} has {saw} fields, expected {expected} like the header"


def _read_xlsx(path: Path, sheet: str | None) -> _Table:
    with path.open("rb") as f:
        signature = f.read(4)
    if signature == _OLE_SIGNATURE:
        raise InputError(
            f"{path}: workbook is encrypted (password-protected) or in the old .xls format;"
            " save it unprotected as .xlsx"
        )
    if signature != _ZIP_SIGNATURE:
        raise InputError(f"{path}: not a valid .xlsx workbook (file is corrupt or not Excel)")
    failure = "no reader for .xlsx installed (python-calamine or openpyxl)"
    for engine in ("calamine", "openpyxl"):
        try:
            with pd.ExcelFile(path, engine=engine) as book:
                data_name, meta_name = _pick_sheets(path, book.sheet_names, sheet)
                grid = pd.read_excel(book, sheet_name=data_name, header=None)
                meta_grid = None if meta_name is None else pd.read_excel(
                    book, sheet_name=meta_name, header=None
                )
            break
        except InputError:
            raise
        except ImportError:
            continue
        except Exception as exc:  # any parser failure means a corrupt workbook
            failure = " ".join(str(exc).split())
    else:
        raise InputError(f"{path}: not a valid .xlsx workbook (file is corrupt): {failure}")
    table = _grid_table(f"{path}, sheet '{data_name}'", grid)
    return replace(table, meta=_meta_rows(meta_grid), meta_where=f"{path}, sheet '{meta_name}'")


def _pick_sheets(path: Path, names: list[str], sheet: str | None) -> tuple[str, str | None]:
    """The data sheet (``sheet``, or the first not called ``meta``) and the ``meta`` sheet."""
    meta_name = next((n for n in names if n.strip().casefold() == _META_SHEET), None)
    if sheet is None:
        sheet = next((n for n in names if n != meta_name), None)
        if sheet is None:
            raise InputError(f"{path}: workbook has no data sheet (only '{meta_name}')")
    elif sheet not in names:
        raise InputError(f"{path}: no sheet '{sheet}'; sheets found: {', '.join(names)}")
    return sheet, meta_name


def _grid_table(where: str, grid: pd.DataFrame) -> _Table:
    """A sheet's cells (from A1) as a table: the first non-empty row is the header."""
    filled = grid.notna().to_numpy()
    used_rows = np.flatnonzero(filled.any(axis=1))
    if used_rows.size == 0:
        raise InputError(f"{where}: sheet is empty")
    first, last = used_rows[0], used_rows[-1]
    used_cols = np.flatnonzero(filled[first])
    header = grid.iloc[first, used_cols]
    if last == first:
        raise InputError(f"{where}: no data rows below the header (row {first + 1})")
    cells = grid.iloc[first + 1 : last + 1, used_cols]
    cells.columns = range(len(used_cols))
    headers = tuple(_cell_text(v) for v in header)
    return _Table(where, headers, cells, np.arange(first + 2, last + 2), ".", (), where)


def _meta_rows(grid: pd.DataFrame | None) -> tuple[tuple[str, object], ...]:
    """Key/value pairs of a ``meta`` sheet (first two columns, an optional header row)."""
    if grid is None or grid.shape[1] < 2:
        return ()
    pairs = [
        (_cell_text(k), v) for k, v in grid.iloc[:, :2].itertuples(index=False) if pd.notna(k)
    ]
    if pairs and pairs[0][0].casefold() == "key":
        pairs = pairs[1:]
    return tuple(pairs)


def _cell_text(value: object) -> str:
    """A cell as text: dates in ISO 8601, whole numbers without ``.0``."""
    if value is None or (isinstance(value, float) and np.isnan(value)):
        return ""
    if isinstance(value, dt.datetime | dt.date | dt.time):
        return value.isoformat()
    if isinstance(value, float) and value.is_integer():
        return str(int(value))
    return str(value).strip()
