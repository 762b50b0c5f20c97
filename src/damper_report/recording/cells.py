"""Cells → numbers: the columns of a recording filled block by block into preallocated arrays
(signals float32, time float64), with the first cell of each column that is no number, or no
finite one, kept for the message. Only an empty cell is a missing value (NaN in the arrays);
a text such as ``NaN``, ``NA``, ``n/a`` or ``1_0`` is no number, like ``abc``, and so is a
number cell holding NaN."""

from __future__ import annotations

import datetime as dt
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from ..errors import InputError

MAX_ROWS = 100_000_000
"""Most data rows a recording may have (about 28 h at 1 kHz)."""
F32_MAX = float(np.finfo(np.float32).max)
"""Largest magnitude a float32 signal sample can hold."""


@dataclass(frozen=True)
class Bad:
    """The first cell of a column that is not a usable number."""

    index: int
    """Data row (0-based)."""
    text: str
    """The cell as text; empty for a number cell holding no plausible number (NaN, inf)."""
    number: bool
    """True when the cell is a number but not a finite one (``inf``, ``1e300`` as float32)."""


@dataclass(frozen=True, eq=False)
class Time:
    """A time column (s) as its first and last value and its steps (float32: a step's
    relative error 6e-8 is far below the 1 % regularity check), with the first empty cell
    and the first step that does not increase (data row, previous time, time) found while
    reading in float64."""

    first: float
    last: float
    size: int
    steps: np.ndarray
    empty: int | None
    back: tuple[int, float, float] | None


@dataclass(frozen=True, eq=False)
class Data:
    """The numbers of the columns asked for. ``signals`` is ``(n_rows, n_columns)`` float32
    (NaN where a cell is empty or bad), ``time`` None without a time column; ``bad`` and
    ``numeric`` (how many cells are numbers) are keyed by the file column index; ``row``
    gives the row or line number of data row ``i`` as the user sees it in Excel or an
    editor."""

    signals: np.ndarray
    time: Time | None
    bad: Mapping[int, Bad]
    numeric: Mapping[int, int]
    row: Callable[[int], int]


Reader = Callable[..., Data]
"""``read(signal_columns, time_column, interpolate=())``: reads the signal columns and the
time column (file column indices) of a table, once; a format whose channels carry their own
time base interpolates the columns of ``interpolate`` onto that of the others (``daq``)."""


class Filler:
    """Preallocated arrays for ``capacity`` rows, filled one block of rows at a time."""

    def __init__(self, where: str, signal_columns: Sequence[int], time_column: int | None,
                 capacity: int) -> None:
        if capacity > MAX_ROWS:
            raise InputError(f"{where}: {capacity} rows; at most {MAX_ROWS} can be read")
        self.signal_columns = tuple(signal_columns)
        self.time_column = time_column
        self.signals = np.empty((capacity, len(self.signal_columns)), np.float32, order="F")
        self.steps = np.empty(max(capacity - 1, 0) if time_column is not None else 0, np.float32)
        self.first = self.last = np.nan
        self.empty: int | None = None
        self.back: tuple[int, float, float] | None = None
        self.bad: dict[int, Bad] = {}
        self.numeric = dict.fromkeys((*self.signal_columns, *([] if time_column is None else
                                                              [time_column])), 0)
        self.n = 0

    def add(self, column: int, values: np.ndarray, bad: tuple[int, str] | None,
            text_of: Callable[[int], str]) -> None:
        """Store one block of a column (float64, NaN where empty) from row ``self.n`` on;
        ``bad`` is the block's first cell that is no number, ``text_of`` a cell's text."""
        limit = np.inf if column == self.time_column else F32_MAX
        with np.errstate(invalid="ignore"):
            over = np.flatnonzero(np.isinf(values) | (np.abs(values) > limit))
        if column not in self.bad:
            found = [] if bad is None else [Bad(self.n + bad[0], bad[1], False)]
            if over.size:
                found.append(Bad(self.n + int(over[0]), text_of(int(over[0])), True))
            if found:
                self.bad[column] = min(found, key=lambda b: b.index)
        if over.size:
            values = values.copy()
            values[over] = np.nan
        self.numeric[column] += int(np.count_nonzero(~np.isnan(values)))
        if column == self.time_column:
            self._add_time(values)
        else:
            self.signals[self.n:self.n + values.size, self.signal_columns.index(column)] = values

    def _add_time(self, values: np.ndarray) -> None:
        if values.size == 0:
            return
        empty = np.flatnonzero(np.isnan(values))
        if self.empty is None and empty.size:
            self.empty = self.n + int(empty[0])
        joined = values if self.n == 0 else np.concatenate(([self.last], values))
        start = self.n - (self.n > 0)
        steps = np.diff(joined)
        back = np.flatnonzero(steps <= 0)
        if self.back is None and back.size:
            i = int(back[0])
            self.back = (start + i + 1, float(joined[i]), float(joined[i + 1]))
        with np.errstate(over="ignore"):  # a step beyond float32 is inf: irregular
            self.steps[start:start + steps.size] = steps
        if self.n == 0:
            self.first = float(values[0])
        self.last = float(values[-1])

    def advance(self, rows: int) -> None:
        self.n += rows

    def data(self, row: Callable[[int], int]) -> Data:
        time = None if self.time_column is None else Time(
            self.first, self.last, self.n, self.steps[: max(self.n - 1, 0)], self.empty,
            self.back)
        return Data(self.signals[: self.n], time, self.bad, self.numeric, row)


def python_floats(cells: Sequence[object], decimal: str = ".") -> tuple[np.ndarray, tuple[int, str] | None]:
    """Cells as read from a workbook (numbers, texts, None, dates) → float64 (NaN where empty
    or not a number) and the first cell that is not a number, with its text."""
    if all(type(c) is float or type(c) is int for c in cells):
        try:
            values = np.array(cells, dtype=np.float64)
            if not np.isnan(values).any():
                return values, None
        except OverflowError:  # an integer beyond the float range
            pass
    out = np.empty(len(cells))
    bad = None
    for i, cell in enumerate(cells):
        value = cell_number(cell, decimal)
        if value is None:
            value = np.nan
            if bad is None:
                bad = (i, number_text(cell))
        out[i] = value
    return out, bad


def cell_number(cell: object, decimal: str) -> float | None:
    """A cell's number (NaN when empty, inf beyond the float range), None when not one (a
    text spelling NaN included)."""
    if cell is None:
        return np.nan
    if isinstance(cell, bool) or not isinstance(cell, int | float | str):
        return None
    if not isinstance(cell, str):
        try:
            value = float(cell)
        except OverflowError:
            return np.inf
        return None if np.isnan(value) else value
    text = cell.strip()
    if not text:
        return np.nan
    if "_" in text:   # float() reads 1_0 as 10
        return None
    try:
        value = float(text.replace(decimal, ".") if decimal != "." else text)
    except ValueError:
        return None
    return None if np.isnan(value) else value


def number_text(value: object) -> str:
    """A cell as text for a message: empty for a number that is NaN or infinite (its digits,
    maybe megabytes of them, are not kept)."""
    if isinstance(value, float) and not np.isfinite(value):
        return ""
    return cell_text(value)


def cell_text(value: object) -> str:
    """A cell as text: dates in ISO 8601, whole numbers without ``.0``."""
    if value is None or (isinstance(value, float) and np.isnan(value)):
        return ""
    if isinstance(value, dt.datetime | dt.date | dt.time):
        return value.isoformat()
    if isinstance(value, float) and value.is_integer():
        return str(int(value))
    return str(value).strip()
