"""Recordings from data-acquisition formats (MDF4, TDMS, Parquet): the same recording as the
CSV, metadata from the file's own properties, a slower speed channel interpolated, and one
line for every file that cannot be used."""

from __future__ import annotations

import re
import sys

import numpy as np
import pytest

from damper_report.errors import InputError
from damper_report.recording import Recording, TripMeta, load_recording, save_recording
from recording_fixtures import FS_HZ, N_SAMPLES, NAMES, ROLES, SHORT, signals

META = TripMeta(vehicle="MAN-A", car="12", datetime="2026-11-05T08:30:00", load="AW0",
                extra=(("seed", "7"),))


@pytest.fixture(scope="module")
def csv_recording(tmp_path_factory):
    """A recording with a speed channel, as read back from a CSV of float32 exact digits."""
    speed = (40 + 10 * np.sin(np.arange(N_SAMPLES) / 100)).astype(np.float32)
    rec = Recording(NAMES, ROLES, signals().astype(np.float32), FS_HZ, META, speed)
    path = tmp_path_factory.mktemp("daq") / "trip.csv"
    save_recording(rec, path, digits=9)
    return load_recording(path, SHORT)


@pytest.mark.parametrize("suffix", [".mf4", ".tdms", ".parquet"])
def test_a_daq_file_reads_as_the_same_recording_as_the_csv(tmp_path, csv_recording, suffix):
    path = tmp_path / f"trip{suffix}"
    save_recording(csv_recording, path)
    rec = load_recording(path, SHORT)
    assert rec.channels == NAMES and rec.roles == ROLES and rec.fs_hz == FS_HZ
    np.testing.assert_array_equal(rec.data, csv_recording.data)
    np.testing.assert_array_equal(rec.speed_kmh, csv_recording.speed_kmh)
    for key in ("vehicle", "car", "datetime", "load", "extra"):
        assert getattr(rec.meta, key) == getattr(csv_recording.meta, key), key


def _mdf(path, groups, comment=None):
    from asammdf import MDF, Signal

    mdf = MDF(version="4.10")
    for signals_of_group in groups:
        mdf.append([Signal(x, t, name=n, unit=u) for n, u, t, x in signals_of_group])
    if comment is not None:
        mdf.header.comment = comment
    import io

    buffer = io.BytesIO()
    mdf.save(buffer)
    path.write_bytes(buffer.getvalue())
    return path


def test_an_mdf4_speed_from_the_train_bus_is_interpolated_onto_the_signals(tmp_path):
    t = np.arange(N_SAMPLES) / FS_HZ
    bus = np.arange(0, t[-1] + 0.1, 0.1)
    acc = [(n, "m/s^2", t, x.astype(np.float32)) for n, x in zip(NAMES, signals().T)]
    path = _mdf(tmp_path / "bus.mf4", [acc, [("speed", "m/s", bus, 10 + bus)]],
                '<HDcomment><TX>x</TX><common_properties><e name="vehicle">MAN-A</e>'
                '<e name="car">7</e></common_properties></HDcomment>')
    rec = load_recording(path, SHORT)
    np.testing.assert_allclose(rec.speed_kmh, 3.6 * (10 + t), rtol=1e-6)
    assert (rec.meta.vehicle, rec.meta.car) == ("MAN-A", "7")
    from asammdf import MDF

    start = MDF(path).header.start_time.replace(tzinfo=None)   # no date in the comment
    assert rec.meta.datetime == start.isoformat(timespec="seconds")


def test_mdf4_signals_on_two_time_bases_are_refused(tmp_path):
    t = np.arange(N_SAMPLES) / FS_HZ
    x = signals()
    path = _mdf(tmp_path / "two.mf4", [
        [(n, "m/s^2", t, x[:, j]) for j, n in enumerate(NAMES[:3])],
        [(NAMES[3], "m/s^2", t[::2], x[::2, 3])]])
    with pytest.raises(InputError, match=r"two.mf4: channel 'axlebox_lead' is on another time "
                                         r"base than 'carbody_lead'"):
        load_recording(path, SHORT)


def test_an_mdf4_without_the_named_channel_is_one_line(tmp_path):
    t = np.arange(N_SAMPLES) / FS_HZ
    path = _mdf(tmp_path / "few.mf4",
                [[(n, "m/s^2", t, x) for n, x in zip(NAMES[:2], signals().T)]])
    with pytest.raises(InputError) as err:
        load_recording(path, SHORT)
    assert str(err.value) == (f"{path}: no column 'bogie_lead' (channel bogie_lead, bogie); "
                              "columns found: 'time [s]', 'carbody_lead [m/s^2]', "
                              "'carbody_trail [m/s^2]'; give --channel bogie_lead=COLUMN "
                              "to read it from one of them")


@pytest.mark.parametrize(("suffix", "kind"), [(".mf4", "MDF4"), (".tdms", "TDMS"),
                                              (".parquet", "Parquet")])
def test_a_corrupt_daq_file_is_one_line(tmp_path, suffix, kind):
    path = tmp_path / f"bad{suffix}"
    path.write_bytes(b"not a data file at all" * 10)
    with pytest.raises(InputError, match=f"bad{suffix}: not a valid {kind} file"):
        load_recording(path, SHORT)


@pytest.mark.parametrize(("suffix", "module", "install"), [
    (".mf4", "asammdf", 'pip install "damper-report[mdf]"'),
    (".tdms", "nptdms", 'pip install "damper-report[tdms]"')])
def test_a_missing_extra_says_what_to_install(tmp_path, monkeypatch, suffix, module, install):
    path = tmp_path / f"trip{suffix}"
    path.write_bytes(b"x")
    monkeypatch.setitem(sys.modules, module, None)        # import fails as when not installed
    with pytest.raises(InputError) as err:
        load_recording(path, SHORT)
    assert str(err.value).endswith(install) and "\n" not in str(err.value)
    with pytest.raises(InputError, match="writing .* needs .*" + re.escape(install)):
        save_recording(Recording(NAMES, ROLES, signals(), FS_HZ), path)


def test_a_tdms_channel_without_a_sample_rate_is_one_line(tmp_path):
    from nptdms import ChannelObject, TdmsWriter

    path = tmp_path / "raw.tdms"
    with TdmsWriter(str(path)) as writer:
        writer.write_segment([ChannelObject("g", n, x) for n, x in zip(NAMES, signals().T)])
    with pytest.raises(InputError, match="raw.tdms: channel 'carbody_lead' has no waveform time "
                                         "step"):
        load_recording(path, SHORT)


def test_the_fleet_finds_daq_recordings(tmp_path):
    from damper_report.fleet.discovery import find_trips

    for name in ("a.mf4", "b.TDMS", "c.parquet", "d.csv", "e.txt", ".f.parquet"):
        (tmp_path / name).write_bytes(b"")
    assert [p.name for p in find_trips(tmp_path)] == ["a.mf4", "b.TDMS", "c.parquet", "d.csv"]


@pytest.mark.parametrize("text", ["abc", "NaN"])
def test_a_parquet_text_cell_that_is_no_number_is_named_as_in_a_csv(tmp_path, text):
    import pyarrow as pa
    import pyarrow.parquet as pq

    x = signals()
    cells = [repr(float(v)) for v in x[:, 1]]
    cells[41] = text                                        # a text spelling NaN is no number
    table = pa.table({"time": np.arange(N_SAMPLES) / FS_HZ, NAMES[0]: x[:, 0],
                      NAMES[1]: pa.array(cells), NAMES[2]: x[:, 2], NAMES[3]: x[:, 3]})
    pq.write_table(table, tmp_path / "text.parquet")
    with pytest.raises(InputError, match=rf"column '{NAMES[1]}', row 42: expected a number, "
                                         rf"found '{text}'"):
        load_recording(tmp_path / "text.parquet", SHORT)
