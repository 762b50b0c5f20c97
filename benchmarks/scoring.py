"""Scoring of an identification against known modes (benchmarks only)."""

from __future__ import annotations

import numpy as np

MATCH = 0.03
"""A found mode within 3 % of a true frequency can be that mode."""


def pair(found: list[tuple[float, float]], truth) -> dict[int, int]:
    """{true index: found index}: one to one, nearest (relative frequency) first, within
    ``MATCH``."""
    pairs = sorted((abs(m[0] / f - 1), i, j) for i, (f, _) in enumerate(truth)
                   for j, m in enumerate(found) if abs(m[0] / f - 1) < MATCH)
    match: dict[int, int] = {}
    used: set[int] = set()
    for _, i, j in pairs:
        if i not in match and j not in used:
            match[i] = j
            used.add(j)
    return match


def score(found: list[tuple[float, float]], truth, scored, band_hz):
    """(errors, missed, spurious). True and found modes are paired one to one, nearest
    (relative frequency) first, within ``MATCH``; ``errors`` are the relative (f, ξ) errors
    of the scored true modes (NaN when unpaired), ``missed`` the unpaired true modes and
    ``spurious`` the unpaired found modes in the band (a second mode near a true one is
    spurious too)."""
    match = pair(found, truth)
    used = set(match.values())
    errs = [(found[match[i]][0] / f - 1, found[match[i]][1] / z - 1) if i in match
            else (np.nan, np.nan) for i, ((f, z), keep) in enumerate(zip(truth, scored)) if keep]
    lo, hi = band_hz
    spurious = sum(j not in used and lo <= m[0] <= hi for j, m in enumerate(found))
    return np.array(errs), len(truth) - len(match), spurious


def floor(truth, scored, duration_s: float) -> np.ndarray:
    """Least expected relative errors (f, ξ) of the scored true modes, (n_scored, 2): the
    Cramér–Rao bound of one mode observed alone, noise-free, for ``duration_s`` s, from
    Whittle's Fisher information of its spectrum (white force, ξ ω T ≫ 1): σ_ξ / ξ =
    1 / √(ξ ω T) and σ_f / f = ξ · σ_ξ / ξ, times √(2/π), the mean absolute value of a
    normal error of that σ. Close modes and sensor noise only raise it."""
    modes = np.array([m for m, keep in zip(truth, scored) if keep]).reshape(-1, 2)
    f, z = modes[:, 0], modes[:, 1]
    rel_xi = 1.0 / np.sqrt(z * 2 * np.pi * f * duration_s)
    return np.sqrt(2 / np.pi) * np.column_stack([z * rel_xi, rel_xi])
