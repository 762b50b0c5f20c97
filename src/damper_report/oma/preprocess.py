"""Detrend, anti-alias and decimate the record to the band of interest."""

from __future__ import annotations

import numpy as np
from scipy import signal


def decimation_factor(fs_hz: float, high_hz: float, oversampling: float) -> int:
    """Integer factor bringing ``fs_hz`` down to about ``oversampling`` × ``high_hz`` (never
    below it), at least 1."""
    return max(1, int(fs_hz // (oversampling * high_hz)))


def preprocess(data: np.ndarray, fs_hz: float, high_hz: float,
               oversampling: float, decimate: bool = True) -> tuple[np.ndarray, float]:
    """Remove each channel's linear trend, then low-pass with a zero-phase FIR (Kaiser window,
    polyphase) and keep every q-th sample. Returns the data and its sample rate (Hz).

    No band-pass: an IIR filter would put its own poles into the impulse responses, while the
    out-of-band content left below the band is rejected later as non-physical poles."""
    x = signal.detrend(np.asarray(data, dtype=float), axis=0, type="linear")
    q = decimation_factor(fs_hz, high_hz, oversampling) if decimate else 1
    if q > 1:
        x = signal.resample_poly(x, 1, q, axis=0)
    return x, fs_hz / q
