"""Exact discretisation and fast simulation of linear time-invariant state-space systems.

``x' = A x + B u``, ``y = C x + D u``. The input is taken piecewise linear between samples
(first-order hold), which is exact for the sampled broadband inputs used here. The discrete
system is diagonalised, so each mode is a first-order recursion run by ``scipy.signal.lfilter``:
10 minutes at 200 Hz of a 30-state model take milliseconds instead of a Python loop.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator

import numpy as np
from scipy import linalg, signal


def discretise(a: np.ndarray, b: np.ndarray, c: np.ndarray, d: np.ndarray, dt: float):
    """First-order-hold discretisation; returns ``(ad, bd, cd, dd)`` with
    ``x[k+1] = ad x[k] + bd u[k]``, ``y[k] = cd x[k] + dd u[k]``. ``dt`` in s."""
    ad, bd, cd, dd, _ = signal.cont2discrete((a, b, c, d), dt, method="foh")
    return ad, bd, cd, dd


def simulate(a: np.ndarray, b: np.ndarray, c: np.ndarray, d: np.ndarray,
             u: np.ndarray, dt: float) -> np.ndarray:
    """Response ``y`` (n_samples, n_outputs) to input ``u`` (n_samples, n_inputs) sampled at
    ``dt`` seconds, from rest."""
    return next(simulate_chunks(a, b, c, d, [u], dt))


def simulate_chunks(a: np.ndarray, b: np.ndarray, c: np.ndarray, d: np.ndarray,
                    chunks: Iterable[np.ndarray], dt: float) -> Iterator[np.ndarray]:
    """The response to an input given in consecutive chunks (each (n, n_inputs), sampled at
    ``dt`` s), chunk by chunk, from rest: the modal state is carried from one chunk to the
    next, so that memory follows the chunk, not the record."""
    ad, bd, cd, dd = discretise(a, b, c, d, dt)
    eigval, vec = linalg.eig(ad)
    out = cd @ vec
    to_modal = linalg.solve(vec, bd)           # inputs into modal coordinates
    state = np.zeros((eigval.size, 1), complex)
    for u in chunks:
        u = np.asarray(u, dtype=float)
        if u.ndim == 1:
            u = u[:, None]
        drive = to_modal @ u.T                   # (n_states, n_samples), modal coordinates
        modal = np.empty_like(drive)
        for k, lam in enumerate(eigval):
            modal[k], state[k] = signal.lfilter([0.0, 1.0], [1.0, -lam], drive[k], zi=state[k])
        yield (out @ modal).real.T + u @ dd.T
