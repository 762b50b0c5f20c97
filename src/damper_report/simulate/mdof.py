"""A linear multi-degree-of-freedom test system with known modes, driven by broadband noise.

The system is built in modal coordinates, ``η_r'' + 2 ξ_r ω_r η_r' + ω_r² η_r = φ_rᵀ u``, with
white forces ``u`` at the sensor points and accelerations ``y = Φ η''`` as outputs, so the
frequencies (Hz), damping ratios (fraction) and real shapes of the truth are exact. It is
simulated by ``simulate.lti`` and serves as the known truth of the OMA tests and benchmarks.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from damper_report.errors import InputError
from damper_report.simulate.lti import simulate


@dataclass(frozen=True, eq=False)
class ModalTruth:
    """The exact modes: frequencies (Hz), damping ratios (fraction), shapes (n_channels, n_modes)."""

    frequency_hz: np.ndarray
    damping_ratio: np.ndarray
    shapes: np.ndarray


@dataclass(frozen=True, eq=False)
class MdofRecord:
    """Simulated accelerations (n_samples, n_channels) in m/s² at ``fs_hz``, and the truth."""

    data: np.ndarray
    fs_hz: float
    truth: ModalTruth


def state_space(truth: ModalTruth):
    """``(A, B, C, D)`` of the modal system: input forces at the channels, output accelerations."""
    omega = 2 * np.pi * np.asarray(truth.frequency_hz, dtype=float)
    zeta = np.asarray(truth.damping_ratio, dtype=float)
    phi = np.asarray(truth.shapes, dtype=float)
    n = omega.size
    stiffness, damping = np.diag(omega**2), np.diag(2 * zeta * omega)
    a = np.block([[np.zeros((n, n)), np.eye(n)], [-stiffness, -damping]])
    b = np.vstack([np.zeros((n, phi.shape[0])), phi.T])
    c = phi @ np.hstack([-stiffness, -damping])
    d = phi @ phi.T
    return a, b, c, d


def simulate_modes(frequency_hz, damping_ratio, shapes, duration_s: float,
                   fs_hz: float = 100.0, noise: float = 0.05, seed: int = 0) -> MdofRecord:
    """Response to independent unit white forces at every channel, sampled at ``fs_hz`` for
    ``duration_s`` seconds, plus white sensor noise of ``noise`` times each channel's rms.
    ``shapes`` is (n_channels, n_modes); the generator is seeded for reproducibility."""
    truth = ModalTruth(np.asarray(frequency_hz, dtype=float),
                       np.asarray(damping_ratio, dtype=float),
                       np.asarray(shapes, dtype=float))
    if truth.shapes.shape != (truth.shapes.shape[0], truth.frequency_hz.size) \
            or truth.damping_ratio.shape != truth.frequency_hz.shape:
        raise InputError("mdof: shapes must be (n_channels, n_modes) and damping ratios one per "
                         "frequency")
    rng = np.random.default_rng(seed)
    n_samples = int(round(duration_s * fs_hz))
    forces = rng.standard_normal((n_samples, truth.shapes.shape[0]))
    y = simulate(*state_space(truth), forces, 1.0 / fs_hz)
    y += noise * y.std(axis=0) * rng.standard_normal(y.shape)
    return MdofRecord(y, fs_hz, truth)
