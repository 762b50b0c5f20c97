"""Hostile recordings (issue 9): small files that claim huge sizes, values that are no finite
acceleration, encodings and characters that used to give misleading messages. Each ends in
one line naming the file (and column and 1-based row where there is one), in bounded memory."""

from __future__ import annotations

import resource
import zipfile

import numpy as np
import openpyxl
import pytest
from recording_fixtures import NAMES, SHORT, rows_of, signals, write_csv, write_xlsx

from damper_report.errors import InputError
from damper_report.recording import LoadSettings, load_recording
from damper_report.recording.xlsxguard import MAX_CELLS, MAX_PART_BYTES

HEADER = ["time", *NAMES]


def message(path, settings=SHORT, **kwargs) -> str:
    with pytest.raises(InputError) as caught:
        load_recording(path, settings, **kwargs)
    text = str(caught.value)
    assert "\n" not in text and str(path) in text and len(text) < 400
    return text


def peak_kb() -> int:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss


def test_a_far_away_cell_is_refused_before_the_workbook_is_loaded(tmp_path):
    path = write_xlsx(tmp_path / "far.xlsx", HEADER, rows_of(signals()))
    book = openpyxl.load_workbook(path)
    book["data"]["XFD1048576"] = 1.0
    book.save(path)
    assert path.stat().st_size < 100_000
    before = peak_kb()
    text = message(path)
    assert "sheet 'data'" in text and "A1:XFD1048576" in text
    assert f"at most {MAX_CELLS} cells" in text
    assert peak_kb() - before < 200_000


def _rewrite_part(path, part, edit):
    with zipfile.ZipFile(path) as src:
        items = [(i, src.read(i.filename)) for i in src.infolist()]
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as dst:
        for info, payload in items:
            dst.writestr(info.filename, edit(payload) if info.filename == part else payload)


def test_a_sheet_whose_dimension_lies_is_measured_by_its_cells(tmp_path):
    path = write_xlsx(tmp_path / "lie.xlsx", HEADER, rows_of(signals()))
    stray = b'<row r="1048576"><c r="XFD1048576" t="n"><v>1</v></c></row></sheetData>'
    _rewrite_part(path, "xl/worksheets/sheet1.xml",
                  lambda xml: xml.replace(b'<dimension ref="A1:E1001"/>', b'<dimension ref="A1:E2"/>')
                  .replace(b"</sheetData>", stray))
    text = message(path)
    assert "the sheet's cells span 1048576 rows × 16384 columns" in text


def test_an_oversized_part_of_the_workbook_is_refused(tmp_path):
    path = write_xlsx(tmp_path / "strings.xlsx", HEADER, rows_of(signals()))
    _rewrite_part(path, "xl/styles.xml",
                  lambda xml: xml.replace(b"</styleSheet>",
                                          b" " * (MAX_PART_BYTES + 1) + b"</styleSheet>"))
    assert path.stat().st_size < 1_000_000
    assert "part 'xl/styles.xml' of the workbook decompresses to more than 64 MB" in message(path)


def test_a_huge_text_cell_in_a_sheet_is_refused_unread(tmp_path):
    path = write_xlsx(tmp_path / "text.xlsx", HEADER, rows_of(signals(n=20)))
    big = b'<c r="F2" t="inlineStr"><is><t>' + b"x" * 40_000_000 + b"</t></is></c>"
    _rewrite_part(path, "xl/worksheets/sheet1.xml",
                  lambda xml: xml.replace(b'</row><row r="3"', big + b'</row><row r="3"', 1))
    assert "a cell or tag of more than 4 MB of XML (a very long text?)" in message(path)


@pytest.mark.parametrize("cell, found", [("1e300", "'1e300'"), ("inf", "'inf'"),
                                         ("-Infinity", "'-Infinity'")])
def test_non_finite_cells_name_file_column_and_row(tmp_path, cell, found):
    rows = rows_of(signals())
    rows[41][2] = cell  # 42nd data row, below the header on line 1 -> line 43
    path = write_csv(tmp_path / "inf.csv", HEADER, rows)
    assert (f"inf.csv: column 'carbody_trail', row 43: expected a finite number, found {found}"
            in message(path))


def test_non_finite_workbook_cell(tmp_path):
    rows = rows_of(signals())
    rows[9][1] = "inf"
    path = write_xlsx(tmp_path / "inf.xlsx", HEADER, rows)
    assert "sheet 'data': column 'carbody_lead', row 11: expected a finite number, found 'inf'" \
        in message(path)


def test_an_implausible_acceleration_is_refused_with_its_row(tmp_path):
    rows = rows_of(signals())
    rows[99][3] = 1e30
    path = write_csv(tmp_path / "big.csv", HEADER, rows)
    text = message(path)
    assert "column 'bogie_lead', row 101: 1e+30 m/s² is beyond the plausible range ±5000 m/s²" \
        in text and "recording.max_abs_m_s2" in text
    rows[99][3] = 6e4
    path = write_csv(tmp_path / "big.csv", HEADER, rows)
    assert "row 101: 60000 m/s² is beyond" in message(path)
    loose = LoadSettings(min_duration_s=10.0, max_abs_m_s2=1e5)
    assert load_recording(path, loose).data[99, 2] == 6e4


def test_plausible_range_applies_after_unit_conversion(tmp_path):
    rows = rows_of(signals())
    rows[4][1] = 600.0  # 600 g = 5884 m/s²
    path = write_csv(tmp_path / "g.csv", HEADER, rows, meta=["units: g"])
    assert "column 'carbody_lead', row 7: 5883.99 m/s² is beyond" in message(path)


def test_utf16_csv_is_named_as_such(tmp_path):
    path = tmp_path / "unicode.csv"
    text = "\n".join(",".join(map(str, r)) for r in [HEADER, *rows_of(signals())])
    path.write_bytes(text.encode("utf-16"))
    assert "text in UTF-16 (Excel 'Unicode text'); save it as 'CSV UTF-8" in message(path)
    path.write_bytes(text.encode("utf-16-le"))
    assert "line 1 holds NUL bytes; expected a text CSV (UTF-8), not a binary or UTF-16" \
        in message(path)


def test_line_separator_in_metadata_stays_in_its_value(tmp_path):
    path = write_csv(tmp_path / "ls.csv", HEADER, rows_of(signals()),
                     meta=["car: M1\u2028spare", "vehicle: X"])
    loaded = load_recording(path, SHORT)
    assert (loaded.meta.car, loaded.meta.vehicle) == ("M1\u2028spare", "X")


def test_control_character_in_metadata_is_refused_with_its_line(tmp_path):
    path = write_csv(tmp_path / "bel.csv", HEADER, rows_of(signals()),
                     meta=["vehicle: X", "car: M\x071"])
    text = message(path)
    assert "bel.csv, line 2: metadata 'car' 'M\\x071' holds the control character U+0007" in text


def test_control_character_in_workbook_metadata(tmp_path):
    path = write_xlsx(tmp_path / "bel.xlsx", HEADER, rows_of(signals()), meta=[("car", "M_1")])
    _rewrite_part(path, "xl/worksheets/sheet2.xml", lambda xml: xml.replace(b"M_1", b"M_x001B_1"))
    assert "sheet 'meta', row 2: metadata 'car' 'M\\x1b1' holds the control character U+001B" \
        in message(path)


def test_a_long_cell_is_quoted_as_a_short_excerpt(tmp_path):
    rows = rows_of(signals())
    rows[2][1] = "y" * 500_000
    path = write_csv(tmp_path / "long.csv", HEADER, rows)
    text = message(path)
    assert "column 'carbody_lead', row 4: expected a number, found 'yyyy" in text


def test_a_line_longer_than_a_block_is_refused(tmp_path):
    rows = rows_of(signals())
    rows[2][1] = "9" * 5_000_000
    path = write_csv(tmp_path / "long.csv", HEADER, rows)
    assert "cannot read the table: a line longer than 1 MB" in message(path)


def test_binary_garbage_and_empty_lines_only(tmp_path):
    path = tmp_path / "zeros.csv"
    with path.open("wb") as f:
        f.truncate(50_000_000)  # sparse: reads as NUL bytes
    before = peak_kb()
    assert "line 1 is longer than 1 MB" in message(path)
    assert peak_kb() - before < 50_000
    path.write_bytes(b"# car: 1\n" + b"\n" * 1000)
    assert "file is empty (no header row" in message(path)


def test_a_fifo_is_not_read(tmp_path):
    import os

    path = tmp_path / "pipe.csv"
    os.mkfifo(path)
    assert "not a regular file" in message(path)


def test_samples_are_stored_as_float32_in_column_order(tmp_path):
    data = signals()
    path = write_csv(tmp_path / "ok.csv", HEADER, rows_of(data))
    loaded = load_recording(path, SHORT)
    assert loaded.data.dtype == np.float32 and loaded.data.flags.f_contiguous
    np.testing.assert_array_equal(loaded.data, data.astype(np.float32))


def test_a_workbook_whose_zip_offsets_point_before_the_file_is_corrupt(tmp_path):
    import struct

    path = write_xlsx(tmp_path / "offsets.xlsx", HEADER, rows_of(signals(n=20)))
    raw = bytearray(path.read_bytes())
    end = raw.rfind(b"PK\x05\x06")  # end of central directory: its offset field at +16
    (offset,) = struct.unpack_from("<I", raw, end + 16)
    struct.pack_into("<I", raw, end + 16, offset + 5000)
    path.write_bytes(bytes(raw))
    assert "not a valid .xlsx workbook (file is corrupt)" in message(path)


@pytest.mark.filterwarnings("error::pytest.PytestUnraisableExceptionWarning")
def test_a_ragged_row_that_is_no_utf8_is_one_line_and_nothing_else(tmp_path, capfd):
    rows = rows_of(signals())
    path = write_csv(tmp_path / "latin.csv", HEADER, rows)
    lines = path.read_bytes().split(b"\n")
    lines[5] += b",caf\xe9"
    path.write_bytes(b"\n".join(lines))
    assert "cannot read the table" in message(path)
    assert capfd.readouterr().err == ""


@pytest.mark.filterwarnings("error::RuntimeWarning")
def test_a_time_step_beyond_float32_is_irregular_without_a_warning(tmp_path, capfd):
    rows = rows_of(signals())
    rows[10][0] = 1e300
    path = write_csv(tmp_path / "t.csv", HEADER, rows)
    assert "row 13: time" in message(path) and capfd.readouterr().err == ""
