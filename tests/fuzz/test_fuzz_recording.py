"""Property: any file given as a recording gives a Recording or one InputError line — never
another exception (issue 9). Inputs: valid recordings with hostile cells, metadata, headers,
separators and encodings mutated in; and random bytes as .csv and .xlsx."""

from __future__ import annotations

import io
import tempfile
import zipfile
from pathlib import Path

import numpy as np
import openpyxl
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from damper_report.errors import DamperReportError
from damper_report.recording import LoadSettings, Recording, load_recording

pytestmark = pytest.mark.filterwarnings("error")  # a warning would print on stderr


SETTINGS = LoadSettings(min_duration_s=1.0, max_gap_s=0.1)
NAMES = ["time", "carbody_lead", "carbody_trail", "bogie_lead", "axlebox_lead"]
SLOW = max(10, settings.default.max_examples // 4)
"""Examples of the slower (workbook) properties."""

cells = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.integers(-10**400, 10**400).map(str),
    st.sampled_from(["", " ", "nan", "NA", "None", "inf", "-Infinity", "1e300", "1e-320",
                     " 1.5 ", "1,5", "0x10", "1_000", "ERR", '"3"', '"', "'", "\x00", "\u2028",
                     "\x07", "#N/A", "true", "1e30", "-0", "1.5.5", "٣"]),
    st.text(max_size=12),
)
headers = st.sampled_from([*NAMES, "time [s]", "time [ms]", "carbody_lead [g]",
                           "bogie_lead (m/s2)", "x", "", "carbody_lead"]) | st.text(max_size=8)
meta_keys = st.sampled_from(["car", "vehicle", "datetime", "date", "time", "speed_kmh", "speed",
                             "fs", "sample_rate_hz", "units", "load"]) | st.text(max_size=8)


@st.composite
def tables(draw) -> tuple[list[str], list[tuple[str, str]], list[list[str]]]:
    """A valid table (regular time, four signals) with mutations drawn in."""
    fs = draw(st.sampled_from([0.5, 12.0, 20.0, 50.0]))
    n = draw(st.integers(0, 120))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    data = np.column_stack([np.arange(n) / fs, rng.standard_normal((n, 4))])
    rows = [[repr(float(v)) for v in row] for row in data]
    header = list(NAMES)
    for i, name in draw(st.lists(st.tuples(st.integers(0, 6), headers), max_size=3)):
        header[min(i, len(header) - 1)] = name
    for r, c, cell in draw(st.lists(st.tuples(st.integers(0, max(n - 1, 0)), st.integers(0, 6),
                                              cells), max_size=6)):
        if rows:
            row = rows[r]
            row[min(c, len(row) - 1)] = cell
    for r, extra in draw(st.lists(st.tuples(st.integers(0, max(n - 1, 0)),
                                            st.lists(cells, max_size=8)), max_size=2)):
        if rows:
            rows[r] = extra
    meta = draw(st.lists(st.tuples(meta_keys, cells | st.text(max_size=20)), max_size=6))
    return header, meta, rows


def _accepts(path: Path, settings: LoadSettings = SETTINGS) -> None:
    try:
        result = load_recording(path, settings)
    except DamperReportError as exc:
        message = str(exc)
        assert "\n" not in message and len(message) < 2000, message
        return
    assert isinstance(result, Recording)
    assert np.isfinite(result.data).all()
    assert np.abs(result.data).max() <= settings.max_abs_m_s2


@given(tables(), st.sampled_from([",", ";", "\t"]), st.sampled_from(["utf-8", "utf-8-sig",
                                                                      "cp1252", "utf-16"]),
       st.booleans())
def test_any_csv_gives_a_recording_or_one_line(table, sep, encoding, blank_lines):
    header, meta, rows = table
    lines = [f"# {k}: {v}" for k, v in meta] + [sep.join(header)]
    for row in rows:
        lines.append(sep.join(row))
        if blank_lines:
            lines.append("")
    text = "\n".join(lines) + "\n"
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "trip.csv"
        path.write_bytes(text.encode(encoding, errors="replace"))
        _accepts(path)
        _accepts(path, LoadSettings(min_duration_s=1.0, all_channels=True))


@given(st.binary(max_size=4000))
def test_any_bytes_as_csv(raw):
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "trip.csv"
        path.write_bytes(raw)
        _accepts(path)


def _workbook(header, meta, rows) -> bytes:
    book = openpyxl.Workbook()
    sheet = book.active
    sheet.title = "data"
    for row in [header, *rows]:
        sheet.append([_cell(v) for v in row])
    if meta:
        m = book.create_sheet("meta")
        for k, v in meta:
            m.append([_cell(k), _cell(v)])
    buffer = io.BytesIO()
    book.save(buffer)
    return buffer.getvalue()


def _cell(text: str):
    """A cell as a workbook holds it: a number when the text is one, else the text (without
    the control characters a workbook cannot store)."""
    try:
        return float(text)
    except ValueError:
        return openpyxl.cell.cell.ILLEGAL_CHARACTERS_RE.sub("", text)


@settings(max_examples=SLOW)
@given(tables())
def test_any_workbook_gives_a_recording_or_one_line(table):
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "trip.xlsx"
        path.write_bytes(_workbook(*table))
        _accepts(path)


@settings(max_examples=SLOW)
@given(tables(), st.lists(st.tuples(st.integers(0, 10**6), st.integers(0, 255)), min_size=1,
                          max_size=20), st.booleans())
def test_damaged_workbooks_give_one_line(table, flips, inside):
    """Bytes flipped in the zip, or inside a decompressed part (the sheet XML)."""
    raw = bytearray(_workbook(*table))
    if inside:
        with zipfile.ZipFile(io.BytesIO(bytes(raw))) as src:
            parts = {i.filename: bytearray(src.read(i.filename)) for i in src.infolist()}
        name = sorted(parts)[flips[0][0] % len(parts)]
        for at, value in flips:
            parts[name][at % len(parts[name])] = value
        out = io.BytesIO()
        with zipfile.ZipFile(out, "w") as dst:
            for part, payload in parts.items():
                dst.writestr(part, bytes(payload))
        raw = bytearray(out.getvalue())
    else:
        for at, value in flips:
            raw[at % len(raw)] = value
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "trip.xlsx"
        path.write_bytes(bytes(raw))
        _accepts(path)
