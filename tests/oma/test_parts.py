"""The building blocks against exact answers."""

import json

import numpy as np
import pytest
from scipy import linalg

from damper_report.errors import InputError
from damper_report.oma import Identification, ModeTarget, identification_to_dict, identify
from damper_report.oma.correlation import next_irf, random_decrement
from damper_report.oma.era import block_rows, era_poles, supports
from damper_report.oma.lsce import (Poles, Regression, _dominant, _least_squares,
                                    physical_poles, regression, roots)
from damper_report.oma.preprocess import preprocess
from damper_report.oma.stabilisation import coded_poles, mac
from damper_report.oma.values import OmaSettings
from damper_report.simulate.mdof import ModalTruth, state_space


def test_preprocess_keeps_band_removes_alias_and_trend():
    fs, t = 100.0, np.arange(60_000) / 100.0
    band = np.sin(2 * np.pi * 1.5 * t)
    x = (band + np.sin(2 * np.pi * 20.0 * t) + 0.01 * t)[:, None]
    y, fs_out = preprocess(x, fs, high_hz=3.0, oversampling=4.0)
    assert fs_out == 12.5
    inner = slice(200, -200)                        # away from the filter's edge transients
    np.testing.assert_allclose(y[inner, 0], band[::8][inner], atol=0.01)   # no delay, no gain


def test_next_is_the_exact_unbiased_correlation():
    x = np.random.default_rng(0).standard_normal((500, 3))
    irf = next_irf(x, 20, references=(0, 2))
    for k in (0, 7, 19):
        direct = x[k:].T @ x[:500 - k, [0, 2]] / (500 - k)
        np.testing.assert_allclose(irf[k], direct, atol=1e-12)


def test_random_decrement_averages_segments_after_crossings():
    x = np.random.default_rng(1).standard_normal((400, 2))
    sig = random_decrement(x, 10, trigger_std=1.0, references=(1,))
    level = x[:, 1].std()
    above = x[:, 1] >= level
    starts = []
    for k in range(399):
        if above[k] != above[k + 1]:
            starts.append(k + (abs(x[k + 1, 1] - level) < abs(x[k, 1] - level)))
    starts = [s for s in starts if s <= 390]
    expected = np.mean([x[s:s + 10] for s in starts], axis=0)
    np.testing.assert_allclose(sig[:, :, 0], expected, atol=1e-12)


def test_lsce_recovers_exact_poles_and_shapes_from_free_decays():
    dt, k = 0.08, np.arange(120)
    freqs, damps = np.array([1.2, 2.3]), np.array([0.02, 0.05])
    shapes = np.array([[1.0, 0.5], [-0.7, 1.0], [0.3, -0.4]])
    s = -damps * 2 * np.pi * freqs + 1j * 2 * np.pi * freqs * np.sqrt(1 - damps**2)
    decay = np.exp(np.outer(k * dt, s))                       # (lags, modes)
    irf = 2 * np.real(np.einsum("km,im,jm->kij", decay, shapes, shapes[:2]))
    (poles,) = physical_poles(regression(irf, dt, 8), [4], (0.5, 3.0), 0.2)
    np.testing.assert_allclose(poles.frequency_hz, freqs, rtol=1e-8)
    np.testing.assert_allclose(poles.damping_ratio, damps, rtol=1e-6)
    for m in range(2):
        assert mac(poles.shapes[m], shapes[:, m]) == pytest.approx(1.0, abs=1e-10)
        # the residue matrix φ φ_refᵀ: its singular value is |φ| |φ_ref|
        assert np.linalg.norm(poles.shapes[m]) == pytest.approx(
            np.linalg.norm(shapes[:, m]) * np.linalg.norm(shapes[:2, m]), rel=1e-8)


def test_singular_normal_equations_take_the_minimum_norm_recurrence():
    """Exactly singular normal equations (G = all ones, right-hand side −1): no error, the
    minimum-norm β = (−½, −½), so the recurrence z² − ½ z − ½ with roots 1 and −½ (an LU
    solution would give other roots, 1.618 and −0.618)."""
    reg = Regression(np.zeros((3, 1)), (1, 1), 0.1, np.ones((3, 3)))
    np.testing.assert_allclose(np.sort(roots(reg, 2).real), [-0.5, 1.0], atol=1e-12)
    assert physical_poles(regression(np.zeros((60, 2, 2)), 0.05, 12), [4, 8, 12],
                          (0.1, 9.9), 0.5)[0].frequency_hz.size == 0      # zero responses


def _free_decays(dt, n_lags, freqs, damps, shapes, n_ref):
    k = np.arange(n_lags)
    s = -damps * 2 * np.pi * freqs + 1j * 2 * np.pi * freqs * np.sqrt(1 - damps**2)
    return 2 * np.real(np.einsum("km,im,jm->kij", np.exp(np.outer(k * dt, s)), shapes,
                                 shapes[:n_ref]))


def test_era_recovers_exact_poles_and_shapes_from_free_decays():
    """Two modes 5 % apart in free decays of 3 channels × 2 references: a model of 4 poles
    (the two pairs) holds them exactly; below that there is no room for both, and above it
    the noise-free responses have no rank left (refused, not fitted to roundoff)."""
    dt = 0.08
    freqs, damps = np.array([1.2, 1.26]), np.array([0.02, 0.05])
    shapes = np.array([[1.0, 0.5], [-0.7, 1.0], [0.3, -0.4]])
    irf = _free_decays(dt, 60, freqs, damps, shapes, 2)
    two, four = era_poles(irf, dt, [2, 4], (0.5, 3.0), 0.2)
    assert (two.order, four.order) == (2, 4) and two.frequency_hz.size <= 1
    np.testing.assert_allclose(four.frequency_hz, freqs, rtol=1e-8)
    np.testing.assert_allclose(four.damping_ratio, damps, rtol=1e-6)
    for m in range(2):
        assert mac(four.shapes[m], shapes[:, m]) == pytest.approx(1.0, abs=1e-10)
    with pytest.raises(InputError, match="rank 4 in ERA's Hankel matrix, fewer than model "
                                         "order 6"):
        era_poles(irf, dt, [2, 4, 6], (0.5, 3.0), 0.2)
    with pytest.raises(ValueError, match="hold no ERA model of order 40"):
        era_poles(irf[:20], dt, [40], (0.5, 3.0), 0.2)


def test_era_poles_do_not_depend_on_the_units_of_channels_or_references():
    """Each channel and each reference is scaled to unit norm before the Hankel matrix: with
    noise, where the weighting matters, a channel in mm/s² instead of m/s² or a reference
    in g changes no pole. The shapes come from the residues of the responses as measured (as
    in LSCE), so they carry the channels' units, and with noise a reference's unit moves
    them a little (the dominant singular vector of a residue matrix that is not exactly of
    rank one)."""
    dt = 0.08
    shapes = np.array([[1.0, 0.5], [-0.7, 1.0], [0.3, -0.4]])
    irf = _free_decays(dt, 60, np.array([1.2, 1.26]), np.array([0.02, 0.05]), shapes, 2)
    noisy = irf + 0.05 * np.random.default_rng(1).normal(size=irf.shape)
    scaled = noisy * np.array([1.0, 1e3, 1e-3])[None, :, None] * np.array([1.0, 1e2])
    plain, other = (era_poles(x, dt, [6], (0.5, 3.0), 0.2)[0] for x in (noisy, scaled))
    np.testing.assert_allclose(other.frequency_hz, plain.frequency_hz, rtol=1e-9)
    np.testing.assert_allclose(other.damping_ratio, plain.damping_ratio, rtol=1e-7)
    assert mac(other.shapes[0] / np.array([1.0, 1e3, 1e-3]), plain.shapes[0]) > 0.999


def test_era_hankel_rows_and_what_the_lags_support():
    """The fewest block rows that hold the order with one to spare for the shift; the lags
    left over are the columns, at least one per pole."""
    assert block_rows(60, 6) == 11 and block_rows(61, 6) == 12 and block_rows(4, 1) == 5
    assert supports(60, 21, 6, 6) and not supports(60, 20, 6, 6)   # (21 − 11) · 6 = 60
    # a mode of a single response: the model still finds it (1 channel, 1 reference)
    (poles,) = era_poles(_free_decays(0.08, 60, np.array([1.2]), np.array([0.02]),
                                      np.array([[1.0]]), 1), 0.08, [2], (0.5, 3.0), 0.2)
    np.testing.assert_allclose(poles.frequency_hz, [1.2], rtol=1e-8)


def _poles(order, f, d, shapes):
    return Poles(order, np.array(f), np.array(d), np.array(shapes, dtype=complex))


@pytest.mark.parametrize("rows, columns, rank", [(40, 12, 12), (8, 12, 8), (40, 12, 7)])
def test_residue_least_squares_is_scipy_lstsq_gelsy(rows, columns, rank):
    # tall, wide (minimum norm) and rank-deficient systems: the direct LAPACK call equals lstsq
    rng = np.random.default_rng(rows + rank)
    a = rng.normal(size=(rows, rank)) @ rng.normal(size=(rank, columns))
    b = rng.normal(size=(rows, 5))
    expected = linalg.lstsq(a, b, lapack_driver="gelsy")[0]
    np.testing.assert_allclose(_least_squares(a, b), expected, rtol=1e-12, atol=1e-12)
    assert _least_squares(np.zeros((0, 3)), np.zeros((0, 2))).shape == (3, 2)


def test_residue_least_squares_of_a_nearly_collinear_basis_is_gelsys():
    # full rank but ill-conditioned (cond ≈ 1e11): plain QR would differ from gelsy by about
    # cond · eps, so an exact match says the pivoted solver took it
    rng = np.random.default_rng(3)
    a = rng.normal(size=(60, 6))
    a[:, 5] = a[:, 4] + 1e-11 * rng.normal(size=60)
    b = rng.normal(size=(60, 4))
    expected = linalg.lstsq(a, b, lapack_driver="gelsy")[0]
    np.testing.assert_allclose(_least_squares(a, b), expected, rtol=1e-13, atol=1e-13)


def test_poles_of_many_orders_at_once_are_those_of_each_order_alone():
    rng = np.random.default_rng(5)
    irf = rng.normal(size=(80, 3, 2)) * np.exp(-0.02 * np.arange(80))[:, None, None]
    reg = regression(irf, 0.05, 16)
    together = physical_poles(reg, [6, 11, 16], (0.1, 9.9), 0.5)
    assert physical_poles(reg, [], (0.1, 9.9), 0.5) == []
    for order, poles in zip([6, 11, 16], together):
        (alone,) = physical_poles(reg, [order], (0.1, 9.9), 0.5)
        assert poles.order == order and poles.frequency_hz.size > 0
        np.testing.assert_array_equal(poles.frequency_hz, alone.frequency_hz)
        np.testing.assert_array_equal(poles.damping_ratio, alone.damping_ratio)
        np.testing.assert_allclose(poles.shapes, alone.shapes, rtol=1e-14, atol=0)


def test_pole_shapes_are_the_dominant_singular_vector_in_any_unit():
    rng = np.random.default_rng(3)
    m = rng.normal(size=(4, 6, 3)) + 1j * rng.normal(size=(4, 6, 3))
    u, sv, _ = np.linalg.svd(m)
    for scale in (1.0, 1e200):                       # M·Mᴴ of 1e200 would overflow
        shapes = _dominant(m * scale) / scale
        # the same vector up to a unit phase, the same length σ₁
        phase = np.sum(shapes * u[:, :, 0].conj(), axis=1) / sv[:, 0]
        np.testing.assert_allclose(np.abs(phase), 1.0, rtol=1e-12)
        np.testing.assert_allclose(shapes, u[:, :, 0] * sv[:, :1] * phase[:, None], atol=1e-12)


def test_stability_codes_follow_the_paper():
    s = OmaSettings(freq_tol=0.01, damping_tol=0.05, mac_min=0.98)
    a, b = [1.0, 0.0], [0.0, 1.0]
    prev = _poles(4, [1.0, 2.0, 3.0, 4.0], [0.02] * 4, [a, a, a, a])
    cur = _poles(6, [1.005, 2.005, 3.005, 4.005, 5.0], [0.0201, 0.03, 0.0201, 0.03, 0.02],
                 [a, a, b, b, a])
    codes = [p.code for p in coded_poles([prev, cur], s)]
    assert codes == ["o"] * 4 + ["s", "v", "d", "f", "o"]


def test_modal_truth_is_the_eigen_solution_of_the_simulator():
    truth = ModalTruth(np.array([1.1, 2.2]), np.array([0.03, 0.1]), np.eye(3)[:, :2] + 0.1)
    eig = linalg.eigvals(state_space(truth)[0])
    eig = eig[eig.imag > 0]
    order = np.argsort(np.abs(eig))
    np.testing.assert_allclose(np.abs(eig[order]) / (2 * np.pi), truth.frequency_hz)
    np.testing.assert_allclose(-eig[order].real / np.abs(eig[order]), truth.damping_ratio)


def test_serialised_identification_is_json_and_stable(five_minutes):
    targets = (ModeTarget("bounce", 0.8, 1.2), ModeTarget("ghost", 2.6, 2.9))
    ident: Identification = identify(five_minutes.data, 100.0, targets=targets)
    names = ["a", "b", "c", "d"]
    out = identification_to_dict(ident, names)
    again = identification_to_dict(identify(five_minutes.data, 100.0, targets=targets), names)
    assert json.dumps(out, sort_keys=True) == json.dumps(again, sort_keys=True)
    assert set(out["settings"]) == set(OmaSettings.__dataclass_fields__)
    assert out["settings"]["targets"][0] == {"name": "bounce", "low_hz": 0.8, "high_hz": 1.2,
                                             "shape": None}
    bounce = next(m for m in out["modes"] if m["name"] == "bounce")
    mags = [c["magnitude"] for c in bounce["shape"]]
    assert [c["channel"] for c in bounce["shape"]] == names
    assert max(mags) == 1.0 and bounce["shape"][int(np.argmax(mags))]["phase_deg"] == 0.0
    assert bounce["n_poles"] >= len(bounce["orders"]) >= 1
    assert out["missing"][0]["name"] == "ghost" and out["missing"][0]["reason"]
    assert len(out["poles"]) == len(ident.diagram.poles)
    assert out["fs_hz"] == 12.5
    assert len(out["spectrum"]["frequency_hz"]) == len(out["spectrum"]["value"])


def test_cross_spectra_are_scipy_welch_a_few_segments_at_a_time():
    from scipy import signal

    from damper_report.oma.spectrum import cross_spectra

    x = np.random.default_rng(4).standard_normal((5003, 3))
    for nperseg in (256, 255):                               # even and odd: Nyquist line
        freq, csd = cross_spectra(x, 12.5, nperseg)
        ref_freq, ref = signal.csd(x[:, :, None], x[:, None, :], 12.5, nperseg=nperseg,
                                   detrend=False, axis=0)
        np.testing.assert_allclose(freq, ref_freq)
        np.testing.assert_allclose(csd, ref, atol=1e-14)
