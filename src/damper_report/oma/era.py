"""Eigensystem realisation (ERA) of impulse responses: the poles of the estimation fit.

The impulse responses H(k) (channels × references) fill a block Hankel matrix, block row a
and block column b holding H(1 + a + b); lag 0 is left out, as it also holds the sensor
noise's variance. The leading n singular vectors of that matrix span the observability of an
n-pole model; shifting them by one block row gives the state matrix (least squares), whose
eigenvalues are the discrete poles z_r (Juang and Pappa 1985; on correlation functions
NExT-ERA, James et al. 1993, the covariance-driven SSI of the peers). Truncating the SVD
discards the noise subspace that a recurrence fit (``oma.lsce``) absorbs with extra poles:
on the benchmarks' records the damping of the modes it estimates is nearer the truth. One
SVD and one QR factorisation serve every order. Shapes, as for LSCE, from the residues
(``lsce.shaped_poles``).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from scipy.linalg import lapack, qr, solve_triangular, svd

from damper_report.oma.lsce import Poles, shaped_poles


def block_rows(order: int, n_channels: int) -> int:
    """Fewest block rows of the Hankel matrix that hold a model of ``order`` poles with one
    block row to spare for the shift: ``rows · n_channels ≥ order + n_channels``. Every other
    lag of the window is a block column (averaging over the most lags)."""
    return -(-order // n_channels) + 1


def supports(order: int, n_lags: int, n_channels: int, n_references: int) -> bool:
    """Whether ``n_lags`` lags of (``n_channels`` × ``n_references``) impulse responses hold a
    Hankel matrix of rank ``order`` (``block_rows`` rows, at least ``order`` columns)."""
    rows = block_rows(order, n_channels)
    return (n_lags - rows) * n_references >= order


def _eigenvalues(a: np.ndarray) -> np.ndarray:
    """The eigenvalues of a real square matrix (LAPACK ``dgeev`` called directly, as
    ``numpy.linalg.eigvals`` would: at this size its checks cost a fifth of the call)."""
    real, imag, *_, info = lapack.dgeev(a, compute_vl=0, compute_vr=0)
    if info != 0:
        raise np.linalg.LinAlgError(f"ERA state matrix of order {a.shape[0]}: eigenvalues "
                                    "did not converge")
    return real + 1j * imag


def era_poles(irf: np.ndarray, dt_s: float, orders: Sequence[int], band_hz: tuple[float, float],
              max_damping_ratio: float) -> list[Poles]:
    """The physical poles and shapes (``lsce.shaped_poles``) of each model order of ``orders``
    (rising, each ``supports``-ed) in ``irf`` (n_lags, n_channels, n_references) sampled
    every ``dt_s`` s."""
    n_lags, n_ch, n_ref = irf.shape
    top = orders[-1]
    rows = block_rows(top, n_ch)
    hankel = np.concatenate([irf[1 + a: n_lags - rows + 1 + a].transpose(1, 0, 2)
                             .reshape(n_ch, -1) for a in range(rows)])
    u, sigma, _ = svd(hankel, full_matrices=False, check_finite=False)
    observability = u[:, :top] * np.sqrt(sigma[:top])
    q, r = qr(observability[:-n_ch], mode="economic", check_finite=False)
    shifted = q.T @ observability[n_ch:]
    found = [(n, _eigenvalues(solve_triangular(r[:n, :n], shifted[:n, :n],
                                               check_finite=False))) for n in orders]
    return shaped_poles(found, irf.reshape(n_lags, -1), (n_ch, n_ref), dt_s, band_hz,
                        max_damping_ratio)
