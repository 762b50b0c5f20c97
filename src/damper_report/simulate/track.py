"""Vertical track irregularity: standard one-sided spectra, random realisations, wheel inputs.

Spectra are one-sided in spatial angular frequency Ω (rad/m): σ² = ∫ S(Ω) dΩ, S in m²/(rad/m).
A realisation is a random-phase sum of harmonics over a wavelength band, built by inverse FFT,
with its slope r' and curvature r'' computed spectrally.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import integrate

from damper_report.errors import InputError

WAVELENGTH_BAND_M = (1.0, 150.0)
"""Default wavelength band of a realisation (m)."""
EN13848_BANDS_M = {"D1": (3.0, 25.0), "D2": (25.0, 70.0)}
"""EN 13848 wavelength bands of the longitudinal level (m)."""


@dataclass(frozen=True)
class Spectrum:
    """Vertical profile PSD. ``erri``: S = A Ω_c² / ((Ω² + Ω_r²)(Ω² + Ω_c²)) with A in m·rad;
    ``fra``: S = 0.25 A Ω_c² / (Ω² (Ω² + Ω_c²)) with A in cm²·rad/m (converted to m²)."""

    name: str
    form: str
    a: float
    omega_c: float
    omega_r: float = 0.0

    def psd(self, omega: np.ndarray | float) -> np.ndarray:
        """One-sided PSD (m²/(rad/m)) at spatial angular frequency Ω (rad/m), Ω > 0."""
        w2 = np.asarray(omega, dtype=float) ** 2
        if self.form == "erri":
            return self.a * self.omega_c**2 / ((w2 + self.omega_r**2) * (w2 + self.omega_c**2))
        return 1e-4 * 0.25 * self.a * self.omega_c**2 / (w2 * (w2 + self.omega_c**2))


_ERRI = {"erri_low": 4.032e-7, "erri_high": 1.080e-6}  # ERRI B176 / ORE, low and high level
_FRA = {1: 1.2107, 2: 1.0181, 3: 0.6816, 4: 0.5376, 5: 0.2095, 6: 0.0339}  # FRA class 6 = best
SPECTRA: dict[str, Spectrum] = {
    **{name: Spectrum(name, "erri", a, 0.8246, 0.0206) for name, a in _ERRI.items()},
    **{f"fra{k}": Spectrum(f"fra{k}", "fra", a, 0.8245) for k, a in _FRA.items()},
}


def spectrum(name: str) -> Spectrum:
    """The standard spectrum called ``name``; InputError naming the known ones otherwise."""
    try:
        return SPECTRA[name]
    except KeyError:
        raise InputError(
            f"track {name!r}: unknown spectrum; expected one of {', '.join(SPECTRA)}"
        ) from None


def band_rms(spec: Spectrum, wavelength_m: tuple[float, float]) -> float:
    """rms (m) of the spectrum between two wavelengths (m), by integration of S over Ω."""
    low, high = sorted(wavelength_m)
    variance, _ = integrate.quad(spec.psd, 2 * np.pi / high, 2 * np.pi / low, limit=200)
    return float(np.sqrt(variance))


@dataclass(frozen=True, eq=False)
class Profile:
    """Track height ``r`` (m), slope ``r1`` (m/m) and curvature ``r2`` (1/m) on a regular grid
    from s = 0 with step ``dx_m`` (m)."""

    dx_m: float
    r: np.ndarray
    r1: np.ndarray
    r2: np.ndarray

    @property
    def length_m(self) -> float:
        return self.r.size * self.dx_m


def synthesise(spec: Spectrum, length_m: float, rng: np.random.Generator, dx_m: float = 0.05,
               wavelength_m: tuple[float, float] = WAVELENGTH_BAND_M) -> Profile:
    """A realisation of the Gaussian process at least ``length_m`` long: Σ A_k cos(Ω_k s + φ_k)
    over the spectral lines Ω_k = 2πk/L inside the wavelength band, with φ_k uniform and
    Rayleigh amplitudes A_k of mean square 2 S(Ω_k) ΔΩ (complex Gaussian coefficients). Fixed
    amplitudes (a random-phase multisine) would make every realisation's spectrum exactly
    S: records would then differ less from one another than real track does, and the
    identification scatter measured on them would be too small."""
    n = int(2 ** np.ceil(np.log2(max(length_m, 2 * max(wavelength_m)) / dx_m)))
    omega = 2 * np.pi * np.fft.rfftfreq(n, dx_m)
    low, high = sorted(wavelength_m)
    lines = (omega >= 2 * np.pi / high) & (omega <= 2 * np.pi / low)
    amplitude = np.zeros(omega.size)
    amplitude[lines] = np.sqrt(2 * spec.psd(omega[lines]) * (omega[1] - omega[0]))
    gauss = rng.standard_normal((2, omega.size))
    coef = 0.5 * n * amplitude * (gauss[0] + 1j * gauss[1]) / np.sqrt(2.0)
    return Profile(
        dx_m=dx_m,
        r=np.fft.irfft(coef, n),
        r1=np.fft.irfft(1j * omega * coef, n),
        r2=np.fft.irfft(-(omega**2) * coef, n),
    )


def wheel_inputs(profile: Profile, positions_m: np.ndarray, speed_ms: float, t_s: np.ndarray,
                 ramp_m: float = 0.0) -> np.ndarray:
    """Input ``[r_i, r'_i, r''_i]`` (n_samples, 3·n_wheels) in m, m/s, m/s² for wheelsets at car
    coordinates ``positions_m`` (leading first, largest x) at constant speed (m/s).

    The leading wheelset starts at s = 0 ahead of the others; the track height rises from zero
    with a raised-cosine ramp over the first ``ramp_m`` metres, so the vehicle starts at rest
    without a step."""
    positions = np.asarray(positions_m, dtype=float)
    s = speed_ms * np.asarray(t_s, dtype=float)[:, None] + (positions - positions.max())[None, :]
    r, r1, r2 = _under_wheels(profile, s, ramp_m)
    return np.hstack([r, speed_ms * r1, speed_ms**2 * r2])


def moving_wheel_inputs(profile: Profile, positions_m: np.ndarray, distance_m: np.ndarray,
                        speed_ms: np.ndarray, acceleration_ms2: np.ndarray,
                        ramp_m: float = 0.0) -> np.ndarray:
    """``wheel_inputs`` at a time-varying speed: the leading wheelset at ``distance_m`` (m)
    along the track at each sample, running at ``speed_ms`` (m/s) and accelerating at
    ``acceleration_ms2`` (m/s²); every wheelset meets the track where the leading one was
    (so the delays between them follow the speed), and by the chain rule
    dr/dt = r'·v, d²r/dt² = r''·v² + r'·a."""
    positions = np.asarray(positions_m, dtype=float)
    s = np.asarray(distance_m, dtype=float)[:, None] + (positions - positions.max())[None, :]
    r, r1, r2 = _under_wheels(profile, s, ramp_m)
    v = np.asarray(speed_ms, dtype=float)[:, None]
    a = np.asarray(acceleration_ms2, dtype=float)[:, None]
    return np.hstack([r, v * r1, v**2 * r2 + a * r1])


def _under_wheels(profile: Profile, s: np.ndarray, ramp_m: float
                  ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Height (m), slope and curvature of the track at positions ``s`` (m), zero before
    s = 0 and raised from zero over the first ``ramp_m`` metres (raised cosine)."""
    grid = np.arange(profile.r.size) * profile.dx_m
    r, r1, r2 = (np.interp(s, grid, x, left=0.0) for x in (profile.r, profile.r1, profile.r2))
    if ramp_m > 0:
        u = np.clip(s / ramp_m, 0.0, 1.0)
        inside = (s > 0) & (s < ramp_m)
        w = 0.5 - 0.5 * np.cos(np.pi * u)
        w1 = np.where(inside, 0.5 * np.pi / ramp_m * np.sin(np.pi * u), 0.0)
        w2 = np.where(inside, 0.5 * (np.pi / ramp_m) ** 2 * np.cos(np.pi * u), 0.0)
        r, r1, r2 = w * r, w1 * r + w * r1, w2 * r + 2 * w1 * r1 + w * r2
    return r, r1, r2
