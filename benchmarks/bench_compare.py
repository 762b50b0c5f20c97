"""identify (NExT-LSCE) against koma's covariance SSI with automatic selection (stable poles +
HDBSCAN pole clustering), on the same data: the MDOF known truth and simulated vehicle trips.
Not a test. Needs koma-python in a separate venv (it is no project dependency):

    python -m venv /work/bench-venv && /work/bench-venv/bin/pip install koma-python
    PYTHONPATH=src /work/bench-venv/bin/python benchmarks/bench_compare.py

Both methods see the same decimated data (``oma.preprocess``, 100 → 12.5 Hz) and no frequency
hint: each returns its automatic list of modes, and the evaluation takes the mode nearest to
each true one (within 3 %)."""

from __future__ import annotations

import time

import numpy as np
from koma import clustering, oma

from bench_identify import DAMPING, FREQ_HZ, IN_BAND, shapes, vehicle_trips
from damper_report.assessment.ruleset import load_rules
from damper_report.oma import identify
from damper_report.oma.preprocess import preprocess
from damper_report.simulate.mdof import simulate_modes

BAND_HZ = (0.5, 3.0)


def koma_modes(data, fs_hz, block_rows: int = 25, orders=range(4, 62, 2)):
    """(frequency Hz, damping ratio) of koma's automatically clustered covariance-SSI modes in
    ``BAND_HZ``: stable poles (koma's default criteria, stability level 2), HDBSCAN clusters."""
    y, fs = preprocess(data, fs_hz, BAND_HZ[1], 4.0)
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
    return [(float(np.median(w)) / (2 * np.pi), float(np.median(z))) for z, w in zip(xi, omega_n)
            if BAND_HZ[0] <= np.median(w) / (2 * np.pi) <= BAND_HZ[1]]


def lsce_modes(data, fs_hz, settings=None):
    ident = identify(data, fs_hz, settings=settings)
    return [(m.frequency_hz, m.damping_ratio) for m in ident.modes]


def errors(modes, truth):
    """Relative (f, ξ) errors of the nearest mode to each true (f, ξ); NaN when none in 3 %."""
    out = []
    for f, z in truth:
        near = [m for m in modes if abs(m[0] / f - 1) < 0.03]
        m = min(near, key=lambda m: abs(m[0] - f)) if near else None
        out.append((m[0] / f - 1, m[1] / z - 1) if m else (np.nan, np.nan))
    return out


def study(cases, method):
    """cases: (data, fs, truth [(f, ξ)], settings); returns median time (s) and per true mode:
    missed, f rms %, ξ mean %, ξ rms %."""
    errs, times = [], []
    for data, fs, truth, settings in cases:
        t0 = time.perf_counter()
        modes = method(data, fs, settings)
        times.append(time.perf_counter() - t0)
        errs.append(errors(modes, truth))
    e = np.array(errs) * 100                                      # cases × modes × (f, ξ)
    return (float(np.median(times)), np.isnan(e[:, :, 0]).sum(axis=0),
            np.sqrt(np.nanmean(e[:, :, 0] ** 2, axis=0)), np.nanmean(e[:, :, 1], axis=0),
            np.sqrt(np.nanmean(e[:, :, 1] ** 2, axis=0)))


def fmt(v, digits=2):
    return " / ".join(f"{x:.{digits}f}" for x in v)


def main() -> None:
    truth = list(zip(FREQ_HZ[:IN_BAND], DAMPING[:IN_BAND]))
    mdof = [(r.data, r.fs_hz, truth, None) for r in
            (simulate_modes(FREQ_HZ, DAMPING, shapes(), 600.0, seed=100 + s) for s in range(8))]
    rules = load_rules(None)
    vehicle = [(rec.data, rec.fs_hz, [t["bounce"], t["pitch"]], rules.oma_settings(rec.channels))
               for rec, t in vehicle_trips(80.0, range(100, 104))]
    print("| data | method | median time (s) | missed | f rms % | ξ mean % | ξ rms % |")
    print("|---|---|---|---|---|---|---|")
    methods = [("identify (NExT-LSCE)", lsce_modes),
               ("koma covssi + HDBSCAN", lambda d, fs, s: koma_modes(d, fs))]
    for label, cases in (("MDOF 0.8/1.47/2.10 Hz, 8 × 10 min, 6 ch", mdof),
                         ("vehicle 80 km/h, 20 × 10 min, 4 ch: bounce / pitch", vehicle)):
        for name, method in methods:
            t, missed, f_rms, z_mean, z_rms = study(cases, method)
            print(f"| {label} | {name} | {t:.2f} | {' / '.join(map(str, missed))} | "
                  f"{fmt(f_rms)} | {fmt(z_mean, 1)} | {fmt(z_rms, 1)} |")


if __name__ == "__main__":
    main()
