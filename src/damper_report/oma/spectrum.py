"""Background of the stabilisation diagram: first singular value of the cross-spectral matrix."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from scipy import fft

SEGMENTS_AT_ONCE = 32
"""Welch segments transformed together: bounds the memory to a few segments' spectra."""


def cross_spectra(x: np.ndarray | Sequence[np.ndarray], fs_hz: float, nperseg: int
                  ) -> tuple[np.ndarray, np.ndarray]:
    """Welch cross-spectral matrix of the channels of ``x`` (n_samples, n_channels), or of a
    sequence of such segments (Welch segments never straddle two): Hann segments of
    ``nperseg`` samples (at most the longest segment), half overlap, no detrending (done
    once before), one-sided density as ``scipy.signal.csd``. Returns frequencies (Hz) and
    (n_freq, n_ch, n_ch) in (unit)²/Hz, accumulated a few segments at a time."""
    parts = [x] if isinstance(x, np.ndarray) else list(x)
    nperseg = min(nperseg, max(p.shape[0] for p in parts))
    step = nperseg - nperseg // 2
    from scipy import signal  # on first use: the settings load without the filter library

    window = signal.get_window("hann", nperseg)
    out = np.zeros((nperseg // 2 + 1, parts[0].shape[1], parts[0].shape[1]), complex)
    count = 0
    for part in parts:
        starts = np.arange(0, part.shape[0] - nperseg + 1, step)
        count += starts.size
        for k in range(0, starts.size, SEGMENTS_AT_ONCE):
            idx = starts[k:k + SEGMENTS_AT_ONCE, None] + np.arange(nperseg)[None, :]
            spec = fft.rfft(part[idx] * window[None, :, None], axis=1)    # (segments, f, ch)
            out += np.matmul(spec.conj().transpose(1, 2, 0), spec.transpose(1, 0, 2))
    out *= 2.0 / (fs_hz * (window**2).sum() * count)
    out[0] /= 2.0
    if nperseg % 2 == 0:
        out[-1] /= 2.0
    return fft.rfftfreq(nperseg, 1.0 / fs_hz), out


def first_singular_value(x: np.ndarray | Sequence[np.ndarray], fs_hz: float, nperseg: int
                         ) -> tuple[np.ndarray, np.ndarray]:
    """Frequencies (Hz) and the largest singular value of the cross-spectral matrix
    (``cross_spectra``) per frequency ((unit)²/Hz)."""
    freq, csd = cross_spectra(x, fs_hz, nperseg)
    return freq, np.linalg.svd(csd, compute_uv=False)[:, 0]
