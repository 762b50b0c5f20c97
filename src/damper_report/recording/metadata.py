"""Metadata of a recording file: trip fields, sample rate (Hz) and units."""

from __future__ import annotations

import datetime as dt
import re
from dataclasses import dataclass

import numpy as np

from ..errors import InputError, excerpt
from .cells import cell_number, cell_text as _cell_text
from .speed import MAX_SPEED_KMH
from .tables import Table, check_text
from .values import G_MS2, TripMeta

_META_ALIASES = {"speed": "speed_kmh", "track_section": "section", "fs": "sample_rate_hz"}
_META_TEXT_FIELDS = ("vehicle", "car", "datetime", "load", "section", "direction")
_UNIT_ALIASES = {
    "m/s2": "m/s2", "m/s^2": "m/s2", "m/s²": "m/s2", "ms-2": "m/s2", "m/s/s": "m/s2",
    "ms^-2": "m/s2", "m·s-2": "m/s2", "m·s^-2": "m/s2", "g": "g",
}
_UNIT_FACTORS = {"m/s2": 1.0, "g": G_MS2}
MAX_SAMPLE_RATE_HZ = 1e6
"""Largest plausible sample rate (Hz) a metadata ``sample_rate_hz`` may give."""


@dataclass(frozen=True)
class _Meta:
    """Metadata of a file: trip fields, and the sample rate (Hz) and units if it gives them."""

    trip: TripMeta
    fs_hz: float | None
    units: str | None


def _parse_meta(table: Table, source: str) -> _Meta:
    where = table.meta_where
    known: dict[str, object] = {}
    extra: list[tuple[str, str]] = []
    for raw_key, value, place in table.meta:
        what = f"{where}, {place}: metadata"
        check_text(raw_key, what)
        if isinstance(value, str):
            check_text(value, f"{what} '{raw_key.strip()}'")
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
    if text.get("datetime") is not None:
        _check_datetime(known.get("datetime") or text["datetime"], where)
    trip = TripMeta(
        **{k: text.get(k) for k in _META_TEXT_FIELDS},
        speed_kmh=_meta_number(known, "speed_kmh", where, MAX_SPEED_KMH, "km/h"),
        source=source,
        extra=tuple(extra),
    )
    fs = _meta_number(known, "sample_rate_hz", where, MAX_SAMPLE_RATE_HZ, "Hz")
    return _Meta(trip, fs, _unit(units, f"{where}: metadata 'units'") if units else None)


def _meta_number(known: dict[str, object], key: str, where: str, limit: float, unit: str
                 ) -> float | None:
    """The number of metadata ``key`` (None when absent); InputError unless it is a number
    above 0 and at most ``limit``."""
    value = known.get(key)
    if value is None or (_cell_text(value) == "" and not isinstance(value, float)):
        return None
    number = cell_number(value, ",")         # a text may write 80,5 as 80.5 does
    if number is None or np.isnan(number):
        raise InputError(f"{where}: metadata '{key}' is {excerpt(value)}; expected a number")
    if not 0 < number <= limit:
        raise InputError(f"{where}: metadata '{key}' is {excerpt(_cell_text(value) or str(value))}"
                         f"; expected a number above 0 and at most {limit:g} {unit}")
    return number


def _check_datetime(value: object, where: str) -> None:
    """InputError unless ``value`` (a workbook date, or a text) is an ISO 8601 date or date
    and time."""
    if isinstance(value, dt.date | dt.datetime):
        return
    try:
        dt.datetime.fromisoformat(_cell_text(value))
    except ValueError:
        raise InputError(f"{where}: metadata 'datetime' is {excerpt(_cell_text(value))}; "
                         "expected an ISO 8601 date and time, e.g. 2026-11-05T08:30") from None


def acceleration_unit(text: str | None) -> str | None:
    """``m/s2`` or ``g`` for a label naming one of them, else None."""
    return None if text is None else _UNIT_ALIASES.get(text.strip().replace(" ", "").casefold())


def _unit(text: str, what: str) -> str:
    unit = acceleration_unit(text)
    if unit is None:
        raise InputError(f"{what}: unknown unit {excerpt(text)}; expected m/s2 or g")
    return unit
