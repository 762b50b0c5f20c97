"""A virtual service day: the vehicle model driven over a random track at the time-varying
speed of a metro line (station stops, acceleration, cruise, braking, dwell), recorded like
the paper's sensors with the speed channel, and the simulated truth in the metadata."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import signal

from damper_report.errors import InputError
from damper_report.recording import Recording, TripMeta
from damper_report.simulate.lti import simulate_chunks
from damper_report.simulate.track import moving_wheel_inputs, spectrum, synthesise
from damper_report.simulate.trip import ROLES, truth_meta
from damper_report.simulate.vehicle import OUTPUTS, Vehicle, check_states, state_space

CHUNK_S = 60.0
"""Simulated time integrated at once (s): memory follows it, not the day."""
RAMP_M = 20.0
"""The track rises from zero over the first metres, so the car leaves its first station
without a step input."""


@dataclass(frozen=True)
class ServiceProfile:
    """How the train runs: the distance between stations (m) and the cruise speed (km/h)
    of each run drawn uniformly between their two bounds, constant acceleration and braking
    (m/s²), a dwell (s) at every station, the first before the first run."""

    station_spacing_m: tuple[float, float] = (1000.0, 2000.0)
    cruise_kmh: tuple[float, float] = (60.0, 80.0)
    acceleration_m_s2: float = 1.0
    braking_m_s2: float = 1.0
    dwell_s: float = 30.0

    def __post_init__(self) -> None:
        (s0, s1), (v0, v1) = self.station_spacing_m, self.cruise_kmh
        if not (0 < s0 <= s1 and 0 < v0 <= v1 and self.acceleration_m_s2 > 0
                and self.braking_m_s2 > 0 and self.dwell_s >= 0):
            raise InputError(f"service profile: station spacing {s0:g}–{s1:g} m and cruise "
                             f"{v0:g}–{v1:g} km/h must be positive and rising, acceleration "
                             f"{self.acceleration_m_s2:g} and braking {self.braking_m_s2:g} "
                             f"m/s² positive, dwell {self.dwell_s:g} s at least 0")


def motion(profile: ServiceProfile, t_s: np.ndarray, rng: np.random.Generator
           ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Distance (m), speed (m/s) and acceleration (m/s²) at the times ``t_s`` (s, rising):
    runs from station to station, each of its own drawn length and cruise speed (a run too
    short to reach it peaks lower), exactly integrated from piecewise constant acceleration."""
    a, b = profile.acceleration_m_s2, profile.braking_m_s2
    # phases as (start time s, start distance m, start speed m/s, acceleration m/s²)
    phases, t, x = [], 0.0, 0.0
    while t <= t_s[-1]:
        phases.append((t, x, 0.0, 0.0))
        t += profile.dwell_s
        spacing = rng.uniform(*profile.station_spacing_m)
        cruise = rng.uniform(*profile.cruise_kmh) / 3.6
        peak = min(cruise, np.sqrt(2 * spacing * a * b / (a + b)))
        ramp_up, ramp_down = peak / a, peak / b
        steady = (spacing - peak**2 / (2 * a) - peak**2 / (2 * b)) / peak
        phases += [(t, x, 0.0, a), (t + ramp_up, x + peak**2 / (2 * a), peak, 0.0),
                   (t + ramp_up + steady, x + spacing - peak**2 / (2 * b), peak, -b)]
        t, x = t + ramp_up + steady + ramp_down, x + spacing
    starts = np.array([p[0] for p in phases])
    k = np.searchsorted(starts, t_s, side="right") - 1
    t0, x0, v0, acc = (np.array([p[i] for p in phases])[k] for i in range(4))
    dt = t_s - t0
    v = np.maximum(v0 + acc * dt, 0.0)
    return x0 + v0 * dt + 0.5 * acc * dt**2, v, acc * (v > 0)


def simulate_service(
    vehicle: Vehicle,
    states: tuple[float, ...],
    profile: ServiceProfile = ServiceProfile(),
    track: str = "erri_low",
    minutes: float = 120.0,
    fs_hz: float = 100.0,
    seed: int = 0,
    noise_rms: float = 0.005,
    *,
    vehicle_id: str | None = None,
    car: str = "1",
    datetime: str = "2024-01-01T06:00:00",
    load: str = "AW0",
) -> Recording:
    """Accelerations (m/s²) of the four sensors of ``vehicle.OUTPUTS`` and the speed (km/h)
    over ``minutes`` of service at ``fs_hz``, for damper states ε1..ε4 on a realisation
    (``seed``) of the spectrum ``track``; the run starts at rest in a station.

    Integrated exactly (first-order hold) at 2 × ``fs_hz`` in chunks of ``CHUNK_S``,
    decimated by a zero-phase FIR. White sensor noise of ``noise_rms`` (m/s²) is added to
    every channel."""
    states = check_states(states)
    if not (0 < minutes < math.inf and 0 < fs_hz < math.inf and 0 <= noise_rms < math.inf):
        raise InputError(f"simulated service: minutes and fs_hz must be finite and > 0, "
                         f"noise_rms finite and >= 0; got {minutes}, {fs_hz}, {noise_rms}")
    rng = np.random.default_rng(seed)
    dt = 0.5 / fs_hz
    t = np.arange(2 * int(round(minutes * 60 * fs_hz))) * dt
    distance, speed, accel = motion(profile, t, rng)
    track_profile = synthesise(spectrum(track), distance[-1] + 1.0, rng)
    positions = vehicle.wheelset_positions_m()
    model = state_space(vehicle, states)
    step = int(round(CHUNK_S / dt))
    chunks = (moving_wheel_inputs(track_profile, positions, distance[i:i + step],
                                  speed[i:i + step], accel[i:i + step], RAMP_M)
              for i in range(0, t.size, step))
    y = np.vstack(list(simulate_chunks(model.a, model.b, model.c, model.d, chunks, dt)))
    y = signal.decimate(y, 2, ftype="fir", axis=0, zero_phase=True)
    y = y + noise_rms * rng.standard_normal(y.shape)
    meta = TripMeta(
        vehicle=vehicle_id or vehicle.name, car=car, datetime=datetime, load=load,
        section=f"simulated service, {track}", source="simulated",
        extra=(*truth_meta(vehicle, states, track, seed), *_profile_meta(profile)),
    )
    return Recording(channels=OUTPUTS, roles=ROLES, data=y, fs_hz=float(fs_hz), meta=meta,
                     speed_kmh=(3.6 * speed[::2]).astype(np.float32))


def _profile_meta(profile: ServiceProfile) -> tuple[tuple[str, str], ...]:
    return (("profile", "service"),
            ("station_spacing_m", "{:g}-{:g}".format(*profile.station_spacing_m)),
            ("cruise_kmh", "{:g}-{:g}".format(*profile.cruise_kmh)),
            ("acceleration_m_s2", f"{profile.acceleration_m_s2:g}"),
            ("braking_m_s2", f"{profile.braking_m_s2:g}"), ("dwell_s", f"{profile.dwell_s:g}"))
