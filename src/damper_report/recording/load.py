"""Loading a recording: column mapping, reading, unit conversion and checks."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace
from pathlib import Path

import numpy as np

from ..errors import InputError
from .checks import _check, _fill_gaps, _sample_rate
from .columns import _Column, _columns, _find, _is_numeric, _not_found, _numbers
from .metadata import _UNIT_FACTORS, _parse_meta, _unit
from .tables import _read_table, _Table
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
