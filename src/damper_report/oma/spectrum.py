"""Background of the stabilisation diagram: first singular value of the cross-spectral matrix."""

from __future__ import annotations

import numpy as np
from scipy import signal


def first_singular_value(x: np.ndarray, fs_hz: float, nperseg: int
                         ) -> tuple[np.ndarray, np.ndarray]:
    """Welch cross-spectral matrix of the channels of ``x`` (n_samples, n_channels): Hann
    segments of ``nperseg`` samples, half overlap, no detrending (done once before). Returns
    frequencies (Hz) and the largest singular value per frequency ((unit)²/Hz)."""
    freq, csd = signal.csd(x[:, :, None], x[:, None, :], fs_hz, nperseg=min(nperseg, x.shape[0]),
                           detrend=False, axis=0)
    return freq, np.linalg.svd(csd, compute_uv=False)[:, 0]
