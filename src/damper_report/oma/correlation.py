"""Impulse-response estimates from ambient responses (NExT and random decrement).

Both return an array ``(n_lags, n_channels, n_references)``: lag ``k`` (at ``k / fs`` s) of the
response of every channel to every reference. Under broadband excitation these behave like free
decays of the structure (sums of damped complex exponentials with the structure's poles).
"""

from __future__ import annotations

import numpy as np
from scipy import fft

from damper_report.errors import InputError


def _cross_correlation_sums(x: np.ndarray, r: np.ndarray, n_lags: int) -> np.ndarray:
    """``Σ_t x_i(t + k) r_j(t)`` for k = 0 … n_lags−1, by one zero-padded FFT (exact, n log n)."""
    n = x.shape[0]
    nfft = fft.next_fast_len(n + n_lags, real=True)
    xf = fft.rfft(x, nfft, axis=0)
    rf = fft.rfft(r, nfft, axis=0)
    prod = xf[:, :, None] * np.conj(rf[:, None, :])
    return fft.irfft(prod, nfft, axis=0)[:n_lags]


def next_irf(x: np.ndarray, n_lags: int, references: tuple[int, ...] | None = None) -> np.ndarray:
    """NExT: unbiased correlation functions ``R_ij(k) = Σ x_i(t+k) x_j(t) / (N − k)`` of every
    channel ``i`` with every reference ``j`` (all channels when ``references`` is None)."""
    refs = list(range(x.shape[1])) if references is None else list(references)
    sums = _cross_correlation_sums(x, x[:, refs], n_lags)
    return sums / (x.shape[0] - np.arange(n_lags))[:, None, None]


def _level_crossings(r: np.ndarray, level: float) -> np.ndarray:
    """Indices of the sample nearest to each up- or down-crossing of ``level``."""
    above = r >= level
    k = np.flatnonzero(above[1:] != above[:-1])          # crossing between k and k + 1
    nearer_next = np.abs(r[k + 1] - level) < np.abs(r[k] - level)
    return k + nearer_next


def random_decrement(x: np.ndarray, n_lags: int, trigger_std: float,
                     references: tuple[int, ...] | None = None) -> np.ndarray:
    """Random decrement signatures: the mean of every channel over the ``n_lags`` samples that
    follow each crossing of ``trigger_std`` standard deviations by a reference channel. With a
    level-crossing trigger the signature is proportional to the correlation function."""
    refs = list(range(x.shape[1])) if references is None else list(references)
    last = x.shape[0] - n_lags
    triggers = np.zeros((x.shape[0], len(refs)))
    for j, ref in enumerate(refs):
        r = x[:, ref]
        idx = _level_crossings(r, trigger_std * r.std())
        idx = idx[idx <= last]
        if idx.size == 0:
            raise InputError(f"random decrement: channel {ref} never crosses its trigger level of "
                             f"{trigger_std:g} standard deviations; lower rd_trigger_std")
        np.add.at(triggers[:, j], idx, 1.0 / idx.size)       # a sample may trigger twice
    return _cross_correlation_sums(x, triggers, n_lags)
