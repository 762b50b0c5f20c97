"""Close partners: a mode hidden in the stabilisation diagram by a stronger mode beside it.

When the half-power bands of two modes overlap, the poles of the stronger one take the whole
band at every order and the weaker one gets no column of its own; a strong mode also draws
the poles of a weak one elsewhere in the band. Their shapes differ, though: with one mode's
shape projected out of the responses, its share of every correlation function vanishes, and
a diagram of the band shows what it hid. Each mode found is projected out in turn; a mode
found so is kept only when it lies clear of every mode already found and is none of them
again. Its shape is the part orthogonal to the projected mode's shape: the component along
it left the data with the projection (a fit of both to the original responses splits that
component between two poles this close no better than the diagram did).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import replace

import numpy as np

from damper_report.oma import derive
from damper_report.oma.lsce import Regression, physical_frequencies, regression, roots
from damper_report.oma.stabilisation import column_energy, diagram_of, mac, normalise_shape
from damper_report.oma.uncertainty import MATCH_MAC, replicate_poles, with_replicates
from damper_report.oma.values import Mode, OmaSettings

BAND = 0.08
"""The core searched is widened by this fraction on both sides (within the fit's band)."""
ORDER_MAX = 40
"""Highest model order of a search's diagram."""
SCREEN_ORDERS = 3
"""Highest orders of a search's diagram that must share a pole clear of every mode before
the whole diagram is built (61 of 548 searches on the tuning structures build it)."""
ENERGY = 1e-4
"""Least energy of a partner's column (``stabilisation.column_energy``) as a fraction of its
parent's: what an imperfect projection leaves of a strong, lightly damped parent is weaker
(tuning records: 1.7e-5 for a 0.595 Hz mode beside the bridge's 0.582 Hz; the modes found
that are true from 1.5e-4)."""
ROUNDOFF = 1e-6
"""A projection that leaves less than this fraction of the responses' norm left roundoff only
(responses that are copies of one another): that mode is not searched."""
SEPARATION = 0.015
"""Least relative distance of a partner from the mode whose shape was projected out: what
is left of that mode itself (its shape is an estimate) stays closer."""
ECHO_DISTANCE = 2.0
"""A column within this many pairing distances of another mode found, with that mode's
shape (``_echo``), is that mode again (tuning records: one spurious partner between the two
modes of a close pair; 1.5 and 3 gave the same tuning results)."""


def _unit(shape: np.ndarray) -> np.ndarray:
    """The real part of ``shape`` normalised (``normalise_shape``), as a unit vector: the
    direction a search projects out."""
    unit = normalise_shape(shape).real
    return unit / np.linalg.norm(unit)


def deflated(irf: np.ndarray, shape: np.ndarray) -> np.ndarray:
    """``irf`` (n_lags, n_responses, n_references) with ``_unit(shape)`` projected out of the
    responses."""
    unit = _unit(shape)
    return irf - unit[None, :, None] * np.einsum("j,kjl->kl", unit, irf)[:, None, :]


def _clear(f_hz: float, parent: Mode, known: Sequence[Mode], freq_tol: float) -> bool:
    """Whether a frequency ``f_hz`` (Hz) lies ``SEPARATION`` from ``parent`` and outside the
    pairing distance (``freq_tol``, or the half-power band ±ξ when wider) of every other mode
    ``known``. Inside the parent's own half-power band is clear: its shape was projected
    out, so a column there is another mode (the heavier-damped one of a pair whose bands
    overlap)."""
    return (abs(f_hz / parent.frequency_hz - 1) > SEPARATION
            and all(abs(f_hz / m.frequency_hz - 1) > derive.pairing_tol(m.damping_ratio, freq_tol)
                    for m in known if m is not parent))


def _echo(mode: Mode, parent: Mode, known: Sequence[Mode], freq_tol: float) -> bool:
    """Whether ``mode``, found with ``parent``'s shape projected out, is another mode
    ``known`` again: within ``ECHO_DISTANCE`` times its pairing distance (``freq_tol``, or
    its half-power band ±ξ when wider) and with its shape, as that projection leaves it
    (MAC ≥ ``uncertainty.MATCH_MAC``, the least MAC of a mode and its replicate). A strong
    mode draws the poles of a diagram toward it, so its column can stand beside it, outside
    its band. With two responses one direction is left after the projection, every shape
    alike: no mode is an echo then."""
    if mode.shape.size < 3:
        return False
    unit = _unit(parent.shape)
    for m in known:
        if m is parent or abs(mode.frequency_hz / m.frequency_hz - 1) > ECHO_DISTANCE * \
                derive.pairing_tol(m.damping_ratio, freq_tol):
            continue
        left = m.shape - unit * (unit @ m.shape)
        if np.linalg.norm(left) > ROUNDOFF * np.linalg.norm(m.shape) and \
                mac(mode.shape, left) >= MATCH_MAC:
            return True
    return False


def _screened(reg: Regression, narrow: OmaSettings, parent: Mode, known: Sequence[Mode]
              ) -> bool:
    """Whether each of the ``SCREEN_ORDERS`` highest orders of the search's diagram has a
    pole within ``freq_tol`` of one of the highest order's poles that are ``_clear`` of the
    parent and of the modes ``known``: a column that is a mode reaches the top orders, so
    without such a pole the whole diagram need not be built."""
    def clear(order: int) -> np.ndarray:
        freq, _, keep = physical_frequencies(roots(reg, order), reg.dt_s, narrow.band_hz,
                                             narrow.max_damping_ratio)
        return np.array([f for f in freq[keep].tolist()
                         if _clear(f, parent, known, narrow.freq_tol)])
    shared = clear(narrow.order_max)
    for k in range(1, SCREEN_ORDERS):
        if shared.size == 0:
            break
        below = clear(narrow.order_max - k * narrow.order_step)
        shared = shared[np.any(np.abs(below[:, None] / shared[None, :] - 1) <= narrow.freq_tol,
                               axis=0)]
    return bool(shared.size)


def _top(irf_shape: tuple[int, int, int], s: OmaSettings) -> int:
    """Highest model order of a search in impulse responses of ``irf_shape`` (n_lags,
    n_responses, n_references): ``ORDER_MAX`` within what the lags support, on ``s``'s grid."""
    n_lags, n_responses, n_references = irf_shape
    return derive.on_grid(s, min(ORDER_MAX, derive.supported_order(
        n_lags, n_responses * n_references)))


def why_not(irf_shape: tuple[int, int, int], modes: Sequence[Mode], s: OmaSettings,
            band_hz: tuple[float, float]) -> str | None:
    """Why no search can run in ``band_hz`` (Hz) among ``modes`` in impulse responses of
    ``irf_shape`` (n_lags, n_responses, n_references) with the orders of ``s``, or None when
    it can."""
    if irf_shape[1] < 2:
        return "one response: nothing is left once a shape is projected out"
    if _top(irf_shape, s) - (SCREEN_ORDERS - 1) * s.order_step < s.order_min:
        return (f"{irf_shape[0]} lags support fewer than {SCREEN_ORDERS} model orders from "
                f"order_min = {s.order_min}")
    if not _parents(modes, band_hz):
        return f"no mode in {band_hz[0]:.4g}–{band_hz[1]:.4g} Hz to project out"
    return None


def _parents(modes: Sequence[Mode], band_hz: tuple[float, float]) -> list[Mode]:
    """The modes whose shapes are projected out in turn: those in ``band_hz`` (Hz)."""
    return [m for m in modes if band_hz[0] <= m.frequency_hz <= band_hz[1]]


def search(irf: np.ndarray, fs: float, modes: Sequence[Mode], s: OmaSettings,
           band_hz: tuple[float, float],
           replicate_irfs: Callable[[], Sequence[np.ndarray]] | None = None
           ) -> tuple[Mode, ...]:
    """The modes hidden by ``modes`` in ``band_hz`` (Hz), in ``irf`` (n_lags, n_responses,
    n_references) at ``fs`` Hz: for each mode in that band, a diagram of the band (orders
    ``s.order_min`` … ``ORDER_MAX``, within what the lags support, and ``s``'s column rules
    but for ``min_energy``) with its shape projected out, built only when ``_screened`` (and
    not at all where the projection leaves ``ROUNDOFF`` only). Its modes that are ``_clear``
    of every mode, no ``_echo`` of one, and hold ``ENERGY`` of the projected mode's (a
    strong mode elsewhere in the band sets no floor) are kept, never named, with ``beside_hz`` that mode's frequency and,
    given ``replicate_irfs`` (called once, when a mode is kept: one impulse-response array
    per jackknife block), their replicates. Empty when ``why_not`` has a reason."""
    if why_not(irf.shape, modes, s, band_hz) is not None:
        return ()
    top = _top(irf.shape, s)
    narrow = replace(s, band_hz=band_hz, order_max=top, responses=None, targets=(),
                     min_energy=0.0, energy_floor_hz=None)
    blocks = None
    found: list[Mode] = []
    for parent in _parents(modes, band_hz):
        rest = deflated(irf, parent.shape)
        if np.linalg.norm(rest) <= ROUNDOFF * np.linalg.norm(irf):
            continue
        reg = regression(rest, 1.0 / fs, top)
        known = [*modes, *found]
        if not _screened(reg, narrow, parent, known):
            continue
        least = ENERGY * column_energy(list(parent.poles))
        reps = None
        for mode in diagram_of(reg, narrow)[1]:
            if not (_clear(mode.frequency_hz, parent, known, s.freq_tol)
                    and column_energy(list(mode.poles)) >= least
                    and not _echo(mode, parent, known, s.freq_tol)):
                continue
            if replicate_irfs is not None:
                blocks = blocks if blocks is not None else replicate_irfs()
                reps = reps or replicate_poles((deflated(r, parent.shape) for r in blocks),
                                               fs, narrow)
                mode = with_replicates([mode], reps, narrow)[0]
            known.append(mode)
            found.append(replace(mode, beside_hz=parent.frequency_hz))
    return tuple(found)


def search_band(core_hz: tuple[float, float], fit_hz: tuple[float, float]
                ) -> tuple[float, float]:
    """The band searched for a fit's core ``core_hz`` (Hz): ``BAND`` wider on both sides,
    within the fit's band ``fit_hz``."""
    return max(fit_hz[0], core_hz[0] / (1 + BAND)), min(fit_hz[1], core_hz[1] * (1 + BAND))
