"""Estimation uncertainty of identified modes: the delete-one-block jackknife.

The record is cut into B contiguous blocks; the correlation functions are sums over time, so
leaving block b out is a subtraction (``correlation.CorrelationSums``). LSCE runs again over
the orders on each of the B reduced records, and each mode's column is followed order by order
through them (not picked again: re-picking made the replicates jump with the picking); the
replicate of a mode is the mean of its tracked poles, and the spread of the replicates gives
its standard error ``√((B − 1)/B · Σ (θ_b − θ̄)²)`` (Efron & Stein; Künsch 1989 for blocks of
a stationary series). The mode's own value is the median of its column: the mean and the
median of a column differ by far less than σ, and the benchmark (``bench_uncertainty.py``)
checks the σ against the spread of the median over independent records. Unlike the spread of a stable column over model orders — consecutive orders fit the
same data, so their poles agree far better than two records would — the replicates differ by
data, which is what makes a second recording of the same state differ. Blocks must be long
against the decay time of the modes (tens of seconds for car-body modes), so that they are
nearly independent.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import replace

import numpy as np

from damper_report.oma.lsce import Poles, regression
from damper_report.oma.stabilisation import mac, normalise_shape, poles_by_order
from damper_report.oma.values import Mode, OmaSettings, Replicates

MATCH_FREQUENCY = 0.05
"""Largest relative frequency difference between an unnamed mode and its replicate."""
MATCH_MAC = 0.8
"""Least MAC between an unnamed mode and its replicate."""


def _tracked(mode: Mode, poles: Mapping[int, Poles]) -> tuple[float, float, np.ndarray] | None:
    """The replicate of ``mode`` in one replicate's poles per order: at every order of the
    mode's column, the pole nearest to the column's pole of that order (within
    ``MATCH_FREQUENCY`` and ``MATCH_MAC``); the mean frequency, damping and aligned shape of
    those, or None when fewer than half the column's poles have one."""
    freq, damp, shapes = [], [], []
    for pole in mode.poles:
        cand = poles.get(pole.order)
        if cand is None or cand.frequency_hz.size == 0:
            continue
        k = int(np.argmin(np.abs(cand.frequency_hz - pole.frequency_hz)))
        if abs(cand.frequency_hz[k] - pole.frequency_hz) > MATCH_FREQUENCY * pole.frequency_hz:
            continue
        if mac(cand.shapes[k], pole.shape) < MATCH_MAC:
            continue
        freq.append(cand.frequency_hz[k])
        damp.append(cand.damping_ratio[k])
        c = np.vdot(cand.shapes[k], mode.shape)
        shapes.append(cand.shapes[k] * (c / abs(c)) / np.linalg.norm(cand.shapes[k]))
    if 2 * len(freq) < len(mode.poles):
        return None
    return float(np.mean(freq)), float(np.mean(damp)), normalise_shape(np.mean(shapes, axis=0))


def with_replicates(modes: Sequence[Mode], replicate_poles: Sequence[Mapping[int, Poles]],
                    settings: OmaSettings) -> tuple[Mode, ...]:
    """``modes`` with their replicates in ``replicate_poles`` (per left-out block, the poles
    of every order)."""
    blocks = len(replicate_poles)
    least = math.ceil(settings.min_replicates * blocks)
    out = []
    for mode in modes:
        hits = [h for h in (_tracked(mode, p) for p in replicate_poles) if h is not None]
        shapes = (np.array([h[2] for h in hits]) if hits
                  else np.empty((0, mode.shape.size), complex))
        out.append(replace(mode, replicates=Replicates(
            blocks, np.array([h[0] for h in hits]), np.array([h[1] for h in hits]), shapes,
            len(hits) >= max(2, least))))
    return tuple(out)


def replicate_poles(irfs: Iterable[np.ndarray], fs: float, s: OmaSettings
                    ) -> list[dict[int, Poles]]:
    """The physical poles of every model order of ``s`` (``order_max`` resolved) in each
    replicate's impulse responses (n_lags, n_responses, n_references) at ``fs`` Hz."""
    return [poles_by_order(regression(irf, 1.0 / fs, s.order_max), s) for irf in irfs]
