"""Least-squares complex exponential (LSCE) on many impulse responses at once.

Every impulse response ``h_c[k]`` (channel × reference) obeys the same linear recurrence
``h_c[k + n] + β_{n−1} h_c[k + n − 1] + … + β_0 h_c[k] = 0`` (Prony). The β of an order ``n``
are the least-squares solution stacked over all responses; the roots ``z_r`` of the polynomial
give the poles ``s_r = ln(z_r)/Δt``; residues by least squares give one complex shape per pole.
The normal equations of every order are sub-blocks of one Gram matrix built for the largest
order, so a whole stabilisation diagram costs one matrix product.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.lib.stride_tricks import sliding_window_view


RESIDUE_LAGS = 256
"""Residues are fitted on the first lags only, where the modes stand above the estimation
noise (and the cost of the fit stays bounded for long windows)."""


@dataclass(frozen=True, eq=False)
class Regression:
    """The impulse responses (n_lags, n_responses), their shape (n_channels, n_references),
    the sample interval ``dt_s`` (s) and the Gram matrix of the Hankel rows up to ``max_order``."""

    irf: np.ndarray
    layout: tuple[int, int]
    dt_s: float
    gram: np.ndarray

    @property
    def max_order(self) -> int:
        return self.gram.shape[0] - 1


@dataclass(frozen=True, eq=False)
class Poles:
    """Physical poles of one order: frequency (Hz), damping ratio (fraction), shapes
    (n_poles, n_channels, complex)."""

    order: int
    frequency_hz: np.ndarray
    damping_ratio: np.ndarray
    shapes: np.ndarray


def regression(irf: np.ndarray, dt_s: float, max_order: int) -> Regression:
    """Prepare LSCE of ``irf`` (n_lags, n_channels, n_references) sampled every ``dt_s`` s.

    In the recurrence fit each response is scaled to unit norm, so that channels of different
    level weigh alike; residues use the responses as measured."""
    n_lags, n_ch, n_ref = irf.shape
    h = irf.reshape(n_lags, n_ch * n_ref)
    weighted = h / np.linalg.norm(h, axis=0)
    rows = sliding_window_view(weighted, max_order + 1, axis=0).reshape(-1, max_order + 1)
    gram = rows.T @ rows
    return Regression(h, (n_ch, n_ref), dt_s, gram)


def all_poles(reg: Regression, order: int) -> np.ndarray:
    """Every continuous-time pole ``s_r`` (rad/s) of the recurrence of ``order`` terms."""
    g = reg.gram
    beta = np.linalg.solve(g[:order, :order], -g[:order, order])
    z = np.roots(np.concatenate(([1.0], beta[::-1])))
    return np.log(z.astype(complex)) / reg.dt_s


def _shapes(reg: Regression, s: np.ndarray, keep: np.ndarray) -> np.ndarray:
    """Residues of all decaying poles fitted together on the first ``RESIDUE_LAGS`` lags
    (growing poles would only blow up the Vandermonde matrix); for the kept poles the shape is
    the dominant left singular vector of the (channel × reference) residue matrix, scaled by
    its singular value."""
    basis = s.real <= 0
    n = min(reg.irf.shape[0], RESIDUE_LAGS)
    vandermonde = np.exp(s[basis][None, :] * np.arange(n)[:, None] * reg.dt_s)
    residues, *_ = np.linalg.lstsq(vandermonde, reg.irf[:n].astype(complex), rcond=None)
    matrices = residues[keep[basis]].reshape(-1, *reg.layout)
    u, sv, _ = np.linalg.svd(matrices)
    return u[:, :, 0] * sv[:, :1]


def physical_poles(reg: Regression, order: int, band_hz: tuple[float, float],
                   max_damping_ratio: float) -> Poles:
    """Poles of ``order`` with positive frequency inside ``band_hz`` (Hz) and
    ``0 < ξ < max_damping_ratio``, with their shapes."""
    s = all_poles(reg, order)
    magnitude = np.abs(s)
    freq = magnitude / (2 * np.pi)
    damping = -s.real / np.where(magnitude > 0, magnitude, 1.0)
    keep = ((s.imag > 0) & (freq >= band_hz[0]) & (freq <= band_hz[1])
            & (damping > 0) & (damping < max_damping_ratio))
    shapes = _shapes(reg, s, keep) if keep.any() else np.empty((0, reg.layout[0]), complex)
    order_idx = np.argsort(freq[keep])
    return Poles(order, freq[keep][order_idx], damping[keep][order_idx], shapes[order_idx])
