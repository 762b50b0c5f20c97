"""Known-truth cases of the general OMA benchmarks (not tests): the two shared reference data
sets and synthetic wide-band systems of ``simulate.mdof``. Each case is a list of records
``Case(name, data, fs_hz, band_hz, truth, scored)``; ``truth`` is (f Hz, ξ) per true mode, and
``scored`` says which of them enter the error means (all but the shear frame's lowest mode,
on which the reference tools disagree by 0.4 %)."""

from __future__ import annotations

import gzip
import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from damper_report.simulate.mdof import simulate_modes

SHARED = Path(__file__).resolve().parents[2] / "shared" / "data"
"""The shared reference data (``../shared/data`` beside the work tree)."""


@dataclass(frozen=True, eq=False)
class Case:
    name: str
    data: np.ndarray
    fs_hz: float
    band_hz: tuple[float, float]
    truth: tuple[tuple[float, float], ...]
    scored: tuple[bool, ...]


@dataclass(frozen=True)
class System:
    """A synthetic structure: modes (Hz, fraction) inside ``band_hz`` and above it."""

    name: str
    frequency_hz: tuple[float, ...]
    damping_ratio: tuple[float, ...]
    band_hz: tuple[float, float]
    fs_hz: float
    shape_seed: int

    def shapes(self, channels: int = 6) -> np.ndarray:
        return np.random.default_rng(self.shape_seed).uniform(
            -1.0, 1.0, (channels, len(self.frequency_hz)))


WIDE = System("wide 0.5–12 Hz", (0.62, 1.48, 1.55, 3.2, 5.1, 5.3, 8.4, 11.0, 17.0),
              (0.02, 0.01, 0.015, 0.03, 0.012, 0.02, 0.04, 0.05, 0.03), (0.5, 12.0), 100.0, 7)
"""8 modes in a band 24× its lower edge, two close pairs (4.7 % and 3.9 % apart), 1–5 %, one
mode above the band."""
LOW = System("low 0.2–6 Hz", (0.26, 0.61, 0.64, 1.3, 2.2, 3.45, 3.58, 5.1, 9.0),
             (0.015, 0.02, 0.01, 0.03, 0.05, 0.012, 0.018, 0.025, 0.02), (0.2, 6.0), 50.0, 11)
"""8 modes in a band 30× its lower edge, close pairs 4.9 % and 3.8 % apart, 1–5 %."""
HIGH_RATE = System("high-rate 1–15 Hz at 256 Hz", (1.21, 2.35, 2.48, 3.9, 5.2, 6.6, 7.9, 9.1, 10.4,
                                                     12.2, 13.9, 25.0, 38.0),
                   (0.012, 0.02, 0.015, 0.025, 0.01, 0.03, 0.018, 0.022, 0.015, 0.03, 0.02,
                    0.02, 0.02), (1.0, 15.0), 256.0, 5)
"""11 modes in 1.2–13.9 Hz (a pair 5.5 % apart), 1–3 %, two above the band, sampled at 256 Hz
(17× the band's upper edge): the regime of a measured building or footbridge, added after
the settings were chosen and never tuned on."""
SNR_NOISE = 0.1
"""Sensor noise at 10 % of each channel's rms: SNR 20 dB."""


def synthetic(system: System, seeds, minutes: float = 20.0, channels: int = 6) -> list[Case]:
    """Records of ``system``: 6 channels, white forces at every sensor, SNR 20 dB."""
    lo, hi = system.band_hz
    truth = tuple((f, z) for f, z in zip(system.frequency_hz, system.damping_ratio)
                  if lo <= f <= hi)
    out = []
    for seed in seeds:
        rec = simulate_modes(system.frequency_hz, system.damping_ratio, system.shapes(channels),
                             minutes * 60.0, system.fs_hz, noise=SNR_NOISE, seed=seed)
        out.append(Case(f"{system.name} seed {seed}", rec.data, system.fs_hz, system.band_hz,
                        truth, (True,) * len(truth)))
    return out


def _csv(path: Path) -> tuple[np.ndarray, float]:
    with gzip.open(path, "rt") as f:
        table = np.loadtxt(f, delimiter=",", skiprows=1)
    return table[:, 1:], float(1.0 / np.median(np.diff(table[:, 0])))


def shared(name: str) -> Case:
    """``koma_shearframe`` or ``cheynet_bridge``: the consensus modes, plus the shear frame's
    lowest shipped mode (must be found, not scored)."""
    ref = json.loads((SHARED / f"{name}.reference.json").read_text())
    data, fs = _csv(next(SHARED.glob(f"{name}_*Hz.csv.gz")))
    truth = list(zip(ref["consensus_frequency_hz"], ref["consensus_damping_ratio"]))
    scored = [True] * len(truth)
    low = ref["shipped_frequency_hz"][0]
    if min(f for f, _ in truth) > 1.5 * low:
        truth.insert(0, (low, ref["shipped_damping_ratio"][0]))
        scored.insert(0, False)
    return Case(name, data, fs, tuple(ref["band_hz"]), tuple(truth), tuple(scored))


def pyoma_example() -> Case:
    """pyOMA-2's own example (``pyoma2.functions.gen.example_data``, benchmark-only): a 5-DOF
    shear building, a white force at every floor, accelerations with 10 % process and sensor
    noise, 300 s at 100 Hz, ξ = 2 % in every mode (0.89–6.0 Hz); band 0.5–7 Hz."""
    from pyoma2.functions.gen import example_data

    data, _, (frequency_hz, damping_ratio, _) = example_data()
    truth = tuple((float(f), float(damping_ratio)) for f in frequency_hz)
    return Case("pyOMA-2 5-DOF example", data, 100.0, (0.5, 7.0), truth, (True,) * len(truth))



def random_structures(seeds) -> list[Case]:
    """Random structures nobody tuned on (a held-out generality check of general OMA). Per
    seed, from ``np.random.default_rng(1000 + seed)``: 6 base frequencies log-uniform in
    0.4–7 Hz, each kept only if ≥ 8 % above the last kept one, plus one close partner
    2.5–5 % above a random kept mode (5–7 modes in all); damping ratios uniform 0.8–5 %;
    shapes uniform(−1, 1) on 6 channels. 20 min at 50 Hz, white forces at the sensors,
    SNR 20 dB (noise 0.1, simulation seed ``seed``); band 0.3–8 Hz, every mode inside it."""
    out = []
    for seed in seeds:
        rng = np.random.default_rng(1000 + seed)
        base = np.sort(np.exp(rng.uniform(np.log(0.4), np.log(7.0), 6)))
        f = [base[0]]
        for x in base[1:]:
            if x / f[-1] > 1.08:
                f.append(x)
        f.append(f[rng.integers(len(f))] * rng.uniform(1.025, 1.05))
        f = np.sort(f)
        xi = rng.uniform(0.008, 0.05, len(f))
        shapes = rng.uniform(-1.0, 1.0, (6, len(f)))
        rec = simulate_modes(f, xi, shapes, 1200.0, 50.0, noise=SNR_NOISE, seed=seed)
        truth = tuple((float(a), float(b)) for a, b in zip(f, xi))
        out.append(Case(f"random seed {seed}: {len(f)} modes {f[0]:.2f}–{f[-1]:.2f} Hz",
                        rec.data, 50.0, (0.3, 8.0), truth, (True,) * len(truth)))
    return out
