"""Loading a recording: column mapping, reading, unit conversion and checks."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace
from pathlib import Path

import numpy as np

from ..errors import InputError, excerpt
from .cells import Data
from .checks import _check, _check_range, _fill_gaps, _sample_rate
from .columns import _Column, _columns, _find, _named, _not_found, column_key
from .metadata import _UNIT_FACTORS, _parse_meta, _unit, acceleration_unit
from .speed import MOTION_ROLES, speed_kmh, unit_factor
from .tables import Table, read_table
from .values import LoadSettings, Recording


def with_channel_overrides(settings: LoadSettings, items: Sequence[str]) -> LoadSettings:
    """Map file columns to channels from ``KEY=COLUMN`` items (the CLI's ``--channel``).

    ``KEY`` is a canonical channel name, a role (the first channel of that role not mapped yet;
    naming the role again maps the next) or ``time``. A mapped channel, or the time, is
    required; a channel (or the time) mapped twice, or a column mapped to one channel (or the
    time) that another reads, is an InputError, and so is a signal channel mapped when
    ``settings.all_channels`` reads every column under its own name.
    """
    channels = list(settings.channels)
    time_column = settings.time_column
    mapped: dict[int, str] = {}   # channel index → the item that mapped it
    time_mapped: str | None = None
    names = [c.name for c in channels]
    roles = list(dict.fromkeys(c.role for c in channels if c.role))
    valid = ", ".join(dict.fromkeys([*names, *roles, "time"]))
    for item in items:
        key, sep, column = (part.strip() for part in item.partition("="))
        if not sep or not key or not column:
            raise InputError(f"--channel '{item}': expected KEY=COLUMN, e.g. bogie=Acc3")
        if key == "time":
            if time_mapped is not None:
                raise InputError(f"--channel '{item}': the time is mapped already by "
                                 f"'{time_mapped}'; expected each KEY once")
            time_column, time_mapped = column, item
            continue
        if key in names:
            index = names.index(key)
            if index in mapped:
                raise InputError(f"--channel '{item}': channel {key} is mapped already by "
                                 f"'{mapped[index]}'; expected each channel once")
        elif key in roles:
            of_role = [i for i, c in enumerate(channels) if c.role == key]
            free = [i for i in of_role if i not in mapped]
            if not free:
                raise InputError(
                    f"--channel '{item}': every channel of role '{key}'"
                    f" ({', '.join(names[i] for i in of_role)}) is mapped already"
                )
            index = free[0]
        else:
            raise InputError(f"--channel '{item}': unknown key '{key}'; valid keys: {valid}")
        if settings.all_channels and channels[index].role not in MOTION_ROLES:
            raise InputError(f"--channel '{item}': every numeric column is read under its own "
                             "name (--channels all, or the rules' recording.all_channels); "
                             "expected only time, speed or distance to be mapped")
        channels[index] = replace(channels[index], column=column, required=True)
        mapped[index] = item
    readers = [("time", time_column, time_mapped is not None),
               *((f"channel {c.name}", c.column, i in mapped) for i, c in enumerate(channels))]
    first: dict[str, tuple[str, bool]] = {}
    for who, column, changed in readers:
        other, other_changed = first.setdefault(column_key(column), (who, changed))
        if other != who and (changed or other_changed):
            raise InputError(f"--channel: {other} and {who} would both read column "
                             f"'{column}'; map each to a column of its own")
    return replace(settings, channels=tuple(channels), time_column=time_column,
                   time_required=settings.time_required or time_mapped is not None)


def load_recording(
    path: str | Path, settings: LoadSettings = LoadSettings(), sheet: str | None = None
) -> Recording:
    """Read and check a recording (``.csv``, ``.xlsx``, ``.mf4``, ``.tdms``, ``.parquet``); signals are returned in m/s² as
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
    if time is None and settings.time_required:
        raise _not_found(table, settings.time_column, "time, s", "time")
    candidates = _select(table, columns, time, settings)
    motion = _motion(table, columns, time, candidates, settings)
    data = table.read([c.index for _, _, c in [*candidates, *motion]],
                      None if time is None else time.index,
                      interpolate=[c.index for _, _, c in motion])
    chosen, signals = _numeric(table, candidates, data, settings.all_channels)
    for column in ([time] if time is not None else []) + [c for _, _, c in [*chosen, *motion]]:
        bad = data.bad.get(column.index)
        if bad is not None:
            expected = "a finite number" if bad.number else "a number"
            found = excerpt(bad.text) if bad.text else "a number cell that is not a plausible " \
                "number (NaN or beyond the float range)"
            raise InputError(f"{table.where}: column '{column.name}', row {data.row(bad.index)}:"
                             f" expected {expected}, found {found}")
    fs = _sample_rate(table.where, time, data.time, data.row, meta.fs_hz, settings.time_column,
                      lambda: _not_found(table, settings.time_column,
                                         "time, s; or give sample_rate_hz in the metadata", "time"))
    default_unit = meta.units or _unit(settings.units, "settings 'units'")
    notes = []

    def fill_gaps(column: _Column, x: np.ndarray) -> None:
        note = _fill_gaps(f"{table.where}: column '{column.name}'", x, data.row, fs,
                          settings.max_gap_s)
        if note is not None:
            notes.append(f"column '{column.name}': {note}")

    for j, (_, _, column) in enumerate(chosen):
        where = f"{table.where}: column '{column.name}'"
        x = signals[:, j]
        fill_gaps(column, x)
        if settings.all_channels:   # general OMA: any quantity; an acceleration in m/s²
            x *= _UNIT_FACTORS.get(acceleration_unit(column.unit) or default_unit, 1.0)
            continue
        unit = _unit(column.unit, where) if column.unit else default_unit
        x *= _UNIT_FACTORS[unit]
        _check_range(where, x, data.row, settings.max_abs_m_s2)
    if settings.all_channels and settings.drop_constant:
        chosen, signals = _without_constant(table.where, chosen, signals, notes)
    speed = None
    for _, role, column in motion:
        where = f"{table.where}: column '{column.name}'"
        x = data.signals[:, len(candidates)]
        factor = unit_factor(role, column.unit, where)
        fill_gaps(column, x)
        speed = speed_kmh(role, x, factor, fs, where, data.row)
    recording = Recording(
        channels=tuple(name for name, _, _ in chosen),
        roles=tuple(role for _, role, _ in chosen),
        data=signals,
        fs_hz=fs,
        meta=meta.trip,
        speed_kmh=speed,
        notes=tuple(notes),
    )
    _check(recording, table.where, settings)
    return recording


def _without_constant(where: str, chosen: list[tuple[str, str | None, _Column]],
                      signals: np.ndarray, notes: list[str]
                      ) -> tuple[list[tuple[str, str | None, _Column]], np.ndarray]:
    """General OMA: the columns whose samples are all equal (a dead sensor, a status flag)
    left out, each with a note; an InputError when no column is left."""
    constant = [j for j in range(signals.shape[1]) if np.ptp(signals[:, j]) == 0]
    if not constant:
        return chosen, signals
    if len(constant) == len(chosen):
        raise InputError(f"{where}: every signal column is constant "
                         f"({', '.join(repr(name) for name, _, _ in chosen)}): nothing to identify")
    notes += [f"column '{chosen[j][0]}' is constant (every sample the same): left out"
              for j in constant]
    keep = [j for j in range(len(chosen)) if j not in constant]
    return [chosen[j] for j in keep], np.asfortranarray(signals[:, keep])


def _motion(table: Table, columns: dict[str, list[_Column]], time: _Column | None,
            signals: list[tuple[str, str | None, _Column]], settings: LoadSettings
            ) -> list[tuple[str, str, _Column]]:
    """The one column of the vehicle's motion to read, as (name, role, file column): the
    speed, else the distance; the distance first when only it was asked for explicitly
    (``required``). A required one that is missing is an InputError."""
    taken = {c.index for _, _, c in signals} | ({time.index} if time else set())
    found = []
    for spec in settings.channels:
        if spec.role not in MOTION_ROLES:
            continue
        what = f"vehicle {spec.role}, {'km/h or m/s' if spec.role == 'speed' else 'm or km'}"
        column = _find(table, columns, spec.column, what)
        if column is None and spec.required:
            raise _not_found(table, spec.column, what, spec.role)
        if column is not None and column.index not in taken:
            found.append((spec, column))
    found.sort(key=lambda item: (not item[0].required, MOTION_ROLES.index(item[0].role)))
    return [(spec.name, spec.role, column) for spec, column in found[:1]]


def _select(
    table: Table, columns: dict[str, list[_Column]], time: _Column | None, settings: LoadSettings
) -> list[tuple[str, str | None, _Column]]:
    """(canonical name, role, file column) of each signal channel to load, in settings
    order; with ``all_channels`` every column but time and the motion columns named in the
    settings, in file order, named as in the file (those without a number are dropped once
    read, see ``_numeric``)."""
    if settings.all_channels:
        skip = {time.index} if time else set()
        skip |= {c.index for spec in settings.channels if spec.role in MOTION_ROLES
                 for c in _named(columns, spec.column)}
        return sorted(((c.name, None, c) for group in columns.values() for c in group
                       if c.index not in skip), key=lambda item: item[2].index)
    chosen = []
    for spec in settings.channels:
        if spec.role in MOTION_ROLES:
            continue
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
    number. The signals are the first columns read (the motion column follows them)."""
    signals = data.signals[:, :len(candidates)]
    if not all_channels:
        return candidates, signals
    keep = [j for j, (_, _, c) in enumerate(candidates) if data.numeric[c.index]]
    if not keep:
        raise InputError(f"{table.where}: no numeric signal columns besides the time column")
    if len(keep) == len(candidates):
        return candidates, signals
    return [candidates[j] for j in keep], np.asfortranarray(signals[:, keep])
