"""General OMA side by side with koma and pyOMA-2 on known truths, automatic selection
everywhere, no hints (not a test). The peers are optional, benchmark-only dependencies:

    python -m venv /work/venv-bench
    /work/venv-bench/bin/pip install -e ".[bench]"
    OPENBLAS_NUM_THREADS=1 PYTHONPATH=benchmarks /work/venv-bench/bin/python -W ignore \\
        benchmarks/bench_peers.py [accuracy|speed|all|random]

Cases (``cases.py``): the shared koma shear frame and Cheynet bridge records, 5 held-out
records (seeds 100–104; the settings were chosen on seeds 0–2) of each synthetic wide-band
system, 20 min × 6 channels at SNR 20 dB, and pyOMA-2's own 5-DOF example (never tuned on). ``identify`` gets the raw record and the band only;
the peers get the record already decimated by ``oma.preprocess`` (not timed) and block rows
from the band's lower edge, ``ceil(fs / (2 f_low))`` (at most 100; the usual rule: the
Hankel matrix spans half a period of the slowest mode), orders 4–80 step 2. Scoring
(``scoring.py``): true and found modes paired one to one within 3 %; a second mode near a true
one is spurious. Timing: the WIDE system at 10/20/40/60 min, records of ``SPEED_SEEDS``,
best of ``REPEAT`` calls of each method per record in one process, interleaved; memory:
tracemalloc peak of one call (the last record) over the input's size. ``random``: 30 random structures (``cases.random_structures``, seeds 0–29, never tuned
on), the same table and each method's missed and spurious modes."""

from __future__ import annotations

import math
import sys
import time
import tracemalloc

import numpy as np
from koma import clustering, oma
from pyoma2.algorithms.data.run_params import Clustering
from pyoma2.algorithms.ssi import SSI
from pyoma2.setup.single import SingleSetup

from cases import HIGH_RATE, LOW, WIDE, pyoma_example, random_structures, shared, synthetic
from damper_report.oma import identify
from damper_report.oma.preprocess import preprocess
from quiet import quiet
from scoring import floor, pair, score

ORDERS = range(4, 82, 2)
MAX_BLOCK_ROWS = 100
HOLD_OUT = range(100, 105)
REPEAT = 7
"""Timing: best of this many calls of each method (the machine is shared)."""


def block_rows(fs: float, band) -> int:
    return min(MAX_BLOCK_ROWS, math.ceil(fs / (2 * band[0])))


def lsce(data, fs_hz, band):
    ident = identify(data, fs_hz, band=band)
    return [(m.frequency_hz, m.damping_ratio) for m in ident.modes]


def _koma(y, fs, band):
    lambd, phi, order_of = oma.covssi(y, fs, block_rows(fs, band), list(ORDERS),
                                      showinfo=False)
    stab = oma.find_stable_poles(lambd, phi, order_of, 2,
                                 valid_range={"freq": [2 * np.pi * f for f in band],
                                              "damping": [0, 0.2]}, indicator="freq")
    if len(stab[0]) < 5:
        return []
    pc = clustering.PoleClusterer(stab[0], stab[1], stab[2], min_samples=5, min_cluster_size=5)
    xi, omega = clustering.group_clusters(*pc.postprocess(prob_threshold=0.5))[:2]
    modes = [(float(np.median(w)) / (2 * np.pi), float(np.median(z))) for z, w in zip(xi, omega)]
    return [m for m in modes if band[0] <= m[0] <= band[1]]


def koma_covssi(y, fs, band):
    """koma 1.3.6 covssi, stable poles (its default criteria, level 2), HDBSCAN clusters,
    cluster medians."""
    return quiet(_koma, y, fs, band)


def pyoma_ssi(y, fs, band, preset):
    """pyOMA-2 1.4.3 SSI-cov with its default criteria, then ``Clustering(quick=preset)``."""
    setup = SingleSetup(y, fs=fs)
    ssi = SSI(name="ssi", br=block_rows(fs, band), ordmin=ORDERS.start, ordmax=ORDERS[-1],
              step=ORDERS.step, method="cov")
    ssi.add_clustering(Clustering(name=preset, quick=preset, freqlim=band))
    setup.add_algorithms(ssi)
    quiet(setup.run_by_name, "ssi")
    quiet(ssi.run_clustering, preset)
    res = ssi.result.clustering_results[preset]
    modes = zip(np.atleast_1d(res.Fn).tolist(), np.atleast_1d(res.Xi).tolist())
    return [m for m in modes if band[0] <= m[0] <= band[1]]


PEERS = [("koma covssi + HDBSCAN", koma_covssi),
         ("pyOMA-2 SSI-cov + Kvaale", lambda y, fs, b: pyoma_ssi(y, fs, b, "Kvaale")),
         ("pyOMA-2 SSI-cov + hier_avg", lambda y, fs, b: pyoma_ssi(y, fs, b, "hier_avg"))]


def run(method, case, raw: bool):
    """(found modes, seconds) of one method on one case."""
    if raw:
        t0 = time.perf_counter()
        return method(case.data, case.fs_hz, case.band_hz), time.perf_counter() - t0
    y, fs = preprocess(case.data, case.fs_hz, case.band_hz[1], 4.0)
    t0 = time.perf_counter()
    return method(y, fs, case.band_hz), time.perf_counter() - t0


METHODS = [("identify (NExT-LSCE, derived)", lsce, True)] + [(n, m, False) for n, m in PEERS]
"""(name, method, gets the raw record) of every compared method."""
SHORT = dict(zip((n for n, _, _ in METHODS), ("identify", "koma", "Kvaale", "hier_avg")))


def _header() -> None:
    print("| case | method | true modes | missed | spurious | mean abs Δf % | mean abs Δξ % | "
          "median time (s) |")
    print("|---|---|---|---|---|---|---|---|")


def group_rows(label: str, cases, known_truth: bool = True) -> dict[str, list]:
    """One table row per method over ``cases``, and with a ``known_truth`` (not a consensus
    of estimates from the same record) the row of its Cramér–Rao floor
    (``scoring.floor``); returns {method name: found modes per case}."""
    out = {}
    for name, method, raw in METHODS:
        errs, missed, spurious, times, n_true, founds = [], 0, 0, [], 0, []
        for case in cases:
            found, seconds = run(method, case, raw)
            e, m, s = score(found, case.truth, case.scored, case.band_hz)
            errs.append(e)
            missed, spurious, n_true = missed + m, spurious + s, n_true + len(case.truth)
            times.append(seconds)
            founds.append(found)
        e = np.abs(np.concatenate(errs)) * 100
        with np.errstate(invalid="ignore"):
            df, dz = np.nanmean(e[:, 0]), np.nanmean(e[:, 1])
        print(f"| {label} | {name} | {n_true} | {missed} | {spurious} | {df:.3f} | {dz:.1f} | "
              f"{np.median(times):.2f} |", flush=True)
        out[name] = founds
    if not known_truth:
        return out
    bound = np.concatenate([floor(c.truth, c.scored, c.data.shape[0] / c.fs_hz)
                            for c in cases]) * 100
    print(f"| {label} | Cramér–Rao floor (any unbiased method) | | | | {bound[:, 0].mean():.3f} | "
          f"{bound[:, 1].mean():.1f} | |", flush=True)
    return out


def accuracy() -> None:
    groups = [("koma shear frame 0.1–2 Hz, 20 min × 5 ch", [shared("koma_shearframe")], False),
              ("Cheynet bridge 0.1–1.6 Hz, 60 min × 5 ch", [shared("cheynet_bridge")], False),
              (f"{WIDE.name}, 8 modes, 5 × 20 min × 6 ch", synthetic(WIDE, HOLD_OUT), True),
              (f"{LOW.name}, 8 modes, 5 × 20 min × 6 ch", synthetic(LOW, HOLD_OUT), True),
              (f"{HIGH_RATE.name}, 11 modes, 5 × 20 min × 5 ch",
               synthetic(HIGH_RATE, HOLD_OUT, channels=5), True),
              ("pyOMA-2 5-DOF example 0.5–7 Hz, 5 min × 5 ch", [pyoma_example()], True)]
    _header()
    for label, cases, known_truth in groups:
        group_rows(label, cases, known_truth)


RANDOM_SEEDS = range(30)
"""Seeds of ``cases.random_structures`` (never tuned on)."""


def _nearest(f: float, others) -> float:
    """Relative distance (fraction) of ``f`` to the nearest of ``others`` (inf if none)."""
    return min((abs(g / f - 1) for g in others), default=math.inf)


def random_check() -> dict[str, list]:
    """The table on ``RANDOM_SEEDS`` of the random structures, then per method its missed
    true modes (f Hz, ξ %, distance to the nearest other true mode %, whether that distance
    is below ξ1 + ξ2: overlapping half-power bands) and its spurious modes (f Hz, ξ %,
    distance to the nearest true mode %). Returns {method name: found modes per case}."""
    cases = random_structures(RANDOM_SEEDS)
    n_modes = sorted({len(c.truth) for c in cases})
    _header()
    found = group_rows(f"random structures, {n_modes[0]}–{n_modes[-1]} modes in 0.4–7.4 Hz, "
                       f"{len(cases)} × 20 min × 6 ch", cases)
    missed_by: dict[tuple[int, int], list[str]] = {}
    for name, per_case in found.items():
        missed, spurious = [], []
        for k, (case, modes) in enumerate(zip(cases, per_case)):
            match = pair(modes, case.truth)
            for i, (f, z) in enumerate(case.truth):
                if i in match:
                    continue
                j = min((j for j in range(len(case.truth)) if j != i),
                        key=lambda j: abs(case.truth[j][0] / f - 1))
                d = abs(case.truth[j][0] / f - 1)
                missed.append(f"seed {RANDOM_SEEDS[k]}: ({f:.3f} Hz, {100 * z:.1f} %, "
                              f"{100 * d:.1f} %, {'overlap' if d < z + case.truth[j][1] else 'apart'})")
                missed_by.setdefault((k, i), []).append(name)
            used = set(match.values())
            lo, hi = case.band_hz
            spurious += [f"seed {RANDOM_SEEDS[k]}: ({f:.3f} Hz, {100 * z:.1f} %, "
                         f"{100 * _nearest(f, [t for t, _ in case.truth]):.1f} %)"
                         for j, (f, z) in enumerate(modes) if j not in used and lo <= f <= hi]
        print(f"\n{name}: {len(missed)} missed (f, ξ, nearest other true mode, half-power "
              f"bands)", *missed, sep="\n  ")
        print(f"{name}: {len(spurious)} spurious (f, ξ, nearest true mode)",
              *(spurious if len(spurious) <= 40 else spurious[:40] + ["…"]), sep="\n  ")
    print("\nmissed true modes and the methods that miss them:")
    for (k, i), names in sorted(missed_by.items()):
        f, z = cases[k].truth[i]
        print(f"  seed {RANDOM_SEEDS[k]} {f:.3f} Hz ({100 * z:.1f} %): "
              f"{len(names)} of {len(METHODS)} ({', '.join(SHORT[n] for n in names)})")
    return found


def _peak_mib(call) -> float:
    tracemalloc.start()
    call()
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    return peak / 2**20


SPEED_SEEDS = (7, *HOLD_OUT)
"""Timing: the records of these seeds (7 was the only one up to version 0.6.2; the time of a
record depends on how far its model orders grow)."""


def speed() -> None:
    print("| minutes | identify median (s) | koma median (s) | koma / identify: median "
          "(lowest–highest record) | identify peak (MiB) | koma peak (MiB) | input (MiB) | "
          "identify peak / input |")
    print("|---|---|---|---|---|---|---|---|")
    for minutes in (10, 20, 40, 60):
        best = []                                  # (identify, koma) best of REPEAT, per seed
        for case in synthetic(WIDE, list(SPEED_SEEDS), minutes=minutes):
            times = [(run(lsce, case, True)[1], run(koma_covssi, case, False)[1])
                     for _ in range(REPEAT)]
            best.append([min(t) for t in zip(*times)])
        t_lsce, t_koma = np.median(best, axis=0)
        ratios = [k / i for i, k in best]
        y, fs = preprocess(case.data, case.fs_hz, case.band_hz[1], 4.0)
        m_lsce = _peak_mib(lambda: lsce(case.data, case.fs_hz, case.band_hz))
        m_koma = _peak_mib(lambda: koma_covssi(y, fs, case.band_hz))
        size = case.data.nbytes / 2**20
        print(f"| {minutes} | {t_lsce:.3f} | {t_koma:.3f} | {np.median(ratios):.2f} "
              f"({min(ratios):.2f}–{max(ratios):.2f}) | {m_lsce:.0f} | {m_koma:.0f} | {size:.0f} | "
              f"{m_lsce / size:.1f} |", flush=True)

if __name__ == "__main__":
    what = sys.argv[1] if len(sys.argv) > 1 else "all"
    if what in ("accuracy", "all"):
        accuracy()
    if what in ("speed", "all"):
        speed()
    if what == "random":  # ≈ 6 min, as long as accuracy: run on purpose, not in "all"
        random_check()
