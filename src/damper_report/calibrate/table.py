"""The modal table of a calibration (the seed paper's Table 2): identified modal parameters per
hypothesis, damper state ε and run, read from and written to CSV and Excel.

File layout (one row per ε and run, as Table 2): columns ``epsilon``, ``run`` (optional) and
``<hypothesis>.<mode>.<quantity>`` with quantity ``frequency_hz`` (Hz), ``damping_pct`` (%)
or ``ratio`` (leading/trailing car-body amplitude); an empty cell = not identified. Optional
columns ``<hypothesis>.<mode>.<quantity>.sigma`` hold each value's standard uncertainty from
the trip's identification (same unit; empty = unknown). Every number is checked: a value
above 0 and at most ``LIMITS`` of its parameter, a σ from 0 to the same, ε a damper state (0,
or from ``simulate.vehicle.MIN_STATE`` to ``MAX_EPSILON``), a run a whole number from 0 to
``MAX_RUN``; at most ``MAX_ROWS`` rows.
"""

from __future__ import annotations

import io
import math
import zipfile
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from ..assessment.ruleset import PARAMETER_UNITS
from ..atomic import write_bytes, write_text
from ..errors import InputError, excerpt, printable
from ..jsonable import DIGITS, rounded
from ..recording import xlsxguard
from ..simulate.vehicle import MAX_STATE, STATES, is_state

QUANTITIES = {"frequency": "frequency_hz", "damping": "damping_pct", "ratio": "ratio"}
"""Model parameter → column suffix (the rule file's units: Hz, %, ratio)."""
LIMITS = {"frequency": 1000.0, "damping": 100.0, "ratio": 1000.0}
"""Largest value of each parameter (Hz, %, ratio), and of its σ, a table may give: far
beyond a car body's modes (a few Hz, a few %, a front/rear ratio near 1)."""
MAX_EPSILON = MAX_STATE
"""Highest damper state ε a table may give (fraction of nominal: 1 = nominal, 0 = removed;
the paper's states are 0.1 … 1.0); as everywhere, ε is 0 or from ``MIN_STATE`` up."""
MAX_RUN = 1_000_000
"""Largest run number a table may give."""
MAX_ROWS = 10_000
"""Most rows a table may have: one per damper state and run, 30 in the default virtual test,
a few thousand in a large campaign; fitting and the report take about 3 ms a row."""
Key = tuple[str, str]
"""(mode, parameter), e.g. ("bounce", "frequency")."""


@dataclass(frozen=True)
class Row:
    """One identified case: ``values`` (mode, parameter) → value in Hz, % or ratio; NaN or
    absent = not identified; ``sigmas`` the same keys → the value's standard uncertainty from
    the trip's identification (absent = unknown)."""

    hypothesis: str
    epsilon: float
    run: int
    values: Mapping[Key, float]
    sigmas: Mapping[Key, float] = field(default_factory=dict)


@dataclass(frozen=True, eq=False)
class ModalTable:
    """Rows of identified cases and the (mode, parameter) columns they fill."""

    rows: tuple[Row, ...]
    keys: tuple[Key, ...]

    @property
    def hypotheses(self) -> tuple[str, ...]:
        return tuple(dict.fromkeys(r.hypothesis for r in self.rows))

    def series(self, hypothesis: str, key: Key) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Identified values x, their ε and their σ (NaN = unknown) for one hypothesis and
        column (rows not identified dropped)."""
        rows = [r for r in self.rows if r.hypothesis == hypothesis]
        x = np.array([r.values.get(key, math.nan) for r in rows], dtype=float)
        eps = np.array([r.epsilon for r in rows], dtype=float)
        sigma = np.array([r.sigmas.get(key, math.nan) for r in rows], dtype=float)
        keep = np.isfinite(x)
        return x[keep], eps[keep], sigma[keep]


def make_table(rows: Iterable[Row]) -> ModalTable:
    """A table of ``rows``, with the columns that have at least one identified value."""
    rows = tuple(rows)
    keys = dict.fromkeys(k for r in rows for k, v in r.values.items() if math.isfinite(v))
    return ModalTable(rows, tuple(keys))


def _column(hypothesis: str, key: Key) -> str:
    return f"{hypothesis}.{key[0]}.{QUANTITIES[key[1]]}"


SIGMA = ".sigma"
"""Suffix of a column of standard uncertainties."""


def table_frame(table: ModalTable) -> pd.DataFrame:
    """The table in file layout: one row per (ε, run), a column per hypothesis × mode ×
    parameter."""
    records: dict[tuple[float, int], dict[str, float]] = {}
    with_sigma = [k for k in table.keys if any(k in r.sigmas for r in table.rows)]
    for row in table.rows:
        record = records.setdefault((row.epsilon, row.run), {})
        record.update({_column(row.hypothesis, k): row.values.get(k, math.nan) for k in table.keys})
        record.update({_column(row.hypothesis, k) + SIGMA: row.sigmas.get(k, math.nan)
                       for k in with_sigma})
    columns = [c for h in table.hypotheses for k in table.keys
               for c in (_column(h, k), *([_column(h, k) + SIGMA] if k in with_sigma else []))]
    return pd.DataFrame([{"epsilon": e, "run": r, **rec} for (e, r), rec in sorted(records.items())],
                        columns=["epsilon", "run", *columns])


def write_table(table: ModalTable, csv_path: Path, xlsx_path: Path) -> None:
    """The table as CSV and as an Excel sheet ``table2`` (both written atomically), every
    value to ``jsonable.DIGITS`` significant digits as in the other workbooks."""
    frame = table_frame(table)
    write_text(csv_path, frame.to_csv(index=False, float_format=f"%.{DIGITS}g", lineterminator="\n"))
    values = frame.map(lambda x: rounded(x) if isinstance(x, float) else x)
    buffer = io.BytesIO()
    with pd.ExcelWriter(buffer, engine="openpyxl") as writer:
        values.to_excel(writer, sheet_name="table2", index=False)
    write_bytes(xlsx_path, buffer.getvalue())


def _parse_column(path: Path, name: str, hypotheses: Sequence[str] | None,
                  modes: Sequence[str] | None) -> tuple[str, Key, bool]:
    """(hypothesis, key, whether the column holds standard uncertainties); the hypothesis
    and the mode one of ``hypotheses`` and ``modes`` (None: any)."""
    sigma = name.endswith(SIGMA)
    parts = name.removesuffix(SIGMA).split(".")
    suffixes = {v: k for k, v in QUANTITIES.items()}
    if len(parts) != 3 or parts[2] not in suffixes or not parts[0] or not parts[1]:
        raise InputError(f"{path}: column {name!r}: expected 'epsilon', 'run' or "
                         f"HYPOTHESIS.MODE.QUANTITY[.sigma] with QUANTITY one of "
                         f"{', '.join(QUANTITIES.values())} (e.g. zeta1.bounce.frequency_hz)")
    for kind, part, allowed in (("hypothesis", parts[0], hypotheses), ("mode", parts[1], modes)):
        if allowed is not None and part not in allowed:
            raise InputError(f"{path}: column {name!r}: unknown {kind} {excerpt(part)}; expected "
                             f"one of {', '.join(allowed)}")
    return parts[0], (parts[1], suffixes[parts[2]]), sigma


Rows = Callable[[int], int]
"""Data row (0-based) → its row as the user sees it: the CSV file's line, the sheet's row."""


def _numbers(path: Path, frame: pd.DataFrame, name: str,
             ok: Callable[[np.ndarray], np.ndarray], expected: str, row_of: Rows,
             required: bool = False) -> np.ndarray:
    """The column ``name`` as floats (NaN = an empty cell). InputError naming the row
    (``row_of``) of the first cell that is no number, a number ``ok`` refuses (``expected``
    says what it should be), or empty when ``required``."""
    raw = frame[name]
    values = pd.to_numeric(raw, errors="coerce").to_numpy(dtype=float)
    empty = (raw.isna() | (raw.astype(str).str.strip() == "")).to_numpy()
    with np.errstate(invalid="ignore"):
        bad = np.where(empty, required, ~ok(values))
    if bad.any():
        row = int(np.flatnonzero(bad)[0])
        got = "an empty cell" if empty[row] else excerpt(raw.iloc[row])
        what = "a number" if not empty[row] and np.isnan(values[row]) else expected
        raise InputError(f"{path}: column {name!r}, row {row_of(row)}: expected {what}, "
                         f"got {got}")
    return values


def _column_numbers(path: Path, frame: pd.DataFrame, name: str, parameter: str,
                    is_sigma: bool, row_of: Rows) -> np.ndarray:
    """A value column (above 0, at most ``LIMITS``) or a σ column (0 to ``LIMITS``)."""
    top = LIMITS[parameter]
    unit = f" {PARAMETER_UNITS[parameter]}".rstrip()
    if is_sigma:
        return _numbers(path, frame, name, lambda v: (v >= 0) & (v <= top),
                        f"a standard uncertainty from 0 to {top:g}{unit}", row_of)
    return _numbers(path, frame, name, lambda v: (v > 0) & (v <= top),
                    f"a value above 0 and at most {top:g}{unit}", row_of)


def csv_line(path: Path, index: int) -> int:
    """The line of ``path`` on which data row ``index`` (0-based) begins, as ``_read_frame``
    reads the CSV (pandas, comment ``#``): a blank line (whitespace only) or one that starts
    with ``#`` is no row, and a quoted cell may span lines. As the recordings' messages do,
    a table's messages name this line as the row."""
    records = -1     # the header is record 0
    quoted = False
    with path.open(encoding="utf-8", errors="replace") as handle:   # \r, \r\n, \n as pandas
        for number, line in enumerate(handle, 1):
            line = line.rstrip("\n")
            if not quoted:
                if not line.strip(" \t") or line.startswith("#"):
                    continue
                records += 1
                if records == index + 1:
                    return number
            if '"' in line:
                quoted = _ends_quoted(line, quoted)
    return index + 2     # not found (the file changed since): the row below the header


def _ends_quoted(line: str, quoted: bool) -> bool:
    """Whether a quoted cell is still open at the end of ``line`` (open at its start when
    ``quoted``): a quote opens one at the start of a cell, two in one stand for a quote, and
    outside one ``#`` makes the rest of the line a comment."""
    state = "quoted" if quoted else "start"
    for c in line:
        if state == "quoted":
            state = "closing" if c == '"' else "quoted"
        elif state == "closing" and c == '"':
            state = "quoted"
        elif c == "#":
            return False
        elif c == ",":
            state = "start"
        else:
            state = "quoted" if state == "start" and c == '"' else "cell"
    return state == "quoted"


def _read_frame(path: Path, suffix: str) -> pd.DataFrame:
    """The cells of a table as text, no more than ``MAX_ROWS`` + 1 rows read (a workbook's
    sheet sized by ``xlsxguard`` before it is loaded); InputError beyond ``MAX_ROWS``."""
    try:
        if suffix == ".csv":
            frame = pd.read_csv(path, comment="#", dtype=str, nrows=MAX_ROWS + 1)
        else:
            _check_workbook(path)
            frame = pd.read_excel(path, sheet_name=0, dtype=str, engine="calamine",
                                  nrows=MAX_ROWS + 1)
    except (ValueError, OSError, pd.errors.ParserError) as exc:
        raise InputError(f"{path}: cannot read the table ({printable(str(exc))})") from None
    if len(frame) > MAX_ROWS:
        raise InputError(f"{path}: more than {MAX_ROWS} rows; a modal table has at most "
                         f"{MAX_ROWS} (one per damper state and run)")
    return frame


def _check_workbook(path: Path) -> None:
    """InputError unless the first sheet of the workbook can be loaded within the limits of
    a workbook recording (``xlsxguard``)."""
    try:
        with zipfile.ZipFile(path) as archive:
            first = next(iter(xlsxguard.sheet_parts(archive, str(path)).values()), None)
            if first is not None:
                xlsxguard.check_sheet(archive, first, str(path))
    except xlsxguard.CORRUPT as exc:
        raise InputError(f"{path}: not a valid .xlsx workbook ({exc})") from None


def read_table(path: str | Path, hypotheses: Sequence[str] | None = None,
               modes: Sequence[str] | None = None) -> ModalTable:
    """A modal table from a ``.csv`` or ``.xlsx`` file (first sheet) in the layout above;
    ``hypotheses`` and ``modes`` (e.g. the rule file's) are the names allowed. InputError
    naming the file, column and row of what is wrong: the row is the CSV file's line (comment
    and blank lines counted, as an editor shows it) or the sheet's row, as recordings name
    theirs."""
    path = Path(path)
    if not path.is_file():
        raise InputError(f"{path}: file not found")
    suffix = path.suffix.lower()
    if suffix not in (".csv", ".xlsx"):
        raise InputError(f"{path}: unsupported table type '{path.suffix}'; expected .csv or .xlsx")
    frame = _read_frame(path, suffix)
    frame.columns = [str(c).strip() for c in frame.columns]
    if "epsilon" not in frame.columns:
        raise InputError(f"{path}: no column 'epsilon' (the damper state of each row, 0.1-1.0)")
    row_of = (lambda i: csv_line(path, i)) if suffix == ".csv" else (lambda i: i + 2)
    eps = _numbers(path, frame, "epsilon", np.vectorize(is_state, otypes=[bool]),
                   f"a damper state ε: {STATES}", row_of, required=True)
    runs = (_numbers(path, frame, "run", lambda v: (v >= 0) & (v <= MAX_RUN) & (v % 1 == 0),
                     f"a whole number from 0 to {MAX_RUN}", row_of, required=True)
            if "run" in frame.columns
            else pd.Series(eps).groupby(eps).cumcount().to_numpy(dtype=float))
    columns = [c for c in frame.columns if c not in ("epsilon", "run")]
    parsed = {c: _parse_column(path, c, hypotheses, modes) for c in columns}
    values = {c: _column_numbers(path, frame, c, key[1], is_sigma, row_of)
              for c, (_, key, is_sigma) in parsed.items()}
    rows = []
    for i in range(len(frame)):
        per_hyp: dict[str, tuple[dict[Key, float], dict[Key, float]]] = {}
        for c, (hyp, key, is_sigma) in parsed.items():
            if math.isfinite(values[c][i]):
                per_hyp.setdefault(hyp, ({}, {}))[is_sigma][key] = float(values[c][i])
        rows += [Row(hyp, float(eps[i]), int(runs[i]), vals, sigmas)
                 for hyp, (vals, sigmas) in per_hyp.items() if vals]
    if not rows:
        raise InputError(f"{path}: the table has no identified values")
    return make_table(rows)
