"""Experiment (not the product, not a test): polyreference LSCE — matrix coefficients over the
reference channels, the companion of order p has p × n_references poles — on `identify`'s own
sub-bands, windows and diagram rules, to see whether it separates the close pairs that the
scalar-coefficient LSCE misses. Tuning structures only (random seeds 30–89, wide / low 0–7, the
shared sets); results in benchmarks/README.md ("A polyreference prototype").

    OPENBLAS_NUM_THREADS=1 PYTHONPATH=src:benchmarks \
        python benchmarks/proto_polyreference.py PMAX detect|estimate
"""

import sys
from dataclasses import replace

import numpy as np

from cases import LOW, WIDE, random_structures, shared, synthetic
from damper_report.oma import identify, lsce
from damper_report.oma.correlation import next_sums
from damper_report.oma.preprocess import decimated_segments, detrend
from damper_report.oma.stabilisation import coded_poles, pick_modes
from scoring import score


def poly_identify(c, pmax, window="detect"):
    """Modes of case ``c``: identify's sub-bands, each fitted at p = 1 … pmax over its
    detection (or estimation) window, the modes of each core."""
    r = identify(c.data, c.fs_hz, band=c.band_hz)
    s0 = r.settings
    x = detrend(c.data)
    modes = []
    for sub in s0.sub_bands:
        ys, fs = decimated_segments(x, c.fs_hz, ((0, x.shape[0]),), sub.band_hz[1],
                                    s0.oversampling, True, True)
        length = sub.irf_length_s if window == "detect" else (sub.estimate_length_s or sub.irf_length_s)
        n = int(round(length * fs))
        irf = next_sums(ys, n, None, 1).total()
        n_ref = irf.shape[2]
        s = replace(s0, band_hz=sub.band_hz, order_min=n_ref, order_max=pmax * n_ref,
                    order_step=n_ref, sub_bands=None, join_columns=True,
                    energy_floor_hz=sub.core_hz)
        per = lsce.polyreference_poles(irf, 1 / fs, range(1, pmax + 1), sub.band_hz,
                                       s.max_damping_ratio)    # what this prototype became
        poles = coded_poles(per, s)
        found, _ = pick_modes(poles, s)
        modes += [m for m in found if sub.core_hz[0] <= m.frequency_hz <= sub.core_hz[1]]
    return modes


if __name__ == "__main__":
    pmax = int(sys.argv[1]); window = sys.argv[2]
    cases = (random_structures(range(30, 90)) + synthetic(WIDE, range(8)) + synthetic(LOW, range(8))
             + [shared("koma_shearframe"), shared("cheynet_bridge")])
    tot = {}
    for c in cases:
        ms = poly_identify(c, pmax, window)
        e, m, sp = score([(x.frequency_hz, x.damping_ratio) for x in ms], c.truth, c.scored, c.band_hz)
        key = c.name.split(" seed")[0].split(":")[0]
        t = tot.setdefault(key, [0, 0, [], []])
        t[0], t[1] = t[0] + m, t[1] + sp
        t[2] += list(np.abs(e[:, 0]))
        t[3] += list(np.abs(e[:, 1]))
    for k, (m, sp, df, dz) in tot.items():   # missed, spurious, mean |Δf| %, mean |Δξ| %
        print(pmax, window, k, m, sp, round(100 * np.nanmean(df), 3), round(100 * np.nanmean(dz), 1))
