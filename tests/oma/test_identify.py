"""identify() against the exact modes of simulated MDOF records."""

import numpy as np
import pytest

from damper_report.errors import InputError
from damper_report.oma import (Identification, ModeTarget, OmaSettings, identification_to_dict,
                              identify)
from damper_report.oma.values import SubBand
from damper_report.simulate.mdof import simulate_modes


def _nearest(ident: Identification, freq_hz: float):
    return min(ident.modes, key=lambda m: abs(m.frequency_hz - freq_hz))


def _assert_accurate(ident, truth, freq_tol, damping_tol):
    for f, z in zip(truth.frequency_hz, truth.damping_ratio):
        m = _nearest(ident, f)
        assert abs(m.frequency_hz / f - 1) < freq_tol, (f, m.frequency_hz)
        assert abs(m.damping_ratio / z - 1) < damping_tol, (z, m.damping_ratio)


def test_ten_minutes_unbiased_and_within_scatter(ten_minute_records):
    """Car-body-like modes (1-2.4 Hz, 2-3 %): 10 minutes hold only ~100-200 decay times, so
    one record scatters by ~0.3 % in frequency and ~12 % in damping (1 std, benchmarks); the
    mean of four records must be within 0.5 % and 15 %, every record within 1 % and 35 %."""
    idents = [identify(r.data, r.fs_hz) for r in ten_minute_records]
    truth = ten_minute_records[0].truth
    for ident in idents:
        assert len(ident.modes) == 3
        _assert_accurate(ident, truth, freq_tol=0.01, damping_tol=0.35)
    for f, z in zip(truth.frequency_hz, truth.damping_ratio):
        found = [_nearest(ident, f) for ident in idents]
        assert np.mean([m.frequency_hz for m in found]) == pytest.approx(f, rel=0.005)
        assert np.mean([m.damping_ratio for m in found]) == pytest.approx(z, rel=0.15)


def test_ten_minutes_of_faster_modes_within_tolerance():
    """Modes of 6-20 Hz give ten minutes enough decay times for 0.5 % and 15 % in one record."""
    shapes = np.array([[1.0, 1.0, 1.0], [1.0, -0.5, -1.0], [0.5, 1.0, -0.3]])
    rec = simulate_modes([6.0, 11.0, 19.0], [0.02, 0.03, 0.025], shapes, duration_s=600.0,
                         fs_hz=100.0, seed=1)
    ident = identify(rec.data, rec.fs_hz, band=(4.0, 25.0), irf_length_s=1.0)
    assert len(ident.modes) == 3
    _assert_accurate(ident, rec.truth, freq_tol=0.005, damping_tol=0.15)


def test_random_decrement_finds_the_modes(ten_minutes):
    ident = identify(ten_minutes.data, ten_minutes.fs_hz, irf_method="rd", irf_length_s=4.0)
    _assert_accurate(ident, ten_minutes.truth, freq_tol=0.01, damping_tol=0.35)


def test_mode_shape_matches_truth(ten_minutes):
    ident = identify(ten_minutes.data, ten_minutes.fs_hz)
    for k, f in enumerate(ten_minutes.truth.frequency_hz):
        shape = _nearest(ident, f).shape
        true = ten_minutes.truth.shapes[:, k]
        mac = abs(np.vdot(shape, true)) ** 2 / (np.vdot(shape, shape).real * true @ true)
        assert mac > 0.98


def test_two_modes_two_percent_apart_are_both_found():
    shapes = np.array([[1.0, 0.2], [1.0, -1.0], [0.5, 1.0]])
    rec = simulate_modes([1.47, 1.50], [0.01, 0.01], shapes, duration_s=600.0, seed=2)
    ident = identify(rec.data, rec.fs_hz, irf_length_s=8.0, order_max=40)
    found = sorted(m.frequency_hz for m in ident.modes)
    assert len(found) == 2
    assert found[0] == pytest.approx(1.47, rel=0.005)
    assert found[1] == pytest.approx(1.50, rel=0.005)


def test_targets_named_by_band_and_shape(five_minutes):
    targets = (ModeTarget("bounce", 0.8, 2.6, "in_phase"), ModeTarget("pitch", 0.8, 2.6,
                                                                       "out_of_phase"))
    ident = identify(five_minutes.data, 100.0, targets=targets, shape_channels=(0, 1))
    assert ident.mode("pitch").frequency_hz == pytest.approx(2.4, rel=0.01)
    # two in-phase modes in the bounce band: the better one is taken, and it is a true mode
    assert min(abs(ident.mode("bounce").frequency_hz / f - 1) for f in (1.0, 1.6)) < 0.01
    assert {m.name for m in ident.modes} == {"bounce", "pitch", None}
    assert not ident.missing


def test_wrong_shape_is_not_taken_and_says_why(five_minutes):
    target = ModeTarget("pitch", 2.2, 2.6, "in_phase")
    ident = identify(five_minutes.data, 100.0, targets=(target,), shape_channels=(0, 1))
    assert ident.mode("pitch") is None
    (missing,) = ident.missing
    assert "in phase expected" in missing.reason and "2.4" in missing.reason


def test_band_without_mode_gives_missing_with_reason(five_minutes):
    ident = identify(five_minutes.data, 100.0, targets=(ModeTarget("bounce", 1.8, 2.2),))
    (missing,) = ident.missing
    assert (missing.name, missing.low_hz, missing.high_hz) == ("bounce", 1.8, 2.2)
    assert "1.80–2.20 Hz" in missing.reason
    assert ident.mode("bounce") is None


def test_decimation_is_applied(five_minutes):
    ident = identify(five_minutes.data, 100.0)
    assert ident.fs_hz == pytest.approx(12.5)          # factor 8 = floor(100 / (4 × 3 Hz))
    assert ident.diagram.spectrum_hz.max() == pytest.approx(6.25)
    plain = identify(five_minutes.data, 100.0, decimate=False, band=(0.5, 3.0),
                     irf_length_s=1.0)
    assert plain.fs_hz == 100.0


def test_other_band_and_sample_rate():
    shapes = np.array([[1.0, 1.0], [0.5, -1.0], [0.8, 0.3]])
    rec = simulate_modes([8.0, 17.0], [0.02, 0.03], shapes, duration_s=120.0, fs_hz=200.0,
                         seed=4)
    ident = identify(rec.data, rec.fs_hz, band=(5.0, 30.0), irf_length_s=1.0)
    assert ident.fs_hz == pytest.approx(200.0 / 1)      # 200 // (4 × 30) = 1: no decimation
    _assert_accurate(ident, rec.truth, freq_tol=0.01, damping_tol=0.3)


def test_diagram_holds_physical_poles_of_every_order(five_minutes):
    s = OmaSettings(irf_length_s=4.0, order_max=40)
    ident = identify(five_minutes.data, 100.0, settings=s)
    assert ident.diagram.orders == tuple(range(s.order_min, s.order_max + 1, s.order_step))
    assert {p.order for p in ident.diagram.poles} <= set(ident.diagram.orders)
    assert all(s.band_hz[0] <= p.frequency_hz <= s.band_hz[1]
               and 0 < p.damping_ratio < s.max_damping_ratio for p in ident.diagram.poles)
    assert {p.code for p in ident.diagram.poles if p.order == s.order_min} == {"o"}
    # the background spectrum peaks at a mode
    peak = ident.diagram.spectrum_hz[np.argmax(ident.diagram.spectrum)]
    assert min(abs(peak - f) for f in (1.0, 1.6, 2.4)) < 0.1


@pytest.mark.parametrize("kwargs, words", [
    ({"band": (0.5, 60.0)}, "fs/2"),
    ({"references": (7,)}, "references: channel 7"),
    ({"shape_channels": (0, 9)}, "shape_channels: channel 9"),
    ({"order_min": 1}, "model orders"),
    ({"irf_length_s": 200.0}, "too short"),
    ({"oversampling_typo": 3}, "unknown OMA setting 'oversampling_typo'"),
    ({"sub_bands": (SubBand((0.5, 3.0), (0.5, 2.0)),)}, "expected them to tile 0.5–3 Hz"),
    ({"sub_bands": (SubBand((0.5, 2.0), (0.5, 1.5)), SubBand((1.0, 3.0), (1.2, 3.0)))},
     "expected them to tile"),
    ({"sub_bands": ()}, "expected them to tile"),
    ({"sub_bands": (SubBand((0.5, 3.0), (0.5, 3.0), order_max=3),)}, "order_max 3 is below"),
    # a lower edge the 300-s record holds 0.3 periods of: refused before any filter is built
    ({"band": (1e-3, 3.0), "irf_length_s": None}, "holds 0.3 periods of its lower edge, at "
     "least 10 expected"),
    ({"band": (1e-7, 3.0)}, "holds 3e-05 periods"),
    ({"band": (0.05, 0.1), "irf_length_s": 4.0},
     r"irf_length_s = 4 s is 2 lags at the analysis rate of 0\.4016 Hz: at least 8 expected"),
])
def test_bad_settings_raise_one_clear_line(five_minutes, kwargs, words):
    with pytest.raises(InputError, match=words) as err:
        identify(five_minutes.data[:30000], 100.0, **kwargs)
    assert "\n" not in str(err.value)


def test_non_finite_data_names_row_and_channel(five_minutes):
    data = five_minutes.data.copy()
    data[123, 2] = np.nan
    with pytest.raises(InputError, match="row 123, channel 2"):
        identify(data, 100.0)


def test_a_derived_order_without_modes_says_so_not_zero_modes():
    noise = np.random.default_rng(1).standard_normal((300 * 20, 2))
    ident = identify(noise, 20.0, band=(1.0, 2.0))
    assert not ident.modes
    notes = " ".join(ident.notes)
    assert "no mode up to it, nor up to order" in notes and "0 mode" not in notes


def test_shape_entries_are_named_after_the_response_channels(five_minutes):
    ident = identify(five_minutes.data, five_minutes.fs_hz, responses=(1, 2))
    names = ["a", "b", "c", "d"]                     # the four channels of the record
    assert [e["channel"] for e in identification_to_dict(ident)["modes"][0]["shape"]] == ["1", "2"]
    assert [e["channel"] for e in identification_to_dict(ident, names)["modes"][0]["shape"]] \
        == names[1:3]
