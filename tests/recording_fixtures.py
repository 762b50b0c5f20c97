"""Small synthetic recordings and raw table files for the loader tests."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import openpyxl

from damper_report.recording import LoadSettings, Recording, TripMeta

FS_HZ = 50.0
N_SAMPLES = 1000
NAMES = ("carbody_lead", "carbody_trail", "bogie_lead", "axlebox_lead")
ROLES = ("carbody", "carbody", "bogie", "axlebox")
SHORT = LoadSettings(min_duration_s=10.0)
"""Default settings, but records of 10 s or more are long enough (keeps fixtures small)."""


def signals(n: int = N_SAMPLES, fs: float = FS_HZ, channels: int = 4, seed: int = 0) -> np.ndarray:
    """Sums of sines (1.5, 2.1 Hz and a per-channel one) plus noise, m/s², shape (n, channels)."""
    t = np.arange(n) / fs
    rng = np.random.default_rng(seed)
    cols = [
        0.3 * np.sin(2 * np.pi * 1.5 * t) + 0.2 * np.sin(2 * np.pi * 2.1 * t + j)
        + 0.1 * np.sin(2 * np.pi * (3 + j) * t) + 0.05 * rng.standard_normal(n)
        for j in range(channels)
    ]
    return np.column_stack(cols)


def recording(meta: TripMeta = TripMeta()) -> Recording:
    return Recording(NAMES, ROLES, signals(), FS_HZ, meta)


def rows_of(data: np.ndarray, fs: float = FS_HZ) -> list[list[float]]:
    """Time (s) and the channels, row by row."""
    t = np.arange(data.shape[0]) / fs
    return np.column_stack([t, data]).tolist()


def write_csv(
    path: Path,
    header: list[str],
    rows: list[list[object]],
    meta: list[str] = (),
    sep: str = ",",
    decimal: str = ".",
) -> Path:
    """A CSV with ``# key: value`` lines; floats written with ``repr`` and ``decimal``."""

    def cell(v: object) -> str:
        return repr(v).replace(".", decimal) if isinstance(v, float) else str(v)

    lines = [f"# {m}" for m in meta] + [sep.join(header)]
    lines += [sep.join(cell(v) for v in row) for row in rows]
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def write_xlsx(
    path: Path,
    header: list[str],
    rows: list[list[object]],
    meta: list[tuple[str, object]] | None = None,
    sheet: str = "data",
) -> Path:
    """A workbook with the table in ``sheet`` (from A1) and an optional ``meta`` sheet."""
    book = openpyxl.Workbook()
    data = book.active
    data.title = sheet
    data.append(header)
    for row in rows:
        data.append(row)
    if meta is not None:
        m = book.create_sheet("meta")
        m.append(["key", "value"])
        for pair in meta:
            m.append(list(pair))
    book.save(path)
    return path
