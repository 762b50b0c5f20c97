"""identify (NExT-LSCE) against other Python OMA libraries on the same data: the MDOF known
truth and simulated vehicle trips. Not a test. The libraries are no project dependencies; they
live in a separate venv:

    python -m venv /work/bench-venv
    /work/bench-venv/bin/pip install koma-python pyOMA-2 sdypy-EMA simpleeval annotated-types
    PYTHONPATH=src:benchmarks /work/bench-venv/bin/python -W ignore benchmarks/bench_compare.py

Every method sees the same decimated data (``oma.preprocess``, 100 → 12.5 Hz) and the band
0.5–3 Hz. Automatic methods get no frequency hint and return their list of modes; the
evaluation takes the mode nearest to each true one (within 3 %) and counts the rest of the band
as spurious. pyOMA-2's EFDD and sdypy-EMA have no automatic selection: they are given the TRUE
frequencies as hints (rows marked "hinted"), so their spurious count is 0 by construction and
their accuracy is an upper bound of what they would do in service."""

from __future__ import annotations

import time
from functools import partial

import numpy as np
from koma import clustering, oma
from pyoma2.algorithms.data.run_params import Clustering
from pyoma2.algorithms.fdd import EFDD
from pyoma2.algorithms.ssi import SSI
from pyoma2.setup.single import SingleSetup
from sdypy import EMA

from bench_identify import CAR_BODY, DAMPING, FREQ_HZ, IN_BAND, shapes, vehicle_trips
from damper_report.assessment.ruleset import load_rules
from damper_report.oma import identify
from damper_report.oma.preprocess import preprocess
from damper_report.simulate.mdof import simulate_modes
from quiet import quiet

BAND_HZ = (0.5, 3.0)
PYOMA_PRESETS = ("Magalhaes", "Reynders", "Neu", "Kvaale", "Dederichs", "hdbscan", "affinity",
                 "spectral", "optics", "hier_avg", "hier_sing", "hier_sing_nodc")
"""Every ``Clustering(quick=...)`` configuration of pyOMA-2 1.4.3."""
BUDGET_S = 120.0
"""Time limit of one method on one data set (s): no further record is started after it."""
SDYPY_LAGS = 128
"""Positive lags of the half-spectra given to sdypy-EMA (10.2 s at 12.5 Hz): the shortest power
of two that leaves its order-40 LSCF enough frequency lines in 0–3 Hz."""
SDYPY_SCALE = 100.0
"""Frequency axis × 100 for sdypy-EMA: ``select_closest_poles`` searches in windows of fixed
width in Hz (≥ 2 Hz, made for kHz FRFs), wider than this whole band. Damping is unchanged."""


def decimated(data, fs_hz):
    return preprocess(data, fs_hz, BAND_HZ[1], 4.0)


def in_band(modes):
    return [(f, z) for f, z in modes if BAND_HZ[0] <= f <= BAND_HZ[1]]


def lsce_modes(data, fs_hz, settings, hints):
    """damper-report's ``identify`` with its default (MDOF) or rule-file (vehicle) settings."""
    ident = identify(data, fs_hz, settings=settings)
    return [(m.frequency_hz, m.damping_ratio) for m in ident.modes]


def koma_modes(data, fs_hz, settings, hints, block_rows: int = 25, orders=range(4, 62, 2)):
    """koma covariance SSI: stable poles (koma's default criteria, stability level 2), HDBSCAN
    clusters, cluster medians."""
    y, fs = decimated(data, fs_hz)
    lambd, phi, order_of = oma.covssi(y, fs, block_rows, list(orders), showinfo=False)
    stab = oma.find_stable_poles(lambd, phi, order_of, 2,
                                 valid_range={"freq": [2 * np.pi * f for f in BAND_HZ],
                                              "damping": [0, 0.2]}, indicator="freq")
    lam, ph, order = stab[0], stab[1], stab[2]
    if len(lam) < 5:
        return []
    pc = clustering.PoleClusterer(lam, ph, order, min_samples=5, min_cluster_size=5)
    grouped = clustering.group_clusters(*pc.postprocess(prob_threshold=0.5))
    xi, omega_n = grouped[0], grouped[1]
    return in_band((float(np.median(w)) / (2 * np.pi), float(np.median(z)))
                   for z, w in zip(xi, omega_n))


def pyoma_ssi_modes(data, fs_hz, settings, hints, preset: str):
    """pyOMA-2 SSI-cov (25 block rows, orders 4–60 step 2, its default hard and soft criteria),
    then its automatic clustering ``quick=preset`` limited to the band."""
    y, fs = decimated(data, fs_hz)
    setup = SingleSetup(y, fs=fs)
    ssi = SSI(name="ssi", br=25, ordmin=4, ordmax=60, step=2, method="cov")
    ssi.add_clustering(Clustering(name=preset, quick=preset, freqlim=BAND_HZ))
    setup.add_algorithms(ssi)
    quiet(setup.run_by_name, "ssi")
    quiet(ssi.run_clustering, preset)
    res = ssi.result.clustering_results[preset]
    return in_band(zip(np.atleast_1d(res.Fn).tolist(), np.atleast_1d(res.Xi).tolist()))


def pyoma_efdd_modes(data, fs_hz, settings, hints):
    """pyOMA-2 EFDD with its defaults (1024-sample segments, DF1 0.1 Hz, DF2 1 Hz, MAC 0.85) at
    the hinted frequencies: it has no automatic peak picking."""
    y, fs = decimated(data, fs_hz)
    setup = SingleSetup(y, fs=fs)
    efdd = EFDD(name="efdd", nxseg=1024)
    setup.add_algorithms(efdd)
    quiet(setup.run_by_name, "efdd")
    quiet(efdd.mpe, sel_freq=list(hints))
    return in_band(zip(efdd.result.Fn.tolist(), efdd.result.Xi.tolist()))


def half_spectra(y, fs, n_lags: int):
    """Positive half-spectra of every channel pair, (pairs, lines), and their frequencies (Hz):
    the rFFT of the unbiased correlation at lags 0 … n_lags − 1."""
    n = y.shape[0]
    nfft = 2 ** int(np.ceil(np.log2(2 * n)))
    spec = np.fft.rfft(y - y.mean(axis=0), nfft, axis=0)
    corr = np.fft.irfft(spec[:, :, None] * spec[:, None, :].conj(), nfft, axis=0)[:n_lags]
    corr /= (n - np.arange(n_lags))[:, None, None]
    half = np.fft.rfft(corr, 2 * n_lags, axis=0)
    return half.reshape(half.shape[0], -1).T, np.fft.rfftfreq(2 * n_lags, 1 / fs)


def sdypy_modes(data, fs_hz, settings, hints):
    """sdypy-EMA LSCF (orders up to 40) on the half-spectra of all channel pairs in the band,
    poles taken by ``select_closest_poles`` at the hinted frequencies: it has no automatic pole
    selection (the alternative is its GUI)."""
    y, fs = decimated(data, fs_hz)
    frf, freq = half_spectra(y, fs, SDYPY_LAGS)
    model = EMA.Model(frf=frf, freq=freq * SDYPY_SCALE, lower=BAND_HZ[0] * SDYPY_SCALE,
                      upper=BAND_HZ[1] * SDYPY_SCALE, pol_order_high=20)
    quiet(model.get_poles, method="lscf", show_progress=False)
    quiet(model.select_closest_poles, np.asarray(hints) * SDYPY_SCALE, f_window=1)
    return in_band(zip((model.nat_freq / SDYPY_SCALE).tolist(), model.nat_xi.tolist()))


def score(modes, truth):
    """Relative (f, ξ) errors of the nearest mode to each true (f, ξ), NaN when none within
    3 %, and the number of band modes near no true mode (spurious)."""
    out = []
    for f, z in truth:
        near = [m for m in modes if abs(m[0] / f - 1) < 0.03]
        m = min(near, key=lambda m: abs(m[0] - f)) if near else None
        out.append((m[0] / f - 1, m[1] / z - 1) if m else (np.nan, np.nan))
    spurious = sum(all(abs(m[0] / f - 1) >= 0.03 for f, _ in truth) for m in in_band(modes))
    return out, spurious


def study(cases, method):
    """cases: (data, fs, truth [(f, ξ)], settings), stopped after ``BUDGET_S``. Returns records
    run, median and best time (s), total spurious and per true mode: missed, f rms %, ξ mean %,
    ξ rms %."""
    errs, times, spurious = [], [], 0
    for data, fs, truth, settings in cases:
        if sum(times) > BUDGET_S:
            break
        t0 = time.perf_counter()
        modes = method(data, fs, settings, [f for f, _ in truth])
        times.append(time.perf_counter() - t0)
        e, s = score(modes, truth)
        errs.append(e)
        spurious += s
    e = np.array(errs) * 100                                      # cases × modes × (f, ξ)
    with np.errstate(invalid="ignore"):
        return (len(times), float(np.median(times)), min(times), spurious, np.isnan(e[:, :, 0]).sum(axis=0),
                np.sqrt(np.nanmean(e[:, :, 0] ** 2, axis=0)), np.nanmean(e[:, :, 1], axis=0),
                np.sqrt(np.nanmean(e[:, :, 1] ** 2, axis=0)))


def fmt(v, digits=2):
    return " / ".join(f"{x:.{digits}f}" for x in v)


METHODS = [("identify (NExT-LSCE)", lsce_modes),
           ("koma covssi + HDBSCAN", koma_modes),
           *((f"pyOMA-2 SSI-cov + {p}", partial(pyoma_ssi_modes, preset=p))
             for p in PYOMA_PRESETS),
           ("pyOMA-2 EFDD, **hinted**", pyoma_efdd_modes),
           ("sdypy-EMA LSCF, **hinted**", sdypy_modes)]


def main() -> None:
    truth = list(zip(FREQ_HZ[:IN_BAND], DAMPING[:IN_BAND]))
    mdof = [(r.data, r.fs_hz, truth, CAR_BODY) for r in
            (simulate_modes(FREQ_HZ, DAMPING, shapes(), 600.0, seed=100 + s) for s in range(8))]
    rules = load_rules(None)
    vehicle = [(rec.data, rec.fs_hz, [t["bounce"], t["pitch"]], rules.oma_settings(rec.channels))
               for rec, t in vehicle_trips(80.0, range(100, 104))]
    print("| data | method | records | median / best time (s) | missed | spurious | f rms % "
          "| ξ mean % | ξ rms % |")
    print("|---|---|---|---|---|---|---|---|---|")
    for label, cases in (("MDOF 0.8/1.47/2.10 Hz, 10 min, 6 ch", mdof),
                         ("vehicle 80 km/h, 10 min, 4 ch: bounce / pitch", vehicle)):
        for name, method in METHODS:
            n, t, best, spurious, missed, f_rms, z_mean, z_rms = study(cases, method)
            print(f"| {label} | {name} | {n} | {t:.2f} / {best:.2f} | {' / '.join(map(str, missed))} | "
                  f"{spurious} | {fmt(f_rms)} | {fmt(z_mean, 1)} | {fmt(z_rms, 1)} |",
                  flush=True)


if __name__ == "__main__":
    main()
