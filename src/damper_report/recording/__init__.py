"""A recorded trip: signals, sample rate and trip metadata; loading, checking and saving of
recordings (``.csv``, ``.xlsx`` and the data-acquisition formats of ``daq``: every suffix of
``filetypes.RECORDING_SUFFIXES``).

CSV and workbook layout (what :func:`load_recording` reads and :func:`save_recording` writes):

- a header row of column names, optionally with a unit suffix (``carbody_lead [g]``,
  ``bogie_lead (m/s2)``, ``time [s]``), then one row per sample;
- a ``time`` column (s), or the sample rate in the metadata (``sample_rate_hz`` or ``fs``);
- metadata as ``# key: value`` lines at the top of a CSV, or a ``meta`` sheet (key, value) in a
  workbook; the data sheet is the first one not called ``meta``;
- CSV with ``,`` separator and ``.`` decimals, or ``;`` separator and ``,`` decimals (detected).

Reading is bounded whatever a file claims: a CSV is streamed in blocks into float32 arrays
allocated once from its line count (``csvfile``, ``cells``); a workbook's sizes are checked
before any sheet is loaded (``xlsxguard``).
"""

from __future__ import annotations

from .load import load_recording, with_channel_overrides
from .save import save_recording
from .values import (
    DEFAULT_CHANNELS, G_MS2, TIME_STEP_TOLERANCE, ChannelSpec, LoadSettings, Recording,
    TripMeta,
)

__all__ = [
    "DEFAULT_CHANNELS", "G_MS2", "TIME_STEP_TOLERANCE", "ChannelSpec", "LoadSettings",
    "Recording", "TripMeta", "load_recording", "save_recording", "with_channel_overrides",
]
