"""Benchmark of ``damper_report.oma.identify`` (not a test): time, peak memory and accuracy
on 10, 30 and 60 minutes of 6-channel, 100 Hz data with known modes, the IRF-estimator
study behind the defaults, and bounce/pitch accuracy on simulated vehicle trips with the rule
file's settings. Run: ``PYTHONPATH=src python benchmarks/bench_identify.py``."""

from __future__ import annotations

import time
import tracemalloc
from dataclasses import replace

import numpy as np
from scipy import signal

from damper_report.assessment.ruleset import load_rules
from damper_report.oma import Identification, OmaSettings, identify
from damper_report.oma.lsce import physical_poles, regression
from damper_report.oma.preprocess import preprocess
from damper_report.oma.stabilisation import coded_poles, pick_modes
from damper_report.simulate.mdof import simulate_modes
from damper_report.simulate.trip import simulate_trip, states_for
from damper_report.simulate.vehicle import eigen_modes, find_mode
from damper_report.simulate.vehiclefile import load_vehicle

VEHICLE_CASES = [("zeta1", 1.0), ("zeta1", 0.7), ("zeta1", 0.3), ("zeta2", 0.5), ("zeta3", 0.2)]
"""Damper cases of the vehicle-trip study (hypothesis, ε)."""
ROUND_1 = {"irf_start_s": 0.0, "responses": None, "column_codes": ("s",), "min_fully_stable": 0}
"""The identification settings before round 2 (with the rule file's 12 s or the 4 s IRF)."""

# car-like: roll 0.8, bounce 1.47, pitch 2.10 Hz in band; bogie-like modes above it
FREQ_HZ = [0.8, 1.47, 2.10, 5.0, 7.5, 9.0, 18.0]
DAMPING = [0.05, 0.03, 0.035, 0.08, 0.06, 0.07, 0.05]
IN_BAND = 3
CAR_BODY = OmaSettings(irf_length_s=4.0, order_max=40)
"""The narrow-band settings these tables were measured with (the defaults before issue 10;
the defaults now follow the band, see bench_peers.py)."""


def shapes() -> np.ndarray:
    return np.random.default_rng(1).uniform(-1.0, 1.0, (6, len(FREQ_HZ)))


def errors(ident, f_true, z_true):
    """Relative frequency and damping errors of the nearest identified mode (NaN if none
    within 3 %)."""
    out = []
    for f, z in zip(f_true, z_true):
        near = [m for m in ident.modes if abs(m.frequency_hz / f - 1) < 0.03]
        m = min(near, key=lambda m: abs(m.frequency_hz - f)) if near else None
        out.append((m.frequency_hz / f - 1, m.damping_ratio / z - 1) if m else (np.nan,) * 2)
    return np.array(out)


def timing(minutes: float, repeat: int = 7):
    rec = simulate_modes(FREQ_HZ, DAMPING, shapes(), minutes * 60.0, seed=0)
    identify(rec.data, rec.fs_hz, settings=CAR_BODY)
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        identify(rec.data, rec.fs_hz, settings=CAR_BODY)
        times.append(time.perf_counter() - t0)
    tracemalloc.start()
    identify(rec.data, rec.fs_hz, settings=CAR_BODY)
    peak = tracemalloc.get_traced_memory()[1] / 2**20
    tracemalloc.stop()
    return min(times), float(np.median(times)), peak, rec.data.nbytes / 2**20


def accuracy(minutes: float, seeds=range(8), **overrides):
    errs = []
    for seed in seeds:
        rec = simulate_modes(FREQ_HZ, DAMPING, shapes(), minutes * 60.0, seed=100 + seed)
        errs.append(errors(identify(rec.data, rec.fs_hz, settings=CAR_BODY, **overrides),
                           FREQ_HZ[:IN_BAND], DAMPING[:IN_BAND]))
    e = np.array(errs)                                       # seeds × modes × (f, ξ)
    rms = np.sqrt(np.nanmean(e**2, axis=0)) * 100
    bias = np.nanmean(e, axis=0) * 100
    return rms, bias, np.isnan(e[:, :, 0]).sum(axis=0)


def identify_welch(data, fs_hz, nperseg_s: float) -> Identification:
    """The identify chain with Welch-averaged (Hann) cross-spectra turned into correlations,
    instead of the exact zero-padded FFT correlation: the estimator comparison only."""
    s = CAR_BODY
    y, fs = preprocess(data, fs_hz, s.band_hz[1], s.oversampling)
    n_lags = int(round(s.irf_length_s * fs))
    _, csd = signal.csd(y[:, :, None], y[:, None, :], fs, nperseg=int(nperseg_s * fs),
                        return_onesided=False, axis=0)
    irf = np.fft.ifft(csd, axis=0).real[:n_lags]
    reg = regression(irf, 1.0 / fs, s.order_max)
    orders = range(s.order_min, s.order_max + 1, s.order_step)
    poles = coded_poles(physical_poles(reg, orders, s.band_hz, s.max_damping_ratio), s)
    modes, missing = pick_modes(poles, s)
    return Identification(modes, missing, None, s, fs)


def accuracy_welch(minutes: float, nperseg_s: float, seeds=range(8)):
    errs = []
    for seed in seeds:
        rec = simulate_modes(FREQ_HZ, DAMPING, shapes(), minutes * 60.0, seed=100 + seed)
        errs.append(errors(identify_welch(rec.data, rec.fs_hz, nperseg_s),
                           FREQ_HZ[:IN_BAND], DAMPING[:IN_BAND]))
    e = np.array(errs)
    return (np.sqrt(np.nanmean(e**2, axis=0)) * 100, np.nanmean(e, axis=0) * 100,
            np.isnan(e[:, :, 0]).sum(axis=0))


def vehicle_trips(speed_kmh: float, seeds, minutes: float = 10.0):
    """(recording, eigen truth {name: (Hz, fraction)}) of every damper case and seed."""
    vehicle = load_vehicle(None)
    for hypothesis, eps in VEHICLE_CASES:
        states = states_for(hypothesis, eps) if eps < 1 else (1.0, 1.0, 1.0, 1.0)
        modes = eigen_modes(vehicle, states)
        truth = {n: (find_mode(modes, n).frequency_hz, find_mode(modes, n).damping_ratio)
                 for n in ("bounce", "pitch")}
        for seed in seeds:
            yield simulate_trip(vehicle, states, speed_kmh=speed_kmh, minutes=minutes,
                                seed=seed), truth


def vehicle_accuracy(trips, **overrides):
    """Per mode (bounce, pitch): missed count, frequency rms / max and damping mean / rms of the
    relative errors (%), with the rule file's settings and ``overrides``."""
    rules = load_rules(None)
    errs = {"bounce": [], "pitch": []}
    for rec, truth in trips:
        ident = identify(rec.data, rec.fs_hz,
                         settings=replace(rules.oma_settings(rec.channels), **overrides))
        for name, (f, z) in truth.items():
            m = ident.mode(name)
            errs[name].append((m.frequency_hz / f - 1, m.damping_ratio / z - 1) if m
                              else (np.nan, np.nan))
    out = {}
    for name, e in errs.items():
        e = np.array(e) * 100
        ok = e[~np.isnan(e[:, 0])]
        if not len(ok):
            out[name] = (len(e), len(e), *[np.nan] * 4)
            continue
        out[name] = (len(e) - len(ok), len(e), np.sqrt(np.mean(ok[:, 0] ** 2)),
                     np.abs(ok[:, 0]).max(), ok[:, 1].mean(), np.sqrt(np.mean(ok[:, 1] ** 2)))
    return out


def vehicle_table() -> None:
    print("Vehicle trips, 10 min, 4 channels, ERRI low (rule-file settings): relative errors %")
    print("| speed, seeds | settings | mode | missed | f rms | f max | ξ mean | ξ rms |")
    print("|---|---|---|---|---|---|---|---|")
    studies = [(80.0, range(100, 104)), (80.0, range(200, 212)), (60.0, range(100, 102)),
               (100.0, range(100, 102))]
    settings = [("round 1, IRF 12 s", {**ROUND_1, "irf_length_s": 12.0}),
                ("round 1, IRF 4 s", {**ROUND_1, "irf_length_s": 4.0}), ("defaults", {})]
    for speed, seeds in studies:
        trips = list(vehicle_trips(speed, seeds))
        for label, overrides in settings:
            if label != "defaults" and seeds != range(100, 104):
                continue
            for name, (miss, n, f_rms, f_max, z_mean, z_rms) in vehicle_accuracy(
                    trips, **overrides).items():
                print(f"| {speed:.0f} km/h, {seeds.start}–{seeds.stop - 1} | {label} | {name} | "
                      f"{miss}/{n} | {f_rms:.2f} | {f_max:.2f} | {z_mean:+.1f} | {z_rms:.1f} |")


def fmt(v):
    return " / ".join(f"{x:.2f}" for x in v)


def main() -> None:
    vehicle_table()
    print()
    print("| minutes | best time (ms) | median (ms) | peak traced memory (MiB) | input (MiB) |")
    print("|---|---|---|---|---|")
    for minutes in (10, 20, 30, 60):
        best, med, peak, size = timing(minutes)
        print(f"| {minutes} | {best * 1e3:.0f} | {med * 1e3:.0f} | {peak:.0f} | {size:.0f} |")
    print()
    print("Accuracy over 8 records (modes 0.8 / 1.47 / 2.10 Hz): rms and mean error in %, "
          "missed")
    print("| minutes | settings | f rms | ξ rms | ξ mean | missed |")
    print("|---|---|---|---|---|---|")
    cases = [(10, {}), (30, {}), (60, {}),
             (10, {"irf_length_s": 8.0}), (10, {"irf_length_s": 12.0}),
             (10, {"irf_method": "rd"}), (10, {"references": (0, 1)})]
    for minutes, overrides in cases:
        rms, bias, missed = accuracy(minutes, **overrides)
        label = ", ".join(f"{k}={v}" for k, v in overrides.items()) or "defaults"
        print(f"| {minutes} | {label} | {fmt(rms[:, 0])} | {fmt(rms[:, 1])} | "
              f"{fmt(bias[:, 1])} | {' / '.join(map(str, missed))} |")
    for nperseg_s in (20.0, 40.0, 80.0):
        rms, bias, missed = accuracy_welch(10, nperseg_s)
        print(f"| 10 | Welch correlation, {nperseg_s:.0f} s Hann segments | {fmt(rms[:, 0])} | "
              f"{fmt(rms[:, 1])} | {fmt(bias[:, 1])} | {' / '.join(map(str, missed))} |")


if __name__ == "__main__":
    main()
