"""Detrend, anti-alias and decimate the record to the band of interest."""

from __future__ import annotations

import math
from collections.abc import Sequence
from functools import lru_cache

import numpy as np

STOPBAND_DB = 60.0
"""Attenuation of the anti-alias filter where content would fold back into the band (dB)."""


def decimation_factor(fs_hz: float, high_hz: float, oversampling: float) -> int:
    """Integer factor bringing ``fs_hz`` down to about ``oversampling`` × ``high_hz`` (never
    below it), at least 1."""
    return max(1, int(fs_hz // (oversampling * high_hz)))


def detrend(x: np.ndarray) -> np.ndarray:
    """Each column minus its least-squares straight line: one copy, column-major (so that
    the channels are contiguous for the filter)."""
    x = np.array(x, dtype=float, order="F")
    t = np.arange(x.shape[0], dtype=float)
    t -= t.mean()
    for j in range(x.shape[1]):
        x[:, j] -= x[:, j].mean()
        x[:, j] -= t * ((t @ x[:, j]) / (t @ t))
    return x


@lru_cache(maxsize=32)
def anti_alias_fir(q: int, fs_hz: float, high_hz: float) -> np.ndarray:
    """Linear-phase Kaiser FIR for decimation by ``q``: flat up to ``high_hz``, ``STOPBAND_DB``
    down from ``fs/q − high_hz``, the lowest frequency that folds back into the band
    (designed once per rate and band: read-only)."""
    from scipy import signal  # on first use: the settings load without the filter library

    nyquist = fs_hz / 2
    low_edge, stop_edge = high_hz, fs_hz / q - high_hz
    numtaps, beta = signal.kaiserord(STOPBAND_DB, (stop_edge - low_edge) / nyquist)
    numtaps += 1 - numtaps % 2                                   # odd: integer delay
    fir = signal.firwin(numtaps, (low_edge + stop_edge) / 2, window=("kaiser", beta), fs=fs_hz)
    fir.flags.writeable = False
    return fir


def decimated(x: np.ndarray, fs_hz: float, high_hz: float, oversampling: float,
              decimate: bool = True) -> tuple[np.ndarray, float]:
    """``x`` (n_samples, n_channels) low-passed with a zero-phase FIR and every q-th sample
    kept (polyphase), q from ``decimation_factor``; and its rate (Hz). ``x`` itself when q = 1.

    No band-pass: an IIR filter would put its own poles into the impulse responses, while the
    content left below the band is rejected later as poles outside the band."""
    q = decimation_factor(fs_hz, high_hz, oversampling) if decimate else 1
    if q == 1:
        return x, fs_hz
    from scipy import signal

    fir = anti_alias_fir(q, fs_hz, high_hz)
    y = signal.resample_poly(np.ascontiguousarray(x.T), 1, q, axis=-1, window=fir)
    return y.T, fs_hz / q                   # column-major: each channel contiguous


def decimated_segments(data: np.ndarray, fs_hz: float, segments: Sequence[tuple[int, int]],
                       high_hz: float, oversampling: float, decimate: bool = True,
                       detrended: bool = False) -> tuple[list[np.ndarray], float]:
    """Each segment ``(start, stop)`` (samples) of ``data`` in float64, detrended (unless
    ``detrended`` says that ``data`` already is) and ``decimated``, one at a time (memory
    follows the longest segment, not the record); and the rate (Hz). The anti-alias filter
    runs over up to its half length of the record on either side of a segment, which is
    then cut away, so that a segment's ends carry no filter transient where the record goes
    on."""
    q = decimation_factor(fs_hz, high_hz, oversampling) if decimate else 1
    reach = 0 if q == 1 else math.ceil(anti_alias_fir(q, fs_hz, high_hz).size / 2 / q)
    out, rate = [], fs_hz / q
    for start, stop in segments:
        before = min(reach, start // q)
        end = min(data.shape[0], stop + reach * q)
        span = data[start - before * q:end]
        y, rate = decimated(span if detrended else detrend(span), fs_hz, high_hz,
                            oversampling, decimate)
        out.append(y[before:before + -(-(stop - start) // q)])
    return out, rate


def preprocess(data: np.ndarray, fs_hz: float, high_hz: float,
               oversampling: float, decimate: bool = True) -> tuple[np.ndarray, float]:
    """Each channel's linear trend removed, then ``decimated``."""
    return decimated(detrend(np.asarray(data, dtype=float)), fs_hz, high_hz, oversampling,
                     decimate)
