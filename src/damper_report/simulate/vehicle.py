"""Vertical (bounce-pitch) model of a two-bogie car: parameters, state space and eigenmodes.

Degrees of freedom: car-body bounce z_c (m) and pitch θ_c (rad, front up), optionally the first
vertical bending mode q_e; bogie j (1 leading at x = +l, 2 trailing at x = −l) bounce and pitch;
optionally four wheelsets on a contact spring, else the wheelsets follow the track rigidly.
Left and right act in parallel (no roll). Each secondary vertical damper δ1..δ4 (δ1, δ2 on the
leading bogie) is a Maxwell element, ``c = ε·c_d`` in series with its end stiffness ``k_d``:
``dF/dt = k_d (dd/dt − F/c)``; ε = 0 removes it. Dampers of one bogie in the same state are
merged into one branch (2 k_d, 2 ε c_d), which has the same dynamics with fewer states.

State ``X = [q, q', F]``; input ``u = [r_1..r_4, r'_1..r'_4, r''_1..r''_4]``, the track height
(m), its time derivatives (m/s, m/s²) under each wheelset, leading first; outputs in
``OUTPUTS`` order, vertical accelerations in m/s².
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Annotated

import numpy as np
from annotated_types import Ge, Lt
from pydantic import AfterValidator
from scipy import linalg

from damper_report.errors import InputError
from damper_report.yamlfile import Text


def _within(low: float, high: float, unit: str, what: str) -> AfterValidator:
    """A vehicle file's number checked to lie from ``low`` to ``high`` (in ``unit``; ``what``
    names the quantity in the message)."""
    def check(value: float) -> float:
        if not low <= value <= high:
            raise ValueError(f"expected {what} from {low:g} to {high:g} {unit}, got {value:g}")
        return value

    return AfterValidator(check)


# Physical bounds of a vehicle file, orders of magnitude around real rail vehicles (car body
# 10-80 t, bogie 2-10 t, wheelset 1-2.5 t; springs 1e5-1e9 N/m; dampers 1e4-1e5 N·s/m), so
# that a typing error (1e300) is refused instead of simulated.
Mass = Annotated[float, _within(10.0, 1e6, "kg", "a mass")]
Inertia = Annotated[float, _within(1.0, 1e8, "kg·m²", "a pitch inertia")]
Stiffness = Annotated[float, _within(100.0, 1e10, "N/m", "a stiffness")]
Damping = Annotated[float, _within(0.0, 1e8, "N·s/m", "a damping")]
DamperDamping = Annotated[float, _within(1.0, 1e8, "N·s/m", "a damper coefficient")]
Length = Annotated[float, _within(0.1, 100.0, "m", "a length")]
Frequency = Annotated[float, _within(0.1, 1000.0, "Hz", "a frequency")]
_FORBID = {"extra": "forbid", "allow_inf_nan": False}  # read by pydantic (a vehicle file)

OUTPUTS = ("carbody_lead", "carbody_trail", "bogie_lead", "axlebox_lead")
"""Car-body floor over the leading (x = +l) and trailing (x = −l) bogie, leading bogie frame
over the leading axle, leading axle box."""

N_INPUTS = 12
_BENDING_BETA_L = 4.730040744862704
"""First root of cosh βL · cos βL = 1 (free-free uniform beam)."""


@dataclass(frozen=True)
class Bending:
    """First vertical bending mode of the car body (free-free uniform beam shape)."""

    __pydantic_config__ = _FORBID
    frequency_hz: Frequency
    damping_ratio: Annotated[float, Ge(0), Lt(1)]


@dataclass(frozen=True)
class Carbody:
    __pydantic_config__ = _FORBID
    mass_kg: Mass
    pitch_inertia_kg_m2: Inertia
    length_m: Length
    """Body length (m); only the bending mode shape uses it."""
    bending: Bending | None = None


@dataclass(frozen=True)
class Bogie:
    """One bogie frame (both bogies are alike)."""

    __pydantic_config__ = _FORBID
    mass_kg: Mass
    pitch_inertia_kg_m2: Inertia
    half_wheelbase_m: Length


@dataclass(frozen=True)
class Contact:
    """Wheel-rail contact and track spring under one wheelset (both wheels)."""

    __pydantic_config__ = _FORBID
    stiffness_n_per_m: Stiffness
    damping_n_s_per_m: Damping


@dataclass(frozen=True)
class Wheelset:
    __pydantic_config__ = _FORBID
    mass_kg: Mass
    contact: Contact | None = None
    """``None``: the wheelset follows the track rigidly (6 or 7 DoF model)."""


@dataclass(frozen=True)
class Primary:
    """Primary suspension per axle box (two per wheelset)."""

    __pydantic_config__ = _FORBID
    stiffness_n_per_m: Stiffness
    damping_n_s_per_m: Damping


@dataclass(frozen=True)
class Secondary:
    """Secondary vertical suspension per car side (two air springs and two dampers per bogie)."""

    __pydantic_config__ = _FORBID
    air_spring_stiffness_n_per_m: Stiffness
    air_spring_damping_n_s_per_m: Damping
    damper_damping_n_s_per_m: DamperDamping
    """Nominal damper coefficient c_d (state ε = 1)."""
    damper_series_stiffness_n_per_m: Stiffness
    """End stiffness k_d in series with each damper."""


@dataclass(frozen=True)
class Vehicle:
    """A car in SI units. ``half_bogie_distance_m`` is l: bogie centres at x = ±l."""

    __pydantic_config__ = _FORBID
    name: Text
    half_bogie_distance_m: Length
    carbody: Carbody
    bogie: Bogie
    wheelset: Wheelset
    primary: Primary
    secondary: Secondary

    def wheelset_positions_m(self) -> np.ndarray:
        """x of the four wheelsets (m), leading first: l+a, l−a, −l+a, −l−a."""
        l, a = self.half_bogie_distance_m, self.bogie.half_wheelbase_m
        return np.array([l + a, l - a, -l + a, -l - a])


@dataclass(frozen=True, eq=False)
class StateSpace:
    """``X' = a X + b u``, ``y = c X + d u``; ``dofs`` names the first ``len(dofs)`` states."""

    a: np.ndarray
    b: np.ndarray
    c: np.ndarray
    d: np.ndarray
    dofs: tuple[str, ...]


@dataclass(frozen=True, eq=False)
class EigenMode:
    """One oscillatory eigenmode. ``shape``: complex displacement per DoF (``dofs``), largest
    entry 1; ``energy_share``: modal kinetic energy fraction per DoF; ``front_rear_ratio``:
    complex car-body floor displacement at x = +l over that at x = −l."""

    name: str
    frequency_hz: float
    damping_ratio: float
    shape: np.ndarray
    energy_share: np.ndarray
    dofs: tuple[str, ...]
    front_rear_ratio: complex


MIN_STATE = 0.001
"""Weakest damper state ε above 0 (a fraction of the nominal damping): 0.1 % of the nominal
force, which no identification tells from a removed damper (ε = 0). Weaker states only
shorten the Maxwell element's relaxation time ε·c_d/k_d until the model's numbers fail: at
ε = 1e-12 the paper car's bounce frequency is off by 3e-6 Hz, at 1e-15 its damping by a
third, at 1e-30 its pitch mode is lost, at 1e-100 the matrices overflow."""
MAX_STATE = 2.0
"""Strongest damper state ε: twice the nominal damping (the highest a calibration table may
give, too)."""
STATES = f"0 (removed) or from {MIN_STATE:g} to {MAX_STATE:g} (1 = nominal)"
"""The damper states ε a file or option may give, for messages."""


def is_state(value: float) -> bool:
    """Whether ``value`` is a damper state ε: 0 (removed) or from ``MIN_STATE`` to
    ``MAX_STATE`` (False for NaN)."""
    return value == 0 or MIN_STATE <= value <= MAX_STATE


def check_states(states: tuple[float, ...]) -> tuple[float, float, float, float]:
    """The four damper states ε1..ε4 as floats; InputError unless four damper states
    (``is_state``)."""
    values = tuple(float(s) for s in states)
    if len(values) != 4 or not all(is_state(v) for v in values):
        raise InputError(
            f"damper states: expected four numbers eps1..eps4, each {STATES}, got {states!r}"
        )
    return values  # type: ignore[return-value]


def bending_shape(vehicle: Vehicle, x_m: np.ndarray | float) -> np.ndarray:
    """Free-free bending mode shape at body coordinate x (m, 0 = centre), normalised to a
    mean square of 1 over the body length (so its modal mass is the car-body mass)."""
    length = vehicle.carbody.length_m
    bl = _BENDING_BETA_L
    sigma = (np.cosh(bl) - np.cos(bl)) / (np.sinh(bl) - np.sin(bl))

    def raw(x):
        u = bl * (np.asarray(x, dtype=float) / length + 0.5)
        return np.cosh(u) + np.cos(u) - sigma * (np.sinh(u) + np.sin(u))

    grid = np.linspace(-length / 2, length / 2, 4001)
    return raw(x_m) / np.sqrt(np.trapezoid(raw(grid) ** 2, grid) / length)


def dof_names(vehicle: Vehicle) -> tuple[str, ...]:
    body = ("bounce", "pitch") + (("bending",) if vehicle.carbody.bending else ())
    bogies = ("bogie1_bounce", "bogie1_pitch", "bogie2_bounce", "bogie2_pitch")
    wheels = tuple(f"wheelset{i}_bounce" for i in range(1, 5)) if vehicle.wheelset.contact else ()
    return body + bogies + wheels


def _carbody_row(vehicle: Vehicle, dofs: tuple[str, ...], x_m: float) -> np.ndarray:
    """Vertical displacement of the car-body floor at x (m) as a row over the DoFs."""
    row = np.zeros(len(dofs))
    row[dofs.index("bounce")] = 1.0
    row[dofs.index("pitch")] = x_m
    if "bending" in dofs:
        row[dofs.index("bending")] = bending_shape(vehicle, x_m)
    return row


def _bogie_row(dofs: tuple[str, ...], j: int, xi_m: float) -> np.ndarray:
    """Vertical displacement of bogie ``j`` (1, 2) frame at local x = ξ (m)."""
    row = np.zeros(len(dofs))
    row[dofs.index(f"bogie{j}_bounce")] = 1.0
    row[dofs.index(f"bogie{j}_pitch")] = xi_m
    return row


def _elements(vehicle: Vehicle, dofs: tuple[str, ...]):
    """Spring-dashpot elements as ``(k, c, g, h)``: deflection = g·q + h·r (compression > 0)."""
    n = len(dofs)
    l, a = vehicle.half_bogie_distance_m, vehicle.bogie.half_wheelbase_m
    sec, pri = vehicle.secondary, vehicle.primary
    out = []
    if vehicle.carbody.bending:
        bend, m = vehicle.carbody.bending, vehicle.carbody.mass_kg
        omega = 2 * np.pi * bend.frequency_hz
        g = np.zeros(n)
        g[dofs.index("bending")] = 1.0
        out.append((m * omega**2, 2 * bend.damping_ratio * m * omega, g, np.zeros(4)))
    for j, x in ((1, l), (2, -l)):
        g = _bogie_row(dofs, j, 0.0) - _carbody_row(vehicle, dofs, x)
        out.append((2 * sec.air_spring_stiffness_n_per_m, 2 * sec.air_spring_damping_n_s_per_m,
                    g, np.zeros(4)))
    contact = vehicle.wheelset.contact
    for i in range(4):
        j, xi = 1 + i // 2, (a if i % 2 == 0 else -a)
        h = np.eye(4)[i]
        g = -_bogie_row(dofs, j, xi)
        if contact:
            wheel = np.zeros(n)
            wheel[dofs.index(f"wheelset{i + 1}_bounce")] = 1.0
            out.append((contact.stiffness_n_per_m, contact.damping_n_s_per_m, -wheel, h))
            g, h = g + wheel, np.zeros(4)
        out.append((2 * pri.stiffness_n_per_m, 2 * pri.damping_n_s_per_m, g, h))
    return out


def _maxwell_branches(vehicle: Vehicle, dofs: tuple[str, ...], states):
    """Active damper branches as ``(k, c, g)``: dampers of a bogie in equal states merged."""
    sec, l = vehicle.secondary, vehicle.half_bogie_distance_m
    out = []
    for j, x, pair in ((1, l, states[:2]), (2, -l, states[2:])):
        g = _bogie_row(dofs, j, 0.0) - _carbody_row(vehicle, dofs, x)
        for eps in sorted(set(pair)):
            count = pair.count(eps)
            if eps > 0:
                out.append((count * sec.damper_series_stiffness_n_per_m,
                            count * eps * sec.damper_damping_n_s_per_m, g))
    return out


def _masses(vehicle: Vehicle, dofs: tuple[str, ...]) -> np.ndarray:
    c, b, w = vehicle.carbody, vehicle.bogie, vehicle.wheelset
    per_dof = {"bounce": c.mass_kg, "pitch": c.pitch_inertia_kg_m2, "bending": c.mass_kg}
    for j in (1, 2):
        per_dof[f"bogie{j}_bounce"], per_dof[f"bogie{j}_pitch"] = b.mass_kg, b.pitch_inertia_kg_m2
    for i in range(1, 5):
        per_dof[f"wheelset{i}_bounce"] = w.mass_kg
    return np.array([per_dof[d] for d in dofs])


def state_space(vehicle: Vehicle, states: tuple[float, ...]) -> StateSpace:
    """State-space model for damper states ε1..ε4 (1 = nominal, 0 = damper removed)."""
    states = check_states(states)
    dofs = dof_names(vehicle)
    n = len(dofs)
    elements = _elements(vehicle, dofs)
    k = sum(ke * np.outer(g, g) for ke, _, g, _ in elements)
    c = sum(ce * np.outer(g, g) for _, ce, g, _ in elements)
    bk = -sum(ke * np.outer(g, h) for ke, _, g, h in elements)
    bc = -sum(ce * np.outer(g, h) for _, ce, g, h in elements)
    branches = _maxwell_branches(vehicle, dofs, states)
    nf = len(branches)
    t_f = np.array([g for _, _, g in branches]).reshape(nf, n)
    k_f = np.array([kb for kb, _, _ in branches])
    c_f = np.array([cb for _, cb, _ in branches])
    m_inv = 1.0 / _masses(vehicle, dofs)

    acc_x = np.hstack([-m_inv[:, None] * k, -m_inv[:, None] * c, -m_inv[:, None] * t_f.T])
    acc_u = np.hstack([m_inv[:, None] * bk, m_inv[:, None] * bc, np.zeros((n, 4))])
    a = np.vstack([
        np.hstack([np.zeros((n, n)), np.eye(n), np.zeros((n, nf))]),
        acc_x,
        np.hstack([np.zeros((nf, n)), k_f[:, None] * t_f, -np.diag(k_f / c_f)]),
    ])
    b = np.vstack([np.zeros((n, N_INPUTS)), acc_u, np.zeros((nf, N_INPUTS))])

    l, a_half = vehicle.half_bogie_distance_m, vehicle.bogie.half_wheelbase_m
    sensors = np.array([
        _carbody_row(vehicle, dofs, l),
        _carbody_row(vehicle, dofs, -l),
        _bogie_row(dofs, 1, a_half),
        np.zeros(n),
    ])
    cy, dy = sensors @ acc_x, sensors @ acc_u
    if vehicle.wheelset.contact:
        cy[3] = acc_x[dofs.index("wheelset1_bounce")]
        dy[3] = acc_u[dofs.index("wheelset1_bounce")]
    else:
        dy[3, 8] = 1.0  # the rigid leading axle box moves with the track: r''_1
    return StateSpace(a, b, cy, dy, dofs)


def eigen_modes(vehicle: Vehicle, states: tuple[float, ...]) -> tuple[EigenMode, ...]:
    """Oscillatory eigenmodes by rising frequency (|λ|/2π, damping −Re λ/|λ|), each named by the
    DoF holding the largest share of its modal kinetic energy (``bounce``, ``pitch``,
    ``bending``, ``bogie1_bounce``, ...)."""
    model = state_space(vehicle, states)
    dofs, n = model.dofs, len(model.dofs)
    masses = _masses(vehicle, dofs)
    lam, vec = linalg.eig(model.a)
    l = vehicle.half_bogie_distance_m
    front, rear = _carbody_row(vehicle, dofs, l), _carbody_row(vehicle, dofs, -l)
    modes = []
    for k in np.flatnonzero(lam.imag > 0):
        shape = vec[:n, k] / vec[:n, k][np.argmax(np.abs(vec[:n, k]))]
        energy = masses * np.abs(shape) ** 2
        share = energy / energy.sum()
        modes.append(EigenMode(
            name=dofs[int(np.argmax(share))],
            frequency_hz=float(abs(lam[k]) / (2 * np.pi)),
            damping_ratio=float(-lam[k].real / abs(lam[k])),
            shape=shape,
            energy_share=share,
            dofs=dofs,
            front_rear_ratio=complex((front @ shape) / (rear @ shape)),
        ))
    return tuple(sorted(modes, key=lambda m: m.frequency_hz))


def find_mode(modes: tuple[EigenMode, ...], name: str) -> EigenMode:
    """The lowest-frequency mode called ``name``; InputError if there is none."""
    for mode in modes:
        if mode.name == name:
            return mode
    found = ", ".join(m.name for m in modes)
    raise InputError(f"vehicle model: no eigenmode {name!r} (found {found})")
