"""An NI TDMS recording (``.tdms``, through npTDMS, the extra ``damper-report[tdms]``): every
channel of every group as a column (unit from its ``unit_string``, time from its waveform
properties ``wf_start_offset`` and ``wf_increment``, else its sample index at the file's
``sample_rate_hz``), metadata from the file's own properties."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..errors import InputError
from .daq import Channel, channel_table, damaged, missing_extra
from .tables import Table


def read_tdms(path: Path) -> Table:
    """The channels and metadata of a TDMS file, and a reader of its columns."""
    try:
        from nptdms import TdmsFile
    except ImportError:
        raise missing_extra(path) from None
    where = str(path)
    with damaged(where, "TDMS"):
        tdms = TdmsFile.open(str(path))
        meta = tuple((str(k), v if isinstance(v, int | float | str) else str(v), "file property")
                     for k, v in tdms.properties.items() if k != "name")
        channels = [_channel(where, c) for g in tdms.groups() for c in g.channels()]
    return channel_table(where, channels, meta)


def _channel(where: str, c) -> Channel:
    props = c.properties
    try:
        step = float(props.get("wf_increment", 0.0))
        start = float(props.get("wf_start_offset", 0.0))
    except (TypeError, ValueError):
        step, start = 0.0, 0.0
    if not np.isfinite(step) or step <= 0:
        raise InputError(f"{where}: channel '{c.name}' has no waveform time step "
                         "(property wf_increment); expected a channel sampled at a fixed rate")
    length = len(c)
    return Channel(c.name, props.get("unit_string") or None, length, (start, step, length),
                   lambda a, b: np.asarray(c.read_data(a, b - a)),
                   lambda a, b: start + step * np.arange(a, b, dtype=np.float64))
