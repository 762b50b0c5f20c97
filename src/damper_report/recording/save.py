"""Saving a recording as ``.csv`` or ``.xlsx`` (byte-reproducible), or in a data-acquisition
format (``daqsave``)."""

from __future__ import annotations

import datetime as dt
import io
import zipfile
from pathlib import Path

import numpy as np

from ..atomic import atomic_path, write_text
from ..errors import InputError
from .daq import require_extra
from .daqsave import save_daq
from ..filetypes import DAQ_READERS, RECORDING_SUFFIXES, RECORDING_TYPES
from .xlsxfile import META_SHEET
from .values import Recording

SPEED_HEADER = "speed [km/h]"
_FIXED_TIME = dt.datetime(2000, 1, 1)
"""Document and zip-entry time of every saved workbook, so that saving is reproducible."""


def save_recording(recording: Recording, path: str | Path, digits: int = 10) -> None:
    """Write ``recording`` as ``.csv`` or ``.xlsx`` (atomically, byte-reproducible), or as
    ``.mf4``, ``.tdms`` or ``.parquet`` (float32, see ``daqsave``).

    Signals in m/s² with a ``time`` column (s), the speed (if any) as ``speed [km/h]`` and the metadata (incl. ``sample_rate_hz`` and ``units: m/s2``). CSV values keep ``digits`` significant digits (10 keep 1e-9 relative;
    7 give files about 20 % smaller, about the precision of the float32 the reader keeps); a
    workbook keeps full precision.
    """
    path = Path(path)
    check_saveable(path)
    suffix = path.suffix.lower()
    if suffix in DAQ_READERS:
        return save_daq(recording, path, _meta_items(recording))
    import pandas as pd

    time = np.arange(recording.data.shape[0]) / recording.fs_hz
    frame = pd.DataFrame(recording.data, columns=list(recording.channels))
    frame.insert(0, "time", time)
    if recording.speed_kmh is not None:
        frame[SPEED_HEADER] = recording.speed_kmh
    meta = _meta_items(recording)
    if suffix == ".csv":
        header = "".join(f"# {key}: {value}\n" for key, value in meta)
        body = frame.to_csv(index=False, float_format=f"%.{digits}g", lineterminator="\n")
        write_text(path, header + body)
    else:
        with atomic_path(path) as tmp:
            tmp.write_bytes(_xlsx_bytes(frame, meta))


def check_saveable(path: Path) -> None:
    """InputError unless ``save_recording`` can write ``path``: a file type it knows, whose
    library (an extra for MDF4 and TDMS) is installed."""
    if path.suffix.lower() not in RECORDING_SUFFIXES:
        raise InputError(f"{path}: unsupported file type '{path.suffix}'; expected {RECORDING_TYPES}")
    require_extra(path, "writing")


def _meta_items(recording: Recording) -> list[tuple[str, str | float]]:
    m = recording.meta
    items: list[tuple[str, str | float]] = [
        (key, getattr(m, key))
        for key in ("vehicle", "car", "datetime", "speed_kmh", "load", "section", "direction")
        if getattr(m, key) is not None
    ]
    return [*items, *m.extra, ("sample_rate_hz", float(recording.fs_hz)), ("units", "m/s2")]


def _xlsx_bytes(frame, meta: list[tuple[str, str | float]]) -> bytes:
    """A workbook with sheets ``data`` and ``meta``, fixed times in properties and zip."""
    from openpyxl import Workbook
    from openpyxl.packaging.core import DocumentProperties
    from openpyxl.xml.functions import tostring

    book = Workbook(write_only=True)
    data = book.create_sheet("data")
    data.append(list(frame.columns))
    for row in frame.to_numpy().tolist():
        data.append(row)
    sheet = book.create_sheet(META_SHEET)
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
