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
