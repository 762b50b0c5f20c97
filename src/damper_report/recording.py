"""A recorded trip: signals, sample rate and trip metadata; loading, checking and saving of
``.csv`` and ``.xlsx`` recordings.

File layout (what :func:`load_recording` reads and :func:`save_recording` writes):

- a header row of column names, optionally with a unit suffix (``carbody_lead [g]``,
  ``bogie_lead (m/s2)``, ``time [s]``), then one row per sample;
- a ``time`` column (s), or the sample rate in the metadata (``sample_rate_hz`` or ``fs``);
- metadata as ``# key: value`` lines at the top of a CSV, or a ``meta`` sheet (key, value) in a
  workbook; the data sheet is the first one not called ``meta``;
- CSV with ``,`` separator and ``.`` decimals, or ``;`` separator and ``,`` decimals (detected).
"""

from __future__ import annotations

import csv
import datetime as dt
import io
import re
import zipfile
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np
import pandas as pd

from .atomic import atomic_path, write_text
from .errors import InputError


@dataclass(frozen=True)
class TripMeta:
    """What is known of the trip besides the signals. Every field is optional in a file."""

    vehicle: str | None = None
    car: str | None = None
    datetime: str | None = None
    """ISO 8601 date and time of the trip start, as given."""
    speed_kmh: float | None = None
    load: str | None = None
    """Load condition, e.g. ``AW0`` (empty car)."""
    section: str | None = None
    """Track section."""
    direction: str | None = None
    source: str | None = None
    """File the recording came from."""
    extra: tuple[tuple[str, str], ...] = ()
    """Every other ``key: value`` of the metadata, in file order (e.g. simulated truth)."""

    def get(self, key: str, default: str | None = None) -> str | None:
        return dict(self.extra).get(key, default)


@dataclass(frozen=True, eq=False)
class Recording:
    """Signals of one trip. ``data`` is ``(n_samples, n_channels)`` in m/s²; ``roles`` maps each
    channel to its role (``carbody``, ``bogie``, ``axlebox``) or ``None`` for an unmapped one."""

    channels: tuple[str, ...]
    roles: tuple[str | None, ...]
    data: np.ndarray
    fs_hz: float
    meta: TripMeta = field(default_factory=TripMeta)

    @property
    def duration_s(self) -> float:
        return self.data.shape[0] / self.fs_hz

    def by_role(self, role: str) -> list[int]:
        """Indices of the channels with ``role``, in channel order."""
        return [i for i, r in enumerate(self.roles) if r == role]


ROLES = ("carbody", "bogie", "axlebox")


@dataclass(frozen=True)
class ChannelSpec:
    """A column expected in a recording and the role it plays. ``name`` is the canonical channel
    name in :attr:`Recording.channels` (default: the column name)."""

    column: str
    role: str | None
    required: bool = True
    name: str = ""

    def __post_init__(self) -> None:
        if not self.name:
            object.__setattr__(self, "name", self.column)


DEFAULT_CHANNELS = (
    ChannelSpec("carbody_lead", "carbody"),
    ChannelSpec("carbody_trail", "carbody", required=False),
    ChannelSpec("bogie_lead", "bogie"),
    ChannelSpec("axlebox_lead", "axlebox"),
)


@dataclass(frozen=True)
class LoadSettings:
    """How to read and check a recording (the ``channels`` and ``recording`` parts of a rule
    file). ``all_channels`` takes every numeric column instead of ``channels`` (general OMA)."""

    channels: tuple[ChannelSpec, ...] = DEFAULT_CHANNELS
    time_column: str = "time"
    all_channels: bool = False
    units: str = "m/s2"
    """Units of the signals when the file does not say: ``m/s2`` or ``g``."""
    max_gap_s: float = 0.0
    """NaN gaps up to this length (s) are linearly interpolated; longer ones are rejected."""
    band_hz: tuple[float, float] = (0.5, 3.0)
    """Band of interest: the sample rate must be at least ``min_fs_factor`` × the upper edge."""
    min_fs_factor: float = 4.0
    min_duration_s: float = 120.0
    """Shortest usable record (s)."""
    flat_std: float = 1e-6
    """A channel whose standard deviation (m/s²) is below this is flat (sensor dead)."""
    clip_fraction: float = 0.01
    """A channel with more than this fraction of samples at its extreme values is clipped."""


G_MS2 = 9.80665
"""Standard gravity (m/s²)."""

TIME_STEP_TOLERANCE = 0.01
"""Largest allowed deviation of one time step from the mean step, as a fraction of it."""

_META_SHEET = "meta"
_META_ALIASES = {"speed": "speed_kmh", "track_section": "section", "fs": "sample_rate_hz"}
_META_TEXT_FIELDS = ("vehicle", "car", "datetime", "load", "section", "direction")
_MISSING = {"", "nan", "na", "n/a", "null", "none"}
_UNIT_ALIASES = {
    "m/s2": "m/s2", "m/s^2": "m/s2", "m/s²": "m/s2", "ms-2": "m/s2", "m/s/s": "m/s2",
    "ms^-2": "m/s2", "m·s-2": "m/s2", "m·s^-2": "m/s2", "g": "g",
}
_UNIT_FACTORS = {"m/s2": 1.0, "g": G_MS2}
_HEADER = re.compile(r"^(?P<name>.*?)\s*(?:[\[(]\s*(?P<unit>[^\])]*?)\s*[\])])?$")
_OLE_SIGNATURE = b"\xd0\xcf\x11\xe0"
_ZIP_SIGNATURE = b"PK\x03\x04"
_FIXED_TIME = dt.datetime(2000, 1, 1)
"""Document and zip-entry time of every saved workbook, so that saving is reproducible."""


# ---------------------------------------------------------------------------------------------
# Channel overrides


def with_channel_overrides(settings: LoadSettings, items: Sequence[str]) -> LoadSettings:
    """Map file columns to channels from ``KEY=COLUMN`` items (the CLI's ``--channel``).

    ``KEY`` is a canonical channel name, a role (the first channel of that role not mapped yet;
    naming the role again maps the next) or ``time``. A mapped channel is required.
    """
    channels = list(settings.channels)
    time_column = settings.time_column
    mapped: set[int] = set()
    names = [c.name for c in channels]
    roles = list(dict.fromkeys(c.role for c in channels if c.role))
    valid = ", ".join([*names, *roles, "time"])
    for item in items:
        key, sep, column = (part.strip() for part in item.partition("="))
        if not sep or not key or not column:
            raise InputError(f"channel mapping '{item}': expected KEY=COLUMN, e.g. bogie=Acc3")
        if key == "time":
            time_column = column
            continue
        if key in names:
            index = names.index(key)
        elif key in roles:
            of_role = [i for i, c in enumerate(channels) if c.role == key]
            free = [i for i in of_role if i not in mapped]
            if not free:
                raise InputError(
                    f"channel mapping '{item}': every channel of role '{key}'"
                    f" ({', '.join(names[i] for i in of_role)}) is mapped already"
                )
            index = free[0]
        else:
            raise InputError(f"channel mapping '{item}': unknown key '{key}'; valid keys: {valid}")
        channels[index] = replace(channels[index], column=column, required=True)
        mapped.add(index)
    return replace(settings, channels=tuple(channels), time_column=time_column)


# ---------------------------------------------------------------------------------------------
# Reading tables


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


# ---------------------------------------------------------------------------------------------
# Metadata


@dataclass(frozen=True)
class _Meta:
    """Metadata of a file: trip fields, and the sample rate (Hz) and units if it gives them."""

    trip: TripMeta
    fs_hz: float | None
    units: str | None


def _parse_meta(table: _Table, source: str) -> _Meta:
    where = table.meta_where
    known: dict[str, object] = {}
    extra: list[tuple[str, str]] = []
    for raw_key, value in table.meta:
        key = re.sub(r"\s+", "_", raw_key.strip().casefold())
        key = _META_ALIASES.get(key, key)
        if key in (*_META_TEXT_FIELDS, "speed_kmh", "sample_rate_hz", "units", "date", "time"):
            known[key] = value
        else:
            extra.append((raw_key.strip(), _cell_text(value)))
    text = {k: _cell_text(v) or None for k, v in known.items()}
    if text.get("datetime") is None and text.get("date"):
        date = known["date"]
        day = date.date().isoformat() if isinstance(date, dt.datetime) else text["date"]
        text["datetime"] = f"{day}T{text['time']}" if text.get("time") else day
    elif text.get("time"):
        extra.append(("time", text["time"]))
    units = text.get("units")
    trip = TripMeta(
        **{k: text.get(k) for k in _META_TEXT_FIELDS},
        speed_kmh=_meta_number(known, "speed_kmh", where),
        source=source,
        extra=tuple(extra),
    )
    fs = _meta_number(known, "sample_rate_hz", where)
    if fs is not None and not fs > 0:
        raise InputError(f"{where}: metadata sample_rate_hz is {fs:g}; expected a rate > 0 Hz")
    return _Meta(trip, fs, _unit(units, f"{where}: metadata 'units'") if units else None)


def _meta_number(known: dict[str, object], key: str, where: str) -> float | None:
    value = known.get(key)
    if value is None or _cell_text(value) == "":
        return None
    if isinstance(value, int | float) and not isinstance(value, bool):
        return float(value)
    try:
        return float(str(value).strip().replace(",", "."))
    except ValueError:
        raise InputError(f"{where}: metadata '{key}' is '{value}'; expected a number") from None


def _unit(text: str, what: str) -> str:
    unit = _UNIT_ALIASES.get(text.strip().replace(" ", "").casefold())
    if unit is None:
        raise InputError(f"{what}: unknown unit '{text}'; expected m/s2 or g")
    return unit


# ---------------------------------------------------------------------------------------------
# Columns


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


# ---------------------------------------------------------------------------------------------
# Loading


def load_recording(
    path: str | Path, settings: LoadSettings = LoadSettings(), sheet: str | None = None
) -> Recording:
    """Read and check a ``.csv`` or ``.xlsx`` recording; signals are returned in m/s².

    Raises :class:`InputError` with one line naming file, sheet, column and row for every
    recording that cannot be used as given.
    """
    path = Path(path)
    table = _read_table(path, sheet)
    meta = _parse_meta(table, str(path))
    columns = _columns(table)
    time = _find(table, columns, settings.time_column, "time, s")
    chosen = _select(table, columns, time, settings)
    fs = _sample_rate(table, time, meta.fs_hz, settings.time_column)
    default_unit = meta.units or _unit(settings.units, "settings 'units'")
    data = np.empty((len(table.rows), len(chosen)))
    for j, (_, _, column) in enumerate(chosen):
        unit = default_unit
        if column.unit:
            unit = _unit(column.unit, f"{table.where}: column '{column.name}'")
        values = _fill_gaps(table, column, _numbers(table, column), fs, settings.max_gap_s)
        data[:, j] = values * _UNIT_FACTORS[unit]
    recording = Recording(
        channels=tuple(name for name, _, _ in chosen),
        roles=tuple(role for _, role, _ in chosen),
        data=data,
        fs_hz=fs,
        meta=meta.trip,
    )
    _check(recording, table.where, settings)
    return recording


def _select(
    table: _Table, columns: dict[str, list[_Column]], time: _Column | None, settings: LoadSettings
) -> list[tuple[str, str | None, _Column]]:
    """(canonical name, role, file column) of each channel to load, in settings order; with
    ``all_channels`` every numeric column but time, in file order, named as in the file."""
    if settings.all_channels:
        skip = {time.index} if time else set()
        chosen = sorted(
            ((c.name, None, c) for group in columns.values() for c in group
             if c.index not in skip and _is_numeric(table, c)),
            key=lambda item: item[2].index,
        )
        if not chosen:
            raise InputError(f"{table.where}: no numeric signal columns besides the time column")
        return chosen
    chosen = []
    for spec in settings.channels:
        what = f"channel {spec.name}, {spec.role or 'no role'}"
        column = _find(table, columns, spec.column, what)
        if column is None and spec.required:
            raise _not_found(table, spec.column, what)
        if column is not None:
            chosen.append((spec.name, spec.role, column))
    return chosen


def _sample_rate(table: _Table, time: _Column | None, fs_meta: float | None, name: str) -> float:
    """Sample rate (Hz) from the time column, checked against the metadata when both exist."""
    if time is None:
        if fs_meta is None:
            raise _not_found(table, name, "time, s; or give sample_rate_hz in the metadata")
        return fs_meta
    if time.unit and time.unit.strip().casefold() not in ("s", "sec"):
        raise InputError(f"{table.where}: time column '{time.name}' in '{time.unit}'; expected s")
    t = _numbers(table, time)
    if np.isnan(t).any():
        row = table.rows[np.flatnonzero(np.isnan(t))[0]]
        raise InputError(f"{table.where}: column '{time.name}', row {row}: time is empty")
    if t.size < 2:
        raise InputError(f"{table.where}: only {t.size} sample; cannot tell the sample rate")
    step = np.diff(t)
    back = np.flatnonzero(step <= 0)
    if back.size:
        i = back[0]
        raise InputError(
            f"{table.where}: column '{time.name}', row {table.rows[i + 1]}: time {t[i + 1]:g} s"
            f" does not increase (previous row {t[i]:g} s)"
        )
    mean_step = (t[-1] - t[0]) / (t.size - 1)
    off = np.flatnonzero(np.abs(step - mean_step) > TIME_STEP_TOLERANCE * mean_step)
    if off.size:
        i = off[0]
        raise InputError(
            f"{table.where}: column '{time.name}', row {table.rows[i + 1]}: irregular time step"
            f" {step[i]:.6g} s; expected {mean_step:.6g} s ± {TIME_STEP_TOLERANCE:.0%}"
            " (missing or repeated samples?)"
        )
    fs = 1.0 / mean_step
    if fs_meta is not None:
        if abs(fs - fs_meta) > TIME_STEP_TOLERANCE * fs_meta:
            raise InputError(
                f"{table.where}: time column gives {fs:.6g} Hz but metadata sample_rate_hz is"
                f" {fs_meta:g} Hz"
            )
        return fs_meta
    return fs


def _fill_gaps(
    table: _Table, column: _Column, x: np.ndarray, fs: float, max_gap_s: float
) -> np.ndarray:
    """Linearly interpolate NaN runs up to ``max_gap_s`` (s) inside the record; reject others."""
    missing = np.isnan(x)
    if not missing.any():
        return x
    where = f"{table.where}: column '{column.name}'"
    if missing.all():
        raise InputError(f"{where}: no values")
    edges = np.diff(np.concatenate(([0], missing.astype(np.int8), [0])))
    starts, ends = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)
    for start, end in zip(starts, ends):
        first, last = table.rows[start], table.rows[end - 1]
        rows = f"row {first}" if first == last else f"rows {first}–{last}"
        if start == 0 or end == x.size:
            raise InputError(f"{where}, {rows}: empty cells at the start or end of the record")
        gap_s = (end - start) / fs
        if gap_s > max_gap_s:
            raise InputError(
                f"{where}, {rows}: gap of {end - start} empty cells ({gap_s:.3g} s); gaps up to"
                f" {max_gap_s:g} s are interpolated"
            )
    filled = x.copy()
    filled[missing] = np.interp(np.flatnonzero(missing), np.flatnonzero(~missing), x[~missing])
    return filled


def _check(recording: Recording, where: str, settings: LoadSettings) -> None:
    """Sample rate, length, flat and clipped channels."""
    needed_fs = settings.min_fs_factor * settings.band_hz[1]
    if recording.fs_hz < needed_fs:
        raise InputError(
            f"{where}: sample rate {recording.fs_hz:g} Hz is too low for the band up to"
            f" {settings.band_hz[1]:g} Hz; at least {needed_fs:g} Hz is needed"
        )
    if recording.duration_s < settings.min_duration_s:
        raise InputError(
            f"{where}: record is {recording.duration_s:.1f} s long; at least"
            f" {settings.min_duration_s:g} s is needed"
        )
    x = recording.data
    std = x.std(axis=0)
    at_max = (x == x.max(axis=0)).mean(axis=0)
    at_min = (x == x.min(axis=0)).mean(axis=0)
    for j, name in enumerate(recording.channels):
        if std[j] < settings.flat_std:
            raise InputError(
                f"{where}: column '{name}' is flat (standard deviation {std[j]:.3g} m/s²):"
                " sensor dead or disconnected?"
            )
        clipped = max(at_max[j], at_min[j])
        if clipped > settings.clip_fraction:
            raise InputError(
                f"{where}: column '{name}' is clipped: {clipped:.1%} of the samples sit at its"
                f" extreme value (at most {settings.clip_fraction:.1%} allowed); sensor range"
                " too small?"
            )


# ---------------------------------------------------------------------------------------------
# Saving


def save_recording(recording: Recording, path: str | Path, digits: int = 10) -> None:
    """Write ``recording`` as ``.csv`` or ``.xlsx`` (atomically, byte-reproducible).

    Signals in m/s² with a ``time`` column (s) and the metadata (incl. ``sample_rate_hz`` and
    ``units: m/s2``). CSV values keep ``digits`` significant digits (10 reads back within
    1e-9 relative; 7 gives files about 20 % smaller); a workbook keeps full precision.
    """
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in (".csv", ".xlsx"):
        raise InputError(f"{path}: unsupported file type '{path.suffix}'; expected .csv or .xlsx")
    time = np.arange(recording.data.shape[0]) / recording.fs_hz
    frame = pd.DataFrame(recording.data, columns=list(recording.channels))
    frame.insert(0, "time", time)
    meta = _meta_items(recording)
    if suffix == ".csv":
        header = "".join(f"# {key}: {value}\n" for key, value in meta)
        body = frame.to_csv(index=False, float_format=f"%.{digits}g", lineterminator="\n")
        write_text(path, header + body)
    else:
        with atomic_path(path) as tmp:
            tmp.write_bytes(_xlsx_bytes(frame, meta))


def _meta_items(recording: Recording) -> list[tuple[str, str | float]]:
    m = recording.meta
    items: list[tuple[str, str | float]] = [
        (key, getattr(m, key))
        for key in ("vehicle", "car", "datetime", "speed_kmh", "load", "section", "direction")
        if getattr(m, key) is not None
    ]
    return [*items, *m.extra, ("sample_rate_hz", float(recording.fs_hz)), ("units", "m/s2")]


def _xlsx_bytes(frame: pd.DataFrame, meta: list[tuple[str, str | float]]) -> bytes:
    """A workbook with sheets ``data`` and ``meta``, fixed times in properties and zip."""
    from openpyxl import Workbook
    from openpyxl.packaging.core import DocumentProperties
    from openpyxl.xml.functions import tostring

    book = Workbook(write_only=True)
    data = book.create_sheet("data")
    data.append(list(frame.columns))
    for row in frame.to_numpy().tolist():
        data.append(row)
    sheet = book.create_sheet(_META_SHEET)
    sheet.append(["key", "value"])
    for key, value in meta:
        sheet.append([key, value])
    buffer = io.BytesIO()
    book.save(buffer)
    properties = DocumentProperties(creator="damper-report", created=_FIXED_TIME,
                                    modified=_FIXED_TIME)
    out = io.BytesIO()
    with zipfile.ZipFile(buffer) as src, zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as dst:
        for item in src.infolist():
            payload = src.read(item.filename)
            if item.filename == "docProps/core.xml":
                payload = tostring(properties.to_tree())
            entry = zipfile.ZipInfo(item.filename, date_time=_FIXED_TIME.timetuple()[:6])
            entry.compress_type = zipfile.ZIP_DEFLATED
            entry.external_attr = 0o644 << 16
            dst.writestr(entry, payload)
    return out.getvalue()
