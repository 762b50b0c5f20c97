"""General OMA on any band: settings that follow the data, against known truths (the shared
reference data sets and a wide-band synthetic structure)."""

import gzip
import json
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from damper_report.oma import OmaSettings, identification_to_dict, identify
from damper_report.oma.derive import (derived, estimate_pairs, order_steps, pairing_tol,
                                      split_band)
from damper_report.oma.stabilisation import (_modes_among, followed, joined, mode_of,
                                             one_per_band, pick_modes)
from damper_report.oma.values import Pole, SubBand
from damper_report.simulate.mdof import simulate_modes

SHARED = Path(__file__).resolve().parents[3] / "shared" / "data"

# 8 modes in 0.5–12 Hz (24× its lower edge), two close pairs, 1–5 %, one mode above the band
WIDE_HZ = [0.62, 1.48, 1.55, 3.2, 5.1, 5.3, 8.4, 11.0, 17.0]
WIDE_XI = [0.02, 0.01, 0.015, 0.03, 0.012, 0.02, 0.04, 0.05, 0.03]


def test_split_band_tiles_the_band_in_overlapping_fits():
    subs = split_band((0.5, 12.0), 2.5)
    assert subs[0].core_hz[0] == 0.5 and subs[-1].core_hz[1] == 12.0
    for a, b in zip(subs[:-1], subs[1:]):
        assert a.core_hz[1] == pytest.approx(b.core_hz[0])
        assert a.band_hz[1] > b.core_hz[0] and b.band_hz[0] < a.core_hz[1]   # overlap
    for sub in subs:
        assert sub.core_hz[1] / sub.core_hz[0] <= 2.5
        assert 0.5 <= sub.band_hz[0] <= sub.core_hz[0] < sub.core_hz[1] <= sub.band_hz[1] <= 12
    assert split_band((0.5, 1.2), 2.5) is None


def test_derived_names_the_settings_that_follow_the_data():
    every = ("estimate_length_s", "irf_length_s", "join_columns", "order_max", "partner_search",
             "sub_bands")
    assert derived(OmaSettings()) == every
    assert derived(OmaSettings(irf_length_s=4.0, order_max=40, join_columns=False,
                               partner_search=False)) == ()
    assert derived(OmaSettings(estimate_cycles=0)) == tuple(n for n in every
                                                            if n != "estimate_length_s")
    subs = (SubBand((0.5, 1.6), (0.5, 1.2), 6.0, 40, 3.0), SubBand((0.9, 3.0), (1.2, 3.0)))
    assert derived(OmaSettings(irf_length_s=4.0, sub_bands=subs, join_columns=True,
                               partner_search=True)) == ("estimate_length_s", "irf_length_s",
                                                         "order_max")
    assert derived(OmaSettings(sub_bands=subs[:1], join_columns=True, partner_search=True)) == ()


def test_order_steps_grow_to_the_support():
    assert order_steps(4, 200) == list(range(40, 161, 10))
    assert order_steps(4, 75) == [40, 50, 60, 70, 75]
    assert order_steps(4, 30) == [30]


@pytest.fixture(scope="module")
def wide():
    shapes = np.random.default_rng(7).uniform(-1.0, 1.0, (6, len(WIDE_HZ)))
    return simulate_modes(WIDE_HZ, WIDE_XI, shapes, duration_s=1200.0, fs_hz=100.0, noise=0.1,
                          seed=50)


@pytest.fixture(scope="module")
def wide_ident(wide):
    return identify(wide.data, wide.fs_hz, band=(0.5, 12.0))


def test_wide_band_finds_every_mode_and_nothing_else(wide_ident):
    """20 min, 6 channels, SNR 20 dB, no hint: each true mode once, frequency within 1 % and
    damping within 40 % (one record: the 0.62 Hz mode holds only ~90 decay times, so it
    scatters by ~0.2 % and ~10 %; the benchmark has the means over seeds)."""
    found = sorted(wide_ident.modes, key=lambda m: m.frequency_hz)
    assert len(found) == 8, [m.frequency_hz for m in found]
    for m, f, xi in zip(found, WIDE_HZ, WIDE_XI):
        assert m.frequency_hz == pytest.approx(f, rel=0.01)
        assert m.damping_ratio == pytest.approx(xi, rel=0.4)


def test_derived_settings_are_resolved_noted_and_reproduce_the_result(wide, wide_ident):
    s = wide_ident.settings
    assert s.irf_length_s is None and s.order_max is None        # per sub-band
    assert len(s.sub_bands) == 4
    assert all(b.irf_length_s > 0 and b.order_max >= s.order_min for b in s.sub_bands)
    # a note per sub-band, then join_columns and partner_search
    assert len(wide_ident.notes) == len(s.sub_bands) + 2
    assert all("(derived" in n for n in wide_ident.notes)
    again = identify(wide.data, wide.fs_hz, settings=s)
    assert [m.frequency_hz for m in again.modes] == [m.frequency_hz for m in wide_ident.modes]
    d = identification_to_dict(wide_ident)
    assert d["settings"]["sub_bands"][0].keys() == {"band_hz", "core_hz", "irf_length_s",
                                                    "order_max", "estimate_length_s"}
    assert d["no_mode_reason"] is None
    assert d["derived"] == ["estimate_length_s", "irf_length_s", "join_columns", "order_max",
                            "partner_search", "sub_bands"]
    assert again.derived == ()                        # every setting given back resolved


def test_a_rule_file_asks_for_general_oma_with_its_own_mode_names(wide, wide_ident, tmp_path):
    from damper_report.assessment.ruleset import load_rules

    path = tmp_path / "general.yaml"
    path.write_text("extends: default\nidentification:\n  band_hz: [0.5, 12]\n"
                    "  irf: {length_s: null, start_s: 0, responses: null}\n"
                    "  orders: {max: null}\n  shape_channels: null\n  uncertainty: {blocks: 0}\n",
                    encoding="utf-8")
    s = load_rules(path).oma_settings([f"s{i}" for i in range(6)])
    ident = identify(wide.data, wide.fs_hz, settings=s)
    assert [m.frequency_hz for m in ident.modes] == [m.frequency_hz for m in wide_ident.modes]
    assert ident.mode("bounce").frequency_hz == pytest.approx(1.48, rel=0.01)
    assert "irf_length_s" in ident.derived and ident.settings.join_columns
    assert ident.settings.partner_search


def test_estimate_pairs_take_the_nearest_estimate_unless_two_modes_share_it():
    assert estimate_pairs([1.0, 2.0, 3.0], [2.01, 0.995, 3.5], [0.01] * 3) == [1, 0, None]
    # a close pair the estimation fit did not resolve keeps its own values
    assert estimate_pairs([1.48, 1.495], [1.49], [0.01] * 2) == [None, None]
    assert estimate_pairs([1.0], [], [0.01]) == [None]
    # a 5 % mode pairs within its half-power band
    tols = [pairing_tol(xi, 0.01) for xi in (0.05, 0.005)]
    assert tols == [0.05, 0.01]
    assert estimate_pairs([2.2, 3.0], [2.27, 3.05], tols) == [0, None]


def test_the_estimation_window_is_noted_reproduced_and_closer_to_the_truth(wide, wide_ident):
    """Half the detection window (3.5 of 7 periods of each sub-band's lower edge): the modes
    it resolves take its values, and their damping is nearer the truth than with the
    detection window alone (the tail of a correlation function is estimation noise)."""
    for sub in wide_ident.settings.sub_bands:
        assert sub.estimate_length_s == pytest.approx(3.5 / sub.band_hz[0], rel=5e-3)
    assert all("estimate_length_s" in n for n in wide_ident.notes[:4])
    alone = identify(wide.data, wide.fs_hz, band=(0.5, 12.0), estimate_cycles=0)
    assert all(b.estimate_length_s is None for b in alone.settings.sub_bands)

    def damping_error(ident):
        found = sorted(ident.modes, key=lambda m: m.frequency_hz)
        assert len(found) == 8
        return np.mean([abs(m.damping_ratio / xi - 1) for m, xi in zip(found, WIDE_XI)])

    assert damping_error(wide_ident) < damping_error(alone)


def test_peak_memory_stays_within_three_times_the_input(wide):
    """Correlations one channel-reference pair at a time, one decimated sub-band at a time
    (the whole cross-spectrum at once took 9.5× the input)."""
    import tracemalloc

    tracemalloc.start()
    identify(wide.data, wide.fs_hz, band=(0.5, 12.0))
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert peak <= 3 * wide.data.nbytes


def test_an_explicit_estimation_window_gives_the_modes_of_that_window(five_minutes,
                                                                      monkeypatch):
    import importlib

    module = importlib.import_module("damper_report.oma.identify")
    fitted = []
    fit = module._era_fit
    monkeypatch.setattr(module, "_era_fit",
                        lambda sums, start, fs, s, detected: fitted.append(s.irf_length_s)
                        or fit(sums, start, fs, s, detected))
    ident = identify(five_minutes.data, 100.0, irf_length_s=8.0, estimate_length_s=4.0,
                     order_max=40)
    assert fitted == [4.0] and ident.settings.estimate_length_s == 4.0
    # 4 references: 15 blocks reach model order 60; the modes' columns are on that grid
    assert ident.notes[0].startswith("estimate_length_s 4 s: 3 of 3 mode(s) from this shorter "
                                     "window (ERA, orders 4–60)")
    assert all(p.order % 4 == 0 for m in ident.modes for p in m.poles)
    alone = identify(five_minutes.data, 100.0, irf_length_s=8.0, order_max=40)
    truth = five_minutes.truth
    for m, a, f, xi in zip(ident.modes, alone.modes, truth.frequency_hz, truth.damping_ratio):
        assert m.damping_ratio != a.damping_ratio
        assert m.frequency_hz == pytest.approx(f, rel=0.01)
        assert m.damping_ratio == pytest.approx(xi, rel=0.2)
    none = identify(five_minutes.data, 100.0, irf_length_s=8.0, estimate_length_s=0.1,
                    order_max=40)
    assert "not used" in none.notes[0]
    few = identify(five_minutes.data, 100.0, irf_length_s=8.0, estimate_length_s=1.0,
                   order_max=40)          # 4 blocks: no column of 4 stable poles
    assert "not used" in few.notes[0] and "too few for a column" in few.notes[0]
    assert [m.damping_ratio for m in none.modes] == [m.damping_ratio for m in alone.modes]


def test_each_estimate_carries_its_own_replicates(five_minutes, monkeypatch):
    """With the middle one of three modes left without an estimate, each mode's jackknife
    replicates are still its own."""
    import importlib

    module = importlib.import_module("damper_report.oma.identify")
    estimates = module._estimates

    def middle_dropped(detected, modes, poles, s):
        out, n = estimates(detected, modes, poles, s)
        return [out[0], None, *out[2:]], n
    monkeypatch.setattr(module, "_estimates", middle_dropped)
    ident = identify(five_minutes.data, 100.0, irf_length_s=8.0, estimate_length_s=4.0,
                     order_max=40, uncertainty_blocks=4)
    truth = five_minutes.truth.frequency_hz
    assert [m.frequency_hz for m in ident.modes] == pytest.approx(truth, rel=0.01)
    for m in ident.modes:
        assert m.replicates.enough
        assert np.median(m.replicates.frequency_hz) == pytest.approx(m.frequency_hz, rel=0.01)


def test_one_derived_sub_band_window_turns_the_close_mode_rules_on(five_minutes):
    """join_columns (and so partner_search) follow a derived window in any fit, not only
    when every sub-band's window is derived."""
    def subs(first_window):
        return (SubBand((0.5, 2.0), (0.5, 1.3), irf_length_s=first_window),
                SubBand((1.0, 3.0), (1.3, 3.0), irf_length_s=4.0))
    one = identify(five_minutes.data, 100.0, band=(0.5, 3.0), sub_bands=subs(None))
    assert one.settings.join_columns is True and one.settings.partner_search is True
    none = identify(five_minutes.data, 100.0, band=(0.5, 3.0), sub_bands=subs(6.0))
    assert none.settings.join_columns is False and none.settings.partner_search is False


def test_a_split_band_keeps_the_orders_and_estimation_window_asked_for(five_minutes):
    """order_max and estimate_length_s given with a derived window hold in every sub-band of
    the split (before: silently derived per sub-band while the settings said otherwise)."""
    ident = identify(five_minutes.data, 100.0, band=(0.5, 3.0), order_max=30,
                     estimate_length_s=3.0)
    assert len(ident.settings.sub_bands) == 2
    assert all(b.order_max == 30 and b.estimate_length_s == 3.0
               for b in ident.settings.sub_bands)
    assert "order_max" not in ident.derived and "estimate_length_s" not in ident.derived
    assert all("estimate_length_s 3 s:" in n for n in ident.notes[:2])


def test_explicit_settings_win(five_minutes):
    ident = identify(five_minutes.data, 100.0, irf_length_s=4.0, order_max=40)
    assert ident.settings.sub_bands is None and ident.notes == ()
    assert ident.diagram.orders == tuple(range(4, 41, 2))
    derived = identify(five_minutes.data, 100.0, irf_length_s=4.0)
    assert derived.settings.order_max in range(40, 161, 2)
    assert derived.notes[0].startswith(f"order_max {derived.settings.order_max} (derived)")


def test_no_mode_is_a_result_with_a_reason(five_minutes):
    ident = identify(five_minutes.data, 100.0, band=(4.0, 5.0))     # modes at 1, 1.6, 2.4 Hz
    assert ident.modes == ()
    assert "4–5 Hz" in ident.no_mode_reason


def test_a_numerical_failure_of_the_fit_is_inconclusive_with_its_reason(five_minutes,
                                                                       monkeypatch):
    from damper_report.errors import InconclusiveError
    from damper_report.oma import lsce

    def unconverged(a, **_):
        return np.zeros(a.shape[0]), np.zeros(a.shape[0]), None, None, 1
    monkeypatch.setattr(lsce, "_GEEV", unconverged)
    with pytest.raises(InconclusiveError, match="step of the fit failed .eigenvalues of order 4 "
                                                "did not converge"):
        identify(five_minutes.data, 100.0, band=(0.5, 3.0))


def _column(freq, damping, scale, orders=range(4, 42, 2)):
    return [Pole(n, freq, damping, scale * np.ones(2, complex), "s") for n in orders]


def test_weak_columns_and_split_halves_are_no_modes():
    s = OmaSettings(order_max=40)
    strong, weak = _column(1.0, 0.02, 1.0), _column(2.0, 0.02, 0.01)  # energy ratio 1/20000
    half = _column(1.005, 0.02, 1.0, range(4, 22, 2))                 # ends at order 20
    twin = _column(1.005, 0.02, 0.9, range(30, 42, 2))
    assert _modes_among([strong, weak], s) == [True, False]
    assert _modes_among([strong, half], s) == [True, False]
    assert _modes_among([strong, twin], s) == [True, False]           # within freq_tol


def _shared(name):
    ref = json.loads((SHARED / f"{name}.reference.json").read_text())
    with gzip.open(next(SHARED.glob(f"{name}_*Hz.csv.gz")), "rt") as f:
        table = np.loadtxt(f, delimiter=",", skiprows=1)
    return table[:, 1:], 1.0 / np.median(np.diff(table[:, 0])), ref


@pytest.mark.skipif(not SHARED.is_dir(), reason="shared reference data not beside the tree")
@pytest.mark.parametrize("name", ["koma_shearframe", "cheynet_bridge"])
def test_shared_reference_sets(name):
    """Every consensus mode of koma and pyOMA-2 within 0.3 % and 20 %, and no other mode
    (but the shear frame's lowest, on which those tools differ by 0.4 %)."""
    data, fs, ref = _shared(name)
    ident = identify(data, fs, band=tuple(ref["band_hz"]))
    found = [m for m in ident.modes]
    for f, xi in zip(ref["consensus_frequency_hz"], ref["consensus_damping_ratio"]):
        m = min(found, key=lambda m: abs(m.frequency_hz - f))
        assert m.frequency_hz == pytest.approx(f, rel=0.003)
        assert m.damping_ratio == pytest.approx(xi, rel=0.2)
        found.remove(m)
    assert [round(m.frequency_hz, 2) for m in found] == ([0.18] if name == "koma_shearframe"
                                                         else [])


def _piece(freq, shape, orders):
    return [Pole(n, freq, 0.02, np.asarray(shape, complex), "s") for n in orders]


def test_pieces_of_a_weak_column_are_joined_into_one_mode():
    """A weak mode's shape drifts over the orders by more than mac_min: clustering cuts its
    column into pieces of 3 poles, none a mode alone; at disjoint orders they are one."""
    strong = _piece(1.0, [1.0, -1.0, 0.2], range(4, 42, 2))
    pieces = [_piece(0.95 + 0.001 * k, [1.0, 0.1, y], range(a, a + 6, 2))
              for k, (a, y) in enumerate(((24, 0.3), (30, 0.5), (36, 0.7)))]
    poles = tuple(p for g in [strong, *pieces] for p in g)
    found = {join: [round(m.frequency_hz, 3) for m in
                    pick_modes(poles, OmaSettings(order_max=40, join_columns=join))[0]]
             for join in (False, True)}
    assert found == {False: [1.0], True: [0.951, 1.0]}
    # pieces at the same orders are two columns, not one
    twins = [_piece(0.95, [1.0, 0.1, 0.3], range(30, 42, 2)),
             _piece(0.951, [1.0, 0.1, 0.7], range(30, 42, 2))]
    assert len(joined(twins, OmaSettings(join_columns=True))) == 2


def test_a_heavily_damped_mode_is_one_mode_and_a_close_pair_two():
    """Columns 3 % apart within the half-power bands of a 5 % mode: one mode when their
    shapes are alike, two (a close pair) when they differ."""
    s = OmaSettings(order_max=40, join_columns=True)
    big, alike = mode_of(_column(2.2, 0.05, 1.0)), mode_of(_column(2.27, 0.05, 0.8))
    other = replace(alike, shape=np.array([1.0, -1.0], complex))
    assert one_per_band([big, None, alike], s) == [big, None, None]
    assert one_per_band([big, other], s) == [big, other]
    apart = replace(alike, frequency_hz=2.5)                          # 14 % > 5 % + 5 %
    assert one_per_band([big, apart], s) == [big, apart]


def test_a_mode_found_on_both_sides_of_a_core_edge_is_one_mode():
    """Two fits overlap at the core edge 1.55 Hz, and each keeps the 1.55 Hz mode (4.5 %) on
    its own side of it: one mode, from the larger column, when the shapes agree."""
    from damper_report.oma.identify import _Fit, _merged

    s = OmaSettings(order_max=40, join_columns=True)
    subs = (SubBand((0.5, 2.0), (0.5, 1.55)), SubBand((1.2, 3.5), (1.55, 3.5)))
    below = replace(mode_of(_column(1.547, 0.045, 1.0)), name=None)
    above = replace(mode_of(_column(1.554, 0.045, 1.0, range(4, 42, 4))), name=None)

    def fits(*modes):
        return [_Fit((), (m,), (), s, 10.0, ()) for m in modes]
    assert _merged(fits(below, above), subs, s)[1] == (below,)
    assert _merged(fits(below, replace(above, poles=above.poles * 3)), subs, s)[1][0] \
        .frequency_hz == 1.554                                     # the larger column kept
    other = replace(above, shape=np.array([1.0, -1.0], complex))     # a close pair
    assert _merged(fits(below, other), subs, s)[1] == (below, other)
    alone = replace(s, join_columns=False)
    assert len(_merged(fits(below, above), subs, alone)[1]) == 2
    # a named mode always stays, and an alike twin 2 % away (beyond freq_tol) goes
    twin = replace(above, frequency_hz=1.58, poles=above.poles * 3)
    named = replace(below, name="bounce")
    assert _merged(fits(named, twin), subs, s)[1] == (named,)


def test_modes_that_the_estimates_made_one_are_one():
    from damper_report.oma.identify import _distinct

    s = OmaSettings(order_max=40, join_columns=True)
    big, alike = mode_of(_column(2.0, 0.06, 1.0)), mode_of(_column(2.1, 0.06, 1.0, range(4, 30, 2)))
    assert _distinct([alike, big], s) == (big,)
    other = replace(alike, shape=np.array([1.0, -1.0], complex))
    assert _distinct([other, big], s) == (big, other)
    # a mode left out still counts: 2.14 Hz is one with 2.07 Hz (left out for 2.0 Hz) only
    a, b, c = (mode_of(_column(f, xi, 1.0, range(4, 4 + 2 * n, 2)))
               for f, xi, n in ((2.0, 0.02, 29), (2.07, 0.03, 20), (2.14, 0.03, 10)))
    assert _distinct([c, b, a], s) == (a,)


def test_followed_poles_are_the_nearest_alike_pole_of_each_order():
    mode = mode_of(_column(1.0, 0.03, 1.0))
    near = [Pole(n, 1.0 + 0.001 * n, 0.03, np.ones(2, complex), "f") for n in (4, 8, 12, 16)]
    far = Pole(20, 1.05, 0.03, np.ones(2, complex), "f")              # beyond 3 %
    crossed = Pole(24, 1.0, 0.03, np.array([1.0, -1.0], complex), "f")  # MAC 0
    (got,) = followed([mode], [*near, far, crossed], [0.03], 0.8, 4)
    assert got.poles == tuple(near) and got.frequency_hz == pytest.approx(1.01)
    assert followed([mode], near[:3], [0.03], 0.8, 4) == [None]        # too few poles
    other = replace(mode, frequency_hz=1.02)                 # the poles lie nearer to it
    first, second = followed([mode, other], near, [0.03, 0.03], 0.8, 2)
    assert first.poles == tuple(near[:2]) and second.poles == tuple(near[2:])
    # a mode that loses its nearest pole to a nearer mode takes its next one
    upper = [replace(p, frequency_hz=1.011) for p in near]
    lower = [replace(p, frequency_hz=0.975) for p in near]
    first, second = followed([mode, other], [*upper, *lower], [0.03, 0.03], 0.8, 4)
    assert first.poles == tuple(lower) and second.poles == tuple(upper)


def test_a_mode_without_a_column_of_its_own_is_followed_over_a_window_long_enough():
    """The estimation diagram has a column for the 2 Hz mode only; the 1 Hz mode (3 %, decay
    time 5.3 s) takes the free poles that follow it when the window spans half of it."""
    from damper_report.oma.identify import _estimates

    one, two = mode_of(_column(1.0, 0.03, 1.0)), mode_of(_column(2.0, 0.02, 1.0))
    column = mode_of(_column(2.01, 0.02, 1.0, range(6, 60, 6)))
    free = [Pole(n, 1.004, 0.028, np.ones(2, complex), "f") for n in range(6, 60, 6)]
    poles = (*column.poles, *free)
    s = OmaSettings(order_max=54, irf_length_s=3.0)
    estimates, n = _estimates((one, two), (column,), poles, s)
    assert n == 1 and estimates[1] is column
    assert estimates[0].frequency_hz == 1.004 and estimates[0].poles == tuple(free)
    short = replace(s, irf_length_s=2.5)                     # 0.47 decay times of 1 Hz
    assert _estimates((one, two), (column,), poles, short) == ([None, column], 0)
    # a column two close modes share (1.012 Hz, between 1.0 and 1.03 Hz) is free to both:
    # its poles follow the nearer mode, the other keeps its own values
    near = mode_of(_column(1.03, 0.03, 1.0))
    shared = mode_of(_column(1.012, 0.03, 1.0, range(6, 60, 6)))
    estimates, n = _estimates((one, near), (shared,), shared.poles, s)
    assert n == 1 and estimates[0].poles == shared.poles and estimates[1] is None
    # the column of another mode's estimate is not free: the 1.046 Hz column is the 1.045 Hz
    # mode's (1 %); the 1.0 Hz mode (5 %) loses the shared 1.01 Hz poles to the 1.02 Hz one
    broad, next_to, narrow = (mode_of(_column(f, xi, 1.0))
                              for f, xi in ((1.0, 0.05), (1.02, 0.05), (1.045, 0.01)))
    between = mode_of(_column(1.01, 0.05, 1.0, range(6, 60, 6)))
    own = mode_of(_column(1.046, 0.01, 1.0, range(6, 60, 6)))
    estimates, n = _estimates((broad, next_to, narrow), (between, own),
                              (*between.poles, *own.poles), s)
    assert estimates[2] is own and estimates[0] is None and n == 1
    assert estimates[1].poles == between.poles


@pytest.fixture(scope="module")
def low_28():
    """The benchmark's low system (0.2–6 Hz, pairs 0.61 / 0.64 and 3.45 / 3.58 Hz), seed 28:
    without the close-mode column rules 0.61 Hz is missed and 2.2 Hz (5 %) found twice."""
    hz = [0.26, 0.61, 0.64, 1.3, 2.2, 3.45, 3.58, 5.1, 9.0]
    xi = [0.015, 0.02, 0.01, 0.03, 0.05, 0.012, 0.018, 0.025, 0.02]
    shapes = np.random.default_rng(11).uniform(-1.0, 1.0, (6, len(hz)))
    return simulate_modes(hz, xi, shapes, duration_s=1200.0, fs_hz=50.0, noise=0.1, seed=28), hz


def test_a_weak_mode_beside_a_strong_one_is_found_and_nothing_else(low_28):
    rec, hz = low_28
    ident = identify(rec.data, rec.fs_hz, band=(0.2, 6.0))
    assert ident.settings.join_columns is True
    assert ident.notes[-2].startswith("join_columns on (derived")
    assert ident.notes[-1].startswith("partner_search on (derived")
    rules_only = identify(rec.data, rec.fs_hz, band=(0.2, 6.0), partner_search=False)
    assert [m.frequency_hz for m in rules_only.modes] == [m.frequency_hz for m in ident.modes]
    assert len(ident.modes) == 8       # each true mode within 3 %, nothing else
    assert all(abs(m.frequency_hz / f - 1) < 0.03 for m, f in zip(ident.modes, hz))
    off = identify(rec.data, rec.fs_hz, band=(0.2, 6.0), join_columns=False)
    assert len(off.modes) == 8 and min(abs(m.frequency_hz / 0.61 - 1) for m in off.modes) > 0.03


def test_the_energy_floor_follows_the_columns_of_its_band():
    # a strong, lightly damped mode in a sub-band's overlap must not push the core's weak but
    # clean column under the floor: the floor is set by the columns of energy_floor_hz
    def column(f, shape):
        return [Pole(n, f * (1 + 1e-5 * n), 0.02, np.asarray(shape, complex), "s")
                for n in range(4, 42, 2)]

    strong, weak = column(4.5, [30.0, 20.0, -10.0]), column(3.1, [0.2, -0.3, 0.1])
    s = OmaSettings(band_hz=(2.0, 5.0), order_min=4, order_max=40, order_step=2)
    assert _modes_among([strong, weak], s) == [True, False]         # 1e-4 of the strongest
    core = replace(s, energy_floor_hz=(2.5, 3.6))
    assert _modes_among([strong, weak], core) == [True, True]


def test_a_decay_shortened_window_is_taken_only_when_it_keeps_every_mode():
    from damper_report.oma.identify import _Fit, _keeps_modes
    from damper_report.oma.values import Mode

    def fit(*freq_hz):
        modes = tuple(Mode(None, f, 0.02, 0.0, 0.0, np.ones(2, complex), ()) for f in freq_hz)
        return _Fit((), modes, (), OmaSettings(), 10.0, ())

    assert _keeps_modes(fit(0.568, 0.587), fit(0.569, 0.586))
    assert not _keeps_modes(fit(0.568, 0.587), fit(0.577))       # the pair merged
    assert not _keeps_modes(fit(0.568, 0.587), fit())             # lost altogether
    assert _keeps_modes(fit(0.577), fit(0.578, 3.1))              # a mode more is no loss


def test_a_shortened_window_that_loses_a_mode_is_not_taken(monkeypatch):
    import importlib

    module = importlib.import_module("damper_report.oma.identify")
    rec = simulate_modes([5.0], [0.05], [[1.0], [0.6], [-0.4]], duration_s=300, fs_hz=50,
                         seed=4)
    shortened = identify(rec.data, 50.0, band=(4.0, 7.0))      # 7 periods of 4 Hz: 1.75 s
    assert shortened.settings.irf_length_s < 1.2               # 1.5 decay times of 5 Hz, 5 %
    assert any("1.5 decay times of the slowest mode" in n for n in shortened.notes)
    monkeypatch.setattr(module, "_keeps_modes", lambda fit, refit: False)
    kept = identify(rec.data, 50.0, band=(4.0, 7.0))
    assert kept.settings.irf_length_s == pytest.approx(1.75)
    assert any("not shortened to" in n and "that fit lost modes" in n for n in kept.notes)


def test_responses_too_degenerate_for_the_estimation_fit_keep_the_first_fits_values():
    """A channel that copies another leaves ERA's Hankel matrix short of the rank its top
    order needs: the estimation fit is not used (a note says why), the first fit's modes
    stay, and nothing fails."""
    shapes = np.random.default_rng(0).uniform(-1.0, 1.0, (3, 3))
    rec = simulate_modes([0.97, 1.47, 2.3], [0.012, 0.02, 0.015], shapes, 1200.0, 25.0,
                         noise=0.1, seed=3)
    copied = np.column_stack([rec.data, rec.data[:, 2]])
    ident = identify(copied, 25.0, band=(0.5, 3.0))
    assert len(ident.modes) == 3
    for mode, f in zip(ident.modes, (0.97, 1.47, 2.3)):
        assert mode.frequency_hz == pytest.approx(f, rel=0.01)
    assert any("estimate_length_s" in n and "not used: the impulse responses have rank" in n
               for n in ident.notes)
    assert ident.settings.sub_bands[0].estimate_length_s is None
