"""The speed channel: a speed column in km/h or m/s by its unit label, a distance column
differentiated, mapped like the other channels; bad speed data is one line."""

from __future__ import annotations

import numpy as np
import pytest

from damper_report.errors import InputError
from damper_report.recording import load_recording, with_channel_overrides
from damper_report.recording.speed import DISTANCE_WINDOW_S, from_distance
from recording_fixtures import FS_HZ, N_SAMPLES, NAMES, SHORT, rows_of, signals, write_csv, write_xlsx

HEADER = ["time", *NAMES]
T = np.arange(N_SAMPLES) / FS_HZ
SPEED_KMH = 30 + 20 * np.sin(2 * np.pi * T / T[-1])


def _with(column: list[float], name: str, tmp_path, suffix=".csv"):
    rows = [row + [v if isinstance(v, str) else float(v)]
            for row, v in zip(rows_of(signals()), column)]
    path = tmp_path / f"trip{suffix}"
    write = write_csv if suffix == ".csv" else write_xlsx
    write(path, [*HEADER, name], rows)
    return path


@pytest.mark.parametrize(("label", "factor"), [("speed", 1.0), ("speed [km/h]", 1.0),
                                               ("Speed (m/s)", 1 / 3.6), ("speed [kph]", 1.0)])
def test_speed_column_by_its_unit_label(tmp_path, label, factor):
    rec = load_recording(_with(list(SPEED_KMH * factor), label, tmp_path), SHORT)
    assert rec.channels == NAMES and rec.data.shape == (N_SAMPLES, 4)
    np.testing.assert_allclose(rec.speed_kmh, SPEED_KMH, rtol=1e-6)


def test_speed_from_a_workbook(tmp_path):
    rec = load_recording(_with(list(SPEED_KMH), "speed [km/h]", tmp_path, ".xlsx"), SHORT)
    np.testing.assert_allclose(rec.speed_kmh, SPEED_KMH, rtol=1e-6)


def test_no_speed_column_is_no_speed(tmp_path):
    path = write_csv(tmp_path / "t.csv", HEADER, rows_of(signals()))
    assert load_recording(path, SHORT).speed_kmh is None


def test_an_odometer_mapped_like_a_channel_is_differentiated(tmp_path):
    distance_km = np.cumsum(SPEED_KMH) / FS_HZ / 3600
    distance_km = np.round(distance_km, 5)                 # an odometer counting in cm
    path = _with(list(distance_km), "odo [km]", tmp_path)
    rec = load_recording(path, with_channel_overrides(SHORT, ["distance=odo"]))
    inner = slice(50, -50)
    np.testing.assert_allclose(rec.speed_kmh[inner], SPEED_KMH[inner], atol=0.2)
    assert rec.channels == NAMES


def test_a_mapped_speed_column_is_read_and_a_missing_one_refused(tmp_path):
    path = _with(list(SPEED_KMH), "v_train [km/h]", tmp_path)
    rec = load_recording(path, with_channel_overrides(SHORT, ["speed=v_train"]))
    np.testing.assert_allclose(rec.speed_kmh, SPEED_KMH, rtol=1e-6)
    with pytest.raises(InputError, match=r"no column 'v_kmh' \(vehicle speed"):
        load_recording(path, with_channel_overrides(SHORT, ["speed=v_kmh"]))


def test_every_numeric_column_leaves_the_speed_out(tmp_path):
    from dataclasses import replace

    path = _with(list(SPEED_KMH), "v [km/h]", tmp_path)
    for mapped in ("speed=v", "speed=v [km/h]"):          # named with its unit or without
        rec = load_recording(path, with_channel_overrides(replace(SHORT, all_channels=True),
                                                          [mapped]))
        assert rec.channels == NAMES and rec.speed_kmh is not None


def test_direction_of_travel_is_dropped(tmp_path):
    rec = load_recording(_with(list(-SPEED_KMH), "speed [km/h]", tmp_path), SHORT)
    np.testing.assert_allclose(rec.speed_kmh, SPEED_KMH, rtol=1e-6)


@pytest.mark.parametrize(("label", "values", "message"), [
    ("speed [mph]", list(SPEED_KMH), r"trip.csv: column 'speed': unknown speed unit 'mph'; "
                                      r"expected km/h or m/s"),
    ("odo [miles]", list(SPEED_KMH), r"column 'odo': unknown distance unit 'miles'; expected m "
                                     r"or km"),
    ("speed [m/s]", list(SPEED_KMH * 10), r"column 'speed', row \d+: speed \d+\.\d km/h is "
                                           r"beyond the plausible 500 km/h"),
    ("speed", [*SPEED_KMH[:300], *[""] * 40, *SPEED_KMH[340:]],
     r"column 'speed', rows 302–341: gap of 40 empty cells \(0.8 s\)"),
    ("speed", [*SPEED_KMH[:300], "inf", *SPEED_KMH[301:]],
     r"column 'speed', row 302: expected a finite number, found 'inf'"),
    ("speed", [*SPEED_KMH[:300], "fast", *SPEED_KMH[301:]],
     r"column 'speed', row 302: expected a number, found 'fast'"),
])
def test_bad_speed_data_is_one_line(tmp_path, label, values, message):
    settings = with_channel_overrides(SHORT, ["distance=odo"]) if "odo" in label else SHORT
    with pytest.raises(InputError, match=message):
        load_recording(_with(values, label, tmp_path), settings)


def test_speed_from_distance_is_the_centred_difference():
    # accelerating: a centred difference is exact, a one-sided one is off by a·h/fs
    t = np.arange(500) / 100.0
    v = from_distance(12.5 * t + 0.5 * 0.8 * t**2, 100.0) / 3.6   # 12.5 m/s + 0.8 m/s²
    h = int(round(DISTANCE_WINDOW_S * 100.0 / 2))
    np.testing.assert_allclose(v[h:-h], 12.5 + 0.8 * t[h:-h], rtol=1e-9)
    assert (v[:h] == v[h]).all() and (v[-h:] == v[-h - 1]).all()      # the ends held
