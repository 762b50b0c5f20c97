"""Saving a recording as ``.mf4``, ``.tdms`` or ``.parquet`` (the data-acquisition formats
the tool reads), laid out as their readers expect: the signals in m/s² (float32) and the
speed in km/h on one time base, the metadata as the file's own properties."""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np

from ..atomic import atomic_path
from .values import Recording

SPEED = ("speed", "km/h")


def save_daq(recording: Recording, path: Path, meta: list[tuple[str, object]]) -> None:
    """Write ``recording`` with ``meta`` (key, value) to ``path`` by its suffix, atomically."""
    channels = [(n, "m/s^2", recording.data[:, j].astype(np.float32))
                for j, n in enumerate(recording.channels)]
    if recording.speed_kmh is not None:
        channels.append((*SPEED, recording.speed_kmh.astype(np.float32)))
    writer = {".mf4": _mdf, ".tdms": _tdms, ".parquet": _parquet}[path.suffix.lower()]
    with atomic_path(path) as tmp:
        writer(tmp, recording.fs_hz, channels, [(k, str(v)) for k, v in meta])


def _mdf(path: Path, fs_hz: float, channels, meta) -> None:
    from xml.sax.saxutils import escape, quoteattr

    from asammdf import MDF, Signal

    t = np.arange(channels[0][2].size) / fs_hz
    mdf = MDF(version="4.10")
    mdf.append([Signal(x, t, name=n, unit=u) for n, u, x in channels], comment="damper-report")
    props = "".join(f"<e name={quoteattr(k)}>{escape(v)}</e>" for k, v in meta)
    mdf.header.comment = (f"<HDcomment><TX>damper-report recording</TX><common_properties>"
                          f"{props}</common_properties></HDcomment>")
    buffer = io.BytesIO()
    mdf.save(buffer)                   # to a file, asammdf would change a suffix of its own
    path.write_bytes(buffer.getvalue())


def _tdms(path: Path, fs_hz: float, channels, meta) -> None:
    from nptdms import ChannelObject, GroupObject, RootObject, TdmsWriter

    with TdmsWriter(str(path)) as writer:
        writer.write_segment([RootObject(properties=dict(meta)), GroupObject("recording"),
                              *(ChannelObject("recording", n, x, properties={
                                  "unit_string": u, "wf_increment": 1.0 / fs_hz,
                                  "wf_start_offset": 0.0}) for n, u, x in channels)])


def _parquet(path: Path, fs_hz: float, channels, meta) -> None:
    import pyarrow as pa
    import pyarrow.parquet as pq

    t = np.arange(channels[0][2].size) / fs_hz
    fields = [pa.field("time", pa.float64(), metadata={"unit": "s"})]
    fields += [pa.field(n, pa.float32(), metadata={"unit": u}) for n, u, _ in channels]
    schema = pa.schema(fields, metadata=dict(meta))
    table = pa.Table.from_arrays([pa.array(t), *(pa.array(x) for _, _, x in channels)],
                                 schema=schema)
    pq.write_table(table, str(path), row_group_size=1 << 20)
