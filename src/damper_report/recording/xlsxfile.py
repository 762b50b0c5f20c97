"""An ``.xlsx`` recording: encrypted and corrupt workbooks told apart, sizes checked
(``xlsxguard``) before calamine loads a sheet, the rows then converted block by block into
preallocated arrays. The data sheet is the first not called ``meta`` (or the one asked for)."""

from __future__ import annotations

import itertools
import zipfile
from collections.abc import Iterator, Sequence
from functools import partial
from pathlib import Path

from ..errors import InputError, printable
from . import xlsxguard
from .cells import Data, Filler, cell_text, number_text, python_floats
from .tables import Table, check_text

META_SHEET = "meta"
_OLE_SIGNATURE = b"\xd0\xcf\x11\xe0"
_ZIP_SIGNATURE = b"PK\x03\x04"
_BLOCK_ROWS = 1 << 16


def read_xlsx(path: Path, sheet: str | None) -> Table:
    """The header and metadata of a workbook recording, and a reader of its columns."""
    with path.open("rb") as f:
        signature = f.read(4)
    if signature == _OLE_SIGNATURE:
        raise InputError(
            f"{path}: workbook is encrypted (password-protected) or in the old .xls format;"
            " save it unprotected as .xlsx"
        )
    if signature != _ZIP_SIGNATURE:
        raise InputError(f"{path}: not a valid .xlsx workbook (file is corrupt or not Excel)")
    try:
        with zipfile.ZipFile(path) as archive:
            parts = xlsxguard.sheet_parts(archive, str(path))
            book = _open(path)
            data_name, meta_name = _pick_sheets(path, book.sheet_names, sheet)
            errors = {}
            for name in filter(None, (data_name, meta_name)):
                part = parts.get(name)
                for p in [part] if part else _all_sheets(archive):
                    errors[name] = xlsxguard.check_sheet(archive, p, f"{path}, sheet '{name}'")
                if not part:   # which of the sheets it is is unknown
                    errors[name] = xlsxguard.ErrorCells([])
    except xlsxguard.CORRUPT as exc:
        raise _corrupt(path, exc) from None
    where = f"{path}, sheet '{data_name}'"
    rows, first_row, first_col, height = _rows(path, book, data_name)
    header, number, below = _header(where, rows, first_row, height)
    used = tuple(i for i, v in enumerate(header) if cell_text(v))
    headers = tuple(check_text(" ".join(cell_text(header[i]).split()),
                               f"{where}: row {number}, column name") for i in used)
    meta_where = f"{path}, sheet '{meta_name}'"
    meta = () if meta_name is None else _meta(path, book, meta_name, meta_where,
                                              errors[meta_name])
    reader = partial(_read_columns, where, rows, used, below, number + 1,
                     partial(_error_text, errors[data_name], first_col))
    return Table(where, headers, meta, meta_where, reader)


def _open(path: Path):
    from python_calamine import CalamineWorkbook

    try:
        return CalamineWorkbook.from_path(str(path))
    except Exception as exc:  # calamine raises its own kinds on any damaged part
        raise _corrupt(path, exc) from None


def _corrupt(path: Path, exc: Exception) -> InputError:
    reason = printable(str(exc), 120)
    return InputError(f"{path}: not a valid .xlsx workbook (file is corrupt): {reason}")


def _all_sheets(archive: zipfile.ZipFile) -> list[str]:
    return [n for n in archive.namelist() if n.startswith("xl/worksheets/") and n.endswith(".xml")]


def _pick_sheets(path: Path, names: list[str], sheet: str | None) -> tuple[str, str | None]:
    """The data sheet (``sheet``, or the first not called ``meta``) and the ``meta`` sheet."""
    meta_name = next((n for n in names if n.strip().casefold() == META_SHEET), None)
    if sheet is None:
        sheet = next((n for n in names if n != meta_name), None)
        if sheet is None:
            raise InputError(f"{path}: workbook has no data sheet (only '{meta_name}')")
    elif sheet not in names:
        raise InputError(f"{path}: no sheet '{sheet}'; sheets found: {', '.join(names)}")
    return sheet, meta_name


def _rows(path: Path, book, name: str) -> tuple[Iterator[list], int, int, int]:
    """The rows of a sheet (lists of cells), the Excel numbers of the first row and column
    and the count of rows."""
    try:
        sheet = book.get_sheet_by_name(name)
        start = sheet.start or (0, 0)
        return iter(sheet.iter_rows()), start[0] + 1, start[1] + 1, sheet.height
    except Exception as exc:  # calamine raises its own kinds on any damaged part
        raise _corrupt(path, exc) from None


def _header(where: str, rows: Iterator[list], first_row: int, height: int
            ) -> tuple[list, int, int]:
    """The first row with a cell (the header), its Excel number and the rows below it."""
    for i, cells in enumerate(rows):
        if any(cell_text(v) for v in cells):
            if height - i - 1 <= 0:
                raise InputError(f"{where}: no data rows below the header (row {first_row + i})")
            return cells, first_row + i, height - i - 1
    raise InputError(f"{where}: sheet is empty")


def _meta(path: Path, book, name: str, where: str, errors: xlsxguard.ErrorCells
          ) -> tuple[tuple[str, object, str], ...]:
    """Key/value pairs of a ``meta`` sheet (first two columns, an optional header row); an
    error cell's value is its text."""
    rows, first_row, first_col, _ = _rows(path, book, name)
    pairs = []
    for i, cells in enumerate(rows):
        key = cell_text(cells[0]) if cells else ""
        if key and len(cells) >= 2:
            value = cells[1]
            if value == "":
                value = _error_text(errors, first_col, first_row + i, 1)
            pairs.append((key, value, f"row {first_row + i}"))
    if pairs and pairs[0][0].casefold() == "key":
        pairs = pairs[1:]
    return tuple(pairs)


def _error_text(errors: xlsxguard.ErrorCells, first_col: int, row: int, at: int) -> str | None:
    """The text of the error cell at Excel ``row`` and cell ``at`` of a row, None if none."""
    return errors.text(row, first_col + at)


def _read_columns(where: str, rows: Iterator[list], used: tuple[int, ...], height: int,
                  first_row: int, error_text, signal_columns: Sequence[int],
                  time_column: int | None, interpolate: Sequence[int] = ()) -> Data:
    """The columns (one time base: ``interpolate`` has nothing to do); an error cell is read
    as its text (no number)."""
    wanted = [*signal_columns, *([] if time_column is None else [time_column])]
    fill = Filler(where, signal_columns, time_column, height)
    while fill.n < height and (block := list(itertools.islice(rows, min(_BLOCK_ROWS,
                                                                        height - fill.n)))):
        for column in wanted:
            at = used[column]
            cells = [r[at] if at < len(r) and r[at] != "" else
                     error_text(first_row + fill.n + i, at) for i, r in enumerate(block)]
            values, bad = python_floats(cells)
            fill.add(column, values, bad, lambda i, c=cells: number_text(c[i]))
        fill.advance(len(block))
    return fill.data(lambda i: first_row + i)
