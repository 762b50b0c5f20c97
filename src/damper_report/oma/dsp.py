"""The few signal-processing routines the analysis uses, as ``scipy.signal`` defines them and
equal to its results to rounding (``tests/oma/test_dsp.py`` compares them): importing
``scipy.signal`` costs about a second, more than the whole analysis of a trip, and
``damper-report analyse`` runs as a fresh process."""

from __future__ import annotations

import math

import numpy as np
from numpy.lib.stride_tricks import sliding_window_view
from numpy.polynomial.polynomial import polyvalfromroots
from scipy import fft, special

_BLOCK_VALUES = 1 << 17
"""Input values gathered at once by ``decimate_fir`` (1 MB: bounds its memory)."""


def hann(n: int) -> np.ndarray:
    """The periodic Hann window of ``n`` samples (``get_window("hann", n)``)."""
    if n <= 1:
        return np.ones(n)
    fac = np.linspace(-np.pi, np.pi, n + 1)
    return (0.5 * np.cos(0 * fac) + 0.5 * np.cos(fac))[:-1]


def welch(x: np.ndarray, fs_hz: float, nperseg: int, axis: int = -1
          ) -> tuple[np.ndarray, np.ndarray]:
    """Welch power spectral density along ``axis`` (``scipy.signal.welch`` defaults: Hann
    segments of ``nperseg`` samples, half overlap, each segment's mean removed, one-sided
    density): frequencies (Hz) and the PSD ((unit)²/Hz), in the precision of ``x``."""
    x = np.moveaxis(np.asarray(x), axis, -1)
    nperseg = min(int(nperseg), x.shape[-1])
    window = hann(nperseg)
    step = nperseg - nperseg // 2
    segments = sliding_window_view(x, nperseg, axis=-1)[..., ::step, :].astype(float)
    segments = (segments - segments.mean(axis=-1, keepdims=True)) * window
    spectra = fft.rfft(segments, axis=-1)
    psd = (spectra.real ** 2 + spectra.imag ** 2).mean(axis=-2) / (fs_hz * (window ** 2).sum())
    psd[..., 1:-1 if nperseg % 2 == 0 else None] *= 2
    return fft.rfftfreq(nperseg, 1.0 / fs_hz), np.moveaxis(
        psd.astype(np.result_type(x.dtype, np.float32)), -1, axis)


def kaiser_order(ripple_db: float, width: float) -> tuple[int, float]:
    """Taps and Kaiser β of a FIR with ``ripple_db`` stop-band attenuation and a transition
    ``width`` (fraction of Nyquist) (``kaiserord``)."""
    a = abs(ripple_db)
    if a > 50:
        beta = 0.1102 * (a - 8.7)
    elif a > 21:
        beta = 0.5842 * (a - 21) ** 0.4 + 0.07886 * (a - 21)
    else:
        beta = 0.0
    return int(math.ceil((a - 7.95) / 2.285 / (np.pi * width) + 1)), beta


def lowpass_fir(numtaps: int, cutoff_hz: float, beta: float, fs_hz: float) -> np.ndarray:
    """Linear-phase low-pass FIR, Kaiser window β, unit gain at 0 Hz (``firwin(numtaps,
    cutoff, window=("kaiser", beta), fs=fs)``)."""
    cutoff = cutoff_hz / (0.5 * fs_hz)
    if not 0 < cutoff < 1:
        raise ValueError(f"cutoff {cutoff_hz} Hz outside (0, fs/2)")
    m = np.arange(numtaps, dtype=float) - 0.5 * (numtaps - 1)
    n = np.arange(numtaps, dtype=float)
    alpha = (numtaps - 1) / 2.0
    window = (special.i0(beta * np.sqrt(1 - ((n - alpha) / alpha) ** 2.0)) / special.i0(beta)
              if numtaps > 1 else np.ones(numtaps))
    h = cutoff * np.sinc(cutoff * m) * window
    return h / h.sum()


def decimate_fir(x: np.ndarray, q: int, fir: np.ndarray) -> np.ndarray:
    """Every ``q``-th sample of ``x`` (along the last axis) filtered by the odd-length FIR
    centred on it, zeros beyond the ends (``resample_poly(x, 1, q, window=fir)``): only the
    kept samples are computed, a block at a time, with no copy of ``x``."""
    x = np.asarray(x, dtype=float)
    n_in, taps = x.shape[-1], fir.size
    half = (taps - 1) // 2
    n_out = -(-n_in // q)
    reversed_fir = fir[::-1].astype(float)
    ends = np.arange(n_out) * q + half                 # output k = Σ fir[i]·x[ends[k] − i]
    out = np.empty((*x.shape[:-1], n_out), dtype=float)
    whole = (ends >= taps - 1) & (ends <= n_in - 1)
    if n_in >= taps:
        windows = sliding_window_view(x, taps, axis=-1)  # windows[..., s, :] = x[..., s:s + taps]
        inside = np.flatnonzero(whole)
        block = max(16, _BLOCK_VALUES // (taps * max(1, math.prod(x.shape[:-1]))))
        for start in range(0, inside.size, block):
            k = inside[start:start + block]
            out[..., k] = windows[..., ends[k] - taps + 1, :] @ reversed_fir
    for k in np.flatnonzero(~whole):                   # near the ends: zeros beyond them
        segment = np.zeros((*x.shape[:-1], taps))
        first = ends[k] - taps + 1
        lo, hi = max(first, 0), min(ends[k] + 1, n_in)
        segment[..., lo - first:hi - first] = x[..., lo:hi]
        out[..., k] = segment @ reversed_fir
    return out


def find_peaks(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Every local maximum of ``x`` (the middle of a flat top, rounded down) and its
    prominence: its height above the higher of the lowest points between it and the nearest
    higher value on either side (``find_peaks(x, prominence=0)``)."""
    x = np.asarray(x, dtype=float)
    peaks = []
    i, last = 1, x.size - 1
    while i < last:
        if x[i - 1] < x[i]:
            ahead = i + 1
            while ahead < last and x[ahead] == x[i]:
                ahead += 1
            if x[ahead] < x[i]:
                peaks.append((i + ahead - 1) // 2)
                i = ahead
        i += 1
    prominences = []
    for peak in peaks:
        top = x[peak]
        k, left = peak, top
        while k >= 0 and x[k] <= top:
            left = min(left, x[k])
            k -= 1
        k, right = peak, top
        while k <= last and x[k] <= top:
            right = min(right, x[k])
            k += 1
        prominences.append(top - max(left, right))
    return np.array(peaks, dtype=np.intp), np.array(prominences, dtype=float)


def tf_to_zpk(b: np.ndarray, a: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
    """Zeros, poles and gain of the transfer function b(s)/a(s), coefficients in falling
    powers (``tf2zpk``)."""
    b = np.trim_zeros(np.atleast_1d(np.asarray(b, dtype=float)), "f")
    a = np.trim_zeros(np.atleast_1d(np.asarray(a, dtype=float)), "f")
    b, a = b / a[0], a / a[0]
    return np.roots(b / b[0]), np.roots(a), float(b[0])


def zpk_response(z: np.ndarray, p: np.ndarray, k: float, w: np.ndarray) -> np.ndarray:
    """The analogue response k·Π(jω − z)/Π(jω − p) at ``w`` (rad/s) (``freqs_zpk``)."""
    s = 1j * np.atleast_1d(w)
    return k * polyvalfromroots(s, z) / polyvalfromroots(s, p)
