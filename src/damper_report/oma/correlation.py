"""Impulse-response estimates from ambient responses (NExT and random decrement).

Both are ratios of sums over the record, ``Σ_t x_i(t + k) w_j(t) / Σ_t w_j(t)``: with
``w_j = r_j`` and a count of the terms (NExT, the unbiased correlation function) or with
``w_j`` the trigger indicator of reference ``j`` (random decrement). The sums are kept per
block of the record (``CorrelationSums``), so that the estimate with one block left out — the
delete-one-block jackknife of ``oma.uncertainty`` — costs a subtraction.

Impulse responses are arrays ``(n_lags, n_channels, n_references)``: lag ``k`` (at ``k / fs``
s) of the response of every channel to every reference. Under broadband excitation they behave
like free decays of the structure (sums of damped complex exponentials with its poles).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import fft

from damper_report.errors import InputError


@dataclass(frozen=True, eq=False)
class CorrelationSums:
    """Per-block numerators ``sums`` (n_blocks, n_lags, n_channels, n_references) and
    denominators ``counts`` (n_blocks, n_lags, 1, n_references) of an impulse-response
    estimate."""

    sums: np.ndarray
    counts: np.ndarray

    @property
    def blocks(self) -> int:
        return self.sums.shape[0]

    def total(self) -> np.ndarray:
        """The estimate from the whole record (n_lags, n_channels, n_references)."""
        return self.sums.sum(axis=0) / self.counts.sum(axis=0)

    def without(self, block: int) -> np.ndarray:
        """The estimate with block ``block`` left out."""
        return ((self.sums.sum(axis=0) - self.sums[block])
                / (self.counts.sum(axis=0) - self.counts[block]))


def block_edges(n_samples: int, blocks: int) -> np.ndarray:
    """Start indices of ``blocks`` contiguous, nearly equal blocks, and the end (n_samples)."""
    return np.round(np.linspace(0, n_samples, blocks + 1)).astype(int)


def _block_sums(x: np.ndarray, w: np.ndarray, n_lags: int, edges: np.ndarray) -> np.ndarray:
    """``Σ_{t in block} x_i(t + k) w_j(t)`` for k = 0 … n_lags−1 and every block, each by one
    zero-padded FFT (exact; x is zero beyond the record). One channel and reference pair at
    a time, so that memory holds the spectra of the block's channels and one product, never
    the whole channel × reference cross-spectrum."""
    n = x.shape[0]
    out = np.empty((edges.size - 1, n_lags, x.shape[1], w.shape[1]))
    for b, (t0, t1) in enumerate(zip(edges[:-1], edges[1:])):
        nfft = fft.next_fast_len(int(t1 - t0) + n_lags, real=True)
        xf = np.empty((nfft // 2 + 1, x.shape[1]), complex, order="F")
        for i in range(x.shape[1]):
            xf[:, i] = fft.rfft(x[t0:min(n, t1 + n_lags), i], nfft)
        for j in range(w.shape[1]):
            wf = np.conj(fft.rfft(w[t0:t1, j], nfft))
            for i in range(x.shape[1]):
                out[b, :, i, j] = fft.irfft(xf[:, i] * wf, nfft)[:n_lags]
    return out


def next_sums(x: np.ndarray, n_lags: int, references: tuple[int, ...] | None = None,
              blocks: int = 1) -> CorrelationSums:
    """NExT: sums of the unbiased correlation functions ``R_ij(k) = Σ x_i(t+k) x_j(t) / (N − k)``
    of every channel ``i`` with every reference ``j`` (all channels when ``references`` is
    None), per block."""
    refs = list(range(x.shape[1])) if references is None else list(references)
    edges = block_edges(x.shape[0], blocks)
    sums = _block_sums(x, x[:, refs], n_lags, edges)
    lags = np.arange(n_lags)
    # terms of block b at lag k: its t with t + k < N
    counts = np.clip(np.minimum(edges[1:, None], x.shape[0] - lags[None, :]) - edges[:-1, None],
                     0, None).astype(float)
    return CorrelationSums(sums, np.broadcast_to(counts[:, :, None, None],
                                                 (blocks, n_lags, 1, len(refs))))


def next_irf(x: np.ndarray, n_lags: int, references: tuple[int, ...] | None = None) -> np.ndarray:
    """NExT correlation functions of the whole record (see ``next_sums``)."""
    return next_sums(x, n_lags, references).total()


def _level_crossings(r: np.ndarray, level: float) -> np.ndarray:
    """Indices of the sample nearest to each up- or down-crossing of ``level``."""
    above = r >= level
    k = np.flatnonzero(above[1:] != above[:-1])          # crossing between k and k + 1
    nearer_next = np.abs(r[k + 1] - level) < np.abs(r[k] - level)
    return k + nearer_next


def random_decrement_sums(x: np.ndarray, n_lags: int, trigger_std: float,
                          references: tuple[int, ...] | None = None,
                          blocks: int = 1) -> CorrelationSums:
    """Random decrement: sums of every channel over the ``n_lags`` samples that follow each
    crossing of ``trigger_std`` standard deviations by a reference channel, and the number of
    triggers, per block. With a level-crossing trigger the signature (their ratio) is
    proportional to the correlation function."""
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
        np.add.at(triggers[:, j], idx, 1.0)                   # a sample may trigger twice
    edges = block_edges(x.shape[0], blocks)
    per_block = np.add.reduceat(triggers, edges[:-1], axis=0)          # (blocks, n_refs)
    counts = np.broadcast_to(per_block[:, None, None, :], (blocks, n_lags, 1, len(refs)))
    return CorrelationSums(_block_sums(x, triggers, n_lags, edges), counts)


def random_decrement(x: np.ndarray, n_lags: int, trigger_std: float,
                     references: tuple[int, ...] | None = None) -> np.ndarray:
    """Random decrement signatures of the whole record (see ``random_decrement_sums``)."""
    return random_decrement_sums(x, n_lags, trigger_std, references).total()
