"""Raw tables of a recording file: the header, the metadata and a reader of the columns, for
``.csv`` (``csvfile``), ``.xlsx`` (``xlsxfile``) and the data-acquisition formats ``.mf4``
(``mdffile``), ``.tdms`` (``tdmsfile``) and ``.parquet`` (``parquetfile``)."""

from __future__ import annotations

import importlib
import stat
from dataclasses import dataclass
from pathlib import Path

from ..errors import CONTROL_CHARACTERS, InputError
from ..filetypes import DAQ_READERS, RECORDING_TYPES
from .cells import Reader



@dataclass(frozen=True, eq=False)
class Table:
    """A recording file before any interpretation."""

    where: str
    """How to name the place in messages: file, and sheet for a workbook."""
    headers: tuple[str, ...]
    meta: tuple[tuple[str, object, str], ...]
    """(key, value, where in the file: ``line 3`` or ``row 3``) of every metadata entry."""
    meta_where: str
    """Where the metadata came from, for messages."""
    read: Reader
    """Reads the columns asked for (once)."""


def read_table(path: Path, sheet: str | None) -> Table:
    """The table of a recording (``filetypes.RECORDING_SUFFIXES``); InputError when it is no
    such file."""
    try:
        mode = path.stat().st_mode
    except FileNotFoundError:
        raise InputError(f"{path}: file not found") from None
    except OSError as exc:
        raise InputError(f"{path}: cannot read the file ({exc.strerror or exc})") from None
    if stat.S_ISDIR(mode):
        raise InputError(f"{path}: is a folder; expected a recording ({RECORDING_TYPES}) — for "
                         "a folder of trips use 'damper-report fleet'")
    if not stat.S_ISREG(mode):
        raise InputError(f"{path}: not a regular file; expected a recording ({RECORDING_TYPES})")
    suffix = path.suffix.lower()
    try:
        if suffix == ".csv":
            from .csvfile import read_csv

            return read_csv(path)
        if suffix == ".xlsx":
            from .xlsxfile import read_xlsx

            return read_xlsx(path, sheet)
        if suffix in DAQ_READERS:
            module, name = DAQ_READERS[suffix]
            return getattr(importlib.import_module(f".{module}", __package__), name)(path)
    except PermissionError as exc:
        raise InputError(f"{path}: cannot read the file ({exc.strerror})") from None
    raise InputError(f"{path}: unsupported file type '{path.suffix}'; expected {RECORDING_TYPES}")


def check_text(text: str, what: str) -> str:
    """``text`` unless it holds a control character (InputError naming ``what``)."""
    found = CONTROL_CHARACTERS.search(text)
    if found:
        raise InputError(f"{what} {text[:40]!r} holds the control character "
                         f"U+{ord(found.group()):04X}; remove it")
    return text
