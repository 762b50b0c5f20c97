"""Least-squares complex exponential (LSCE) on many impulse responses at once.

Every impulse response ``h_c[k]`` (channel × reference) obeys the same linear recurrence
``h_c[k + n] + β_{n−1} h_c[k + n − 1] + … + β_0 h_c[k] = 0`` (Prony). The β of an order ``n``
are the least-squares solution stacked over all responses; the roots ``z_r`` of the polynomial
give the poles ``s_r = ln(z_r)/Δt``; residues by least squares give one complex shape per pole.
The normal equations of every order are sub-blocks of one Gram matrix built for the largest
order, so a whole stabilisation diagram costs one matrix product. ``shaped_poles``
gives the physical poles and shapes of any set of discrete poles (also those of ``oma.era``).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.lib.stride_tricks import sliding_window_view
from scipy.linalg import lapack


_GESV, _GEEV = lapack.dgesv, lapack.dgeev
"""LAPACK's LU solve and eigenvalues, called directly as ``numpy.linalg`` would (the same
results to roundoff): at the size of one model order its checks cost a third of the call."""

RESIDUE_LAGS = 256
"""Residues are fitted on the first lags only, where the modes stand above the estimation
noise (and the cost of the fit stays bounded for long windows)."""


@dataclass(frozen=True, eq=False)
class Regression:
    """The impulse responses (n_lags, n_responses), their shape (n_channels, n_references),
    the sample interval ``dt_s`` (s) and the Gram matrix of the Hankel rows of the largest
    order (its size less one)."""

    irf: np.ndarray
    layout: tuple[int, int]
    dt_s: float
    gram: np.ndarray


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
    norms = np.linalg.norm(h, axis=0)
    weighted = h / np.where(norms > 0, norms, 1.0)          # an all-zero response adds nothing
    rows = sliding_window_view(weighted, max_order + 1, axis=0).reshape(-1, max_order + 1)
    gram = rows.T @ rows
    return Regression(h, (n_ch, n_ref), dt_s, gram)


def roots(reg: Regression, order: int) -> np.ndarray:
    """The discrete poles ``z_r`` of the recurrence of ``order`` terms (the roots of a real
    polynomial: real, or in exactly conjugate pairs). Exactly singular normal equations (the
    LU factorisation breaks down, e.g. all-zero responses) take their minimum-norm
    solution."""
    g = reg.gram
    *_, beta, info = _GESV(g[:order, :order], -g[:order, order])
    if info > 0:
        beta = _least_squares(g[:order, :order], -g[:order, order:order + 1])[:, 0]
    if not np.all(np.isfinite(beta)):
        raise np.linalg.LinAlgError(f"non-finite normal equations of order {order}")
    companion = np.diag(np.ones(order - 1), -1)
    companion[0] = -beta[::-1]
    return eigenvalues(companion, f"order {order}")


def eigenvalues(a: np.ndarray, what: str) -> np.ndarray:
    """The eigenvalues of the real square matrix ``a`` (``what`` names it in the error when
    LAPACK's QR iteration does not converge)."""
    real, imag, *_, info = _GEEV(a, compute_vl=0, compute_vr=0)
    if info != 0:
        raise np.linalg.LinAlgError(f"eigenvalues of {what} did not converge")
    return real + 1j * imag


def _upper_residues(irf: np.ndarray, z: np.ndarray) -> np.ndarray:
    """Residues (n_upper, n_responses) of the poles ``z`` with ``Im z > 0`` in the impulse
    responses ``irf`` (n_lags, n_responses), from all decaying
    poles fitted together on the first ``RESIDUE_LAGS`` lags (growing poles would only blow
    up the Vandermonde matrix). The impulse responses are real, so a conjugate pair enters as
    the two real columns Re zᵏ, Im zᵏ, whose coefficients (a, b) give the residue
    (a − i b)/2: the complex fit at a quarter of its cost."""
    n = min(irf.shape[0], RESIDUE_LAGS)
    decaying = np.abs(z) <= 1
    upper, real = z[decaying & (z.imag > 0)], z[decaying & (z.imag == 0)].real
    powers = np.vander(upper, n, increasing=True).T
    basis = np.concatenate([powers.real, powers.imag, np.vander(real, n, increasing=True).T],
                           axis=1)
    coef = _least_squares(basis, irf[:n])
    residues = np.zeros((int((z.imag > 0).sum()), irf.shape[1]), complex)
    residues[decaying[z.imag > 0]] = (coef[:upper.size] - 1j * coef[upper.size:2 * upper.size]
                                      ) / 2
    return residues


WELL_CONDITIONED = 1e-5
"""A least-squares basis whose triangular factor has at least this reciprocal condition
number is solved by plain QR; any other by QR with column pivoting."""


def _least_squares(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Least-squares (minimum-norm when underdetermined) solution of ``a x = b``: by LAPACK's
    QR (``geqrf``, the explicit Q, a triangular solve) when ``a`` has full column rank and is
    ``WELL_CONDITIONED``, else by QR with column pivoting, ``gelsy``, with
    ``scipy.linalg.lstsq``'s default ``cond``. LAPACK is called directly: at the size of one
    model order lstsq's own checks cost a third of the call, and plain QR half of gelsy."""
    m, n = a.shape
    if m == 0 or n == 0:
        return np.zeros((n, b.shape[1]))
    if m >= n:
        qr, tau, _, info = lapack.dgeqrf(a)
        r = qr[:n]                 # the triangular routines read its upper triangle only
        if info == 0 and lapack.dtrcon(r)[0] > WELL_CONDITIONED:
            q, _, info = lapack.dorgqr(qr, tau)
            x, solved = lapack.dtrtrs(r, q.T @ b)
            if info == 0 and solved == 0:
                return x
    gelsy, gelsy_lwork = lapack.get_lapack_funcs(("gelsy", "gelsy_lwork"), (a, b))
    cond = np.finfo(a.dtype).eps
    if m < n:                      # gelsy returns x in b's place: room for n rows
        b = np.vstack([b, np.zeros((n - m, b.shape[1]))])
    work, _ = gelsy_lwork(m, n, b.shape[1], cond)
    _, x, _, _, info = gelsy(a, b, np.zeros((n, 1), np.int32), cond, int(work), False, False)
    if info < 0:
        raise ValueError(f"illegal value in argument {-info} of gelsy")
    return x[:n]


def _dominant(matrices: np.ndarray) -> np.ndarray:
    """Dominant left singular vector of each (rows × columns) matrix, scaled by its singular
    value: the top eigenvector of ``M Mᴴ`` times the root of its eigenvalue, with each matrix
    scaled to a largest entry of 1 first (no overflow in any unit)."""
    scale = np.abs(matrices).max(axis=(1, 2), keepdims=True)
    unit = matrices / np.where(scale > 0, scale, 1.0)
    values, vectors = np.linalg.eigh(unit @ unit.conj().transpose(0, 2, 1))
    return vectors[:, :, -1] * np.sqrt(np.maximum(values[:, -1:], 0.0)) * scale[:, :, 0]


def physical_frequencies(z: np.ndarray, dt_s: float, band_hz: tuple[float, float],
                         max_damping_ratio: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Frequency (Hz) and damping ratio of each discrete pole ``z`` with ``Im z > 0`` sampled
    every ``dt_s`` s, and which of them are physical: inside ``band_hz`` (Hz) with
    ``0 < ξ < max_damping_ratio``."""
    s = np.log(z[z.imag > 0]) / dt_s      # a negative real root would lie at Nyquist
    magnitude = np.abs(s)
    freq = magnitude / (2 * np.pi)
    damping = -s.real / np.where(magnitude > 0, magnitude, 1.0)
    keep = ((freq >= band_hz[0]) & (freq <= band_hz[1])
            & (damping > 0) & (damping < max_damping_ratio))
    return freq, damping, keep


def physical_poles(reg: Regression, orders: Sequence[int], band_hz: tuple[float, float],
                   max_damping_ratio: float) -> list[Poles]:
    """The poles of each of ``orders`` with positive frequency inside ``band_hz`` (Hz) and
    ``0 < ξ < max_damping_ratio``, with their shapes (``shaped_poles``)."""
    return shaped_poles([(n, roots(reg, n)) for n in orders], reg.irf, reg.layout, reg.dt_s,
                        band_hz, max_damping_ratio)


def shaped_poles(roots_by_order: list[tuple[int, np.ndarray]], irf: np.ndarray,
                 layout: tuple[int, int], dt_s: float, band_hz: tuple[float, float],
                 max_damping_ratio: float) -> list[Poles]:
    """For each (order, discrete poles ``z``), the poles with positive frequency inside
    ``band_hz`` (Hz) and ``0 < ξ < max_damping_ratio``, with their shapes: the dominant left
    singular vector of each pole's (channel × reference) residue matrix in ``irf`` (n_lags,
    n_responses), scaled by its singular value (those of all orders in one batch)."""
    found = []
    for order, z in roots_by_order:
        freq, damping, keep = physical_frequencies(z, dt_s, band_hz, max_damping_ratio)
        residues = (_upper_residues(irf, z)[keep] if keep.any()
                    else np.empty((0, irf.shape[1]), complex))
        by_frequency = np.argsort(freq[keep])
        found.append((order, freq[keep][by_frequency], damping[keep][by_frequency],
                      residues[by_frequency]))
    if not found:
        return []
    matrices = np.concatenate([r for *_, r in found]).reshape(-1, *layout)
    shapes = (_dominant(matrices) if matrices.shape[0]
              else np.empty((0, layout[0]), complex))
    ends = np.cumsum([f.size for _, f, _, _ in found])[:-1]
    return [Poles(order, f, d, part) for (order, f, d, _), part in
            zip(found, np.split(shapes, ends))]
