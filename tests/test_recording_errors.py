"""Every bad recording gives one InputError line that names file, sheet, column and row."""

from __future__ import annotations

import os

import numpy as np
import pytest
from recording_fixtures import FS_HZ, NAMES, SHORT, rows_of, signals, write_csv, write_xlsx

from damper_report.errors import InputError
from damper_report.recording import LoadSettings, load_recording, with_channel_overrides

HEADER = ["time", *NAMES]


def message(path, settings=SHORT, **kwargs) -> str:
    with pytest.raises(InputError) as caught:
        load_recording(path, settings, **kwargs)
    text = str(caught.value)
    assert "\n" not in text and str(path) in text
    return text


def test_file_not_found(tmp_path):
    assert "file not found" in message(tmp_path / "nope.csv")


def test_unsupported_extension(tmp_path):
    path = tmp_path / "trip.txt"
    path.write_text("time,carbody_lead\n")
    assert "unsupported file type '.txt'; expected .csv, .xlsx, .mf4, .tdms, .parquet" in message(path)


def test_empty_csv(tmp_path):
    path = tmp_path / "empty.csv"
    path.write_text("")
    assert "file is empty" in message(path)


def test_csv_with_header_only(tmp_path):
    path = write_csv(tmp_path / "h.csv", HEADER, [], meta=["vehicle: X"])
    assert "no data rows below the header (line 2)" in message(path)


def test_empty_workbook_sheet(tmp_path):
    path = write_xlsx(tmp_path / "e.xlsx", [], [])
    assert "sheet 'data': sheet is empty" in message(path)


def test_corrupt_workbook(tmp_path):
    path = tmp_path / "bad.xlsx"
    path.write_bytes(os.urandom(2000))
    assert "not a valid .xlsx workbook" in message(path)


def test_truncated_workbook_zip(tmp_path):
    good = write_xlsx(tmp_path / "good.xlsx", HEADER, rows_of(signals()))
    path = tmp_path / "cut.xlsx"
    path.write_bytes(good.read_bytes()[:3000])
    assert "corrupt" in message(path)


def test_encrypted_workbook(tmp_path):
    path = tmp_path / "locked.xlsx"
    path.write_bytes(b"\xd0\xcf\x11\xe0\xa1\xb1\x1a\xe1" + os.urandom(4000))
    assert "encrypted (password-protected)" in message(path)


def test_missing_column_names_the_columns_found_and_how_to_map_one(tmp_path):
    path = write_csv(tmp_path / "m.csv", ["time", "carbody_lead", "Acc3", "axlebox_lead"],
                     rows_of(signals(channels=3)))
    text = message(path)
    assert "no column 'bogie_lead' (channel bogie_lead, bogie)" in text
    assert "columns found: 'time', 'carbody_lead', 'Acc3', 'axlebox_lead'" in text
    assert text.endswith("give --channel bogie_lead=COLUMN to read it from one of them")


def test_a_mapped_time_column_that_is_missing_is_refused_not_replaced_by_the_metadata(tmp_path):
    # the metadata's rate would do without a time column; one named by --channel must be there
    path = write_csv(tmp_path / "t.csv", HEADER, rows_of(signals()),
                     meta=[f"sample_rate_hz: {FS_HZ}"])
    assert load_recording(path, SHORT).fs_hz == FS_HZ
    text = message(path, with_channel_overrides(SHORT, ["time=nosuch"]))
    assert "no column 'nosuch' (time, s); columns found: 'time', 'carbody_lead'," in text
    assert text.endswith("give --channel time=COLUMN to read it from one of them")


def test_the_columns_a_message_lists_are_bounded(tmp_path):
    header = [*HEADER, *(f"extra{i}_{'x' * 60}" for i in range(500))]
    rows = [[*row, *[0.0] * 500] for row in rows_of(signals())]
    text = message(write_csv(tmp_path / "wide.csv", header, rows),
                   with_channel_overrides(SHORT, ["bogie_lead=nosuch"]))
    assert text.endswith("'extra14_xxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxx'… and 485 more; give "
                         "--channel bogie_lead=COLUMN to read it from one of them")
    assert len(text) < 1500


def test_duplicate_column(tmp_path):
    path = write_csv(tmp_path / "d.csv", [*HEADER, "bogie_lead [g]"],
                     rows_of(signals(channels=5)))
    assert "column 'bogie_lead' (channel bogie_lead, bogie) appears 2 times" in message(path)


def test_unknown_sheet_names_the_sheets(tmp_path):
    path = write_xlsx(tmp_path / "s.xlsx", HEADER, rows_of(signals()), meta=[("car", "M1")])
    assert "no sheet 'run9'; sheets found: data, meta" in message(path, sheet="run9")


def test_non_numeric_csv_cell_names_line_and_column(tmp_path):
    rows = rows_of(signals())
    rows[9][3] = "ERR"  # 10th data row; 2 meta lines + header above it -> line 13
    path = write_csv(tmp_path / "n.csv", HEADER, rows, meta=["car: M1", "speed_kmh: 80"])
    assert "column 'bogie_lead', row 13: expected a number, found 'ERR'" in message(path)


def test_non_numeric_semicolon_csv_cell(tmp_path):
    rows = rows_of(signals())
    rows[0][1] = "1.234,5"
    path = write_csv(tmp_path / "n.csv", HEADER, rows, sep=";", decimal=",")
    assert "column 'carbody_lead', row 2: expected a number, found '1.234,5'" in message(path)


def test_non_numeric_workbook_cell_names_sheet_row_and_column(tmp_path):
    rows = rows_of(signals())
    rows[4][4] = "#N/A!"  # 5th data row below the header in row 1 -> Excel row 6
    path = write_xlsx(tmp_path / "n.xlsx", HEADER, rows)
    text = message(path)
    assert "sheet 'data': column 'axlebox_lead', row 6: expected a number, found '#N/A!'" in text


@pytest.mark.parametrize("text", ["n/a", "NA", "NaN", "nan", "null", "None", "-", "abc", "1_0"])
@pytest.mark.parametrize("write", [write_csv, write_xlsx], ids=["csv", "xlsx"])
def test_a_text_for_a_missing_value_is_no_number(tmp_path, write, text):
    """Only an empty cell is a missing value (README): a text is refused however it reads."""
    rows = rows_of(signals())
    rows[100][2] = text
    path = write(tmp_path / f"n{'.csv' if write is write_csv else '.xlsx'}", HEADER, rows)
    assert f"column 'carbody_trail', row 102: expected a number, found {text!r}" in message(path)


def test_a_nan_text_in_the_time_column_is_no_number(tmp_path):
    rows = rows_of(signals())
    rows[7][0] = "NaN"
    path = write_csv(tmp_path / "t.csv", HEADER, rows)
    assert "column 'time', row 9: expected a number, found 'NaN'" in message(path)


def test_ragged_csv_row_names_the_line(tmp_path):
    rows = rows_of(signals())
    rows[3].append(1.0)
    path = write_csv(tmp_path / "r.csv", HEADER, rows)
    assert "line 5 has 6 fields, expected 5" in message(path)


def test_gap_longer_than_allowed(tmp_path):
    rows = rows_of(signals())
    for r in rows[300:304]:
        r[2] = ""
    path = write_csv(tmp_path / "g.csv", HEADER, rows)
    text = message(path, LoadSettings(min_duration_s=10.0, max_gap_s=0.05))
    assert "column 'carbody_trail', rows 302–305: gap of 4 empty cells (0.08 s)" in text
    assert "gaps up to 0.05 s are interpolated" in text


def test_gap_at_the_start_cannot_be_interpolated(tmp_path):
    rows = rows_of(signals())
    rows[0][1] = ""
    path = write_csv(tmp_path / "g.csv", HEADER, rows)
    text = message(path, LoadSettings(min_duration_s=10.0, max_gap_s=1.0))
    assert "column 'carbody_lead', row 2: empty cells at the start or end" in text


def test_time_not_increasing(tmp_path):
    rows = rows_of(signals())
    rows[50][0] = rows[49][0]
    path = write_csv(tmp_path / "t.csv", HEADER, rows)
    assert "column 'time', row 52: time 0.98 s does not increase" in message(path)


def test_irregular_time_step(tmp_path):
    rows = rows_of(signals())
    rows[500][0] += 0.003  # 15 % of the 0.02 s step
    path = write_xlsx(tmp_path / "t.xlsx", HEADER, rows)
    assert "column 'time', row 502: irregular time step 0.023 s" in message(path)


def test_missing_time_without_sample_rate(tmp_path):
    path = write_csv(tmp_path / "t.csv", list(NAMES), signals().tolist())
    assert "no column 'time' (time, s; or give sample_rate_hz in the metadata)" in message(path)


def test_time_column_disagrees_with_metadata_rate(tmp_path):
    path = write_csv(tmp_path / "t.csv", HEADER, rows_of(signals()), meta=["sample_rate_hz: 100"])
    assert "time column gives 50 Hz but metadata sample_rate_hz is 100 Hz" in message(path)


def test_sample_rate_too_low_for_the_band(tmp_path):
    data = signals(n=400, fs=10.0)
    path = write_csv(tmp_path / "f.csv", HEADER, rows_of(data, fs=10.0))
    text = message(path)
    assert "sample rate 10 Hz is too low for the band up to 3 Hz; at least 12 Hz" in text


def test_a_rate_exactly_at_the_bound_from_time_stamps_is_enough(tmp_path):
    from damper_report.recording.load import load_recording

    fs = 12.0                           # 4 × the band's 3 Hz, time written to 10 digits as
    data = signals(n=int(150 * fs), fs=fs)   # a logger does: the rate reads 11.9999999… Hz
    rows = [[float(f"{t:.10g}"), *rest] for t, *rest in rows_of(data, fs=fs)]
    path = write_csv(tmp_path / "e.csv", HEADER, rows)
    assert load_recording(path).fs_hz == pytest.approx(fs)


def test_record_too_short_says_both_lengths(tmp_path):
    path = write_csv(tmp_path / "s.csv", HEADER, rows_of(signals()))
    assert "record is 20.0 s long; at least 120 s is needed" in message(path, LoadSettings())


def test_flat_channel(tmp_path):
    data = signals()
    data[:, 2] = 0.01
    path = write_csv(tmp_path / "flat.csv", HEADER, rows_of(data))
    assert "column 'bogie_lead' is flat" in message(path)


def test_clipped_channel(tmp_path):
    data = signals()
    data[:, 0] = np.clip(data[:, 0], None, 0.4)  # the 0.3+0.2 sine peaks sit at the rail
    path = write_csv(tmp_path / "clip.csv", HEADER, rows_of(data))
    assert "column 'carbody_lead' is clipped" in message(path)


def test_unknown_unit_in_header(tmp_path):
    path = write_csv(tmp_path / "u.csv", ["time", "carbody_lead [mm/s]", *NAMES[1:]],
                     rows_of(signals()))
    assert "column 'carbody_lead': unknown unit 'mm/s'; expected m/s2 or g" in message(path)


def test_bad_metadata_number_names_the_key(tmp_path):
    path = write_xlsx(tmp_path / "m.xlsx", HEADER, rows_of(signals()),
                      meta=[("speed_kmh", "fast")])
    assert "sheet 'meta': metadata 'speed_kmh' is 'fast'; expected a number" in message(path)


def test_clean_fixture_loads(tmp_path):
    """The fixtures above fail only through what each test broke."""
    path = write_csv(tmp_path / "ok.csv", HEADER, rows_of(signals()))
    assert load_recording(path, SHORT).fs_hz == pytest.approx(FS_HZ)


def test_workbook_with_a_broken_sheet(tmp_path):
    import zipfile

    good = write_xlsx(tmp_path / "good.xlsx", HEADER, rows_of(signals()))
    path = tmp_path / "broken.xlsx"
    with zipfile.ZipFile(good) as src, zipfile.ZipFile(path, "w") as dst:
        for item in src.infolist():
            payload = src.read(item.filename)
            if item.filename == "xl/worksheets/sheet1.xml":
                payload = payload[: len(payload) // 2]
            dst.writestr(item, payload)
    assert "not a valid .xlsx workbook (file is corrupt)" in message(path)


def test_a_folder_is_not_a_recording(tmp_path):
    with pytest.raises(InputError, match="is a folder; expected a recording .* fleet"):
        load_recording(tmp_path)
