"""Recordings from data-acquisition formats whose channels carry their own time base (ASAM
MDF4, NI TDMS): the channels as columns of a ``Table``, read in chunks into the arrays of
``cells.Filler``.

The columns are the channel names with their unit (``carbody_lead [m/s^2]``) and a ``time``
column (s): the time base of the first signal channel read. The signal channels must share
that time base; the vehicle's speed (or distance), often recorded at a lower rate from the
train bus, is interpolated linearly onto it. A "row" in a message is a sample (1-based).
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import InputError, printable
from .cells import MAX_ROWS, Data, Filler
from .tables import Table, check_text

CHUNK = 1 << 20
"""Samples read at a time."""
TIME_HEADER = "time [s]"


@dataclass(frozen=True)
class Channel:
    """A channel of a DAQ file: ``length`` samples, their ``values`` and ``times`` (s) read
    between two sample indices, and the key of its time base (equal keys: the same
    timestamps)."""

    name: str
    unit: str | None
    length: int
    base: object
    values: Callable[[int, int], np.ndarray]
    times: Callable[[int, int], np.ndarray]


EXTRAS = {".mf4": ("MDF4 (.mf4)", "asammdf", "asammdf", "mdf"),
          ".tdms": ("TDMS (.tdms)", "npTDMS", "nptdms", "tdms")}
"""The formats whose library is an extra, by suffix: (format, package, module, extra)."""


def missing_extra(path: str | Path, doing: str = "reading") -> InputError:
    """The one line for a format whose library (an extra) is not installed."""
    fmt, package, _, extra = EXTRAS[Path(path).suffix.lower()]
    return InputError(f"{path}: {doing} {fmt} files needs {package}: "
                      f"pip install \"damper-report[{extra}]\"")


@contextmanager
def damaged(where: str, kind: str) -> Iterator[None]:
    """Any error of a format library inside (they raise many kinds on a damaged file) as the
    one line "not a valid ``kind`` file"; an InputError passes as it is."""
    try:
        yield
    except InputError:
        raise
    except Exception as exc:
        raise InputError(f"{where}: not a valid {kind} file: {printable(str(exc), 120)}"
                         ) from None


def require_extra(path: str | Path, doing: str) -> None:
    """``missing_extra`` when the format of ``path`` needs an extra that is not installed."""
    suffix = Path(path).suffix.lower()
    if suffix in EXTRAS:
        try:
            importlib.import_module(EXTRAS[suffix][2])
        except ImportError:
            raise missing_extra(path, doing) from None


def channel_table(where: str, channels: Sequence[Channel],
                  meta: tuple[tuple[str, object, str], ...]) -> Table:
    """The table of ``channels`` (a ``time`` column first) and their reader."""
    headers = (TIME_HEADER, *(check_text(f"{c.name} [{c.unit}]" if c.unit else c.name,
                                         f"{where}: channel name") for c in channels))

    def read(signal_columns: Sequence[int], time_column: int | None,
             interpolate: Sequence[int] = ()) -> Data:
        return _read(where, channels, signal_columns, time_column, set(interpolate))

    return Table(where, headers, meta, where, read)


def _read(where: str, channels: Sequence[Channel], signal_columns: Sequence[int],
          time_column: int | None, interpolate: set[int]) -> Data:
    chosen = {i: channels[i - 1] for i in signal_columns}
    base = next((c for i, c in chosen.items() if i not in interpolate),
                next(iter(chosen.values())))
    if base.length > MAX_ROWS:
        raise InputError(f"{where}: channel '{base.name}' has {base.length} samples; at most "
                         f"{MAX_ROWS} can be read")
    slow = {}
    for i, c in chosen.items():
        if c.base == base.base:
            continue
        if i not in interpolate:
            raise InputError(f"{where}: channel '{c.name}' is on another time base than "
                             f"'{base.name}'; expected the signal channels on one time base")
        if c.length > base.length:
            raise InputError(f"{where}: channel '{c.name}' has more samples ({c.length}) than "
                             f"'{base.name}' ({base.length}); expected a slower channel")
        slow[i] = (c.times(0, c.length), c.values(0, c.length).astype(np.float64))
    fill = Filler(where, signal_columns, time_column, base.length)
    for a in range(0, base.length, CHUNK):
        b = min(base.length, a + CHUNK)
        t = base.times(a, b).astype(np.float64)
        for i, c in chosen.items():
            if i in slow:
                values = _interpolated(where, c, t, *slow[i])
            else:
                values = c.values(a, b).astype(np.float64)
            fill.add(i, values, None, lambda k, v=values: repr(float(v[k])))
        if time_column is not None:
            fill.add(time_column, t, None, lambda k, v=t: repr(float(v[k])))
        fill.advance(b - a)
    return fill.data(lambda i: i + 1)


def _interpolated(where: str, c: Channel, t: np.ndarray, times: np.ndarray,
                  values: np.ndarray) -> np.ndarray:
    if times.size == 0 or t[0] < times[0] - 1e-9 or t[-1] > times[-1] + 1e-9 * max(1, t[-1]):
        span = "no samples" if times.size == 0 else f"{times[0]:g}–{times[-1]:g} s"
        raise InputError(f"{where}: channel '{c.name}' ({span}) does not cover the signals' "
                         f"time {t[0]:g}–{t[-1]:g} s")
    return np.interp(t, times, values)
