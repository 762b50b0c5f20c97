"""Findings of a fuzzing session: size-guard bypasses through other spellings of a cell
reference, error and NaN cells taken as empty, numbers Python reads but a sheet does not,
implausible metadata and messages without the file or row."""

from __future__ import annotations

import random
import re

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq
import pytest
from recording_fixtures import NAMES, SHORT, rows_of, signals, write_csv, write_xlsx
from test_recording_limits import _rewrite_part, message

from damper_report.recording import load_recording

HEADER = ["time", *NAMES]
SHEET = "xl/worksheets/sheet1.xml"
STRAY = [
    b"<row r='1048576'><c r='XFD1048576' t='n'><v>1</v></c></row>",
    b'<row r="1048576"><c\tr="XFD1048576" t="n"><v>1</v></c></row>',
    b'<row r="1048576"><c\nr="XFD1048576" t="n"><v>1</v></c></row>',
    b'<row r = "1048576"><c r = "XFD1048576" t="n"><v>1</v></c></row>',
    b'<row r="1048576"><c t="n"r="XFD1048576"><v>1</v></c></row>',
    b'<row r="1048576"><c r="A1048576" r="xfd1048576"><v>1</v></c></row>',
    b'<row r="1048576"><c r="CV000000000001048576"><v>1</v></c></row>',
]


@pytest.mark.parametrize("stray", STRAY, ids=range(len(STRAY)))
@pytest.mark.parametrize("sheet", ["data", "meta"])
def test_any_spelling_of_a_far_away_reference_is_refused(tmp_path, stray, sheet):
    path = write_xlsx(tmp_path / "far.xlsx", HEADER, rows_of(signals()), meta=[("car", "1")])
    part = SHEET if sheet == "data" else "xl/worksheets/sheet2.xml"
    _rewrite_part(path, part, lambda xml: xml.replace(b"</sheetData>", stray + b"</sheetData>"))
    text = message(path)
    assert f"sheet '{sheet}': the sheet's cells span" in text and "at most 12000000" in text


def test_unreferenced_prefixed_cells_are_counted(tmp_path):
    path = write_xlsx(tmp_path / "pfx.xlsx", HEADER, rows_of(signals()))
    cells = b"<x:c xmlns:x='http://schemas.openxmlformats.org/spreadsheetml/2006/main'/>" * 20
    stray = b'<row r="1048576">' + cells + b"</row></sheetData>"
    _rewrite_part(path, SHEET, lambda xml: xml.replace(b"</sheetData>", stray))
    assert "the sheet's cells span 1048576 rows × 25 columns" in message(path)


def test_a_valid_workbook_with_single_quotes_still_loads(tmp_path):
    path = write_xlsx(tmp_path / "ok.xlsx", HEADER, rows_of(signals()))
    _rewrite_part(path, SHEET, lambda xml: re.sub(rb' r="([^"]*)"', rb"\tr = '\1'", xml))
    assert load_recording(path, SHORT).data.shape == (1000, 4)


def _cell(path, ref: bytes, new: bytes):
    def edit(xml):
        start = xml.index(b'<c r="' + ref + b'"')
        return xml[:start] + new + xml[xml.index(b"</c>", start) + 4:]
    _rewrite_part(path, SHEET, edit)


@pytest.mark.parametrize("cell, found", [
    (b'<c r="C6" t="e"><v>#DIV/0!</v></c>', "'#DIV/0!'"),
    (b"<c r='C6' t = 'e'><v>#N/A</v></c>", "'#N/A'"),
    (b'<c r="C6" t="n"><v>nan</v></c>', "a number cell that is not a plausible number"),
    (b'<c r="C6" t="n"><v>' + b"9" * 5_000_000 + b"</v></c>",
     "a number cell that is not a plausible number"),
])
def test_an_error_or_nan_cell_is_no_number(tmp_path, cell, found):
    path = write_xlsx(tmp_path / "e.xlsx", HEADER, rows_of(signals()))
    _cell(path, b"C6", cell)
    text = message(path)
    assert f"sheet 'data': column 'carbody_trail', row 6: expected a" in text
    assert f"found {found}" in text and len(text) < 250


def test_an_error_cell_without_a_reference_is_refused(tmp_path):
    path = write_xlsx(tmp_path / "e.xlsx", HEADER, rows_of(signals()))
    _cell(path, b"C6", b'<c t="e"><v>#DIV/0!</v></c>')
    assert "an error cell (t=\"e\") without a cell reference" in message(path)


def test_an_error_cell_in_the_meta_sheet_is_no_number(tmp_path):
    path = write_xlsx(tmp_path / "m.xlsx", HEADER, rows_of(signals()), meta=[("speed_kmh", 80)])
    _rewrite_part(path, "xl/worksheets/sheet2.xml",
                  lambda xml: xml.replace(b'<c r="B2" t="n"><v>80</v>',
                                          b'<c r="B2" t="e"><v>#N/A</v>'))
    assert "sheet 'meta': metadata 'speed_kmh' is '#N/A'; expected a number" in message(path)


def test_an_unterminated_quote_is_one_line(tmp_path):
    rows = rows_of(signals(n=40_000))   # more than one block: pyarrow's chunker fails
    rows[30][2] = '"0.5'
    path = write_csv(tmp_path / "q.csv", HEADER, rows)
    assert "cannot read the table: a quote (\") is not closed" in message(path)


def test_a_damaged_parquet_page_names_the_file(tmp_path):
    path = tmp_path / "p.parquet"
    data = signals(n=20_000)
    table = pa.table({"time": np.arange(data.shape[0]) / 50.0,
                      **{n: data[:, j] for j, n in enumerate(NAMES)}})
    pq.write_table(table, path, compression="snappy")
    raw = bytearray(path.read_bytes())
    footer = int.from_bytes(raw[-8:-4], "little") + 8
    rng = random.Random(0)
    for _ in range(50):
        raw[rng.randrange(4, len(raw) - footer)] ^= 0xFF
    path.write_bytes(bytes(raw))
    assert "p.parquet: not a readable Parquet file" in message(path)


@pytest.mark.parametrize("line, found", [
    ("speed_kmh: -1e308", "metadata 'speed_kmh' is '-1e308'; expected a number above 0 and at "
                          "most 500 km/h"),
    ("speed_kmh: nan", "metadata 'speed_kmh' is 'nan'"),
    ("speed_kmh: 501", "metadata 'speed_kmh' is '501'"),
    ("datetime: 2026-13-45T99:00", "metadata 'datetime' is '2026-13-45T99:00'; expected an ISO"),
    ("sample_rate_hz: inf", "metadata 'sample_rate_hz' is 'inf'; expected a number above 0"),
    ("sample_rate_hz: 1e300", "metadata 'sample_rate_hz' is '1e300'"),
    ("sample_rate_hz: 0", "metadata 'sample_rate_hz' is '0'"),
])
def test_implausible_metadata_is_refused_with_the_file(tmp_path, line, found):
    path = write_csv(tmp_path / "m.csv", HEADER, rows_of(signals()), meta=[line])
    assert f"m.csv: {found}" in message(path)
