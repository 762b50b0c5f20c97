"""A virtual trip: the vehicle model run over a random track at constant speed, recorded like
the paper's sensors, with the simulated truth in the trip metadata."""

from __future__ import annotations

import math

import numpy as np
from scipy import signal

from damper_report.errors import InputError
from damper_report.recording import Recording, TripMeta
from damper_report.simulate.lti import simulate
from damper_report.simulate.track import spectrum, synthesise, wheel_inputs
from damper_report.simulate.vehicle import (OUTPUTS, Vehicle, check_states, eigen_modes,
                                            find_mode, state_space)

ROLES = ("carbody", "carbody", "bogie", "axlebox")
"""Role of each channel of ``vehicle.OUTPUTS``."""
HYPOTHESES = ("zeta1", "zeta2", "zeta3")
"""All four dampers, the leading two (δ1, δ2), the trailing two (δ3, δ4) degraded."""


def states_for(hypothesis: str, epsilon: float) -> tuple[float, float, float, float]:
    """Damper states ε1..ε4 for a hypothesis: the degraded dampers at ``epsilon``, the others
    nominal (1)."""
    eps = float(epsilon)
    table = {"zeta1": (eps, eps, eps, eps), "zeta2": (eps, eps, 1.0, 1.0),
             "zeta3": (1.0, 1.0, eps, eps)}
    if hypothesis not in table:
        raise InputError(f"hypothesis {hypothesis!r}: expected one of {', '.join(HYPOTHESES)}")
    return check_states(table[hypothesis])


def hypothesis_of(states: tuple[float, ...]) -> tuple[str, float] | None:
    """The hypothesis and ε that the states ε1..ε4 express, or ``None`` (nominal, or a pattern
    that is none of zeta1..zeta3)."""
    e1, e2, e3, e4 = check_states(states)
    if e1 == e2 == e3 == e4 < 1:
        return "zeta1", e1
    if e1 == e2 < 1 and e3 == e4 == 1:
        return "zeta2", e1
    if e3 == e4 < 1 and e1 == e2 == 1:
        return "zeta3", e3
    return None


def simulate_trip(
    vehicle: Vehicle,
    states: tuple[float, ...],
    speed_kmh: float = 80.0,
    track: str = "erri_low",
    minutes: float = 10.0,
    fs_hz: float = 100.0,
    seed: int = 0,
    noise_rms: float = 0.005,
    *,
    vehicle_id: str | None = None,
    car: str = "1",
    datetime: str = "2024-01-01T08:00:00",
    load: str = "AW0",
    warmup_s: float = 30.0,
) -> Recording:
    """Accelerations (m/s²) of the four sensors of ``vehicle.OUTPUTS`` over ``minutes`` at
    ``fs_hz``, for damper states ε1..ε4 on a realisation (``seed``) of the spectrum ``track``.

    Integrated exactly (first-order hold) at 2 × ``fs_hz``, decimated by a zero-phase FIR. The
    track rises from zero over the first ``warmup_s`` (s), which are then dropped. White sensor
    noise of ``noise_rms`` (m/s²) is added to every channel. ``vehicle_id`` (default: the
    vehicle's name), ``car``, ``datetime`` and ``load`` go to the trip metadata."""
    states = check_states(states)
    if not (0 < speed_kmh < math.inf and 0 < minutes < math.inf and 0 < fs_hz < math.inf
            and 0 <= warmup_s < math.inf and 0 <= noise_rms < math.inf):
        raise InputError(
            f"simulated trip: speed_kmh, minutes and fs_hz must be finite and > 0, warmup_s and "
            f"noise_rms finite and >= 0; got {speed_kmh}, {minutes}, {fs_hz}, {warmup_s}, {noise_rms}"
        )
    rng = np.random.default_rng(seed)
    speed = speed_kmh / 3.6
    dt = 0.5 / fs_hz
    n_keep = int(round(minutes * 60 * fs_hz))
    n_warm = int(round(warmup_s * fs_hz))
    t = np.arange(2 * (n_keep + n_warm)) * dt
    profile = synthesise(spectrum(track), speed * t[-1] + 1.0, rng)
    u = wheel_inputs(profile, vehicle.wheelset_positions_m(), speed, t, ramp_m=speed * warmup_s / 2)
    model = state_space(vehicle, states)
    y = simulate(model.a, model.b, model.c, model.d, u, dt)
    y = signal.decimate(y, 2, ftype="fir", axis=0, zero_phase=True)[n_warm:]
    y = y + noise_rms * rng.standard_normal(y.shape)
    meta = TripMeta(
        vehicle=vehicle_id or vehicle.name,
        car=car,
        datetime=datetime,
        speed_kmh=float(speed_kmh),
        load=load,
        section=f"simulated {track}",
        source="simulated",
        extra=truth_meta(vehicle, states, track, seed),
    )
    return Recording(channels=OUTPUTS, roles=ROLES, data=y, fs_hz=float(fs_hz), meta=meta)


def truth_meta(vehicle: Vehicle, states, track: str, seed: int) -> tuple[tuple[str, str], ...]:
    """The simulated truth as metadata: hypothesis and ε when the states express one, the four
    states, track and seed, and the eigen frequency (Hz) and damping ratio (fraction) of the
    car-body bounce and pitch modes."""
    found = hypothesis_of(states)
    out: list[tuple[str, str]] = []
    if found:
        out += [("hypothesis", found[0]), ("epsilon", f"{found[1]:g}")]
    elif min(states) == 1 == max(states):
        out.append(("epsilon", "1"))
    out += [("damper_states", ",".join(f"{s:g}" for s in states)), ("seed", str(seed)),
            ("track", track)]
    modes = eigen_modes(vehicle, states)
    for name in ("bounce", "pitch"):
        mode = find_mode(modes, name)
        out += [(f"{name}_frequency_hz", f"{mode.frequency_hz:.6g}"),
                (f"{name}_damping_ratio", f"{mode.damping_ratio:.6g}")]
    return tuple(out)
