"""A ``.csv`` recording read in bounded memory: the ``#`` metadata lines and the header line by
line, then the data streamed by pyarrow in blocks into arrays preallocated from the line
count. Separator (``,`` ``;`` tab) and decimal comma are detected."""

from __future__ import annotations

import contextlib
import csv
import re
import sys
from collections.abc import Iterator, Sequence
from functools import partial
from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.compute as pc
import pyarrow.csv as pa_csv

from ..errors import InputError, excerpt
from .cells import Data, Filler, python_floats
from .tables import Table, check_text

MAX_LINE_BYTES = 1 << 20
"""Longest metadata or header line (bytes)."""
BLOCK_BYTES = 1 << 20
"""Bytes parsed at a time; also the longest data line."""
_BOMS = {b"\xff\xfe": "UTF-16", b"\xfe\xff": "UTF-16"}


def read_csv(path: Path) -> Table:
    """The metadata and header of a CSV recording, and a reader of its columns."""
    where = str(path)
    with path.open("rb") as handle:
        if handle.read(2) in _BOMS:
            raise InputError(f"{where}: text in UTF-16 (Excel 'Unicode text'); save it as "
                             "'CSV UTF-8 (comma delimited)'")
        handle.seek(0)
        meta, header, number = [], None, 0
        while header is None:
            raw = handle.readline(MAX_LINE_BYTES + 1)
            if not raw:
                raise InputError(f"{where}: file is empty (no header row of column names)")
            number += 1
            text = _line_text(raw, number, where)
            if text.strip() and not text.lstrip().startswith("#"):
                header = text
                break
            key, sep, value = text.lstrip().lstrip("#").partition(":")
            if sep and key.strip():
                meta.append((key.strip(), value.strip(), f"line {number}"))
        offset = handle.tell()
        first = _first_data_line(handle, where, number)
    sep = max((",", ";", "\t"), key=header.count)
    decimal = "," if sep != "," and re.search(r"\d,\d", first) else "."
    try:
        names = next(csv.reader([header], delimiter=sep))
    except csv.Error as exc:
        raise InputError(f"{where}: line {number}: cannot read the header ({exc})") from None
    headers = tuple(check_text(" ".join(h.split()), f"{where}: line {number}, column name")
                    for h in names)
    reader = partial(_read_columns, path, offset, number, sep, decimal, len(headers))
    return Table(where, headers, tuple(meta), where, reader)


def _line_text(raw: bytes, number: int, where: str) -> str:
    """One metadata or header line as text (UTF-8, else Windows-1252 as Excel writes it)."""
    if len(raw) > MAX_LINE_BYTES:
        raise InputError(f"{where}: line {number} is longer than {MAX_LINE_BYTES >> 20} MB; "
                         "expected a CSV recording")
    if b"\x00" in raw:
        raise InputError(f"{where}: line {number} holds NUL bytes; expected a text CSV "
                         "(UTF-8), not a binary or UTF-16 file")
    try:
        text = raw.decode("utf-8-sig" if number == 1 else "utf-8")
    except UnicodeDecodeError:
        text = raw.decode("cp1252", errors="replace")
    return text.rstrip("\r\n")


def _first_data_line(handle, where: str, header_line: int) -> str:
    while raw := handle.readline(BLOCK_BYTES):
        if raw.strip():
            return raw.decode("utf-8", errors="replace")
    raise InputError(f"{where}: no data rows below the header (line {header_line})")


def _read_columns(path: Path, offset: int, header_line: int, sep: str, decimal: str,
                  n_headers: int, signal_columns: Sequence[int], time_column: int | None,
                  interpolate: Sequence[int] = ()) -> Data:
    """The columns (one time base: ``interpolate`` has nothing to do)."""
    where = str(path)
    wanted = [*signal_columns, *([] if time_column is None else [time_column])]
    fill = Filler(where, signal_columns, time_column, _count_lines(path, offset))
    names = [f"c{i}" for i in range(n_headers)]
    ragged = []

    def invalid(row) -> str:
        if not row.text.strip():
            return "skip"
        ragged.append(row)
        return "error"

    options = dict(
        read_options=pa_csv.ReadOptions(column_names=names, block_size=BLOCK_BYTES,
                                        use_threads=False),
        parse_options=pa_csv.ParseOptions(delimiter=sep, invalid_row_handler=invalid),
        convert_options=pa_csv.ConvertOptions(
            include_columns=[names[c] for c in wanted], null_values=[""],
            column_types={names[c]: pa.string() for c in wanted}, strings_can_be_null=True,
            quoted_strings_can_be_null=True, check_utf8=False))
    with pa.OSFile(str(path)) as handle, _quiet_unraisable():  # native reads
        handle.seek(offset)
        try:
            for batch in pa_csv.open_csv(handle, **options):
                for column in wanted:
                    cells = batch.column(names[column])
                    values, bad = _floats(cells, decimal)
                    fill.add(column, values, bad, partial(_text, cells))
                fill.advance(batch.num_rows)
        except pa.ArrowInvalid as exc:
            raise _table_error(path, offset, header_line, ragged, exc) from None
    pa.default_memory_pool().release_unused()
    return fill.data(partial(_line_of, path, offset, header_line))


@contextlib.contextmanager
def _quiet_unraisable() -> Iterator[None]:
    """pyarrow passes an invalid row to the handler as text: a row that is no UTF-8 fails
    before the handler runs, and Python would print that on stderr; the read then fails and
    is reported in one line, so nothing else is printed."""
    previous = sys.unraisablehook
    sys.unraisablehook = lambda unraisable: None
    try:
        yield
    finally:
        sys.unraisablehook = previous


def _floats(cells: pa.Array, decimal: str) -> tuple[np.ndarray, tuple[int, str] | None]:
    """A block of one column as float64 (NaN where empty); the first cell that is no number
    (a text that pyarrow reads as NaN, ``nan`` or ``NaN``, is none)."""
    try:
        text = pc.utf8_trim_whitespace(cells)
        if decimal != ".":
            text = pc.replace_substring(text, decimal, ".")
        values = pc.cast(text, pa.float64()).to_numpy(zero_copy_only=False)
    except (pa.ArrowInvalid, pa.ArrowNotImplementedError):
        return python_floats(_texts(cells), decimal)
    if np.count_nonzero(np.isnan(values)) > cells.null_count:
        return python_floats(_texts(cells), decimal)
    return values, None


def _texts(cells: pa.Array) -> list[str | None]:
    """The cells as text (None where empty); bytes that are no UTF-8 replaced."""
    return [None if raw is None else raw.decode("utf-8", errors="replace")
            for raw in cells.cast(pa.binary()).to_pylist()]


def _text(cells: pa.Array, i: int) -> str:
    raw = cells.cast(pa.binary())[i].as_py()
    return "" if raw is None else raw.decode("utf-8", errors="replace").strip()


def _count_lines(path: Path, offset: int) -> int:
    """Lines after ``offset``: an upper bound of the data rows (blank lines are none)."""
    count, last, buffer = 0, b"\n", bytearray(1 << 22)
    with path.open("rb", buffering=0) as handle:
        handle.seek(offset)
        while size := handle.readinto(buffer):
            count += buffer.count(b"\n", 0, size)
            last = buffer[size - 1:size]
    return count + (last != b"\n")


def _line_of(path: Path, offset: int, header_line: int, index: int) -> int:
    """The line number of data row ``index`` (0-based; blank lines are no rows)."""
    number, rows = header_line, -1
    with path.open("rb") as handle:
        handle.seek(offset)
        while raw := handle.readline(BLOCK_BYTES + 1):
            number += 1
            rows += bool(raw.strip())
            if rows == index:
                return number
    return number


def _table_error(path: Path, offset: int, header_line: int, ragged: list,
                 exc: Exception) -> InputError:
    where = str(path)
    if ragged:
        row = ragged[0]
        line = _line_of(path, offset, header_line, row.number - 1) if row.number else "?"
        return InputError(f"{where}: cannot read the table: line {line} has "
                          f"{row.actual_columns} fields, expected {row.expected_columns} like "
                          "the header")
    message = " ".join(str(exc).split())
    if "straddl" in message:
        return InputError(f"{where}: cannot read the table: a line longer than "
                          f"{BLOCK_BYTES >> 20} MB (not a recording?)")
    if "out of sync" in message:   # the chunker found a quote left open to the end
        return InputError(f"{where}: cannot read the table: a quote (\") is not closed; "
                          "expected each quoted field to end on its line")
    return InputError(f"{where}: cannot read the table: {excerpt(message, 120)[1:-1]}")
