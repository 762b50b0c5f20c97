"""Loading and saving recordings: round trips, CSV conventions, units, metadata, channel maps."""

from __future__ import annotations

import datetime as dt
import re
import zipfile

import numpy as np
import pytest
from recording_fixtures import (
    FS_HZ, NAMES, ROLES, SHORT, recording, rows_of, signals, write_csv, write_xlsx,
)

from damper_report.errors import InputError
from damper_report.recording import (
    G_MS2, ChannelSpec, LoadSettings, TripMeta, load_recording, save_recording,
    with_channel_overrides,
)

F32 = 2.0**-23
"""Relative rounding of one float32 value: signals are stored as float32."""
META = TripMeta(
    vehicle="MAN-12", car="M1", datetime="2024-05-01T10:30:00", speed_kmh=80.0, load="AW0",
    section="Niquía–Bello", direction="south",
    extra=(("hypothesis", "leading two"), ("epsilon", "0.4"), ("damper_states", "0.4,0.4,1,1")),
)


@pytest.mark.parametrize("suffix", [".csv", ".xlsx"])
def test_round_trip_keeps_signals_rate_channels_and_metadata(tmp_path, suffix):
    original = recording(META)
    path = tmp_path / f"trip{suffix}"
    save_recording(original, path)
    loaded = load_recording(path, SHORT)
    np.testing.assert_allclose(loaded.data, original.data, rtol=F32 + 1e-9, atol=0)  # float32
    assert loaded.fs_hz == FS_HZ
    assert loaded.channels == NAMES and loaded.roles == ROLES
    assert loaded.meta == TripMeta(**{**META.__dict__, "source": str(path)})


def test_saved_workbook_is_byte_reproducible(tmp_path):
    a, b = tmp_path / "a.xlsx", tmp_path / "b.xlsx"
    save_recording(recording(META), a)
    save_recording(recording(META), b)
    assert a.read_bytes() == b.read_bytes()
    with zipfile.ZipFile(a) as z:
        assert {info.date_time for info in z.infolist()} == {(2000, 1, 1, 0, 0, 0)}
        core = z.read("docProps/core.xml").decode()
    assert core.count("2000-01-01T00:00:00Z") == 2  # created and modified
    with zipfile.ZipFile(a) as z:
        assert set(z.namelist()) >= {"xl/worksheets/sheet1.xml", "xl/worksheets/sheet2.xml"}


def test_csv_digits_trade_precision_for_size(tmp_path):
    original = recording()
    save_recording(original, tmp_path / "full.csv")
    save_recording(original, tmp_path / "small.csv", digits=7)
    small = load_recording(tmp_path / "small.csv", SHORT)
    np.testing.assert_allclose(small.data, original.data, rtol=5e-7 + F32, atol=1e-12)
    assert (tmp_path / "small.csv").stat().st_size < 0.85 * (tmp_path / "full.csv").stat().st_size


def test_semicolon_csv_with_decimal_commas(tmp_path):
    data = signals()
    path = write_csv(tmp_path / "es.csv", ["time", *NAMES], rows_of(data), sep=";", decimal=",")
    assert "0,02;" in path.read_text()
    loaded = load_recording(path, SHORT)
    np.testing.assert_array_equal(loaded.data, data.astype(np.float32))
    assert loaded.fs_hz == pytest.approx(FS_HZ, rel=1e-12)


def test_units_g_from_metadata_and_from_header_suffix(tmp_path):
    data = signals()
    header = ["time [s]", "carbody_lead [g]", "carbody_trail", "bogie_lead (m/s2)",
              "axlebox_lead (m/s²)"]
    path = write_csv(tmp_path / "g.csv", header, rows_of(data), meta=["units: g"])
    loaded = load_recording(path, SHORT)
    np.testing.assert_allclose(loaded.data[:, :2], data[:, :2] * G_MS2, rtol=2 * F32)
    np.testing.assert_array_equal(loaded.data[:, 2:], data[:, 2:].astype(np.float32))
    assert loaded.channels == NAMES


def test_units_g_from_settings_when_file_is_silent(tmp_path):
    data = signals()
    path = write_csv(tmp_path / "g.csv", ["time", *NAMES], rows_of(data))
    loaded = load_recording(path, LoadSettings(min_duration_s=10.0, units="g"))
    np.testing.assert_allclose(loaded.data, data * G_MS2, rtol=2 * F32)


def test_sample_rate_from_metadata_without_time_column(tmp_path):
    data = signals()
    path = write_csv(tmp_path / "fs.csv", list(NAMES), data.tolist(), meta=["fs: 50"])
    loaded = load_recording(path, SHORT)
    assert loaded.fs_hz == 50.0
    assert loaded.duration_s == pytest.approx(data.shape[0] / 50.0)


def test_csv_metadata_keys_aliases_and_extra_in_order(tmp_path):
    meta = ["exported by logger v2", "Vehicle: MAN-07", "date: 2024-05-01", "time: 10:30:00",
            "speed: 79,5", "track section: Poblado", "epsilon: 0.3", "seed: 11", "car: R2"]
    path = write_csv(tmp_path / "m.csv", ["time", *NAMES], rows_of(signals()), meta=meta)
    m = load_recording(path, SHORT).meta
    assert (m.vehicle, m.car, m.datetime, m.speed_kmh, m.section) == (
        "MAN-07", "R2", "2024-05-01T10:30:00", 79.5, "Poblado")
    assert m.extra == (("epsilon", "0.3"), ("seed", "11"))
    assert m.get("seed") == "11" and m.source == str(path)


def test_workbook_meta_sheet_with_excel_dates_and_numbers(tmp_path):
    meta = [("vehicle", "MAN-03"), ("date", dt.datetime(2024, 6, 2)), ("time", dt.time(7, 5)),
            ("speed_kmh", 80), ("sample_rate_hz", 50), ("direction", "north"), ("epsilon", 1.0),
            ("note", "wet rail")]
    path = write_xlsx(tmp_path / "m.xlsx", ["time", *NAMES], rows_of(signals()), meta=meta)
    loaded = load_recording(path, SHORT)
    m = loaded.meta
    assert (m.vehicle, m.datetime, m.speed_kmh, m.direction) == (
        "MAN-03", "2024-06-02T07:05:00", 80.0, "north")
    assert m.extra == (("epsilon", "1"), ("note", "wet rail"))
    assert loaded.fs_hz == 50.0


def test_workbook_data_sheet_is_first_non_meta_or_named(tmp_path):
    import openpyxl

    data = signals()
    book = openpyxl.Workbook()
    book.active.title = "meta"
    book.active.append(["vehicle", "X"])
    for name, scale in (("run1", 1.0), ("run2", 2.0)):
        sheet = book.create_sheet(name)
        sheet.append(["time", *NAMES])
        for row in rows_of(data * scale):
            sheet.append(row)
    path = tmp_path / "two.xlsx"
    book.save(path)
    # openpyxl writes 16 significant digits
    np.testing.assert_array_equal(load_recording(path, SHORT).data, data.astype(np.float32))
    np.testing.assert_array_equal(load_recording(path, SHORT, sheet="run2").data,
                                  (2 * data).astype(np.float32))
    assert load_recording(path, SHORT).meta.vehicle == "X"


@pytest.mark.parametrize("unit", ["", " [m/s2]"])
def test_channel_overrides_map_file_columns_to_canonical_names(tmp_path, unit):
    # an override may name the column with its unit as the file lists it, or without it
    data = signals()
    header = ["t" + (" [s]" if unit else ""), *(f"{c}{unit}" for c in
                                                ("AccFront", "AccRear", "Acc3", "Acc4"))]
    path = write_csv(tmp_path / "raw.csv", header, rows_of(data))
    settings = with_channel_overrides(
        SHORT, [f"time={header[0]}", f"carbody=AccFront{unit}", "carbody=AccRear",
                f"bogie=Acc3{unit}", f"axlebox_lead=Acc4{unit}"])
    loaded = load_recording(path, settings)
    assert loaded.channels == NAMES and loaded.roles == ROLES
    np.testing.assert_array_equal(loaded.data, data.astype(np.float32))


def test_override_of_an_optional_channel_makes_it_required():
    settings = with_channel_overrides(LoadSettings(), ["carbody_trail=AccRear"])
    spec = settings.channels[1]
    assert (spec.name, spec.column, spec.required) == ("carbody_trail", "AccRear", True)
    assert settings.channels[0] == ChannelSpec("carbody_lead", "carbody")


@pytest.mark.parametrize(
    ("item", "expected"),
    [
        ("wheel=Acc9", "unknown key 'wheel'; valid keys: carbody_lead, carbody_trail, bogie_lead,"
                       " axlebox_lead, speed, distance, carbody, bogie, axlebox, time"),
        ("bogie", "expected KEY=COLUMN"),
        ("bogie=", "expected KEY=COLUMN"),
    ],
)
def test_bad_channel_override_names_valid_keys(item, expected):
    with pytest.raises(InputError, match=expected):
        with_channel_overrides(LoadSettings(), [item])


def test_role_named_more_often_than_it_has_channels():
    with pytest.raises(InputError, match=r"every channel of role 'bogie' \(bogie_lead\) is mapped"):
        with_channel_overrides(LoadSettings(), ["bogie=A", "bogie=B"])


def test_role_skips_a_channel_mapped_by_name():
    settings = with_channel_overrides(LoadSettings(), ["carbody_lead=F", "carbody=R"])
    assert [(c.name, c.column) for c in settings.channels[:2]] == [
        ("carbody_lead", "F"), ("carbody_trail", "R")]


@pytest.mark.parametrize(("items", "expected"), [
    (["time=t", "time=T"], "--channel 'time=T': the time is mapped already by 'time=t'"),
    (["bogie_lead=A", "bogie_lead=B"], "--channel 'bogie_lead=B': channel bogie_lead is mapped "
                                       "already by 'bogie_lead=A'"),
    (["carbody=F", "carbody_lead=R"], "channel carbody_lead is mapped already by 'carbody=F'"),
])
def test_a_channel_mapped_twice_is_refused_not_taken_last(items, expected):
    with pytest.raises(InputError, match=re.escape(expected)):
        with_channel_overrides(LoadSettings(), items)


@pytest.mark.parametrize(("items", "expected"), [
    (["carbody_trail=carbody_lead"], "channel carbody_lead and channel carbody_trail would both "
                                     "read column 'carbody_lead'"),
    (["carbody=A", "carbody=a [g]"], "channel carbody_lead and channel carbody_trail"),
    (["time=speed"], "time and channel speed would both read column 'speed'"),
    (["bogie=time"], "time and channel bogie_lead"),
])
def test_two_channels_mapped_to_one_column_are_refused(items, expected):
    with pytest.raises(InputError, match=rf"^--channel: {re.escape(expected)}.*its own$"):
        with_channel_overrides(LoadSettings(), items)


def test_optional_channel_absent_is_skipped(tmp_path):
    data = signals(channels=3)
    names = ["carbody_lead", "bogie_lead", "axlebox_lead"]
    loaded = load_recording(write_csv(tmp_path / "3.csv", ["time", *names], rows_of(data)), SHORT)
    assert loaded.channels == tuple(names)
    assert loaded.by_role("carbody") == [0]


def test_all_channels_takes_every_numeric_column_with_file_names(tmp_path):
    data = signals(channels=3)
    rows = [[*r, "ok"] for r in rows_of(data)]
    path = write_csv(tmp_path / "all.csv", ["time", "A1", "B2 [g]", "C3", "comment"], rows)
    loaded = load_recording(path, LoadSettings(all_channels=True, min_duration_s=10.0))
    assert loaded.channels == ("A1", "B2", "C3") and loaded.roles == (None, None, None)
    np.testing.assert_allclose(loaded.data[:, 1], data[:, 1] * G_MS2, rtol=2 * F32)


def test_general_oma_reads_any_quantity_without_railway_limits(tmp_path):
    from damper_report.analysis import load_trip
    from damper_report.assessment.ruleset import load_rules

    data = signals(n=600, channels=2) * 1e5                    # 12 s at 50 Hz, in mm, large
    path = write_csv(tmp_path / "mm.csv", ["time", "x1 [mm]", "x2 [mm]"], rows_of(data))
    loaded = load_trip(path, load_rules(), all_channels=True, band_hz=(5.0, 20.0))
    assert loaded.channels == ("x1", "x2")                     # 12 s, 20 Hz of 25: still read
    np.testing.assert_allclose(loaded.data, data, rtol=2 * F32)  # as in the file


def test_general_oma_maps_only_the_time_and_the_motion(tmp_path):
    # every column is read under its own name: a signal channel's mapping would do nothing
    from damper_report.analysis import load_trip
    from damper_report.assessment.ruleset import load_rules

    data = signals(channels=2)
    path = write_csv(tmp_path / "g.csv", ["t", "A", "B"], rows_of(data))
    for item in ("carbody_lead=A", "bogie=B"):
        with pytest.raises(InputError, match=rf"^--channel '{item}': every numeric column is "
                           "read under its own name"):
            load_trip(path, load_rules(), channel_overrides=[item], all_channels=True)
    loaded = load_trip(path, load_rules(), channel_overrides=["time=t"], all_channels=True)
    assert loaded.channels == ("A", "B")


def test_general_oma_leaves_out_a_constant_column_with_a_note(tmp_path):
    data = signals(channels=2)
    rows = [[*r, 0.5] for r in rows_of(data)]                  # a dead sensor reading 0.5
    path = write_csv(tmp_path / "dead.csv", ["time", "A", "B", "dead"], rows)
    general = LoadSettings(all_channels=True, min_duration_s=10.0, drop_constant=True)
    loaded = load_recording(path, general)
    assert loaded.channels == ("A", "B") and loaded.data.shape[1] == 2
    assert loaded.notes == ("column 'dead' is constant (every sample the same): left out",)
    only = write_csv(tmp_path / "only.csv", ["time", "dead"], [[r[0], 0.0] for r in rows])
    with pytest.raises(InputError, match="every signal column is constant"):
        load_recording(only, general)
    # a rule file taking every column (all_channels) still refuses a dead sensor
    with pytest.raises(InputError, match="column 'dead' is"):
        load_recording(path, LoadSettings(all_channels=True, min_duration_s=10.0))


def test_short_gaps_are_interpolated_linearly(tmp_path):
    data = signals()
    rows = rows_of(data)
    rows[100][2] = ""  # carbody_trail, one sample
    rows[200][3] = rows[201][3] = ""  # bogie_lead, two samples = 0.04 s
    path = write_csv(tmp_path / "gap.csv", ["time", *NAMES], rows)
    loaded = load_recording(path, LoadSettings(min_duration_s=10.0, max_gap_s=0.05))
    assert loaded.data[100, 1] == pytest.approx((data[99, 1] + data[101, 1]) / 2, rel=4 * F32)
    b = data[:, 2]
    assert loaded.data[200:202, 2] == pytest.approx(
        [b[199] + (b[202] - b[199]) / 3, b[199] + 2 * (b[202] - b[199]) / 3], rel=4 * F32)
    np.testing.assert_array_equal(np.delete(loaded.data, [100, 200, 201], 0),
                                  np.delete(data, [100, 200, 201], 0).astype(np.float32))
    assert loaded.notes == ("column 'carbody_trail': 1 empty cell interpolated linearly (row 102)",
                            "column 'bogie_lead': 2 empty cells interpolated linearly (the first "
                            "at row 202)")
    assert load_recording(write_csv(tmp_path / "full.csv", ["time", *NAMES], rows_of(data)),
                          LoadSettings(min_duration_s=10.0)).notes == ()
