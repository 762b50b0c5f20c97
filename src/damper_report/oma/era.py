"""Eigensystem realisation (ERA) of impulse responses: the poles of the estimation fit.

The impulse responses H(k) (channels × references), each channel and each reference scaled
to unit norm (balanced, so that the poles do not depend on the units), fill a block Hankel matrix, block
row a and block column b holding H(1 + a + b): the window's first lag is left out (lag 0
when the window starts there, which also holds the sensor noise's variance). The leading n singular vectors of that matrix span the observability of an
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
from scipy.linalg import qr, solve_triangular, svd

from damper_report.errors import InputError
from damper_report.oma.lsce import Poles, eigenvalues, shaped_poles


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


RANK_TOL = 1e-10
"""Singular values of the Hankel matrix below this fraction of the largest are roundoff
(responses that copy one another, a silent channel): a model order needs that many above."""


BALANCE_STEPS = 100
"""Most rounds of scaling channels and references to unit norm in turn (``_balanced``)."""


def _balanced(irf: np.ndarray) -> np.ndarray:
    """``irf`` (n_lags, n_channels, n_references) with each channel and each reference
    scaled to unit norm, in turn until both hold to 1e-12 (at most ``BALANCE_STEPS``
    rounds, on the channel × reference matrix of squared norms; an all-zero one left as it
    is). The balanced form is the same whatever units the channels and the references come
    in, so the poles are too."""
    energy = np.einsum("ljk,ljk->jk", irf, irf)
    channels, references = np.ones(irf.shape[1]), np.ones(irf.shape[2])

    def unit(norms_squared: np.ndarray) -> np.ndarray:
        return 1.0 / np.sqrt(np.where(norms_squared > 0, norms_squared, 1.0))
    for _ in range(BALANCE_STEPS):
        channels *= unit(energy @ references**2 * channels**2)
        step = unit(references**2 * (channels**2 @ energy))
        references *= step
        if np.max(np.abs(step - 1.0)) < 1e-12:
            break
    return irf * channels[None, :, None] * references[None, None, :]


RANK_TOL = 1e-10
"""Singular values of the Hankel matrix below this fraction of the largest are roundoff
(responses that copy one another, a silent channel): a model order needs that many above."""


BALANCE_STEPS = 100
"""Most rounds of scaling channels and references to unit norm in turn (``_balanced``)."""


def _balanced(irf: np.ndarray) -> np.ndarray:
    """``irf`` (n_lags, n_channels, n_references) with each channel and each reference
    scaled to unit norm, in turn until both hold to 1e-12 (at most ``BALANCE_STEPS``
    rounds; an all-zero one left as it is). The balanced form is the same whatever units
    the channels and the references come in, so the poles are too."""
    for _ in range(BALANCE_STEPS):
        worst = 0.0
        for axis in ((0, 2), (0, 1)):
            norms = np.linalg.norm(irf, axis=axis, keepdims=True)
            norms = np.where(norms > 0, norms, 1.0)
            irf = irf / norms
            worst = max(worst, float(np.max(np.abs(norms - 1.0))))
        if worst < 1e-12:
            break
    return irf


def era_poles(irf: np.ndarray, dt_s: float, orders: Sequence[int], band_hz: tuple[float, float],
              max_damping_ratio: float) -> list[Poles]:
    """The physical poles and shapes (``lsce.shaped_poles``, from the responses as measured)
    of each model order of ``orders`` in ``irf`` (n_lags, n_channels, n_references) sampled
    every ``dt_s`` s. The highest order must be ``supports``-ed (``ValueError``) and no
    higher than the Hankel matrix's rank (``RANK_TOL``; ``InputError``)."""
    n_lags, n_ch, n_ref = irf.shape
    top = max(orders)
    if not supports(top, n_lags, n_ch, n_ref):
        raise ValueError(f"{n_lags} lags of {n_ch} × {n_ref} impulse responses hold no ERA "
                         f"model of order {top}")
    rows = block_rows(top, n_ch)
    unit = _balanced(irf)
    hankel = np.concatenate([unit[1 + a: n_lags - rows + 1 + a].transpose(1, 0, 2)
                             .reshape(n_ch, -1) for a in range(rows)])
    u, sigma, _ = svd(hankel, full_matrices=False, check_finite=False)
    rank = int(np.sum(sigma > RANK_TOL * sigma[0])) if sigma[0] > 0 else 0
    if rank < top:
        raise InputError(f"the impulse responses have rank {rank} in ERA's Hankel matrix, "
                         f"fewer than model order {top} needs (channels that copy one "
                         "another, or a silent one?)")
    observability = u[:, :top] * np.sqrt(sigma[:top])
    q, r = qr(observability[:-n_ch], mode="economic", check_finite=False)
    shifted = q.T @ observability[n_ch:]
    found = [(n, eigenvalues(solve_triangular(r[:n, :n], shifted[:n, :n], check_finite=False),
                             f"the ERA state matrix of order {n}")) for n in orders]
    return shaped_poles(found, irf.reshape(n_lags, -1), (n_ch, n_ref), dt_s, band_hz,
                        max_damping_ratio)
