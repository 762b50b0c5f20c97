"""Human-vibration frequency weightings from the standards' published parameters.

Each weighting is an analogue filter W(s) in zeros/poles/gain form (s in rad/s):

* ``Wb_en12299``   vertical, rail (EN 12299:2009 Annex A), used for Cc_z and N_MV;
* ``Wb_iso2631_4`` vertical, rail (BS 6841 / ISO 2631-4), used for the ISO a_w with Wb;
* ``Wk``           vertical z (ISO 2631-1:1997 Annex A);
* ``Wd``           horizontal x, y (ISO 2631-1 / EN 12299);
* ``Bz_sperling``  Sperling ride-index filter, vertical (DB/ORE filter form).

The ISO/EN ones are the four-factor product band limit × a–v transition × upward step.
A record is weighted in the frequency domain with the exact analogue response W(j2πf), phase
included: unlike the bilinear transform (−4.9 % at 16 Hz for Wb at
100 Hz sampling) this is exact up to the Nyquist frequency at any sample rate.
"""

from __future__ import annotations

from dataclasses import dataclass
import numpy as np
import scipy.fft
import scipy.signal

from damper_report.errors import InputError

_Q1 = 1.0 / np.sqrt(2.0)


@dataclass(frozen=True)
class Zpk:
    """An analogue filter: zeros, poles (rad/s) and gain."""

    zeros: np.ndarray
    poles: np.ndarray
    gain: float


def _quadratic_roots(w0: float, q: float) -> np.ndarray:
    """Roots of s² + (w0/q) s + w0² (rad/s)."""
    return np.roots([1.0, w0 / q, w0 * w0])


def _four_factor(
    f1: float,
    f2: float,
    f3: float | None,
    f4: float | None,
    q4: float | None,
    step: tuple[float, float, float, float, float] | None,
) -> Zpk:
    """ISO 2631-1 / EN 12299 structure from the tabulated f (Hz), Q and step gain K.

    ``step`` is (f5, Q5, f6, Q6, K); the upward step is K·(1 + s/(Q5ω5) + s²/ω5²) /
    (1 + s/(Q6ω6) + s²/ω6²).
    """
    w1, w2 = 2 * np.pi * f1, 2 * np.pi * f2
    zeros = [0.0, 0.0]  # high-pass s² / (s² + ω1 s/Q1 + ω1²)
    poles = [*_quadratic_roots(w1, _Q1), *_quadratic_roots(w2, _Q1)]
    gain = w2 * w2  # low-pass ω2² / (s² + ω2 s/Q1 + ω2²)
    if f3 is not None and f4 is not None and q4 is not None:
        w3, w4 = 2 * np.pi * f3, 2 * np.pi * f4
        zeros.append(-w3)  # (1 + s/ω3) / (1 + s/(Q4ω4) + s²/ω4²)
        poles.extend(_quadratic_roots(w4, q4))
        gain *= w4 * w4 / w3
    if step is not None:
        f5, q5, f6, q6, k = step
        w5, w6 = 2 * np.pi * f5, 2 * np.pi * f6
        zeros.extend(_quadratic_roots(w5, q5))
        poles.extend(_quadratic_roots(w6, q6))
        gain *= k * (w6 * w6) / (w5 * w5)
    return Zpk(np.array(zeros, dtype=complex), np.array(poles, dtype=complex), float(gain))


def _sperling_bz() -> Zpk:
    """B_z(p) = 0.588 (0.25 p² + 1.3824 p) / (0.0368 p³ + 0.277 p² + 1.563 p + 1), p = s/2π."""
    c = 1.0 / (2 * np.pi)
    num = 0.588 * np.array([0.25 * c**2, 1.3824 * c, 0.0])
    den = np.array([0.0368 * c**3, 0.277 * c**2, 1.563 * c, 1.0])
    z, p, k = scipy.signal.tf2zpk(num, den)
    return Zpk(z.astype(complex), p.astype(complex), float(k))


WEIGHTINGS: dict[str, Zpk] = {
    "Wb_en12299": _four_factor(0.4, 100.0, 16.0, 16.0, 0.63, (2.5, 0.8, 4.0, 0.8, 0.4)),
    "Wb_iso2631_4": _four_factor(0.4, 100.0, 16.0, 16.0, 0.55, (2.5, 0.9, 4.0, 0.95, 0.4)),
    "Wk": _four_factor(
        0.4, 100.0, 12.5, 12.5, 0.63, (2.37, 0.91, 3.35, 0.91, (2.37 / 3.35) ** 2)
    ),
    "Wd": _four_factor(0.4, 100.0, 2.0, 2.0, 0.63, None),
    "Bz_sperling": _sperling_bz(),
}
"""Every weighting by name."""

DEFINED_UP_TO_HZ = 80.0
"""Upper frequency of the ISO 2631 / EN 12299 weightings' defined range (Hz)."""


def _zpk(name: str) -> Zpk:
    try:
        return WEIGHTINGS[name]
    except KeyError:
        raise InputError(
            f"unknown frequency weighting {name!r}: expected one of {', '.join(WEIGHTINGS)}"
        ) from None


def weighting_response(name: str, f_hz: np.ndarray | float) -> np.ndarray:
    """Complex analogue response W(j2πf) of weighting ``name`` at ``f_hz`` (Hz)."""
    zpk = _zpk(name)
    _, h = scipy.signal.freqs_zpk(
        zpk.zeros, zpk.poles, zpk.gain, 2 * np.pi * np.atleast_1d(np.asarray(f_hz, float))
    )
    return h


def weighting_magnitude(name: str, f_hz: np.ndarray | float) -> np.ndarray | float:
    """|W(f)| of the analogue weighting ``name`` at ``f_hz`` (Hz); a float for a float."""
    mag = np.abs(weighting_response(name, f_hz))
    return float(mag[0]) if np.ndim(f_hz) == 0 else mag


def apply_weighting(name: str, signal: np.ndarray, fs_hz: float) -> np.ndarray:
    """The signal (any unit, sampled at ``fs_hz`` Hz) weighted by ``name``, same length.

    The record is taken as one period of a stationary signal and multiplied by W(j2πf) on its
    FFT: the result is the filter's steady-state response, exact at every frequency below
    fs/2, with no start-up transient (only a jump between the record's end and start, if any,
    spreads over the first second or two). The mean is removed first; every weighting here
    rejects DC.
    """
    x = np.asarray(signal, dtype=float)
    if x.ndim != 1:
        raise InputError(f"a weighting needs a 1-D signal, got shape {x.shape}")
    spectrum = scipy.fft.rfft(x - x.mean())
    spectrum *= weighting_response(name, scipy.fft.rfftfreq(x.size, 1.0 / fs_hz))
    return scipy.fft.irfft(spectrum, x.size)
