"""The vertical vehicle model against the paper, the reference eigen-tables and hand physics."""

from dataclasses import replace

import numpy as np
import pytest

from damper_report.errors import InputError
from damper_report.simulate.trip import states_for
from damper_report.simulate.vehicle import (Bending, Contact, bending_shape, eigen_modes,
                                            find_mode, state_space)
from damper_report.simulate.vehiclefile import load_vehicle

VEHICLE = load_vehicle()


def body_modes(vehicle, states):
    modes = eigen_modes(vehicle, states)
    return find_mode(modes, "bounce"), find_mode(modes, "pitch")


def test_without_dampers_matches_paper_table_1():
    bounce, pitch = body_modes(VEHICLE, (0, 0, 0, 0))
    assert bounce.frequency_hz == pytest.approx(1.47, abs=0.005)
    assert pitch.frequency_hz == pytest.approx(2.10, abs=0.005)


# railway-domain note §1.5, preset paper_freq: (hypothesis, ε, f_b Hz, ζ_b %, f_p Hz, ζ_p %)
TABLE = [
    ("zeta1", 0.0, 1.4700, 0.007, 2.1000, 0.010),
    ("zeta1", 0.1, 1.4729, 1.291, 2.1084, 1.803),
    ("zeta1", 0.5, 1.5198, 4.035, 2.2037, 3.971),
    ("zeta1", 1.0, 1.5610, 3.450, 2.2487, 2.711),
    ("zeta2", 0.0, 1.5113, 1.435, 2.1783, 1.650),
    ("zeta2", 0.5, 1.5397, 3.779, 2.2268, 3.304),
    ("zeta3", 0.2, 1.5172, 2.902, 2.1935, 2.956),
]


@pytest.mark.parametrize("hypothesis, eps, fb, zb, fp, zp", TABLE)
def test_reference_eigen_table(hypothesis, eps, fb, zb, fp, zp):
    bounce, pitch = body_modes(VEHICLE, states_for(hypothesis, eps))
    assert bounce.frequency_hz == pytest.approx(fb, rel=1e-3)
    assert pitch.frequency_hz == pytest.approx(fp, rel=1e-3)
    assert 100 * bounce.damping_ratio == pytest.approx(zb, rel=1e-3, abs=6e-4)
    assert 100 * pitch.damping_ratio == pytest.approx(zp, rel=1e-3, abs=6e-4)


@pytest.mark.parametrize("hypothesis", ["zeta1", "zeta2", "zeta3"])
def test_frequencies_rise_with_damper_state(hypothesis):
    eps = np.linspace(0, 1, 11)
    freqs = np.array([[m.frequency_hz for m in body_modes(VEHICLE, states_for(hypothesis, e))]
                      for e in eps])
    assert np.all(np.diff(freqs, axis=0) > 0)


def test_leading_and_trailing_pairs_are_mirror_images():
    lead = body_modes(VEHICLE, states_for("zeta2", 0.0))
    trail = body_modes(VEHICLE, states_for("zeta3", 0.0))
    for a, b in zip(lead, trail):
        assert a.frequency_hz == pytest.approx(b.frequency_hz, rel=1e-9)
        assert a.damping_ratio == pytest.approx(b.damping_ratio, rel=1e-9)
        assert a.front_rear_ratio * b.front_rear_ratio == pytest.approx(1.0, abs=1e-9)
    # the weak (undamped) end moves more: 1.259 ∠+7.7° versus 0.794 ∠−7.7° (note §1.5)
    assert abs(lead[0].front_rear_ratio) == pytest.approx(1.259, abs=0.002)
    assert abs(trail[0].front_rear_ratio) == pytest.approx(0.794, abs=0.002)
    assert np.degrees(np.angle(lead[0].front_rear_ratio)) == pytest.approx(7.7, abs=0.1)
    assert abs(lead[1].front_rear_ratio) == pytest.approx(0.879, abs=0.002)


def test_symmetric_states_give_symmetric_shapes():
    bounce, pitch = body_modes(VEHICLE, states_for("zeta1", 0.4))
    assert bounce.front_rear_ratio == pytest.approx(1.0, abs=1e-9)
    assert pitch.front_rear_ratio == pytest.approx(-1.0, abs=1e-9)
    assert bounce.energy_share[0] > 0.9 and pitch.energy_share[1] > 0.9


def test_undamped_frequencies_match_two_mass_chains():
    """Without dampers bounce and pitch are each a 2-DoF chain car body - bogies - track."""
    v = VEHICLE
    k_s = 4 * v.secondary.air_spring_stiffness_n_per_m
    k_p = 8 * v.primary.stiffness_n_per_m
    l2 = v.half_bogie_distance_m ** 2
    for inertia, k_top, k_bottom, mode in (
        (v.carbody.mass_kg, k_s, k_p, 0),
        (v.carbody.pitch_inertia_kg_m2, k_s * l2, k_p * l2, 1),
    ):
        m = np.diag([inertia, 2 * v.bogie.mass_kg * (l2 if mode else 1)])
        k = np.array([[k_top, -k_top], [-k_top, k_top + k_bottom]])
        omega = np.sqrt(np.linalg.eigvals(np.linalg.solve(m, k)).real.min())
        no_primary_damping = replace(v, primary=replace(v.primary, damping_n_s_per_m=0.0))
        got = body_modes(no_primary_damping, (0, 0, 0, 0))[mode]
        assert got.frequency_hz == pytest.approx(omega / (2 * np.pi), rel=1e-9)
        assert got.damping_ratio == pytest.approx(0.0, abs=1e-9)


def frequency_response(model, omega, r):
    """Outputs for a harmonic track height r (per wheelset) at ω (rad/s)."""
    r = np.asarray(r, dtype=complex)
    u = np.concatenate([r, 1j * omega * r, -(omega**2) * r])
    x = np.linalg.solve(1j * omega * np.eye(model.a.shape[0]) - model.a, model.b @ u)
    return model.c @ x + model.d @ u


@pytest.mark.parametrize("contact", [None, Contact(2e8, 2e5)])
def test_slow_track_motion_is_followed_quasi_statically(contact):
    vehicle = replace(VEHICLE, wheelset=replace(VEHICLE.wheelset, contact=contact))
    model = state_space(vehicle, (1, 1, 1, 1))
    omega = 2 * np.pi * 0.02
    lift = frequency_response(model, omega, [1, 1, 1, 1])
    assert lift == pytest.approx(-(omega**2) * np.ones(4), rel=1e-3)
    # only the leading bogie's wheelsets lifted: the front floor follows, the rear does not
    front = frequency_response(model, omega, [1, 1, 0, 0])
    assert front == pytest.approx(-(omega**2) * np.array([1, 0, 1, 1]), rel=1e-3, abs=1e-6)


def test_removed_dampers_remove_their_states():
    """6 DoF (12 states) plus one force per distinct damper state and bogie."""
    assert state_space(VEHICLE, (1, 1, 1, 1)).a.shape == (14, 14)
    assert state_space(VEHICLE, (0.5, 1, 1, 1)).a.shape == (15, 15)
    assert state_space(VEHICLE, (0, 0, 1, 0)).a.shape == (13, 13)


def test_unequal_states_on_a_bogie_lie_between_the_equal_ones():
    low = body_modes(VEHICLE, (0.2, 0.2, 1, 1))[0].frequency_hz
    mixed = body_modes(VEHICLE, (0.2, 0.8, 1, 1))[0].frequency_hz
    high = body_modes(VEHICLE, (0.8, 0.8, 1, 1))[0].frequency_hz
    assert low < mixed < high
    assert body_modes(VEHICLE, (0.8, 0.2, 1, 1))[0].frequency_hz == pytest.approx(mixed, rel=1e-12)


def test_bending_option():
    vehicle = replace(VEHICLE, carbody=replace(VEHICLE.carbody, bending=Bending(10.0, 0.02)))
    x = np.linspace(-vehicle.carbody.length_m / 2, vehicle.carbody.length_m / 2, 20001)
    shape = bending_shape(vehicle, x)
    assert np.mean(shape**2) == pytest.approx(1.0, rel=1e-3)
    nodes = x[np.flatnonzero(np.diff(np.sign(shape)))]
    assert nodes[0] + vehicle.carbody.length_m / 2 == pytest.approx(0.224 * 23.3, abs=0.01)
    modes = eigen_modes(vehicle, (1, 1, 1, 1))
    assert find_mode(modes, "bounce").frequency_hz == pytest.approx(1.552, abs=0.001)
    assert find_mode(modes, "pitch").frequency_hz == pytest.approx(2.2487, rel=1e-3)
    assert find_mode(modes, "bending").frequency_hz == pytest.approx(10.0, rel=0.1)


def test_contact_option_adds_wheelset_modes():
    vehicle = replace(VEHICLE, wheelset=replace(VEHICLE.wheelset, contact=Contact(2e8, 2e5)))
    modes = eigen_modes(vehicle, (1, 1, 1, 1))
    # the contact spring in series with the primary barely softens the car-body bounce
    assert find_mode(modes, "bounce").frequency_hz == pytest.approx(1.5610, rel=3e-3)
    assert find_mode(modes, "wheelset1_bounce").frequency_hz == pytest.approx(57, rel=0.05)


@pytest.mark.parametrize("states", [(1, 1, 1), (1, 1, -0.1, 1), (1, 1, float("nan"), 1),
                                    (1, 1, 1e-300, 1), (1, 1, 0.0009, 1), (2.5, 1, 1, 1)])
def test_bad_states_are_input_errors(states):
    with pytest.raises(InputError, match="four numbers"):
        state_space(VEHICLE, states)
