"""Loading a recording: column mapping, reading, unit conversion and checks."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace
from pathlib import Path

import numpy as np

from ..errors import InputError, excerpt
from .cells import Data
from .checks import _check, _check_range, _fill_gaps, _sample_rate
from .columns import _Column, _columns, _find, _not_found
from .metadata import _UNIT_FACTORS, _parse_meta, _unit
from .tables import Table, read_table
from .values import LoadSettings, Recording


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


def load_recording(
    path: str | Path, settings: LoadSettings = LoadSettings(), sheet: str | None = None
) -> Recording:
    """Read and check a ``.csv`` or ``.xlsx`` recording; signals are returned in m/s² as
    float32 (the 24-bit mantissa resolves 6e-8 of full scale, finer than any accelerometer's
    converter, and halves the memory of a long recording).

    Raises :class:`InputError` with one line naming file, sheet, column and row for every
    recording that cannot be used as given.
    """
    path = Path(path)
    return table_recording(read_table(path, sheet), path, settings)


def table_recording(table: Table, path: Path, settings: LoadSettings = LoadSettings()) -> Recording:
    """``load_recording`` of a file whose table (header and metadata) is read already: its
    columns are read now (once)."""
    meta = _parse_meta(table, str(path))
    columns = _columns(table)
    time = _find(table, columns, settings.time_column, "time, s")
    candidates = _select(table, columns, time, settings)
    data = table.read([c.index for _, _, c in candidates], None if time is None else time.index)
    chosen, signals = _numeric(table, candidates, data, settings.all_channels)
    for column in ([time] if time is not None else []) + [c for _, _, c in chosen]:
        bad = data.bad.get(column.index)
        if bad is not None:
            expected = "a finite number" if bad.number else "a number"
            raise InputError(f"{table.where}: column '{column.name}', row {data.row(bad.index)}:"
                             f" expected {expected}, found {excerpt(bad.text)}")
    fs = _sample_rate(table.where, time, data.time, data.row, meta.fs_hz, settings.time_column,
                      lambda: _not_found(table, settings.time_column,
                                         "time, s; or give sample_rate_hz in the metadata", "time"))
    default_unit = meta.units or _unit(settings.units, "settings 'units'")
    for j, (_, _, column) in enumerate(chosen):
        unit = default_unit
        if column.unit:
            unit = _unit(column.unit, f"{table.where}: column '{column.name}'")
        where = f"{table.where}: column '{column.name}'"
        x = signals[:, j]
        _fill_gaps(where, x, data.row, fs, settings.max_gap_s)
        x *= _UNIT_FACTORS[unit]
        _check_range(where, x, data.row, settings.max_abs_m_s2)
    recording = Recording(
        channels=tuple(name for name, _, _ in chosen),
        roles=tuple(role for _, role, _ in chosen),
        data=signals,
        fs_hz=fs,
        meta=meta.trip,
    )
    _check(recording, table.where, settings)
    return recording


def _select(
    table: Table, columns: dict[str, list[_Column]], time: _Column | None, settings: LoadSettings
) -> list[tuple[str, str | None, _Column]]:
    """(canonical name, role, file column) of each channel to load, in settings order; with
    ``all_channels`` every column but time, in file order, named as in the file (those
    without a number are dropped once read, see ``_numeric``)."""
    if settings.all_channels:
        skip = {time.index} if time else set()
        return sorted(((c.name, None, c) for group in columns.values() for c in group
                       if c.index not in skip), key=lambda item: item[2].index)
    chosen = []
    for spec in settings.channels:
        what = f"channel {spec.name}, {spec.role or 'no role'}"
        column = _find(table, columns, spec.column, what)
        if column is None and spec.required:
            raise _not_found(table, spec.column, what, spec.name)
        if column is not None:
            chosen.append((spec.name, spec.role, column))
    return chosen


def _numeric(table: Table, candidates: list[tuple[str, str | None, _Column]], data: Data,
             all_channels: bool) -> tuple[list[tuple[str, str | None, _Column]], np.ndarray]:
    """The channels and their signals; with ``all_channels`` only the columns holding a
    number."""
    if not all_channels:
        return candidates, data.signals
    keep = [j for j, (_, _, c) in enumerate(candidates) if data.numeric[c.index]]
    if not keep:
        raise InputError(f"{table.where}: no numeric signal columns besides the time column")
    if len(keep) == len(candidates):
        return candidates, data.signals
    return [candidates[j] for j in keep], np.asfortranarray(data.signals[:, keep])
