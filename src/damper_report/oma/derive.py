"""Settings that follow the band and the data: sub-bands, the IRF window and the growth of the
model orders. Pure functions of frequencies (Hz), times (s) and orders."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from damper_report.oma.values import Mode, OmaSettings, SubBand

SUB_BAND_OVERLAP = 1.3
"""Each sub-band is fitted this factor beyond its core on both sides, so that no mode kept
lies near the edge of its fit."""
DECAY_TIMES = 1.5
"""A derived IRF window need not be longer than this many decay times 1/(ξω) of the slowest
mode: beyond, the correlation functions are mostly estimation noise."""
REFIT = 1.2
"""The band is fitted again with the decay window only when that is this much shorter."""
ORDER_START = 40
"""First highest model order of a grown diagram."""
ORDER_GROWTH = 10
"""Step of a grown highest model order."""
ORDER_LIMIT = 160
"""Largest highest model order a diagram is grown to."""


def split_band(band_hz: tuple[float, float], ratio: float) -> tuple[SubBand, ...] | None:
    """Sub-bands of ``band_hz`` whose cores tile it in equal ratios of at most ``ratio``,
    each fitted ``SUB_BAND_OVERLAP`` beyond its core (within the band); None when the band
    itself is within ``ratio``."""
    low, high = band_hz
    n = math.ceil(math.log(high / low) / math.log(ratio) - 1e-9)
    if n <= 1:
        return None
    edges = low * (high / low) ** (np.arange(n + 1) / n)
    edges[0], edges[-1] = low, high
    return tuple(SubBand((max(low, a / SUB_BAND_OVERLAP), min(high, b * SUB_BAND_OVERLAP)),
                         (float(a), float(b)))
                 for a, b in zip(edges[:-1].tolist(), edges[1:].tolist()))


def derived(s: OmaSettings) -> tuple[str, ...]:
    """The settings of ``s`` (as asked for, before an identification) that follow the data,
    sorted: ``irf_length_s`` when a fit's window is None (each sub-band's when ``sub_bands``
    are given, else the band's), ``estimate_length_s`` when such a fit's estimation window
    comes from ``estimate_cycles``, ``order_max`` when a fit's highest order is grown,
    ``sub_bands`` when a derived window may split the band (``sub_band_ratio``), and
    ``join_columns`` / ``partner_search`` when None."""
    fits = s.sub_bands or (s,)
    names = set()
    if any(f.irf_length_s is None for f in fits):
        names.add("irf_length_s")
    if s.estimate_cycles and any(f.irf_length_s is None and f.estimate_length_s is None
                                 for f in fits):
        names.add("estimate_length_s")
    if any(f.order_max is None for f in fits):
        names.add("order_max")
    if s.sub_bands is None and s.irf_length_s is None:
        names.add("sub_bands")
    names.update(n for n in ("join_columns", "partner_search") if getattr(s, n) is None)
    return tuple(sorted(names))


def cores_tile(subs: Sequence[SubBand], band_hz: tuple[float, float]) -> bool:
    """Whether the cores of ``subs`` tile ``band_hz`` in rising order, each one starting where
    the one before ends (to a relative 1e-6: values written with 6 digits and read back)."""
    edges = [band_hz[0], *(x for b in subs for x in b.core_hz), band_hz[1]]
    return bool(subs) and all(math.isclose(a, b, rel_tol=1e-6)
                              for a, b in zip(edges[0::2], edges[1::2]))


def rounded(value: float) -> float:
    """``value`` to 3 significant digits (derived settings stay readable)."""
    return float(f"{value:.3g}")


def irf_length_s(low_hz: float, cycles: float) -> float:
    """IRF window of ``cycles`` periods of ``low_hz`` (s)."""
    return rounded(cycles / low_hz)


def slowest(modes: Sequence[Mode]) -> tuple[float, float] | None:
    """(frequency Hz, damping ratio) of the mode with the longest decay time, or None."""
    if not modes:
        return None
    m = max(modes, key=lambda m: 1.0 / (m.damping_ratio * m.frequency_hz))
    return m.frequency_hz, m.damping_ratio


def decay_window_s(frequency_hz: float, damping_ratio: float) -> float:
    """``DECAY_TIMES`` decay times 1/(ξω) of a mode (s)."""
    return rounded(DECAY_TIMES / (damping_ratio * 2 * np.pi * frequency_hz))


def on_grid(s: OmaSettings, order: int) -> int:
    """The highest order of ``s``'s order grid (``order_min`` + k · ``order_step``) not above
    ``order``."""
    return s.order_min + (order - s.order_min) // s.order_step * s.order_step


def supported_order(n_lags: int, n_responses: int, unknowns: int = 1) -> int:
    """Largest order ``n`` whose recurrence fit has at least two equations per unknown:
    ``(n_lags − n) · n_responses ≥ 2 n · unknowns`` (``unknowns`` per order and equation: 1
    for the scalar recurrence, the number of references for the ERA estimation fit, where
    ``n`` counts blocks of that many poles)."""
    return n_lags * n_responses // (n_responses + 2 * unknowns)


def order_steps(order_min: int, most: int) -> list[int]:
    """Highest orders to try when growing a diagram: ``ORDER_START``, then every
    ``ORDER_GROWTH`` up to ``min(most, ORDER_LIMIT)`` (at least ``order_min``)."""
    top = max(order_min, min(most, ORDER_LIMIT))
    steps = list(range(min(ORDER_START, top), top + 1, ORDER_GROWTH))
    return steps if steps[-1] == top else [*steps, top]


def same_modes(a: Sequence[float], b: Sequence[float], tol: float) -> bool:
    """Whether two lists of mode frequencies (Hz) pair one to one within relative ``tol``."""
    if len(a) != len(b):
        return False
    return all(abs(x / y - 1) <= tol for x, y in zip(sorted(a), sorted(b)))


def estimate_pairs(modes_hz: Sequence[float], estimates_hz: Sequence[float],
                   tols: Sequence[float]) -> list[int | None]:
    """For each mode (Hz), the index of the nearest estimate (Hz) within its relative
    tolerance ``tols``, or None when there is none or when that estimate is the nearest of
    another mode too (two close modes the estimation fit did not resolve)."""
    nearest = []
    for f, tol in zip(modes_hz, tols):
        near = [k for k, e in enumerate(estimates_hz) if abs(e / f - 1) <= tol]
        nearest.append(min(near, key=lambda k: abs(estimates_hz[k] / f - 1)) if near else None)
    return [k if k is not None and nearest.count(k) == 1 else None for k in nearest]


def pairing_tol(damping_ratio: float, freq_tol: float) -> float:
    """Relative distance within which an estimate can be a mode of damping ratio
    ``damping_ratio``: its half-power band, at least ``freq_tol`` (the poles of a heavily
    damped mode scatter over that band from one window to the next)."""
    return max(freq_tol, damping_ratio)
