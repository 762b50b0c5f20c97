"""Impulse-response estimates from ambient responses (NExT and random decrement).

Both are ratios of sums over the record, ``Σ_t x_i(t + k) w_j(t) / Σ_t w_j(t)``: with
``w_j = r_j`` and a count of the terms (NExT, the unbiased correlation function) or with
``w_j`` the trigger indicator of reference ``j`` (random decrement). The sums are kept per
block of the record (``CorrelationSums``), so that the estimate with one block left out — the
delete-one-block jackknife of ``oma.uncertainty`` — costs a subtraction.

A record may be several segments (stretches of steady running): every sum runs inside one
segment, never across the join of two, and the blocks of the jackknife are cut from the
segments laid end to end (a segment end is always a cut), so that each block holds nearly the
same number of samples.

Impulse responses are arrays ``(n_lags, n_channels, n_references)``: lag ``k`` (at ``k / fs``
s) of the response of every channel to every reference. Under broadband excitation they behave
like free decays of the structure (sums of damped complex exponentials with its poles).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.lib.stride_tricks import sliding_window_view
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


CHUNK_LAGS = 4
"""The sums run over chunks of this many times the lags (overlap-add, exact): short FFTs,
whose products are summed before one short inverse FFT per channel pair."""
GROUP_SAMPLES = 2**12
"""Chunks are transformed this many samples at a time (bounded memory)."""


def _block_sums(x: np.ndarray, w: np.ndarray, n_lags: int, edges: np.ndarray) -> np.ndarray:
    """``Σ_{t in block} x_i(t + k) w_j(t)`` for k = 0 … n_lags−1 and every block (exact; x is
    zero beyond the record). Each block is cut into chunks of ``CHUNK_LAGS`` × n_lags
    samples of w; the chunk's x runs n_lags further, and with an FFT longer than both the
    circular correlation of the two is the chunk's share of the sum at every lag."""
    n = x.shape[0]
    chunk = CHUNK_LAGS * n_lags
    nfft = fft.next_fast_len(chunk + n_lags, real=True)
    group = max(1, GROUP_SAMPLES // chunk) * chunk
    out = np.empty((edges.size - 1, n_lags, x.shape[1], w.shape[1]))
    for b, (t0, t1) in enumerate(zip(edges[:-1], edges[1:])):
        acc = np.zeros((nfft // 2 + 1, x.shape[1], w.shape[1]), complex)
        for g0 in range(t0, t1, group):
            g1 = min(t1, g0 + group)
            m = -(-(g1 - g0) // chunk)
            xs = np.zeros((m * chunk + n_lags, x.shape[1]))
            part = x[g0:min(n, g1 + n_lags)]
            xs[:part.shape[0]] = part
            ws = np.zeros((m * chunk, w.shape[1]))
            ws[:g1 - g0] = w[g0:g1]
            xf = fft.rfft(sliding_window_view(xs, chunk + n_lags, axis=0)[::chunk], nfft)
            wf = fft.rfft(ws.reshape(m, chunk, -1), nfft, axis=1)
            acc += np.matmul(xf.transpose(2, 1, 0), wf.conj().transpose(1, 0, 2))
        out[b] = fft.irfft(acc, nfft, axis=0)[:n_lags]
    return out


def _pieces(lengths: Sequence[int], blocks: int) -> list[tuple[np.ndarray, np.ndarray]]:
    """For each segment of ``lengths`` samples: the local edges of its pieces and the block
    of each piece. The segments laid end to end are cut into ``blocks`` nearly equal blocks
    (``block_edges``), and every segment end is a cut too."""
    cuts = block_edges(int(sum(lengths)), blocks)
    out, offset = [], 0
    for n in lengths:
        inner = cuts[(cuts > offset) & (cuts < offset + n)] - offset
        edges = np.concatenate(([0], inner, [n])).astype(int)
        out.append((edges, np.searchsorted(cuts, offset + edges[:-1], side="right") - 1))
        offset += n
    return out


def _pooled(segments: Sequence[np.ndarray], n_lags: int, n_refs: int, blocks: int,
            piece_sums) -> CorrelationSums:
    """``CorrelationSums`` of ``blocks`` blocks from the segments: ``piece_sums(x, edges)``
    gives one segment's (sums, counts) per piece, which are added into their blocks."""
    n_ch = segments[0].shape[1]
    sums = np.zeros((blocks, n_lags, n_ch, n_refs))
    counts = np.zeros((blocks, n_lags, 1, n_refs))
    for x, (edges, owner) in zip(segments, _pieces([x.shape[0] for x in segments], blocks)):
        part, part_counts = piece_sums(x, edges)
        np.add.at(sums, owner, part)
        np.add.at(counts, owner, part_counts)
    return CorrelationSums(sums, counts)


def _next_pieces(x: np.ndarray, edges: np.ndarray, n_lags: int, refs: list[int]
                 ) -> tuple[np.ndarray, np.ndarray]:
    lags = np.arange(n_lags)
    # terms of piece b at lag k: its t with t + k < N
    counts = np.clip(np.minimum(edges[1:, None], x.shape[0] - lags[None, :]) - edges[:-1, None],
                     0, None).astype(float)
    return (_block_sums(x, x[:, refs], n_lags, edges),
            np.broadcast_to(counts[:, :, None, None], (edges.size - 1, n_lags, 1, len(refs))))


def next_sums(x: np.ndarray | Sequence[np.ndarray], n_lags: int,
              references: tuple[int, ...] | None = None, blocks: int = 1) -> CorrelationSums:
    """NExT: sums of the unbiased correlation functions ``R_ij(k) = Σ x_i(t+k) x_j(t) / (N − k)``
    of every channel ``i`` with every reference ``j`` (all channels when ``references`` is
    None), per block. ``x`` is one record or a sequence of segments (n_samples, n_channels)."""
    segments = _segments(x)
    refs = list(range(segments[0].shape[1])) if references is None else list(references)
    return _pooled(segments, n_lags, len(refs), blocks,
                   lambda seg, edges: _next_pieces(seg, edges, n_lags, refs))


def _segments(x: np.ndarray | Sequence[np.ndarray]) -> list[np.ndarray]:
    return [x] if isinstance(x, np.ndarray) else list(x)


def next_irf(x: np.ndarray, n_lags: int, references: tuple[int, ...] | None = None) -> np.ndarray:
    """NExT correlation functions of the whole record (see ``next_sums``)."""
    return next_sums(x, n_lags, references).total()


def _level_crossings(r: np.ndarray, level: float) -> np.ndarray:
    """Indices of the sample nearest to each up- or down-crossing of ``level``."""
    above = r >= level
    k = np.flatnonzero(above[1:] != above[:-1])          # crossing between k and k + 1
    nearer_next = np.abs(r[k + 1] - level) < np.abs(r[k] - level)
    return k + nearer_next


def random_decrement_sums(x: np.ndarray | Sequence[np.ndarray], n_lags: int, trigger_std: float,
                          references: tuple[int, ...] | None = None,
                          blocks: int = 1) -> CorrelationSums:
    """Random decrement: sums of every channel over the ``n_lags`` samples that follow each
    crossing of ``trigger_std`` standard deviations (over all segments) by a reference
    channel, and the number of triggers, per block. With a level-crossing trigger the
    signature (their ratio) is proportional to the correlation function. ``x`` is one record
    or a sequence of segments."""
    segments = _segments(x)
    refs = list(range(segments[0].shape[1])) if references is None else list(references)
    levels = [trigger_std * np.concatenate([seg[:, ref] for seg in segments]).std()
              for ref in refs]
    found = [0] * len(refs)

    def pieces(seg: np.ndarray, edges: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        last = seg.shape[0] - n_lags
        triggers = np.zeros((seg.shape[0], len(refs)))
        for j, ref in enumerate(refs):
            idx = _level_crossings(seg[:, ref], levels[j])
            idx = idx[idx <= last]
            found[j] += idx.size
            np.add.at(triggers[:, j], idx, 1.0)               # a sample may trigger twice
        per_piece = np.add.reduceat(triggers, edges[:-1], axis=0)      # (pieces, n_refs)
        counts = np.broadcast_to(per_piece[:, None, None, :],
                                 (edges.size - 1, n_lags, 1, len(refs)))
        return _block_sums(seg, triggers, n_lags, edges), counts

    sums = _pooled(segments, n_lags, len(refs), blocks, pieces)
    for j, ref in enumerate(refs):
        if not found[j]:
            raise InputError(f"random decrement: channel {ref} never crosses its trigger level of "
                             f"{trigger_std:g} standard deviations; lower rd_trigger_std")
    return sums


def random_decrement(x: np.ndarray, n_lags: int, trigger_std: float,
                     references: tuple[int, ...] | None = None) -> np.ndarray:
    """Random decrement signatures of the whole record (see ``random_decrement_sums``)."""
    return random_decrement_sums(x, n_lags, trigger_std, references).total()
