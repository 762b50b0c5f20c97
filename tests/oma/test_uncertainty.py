"""The jackknife: block sums against direct sums, the standard error by hand, and replicates
of a known structure."""

import re

import numpy as np
import pytest

from damper_report.errors import InputError
from damper_report.oma import identify
from damper_report.oma.correlation import (block_edges, next_irf, next_sums,
                                           random_decrement, random_decrement_sums)
from damper_report.oma.values import Replicates



def test_block_sums_add_up_to_the_whole_record_and_leave_one_block_out_exactly():
    x = np.random.default_rng(2).standard_normal((503, 3))
    sums = next_sums(x, 12, references=(1,), blocks=5)
    np.testing.assert_allclose(sums.total(), next_irf(x, 12, references=(1,)), atol=1e-12)
    edges = block_edges(503, 5)
    t0, t1 = edges[2], edges[3]
    keep = np.r_[0:t0, t1:503]                        # reference times outside block 2
    for k in (0, 5, 11):
        t = keep[keep + k < 503]
        direct = x[t + k].T @ x[t][:, [1]] / t.size
        np.testing.assert_allclose(sums.without(2)[k], direct, atol=1e-12)


def test_random_decrement_block_sums_give_the_same_signature():
    x = np.random.default_rng(3).standard_normal((800, 2))
    whole = random_decrement(x, 10, trigger_std=1.0, references=(0,))
    np.testing.assert_allclose(
        random_decrement_sums(x, 10, 1.0, references=(0,), blocks=4).total(), whole, atol=1e-12)


def test_jackknife_standard_error_by_hand():
    values = np.array([1.0, 2.0, 4.0])
    rep = Replicates(3, values, values, np.ones((3, 2), complex), enough=True)
    # (n - 1)/n · Σ (θ - θ̄)² = 2/3 · (1/9·(16 + 1 + 25)) ... θ̄ = 7/3
    expected = np.sqrt(2 / 3 * np.sum((values - 7 / 3) ** 2))
    assert rep.sigma(values) == pytest.approx(expected)
    assert Replicates(3, values, values, np.ones((3, 2)), enough=False).sigma(values) is None
    assert rep.sigma(np.array([1.0, np.nan, 2.0])) is None


def test_every_mode_of_a_known_structure_gets_a_plausible_uncertainty(ten_minutes):
    """Each mode is found by every replicate; its σ is positive and its error against the
    truth is within a few σ (the calibration over many records is in benchmarks/)."""
    ident = identify(ten_minutes.data, ten_minutes.fs_hz, band=(0.5, 3.0), uncertainty_blocks=10)
    truth = ten_minutes.truth
    assert len(ident.modes) == len(truth.frequency_hz)
    for mode, f, xi in zip(ident.modes, truth.frequency_hz, truth.damping_ratio):
        assert mode.replicates.blocks == 10 and mode.replicates.found == 10
        assert 0 < mode.frequency_sigma_hz < 0.01 * f
        assert abs(mode.frequency_hz - f) < 4 * mode.frequency_sigma_hz
        assert 0 < mode.damping_sigma < 0.5 * xi
        assert abs(mode.damping_ratio - xi) < 4 * mode.damping_sigma


def test_without_blocks_there_is_no_uncertainty_and_bad_block_counts_are_refused(ten_minutes):
    ident = identify(ten_minutes.data, ten_minutes.fs_hz, band=(0.5, 3.0))
    assert all(m.replicates is None and m.frequency_sigma_hz is None for m in ident.modes)
    with pytest.raises(InputError, match="uncertainty_blocks = 1"):
        identify(ten_minutes.data, ten_minutes.fs_hz, uncertainty_blocks=1)
    fewer = identify(ten_minutes.data, ten_minutes.fs_hz, band=(0.5, 3.0), uncertainty_blocks=200)
    used = [int(n) for note in fewer.notes
            for n in re.findall(r"uncertainty from (\d+) jackknife blocks instead of 200", note)]
    assert used and all(2 <= n < 200 for n in used)
    assert all(m.replicates.blocks in used for m in fewer.modes)


def test_segment_sums_never_cross_a_join_and_blocks_are_cut_from_the_segments_end_to_end():
    """Two segments: each lag-k term pairs samples of one segment only; the blocks cut the
    segments laid end to end into nearly equal parts, and a segment end is a cut."""
    rng = np.random.default_rng(5)
    a, b = rng.standard_normal((300, 2)), rng.standard_normal((211, 2))
    sums = next_sums([a, b], 9, references=(0,), blocks=4)
    assert sums.blocks == 4
    np.testing.assert_allclose(sums.counts[:, 0, 0, 0], np.diff(block_edges(511, 4)))
    for k in (0, 4, 8):
        direct = (a[k:].T @ a[:300 - k, [0]] + b[k:].T @ b[:211 - k, [0]]) / (511 - 2 * k)
        np.testing.assert_allclose(sums.total()[k], direct, atol=1e-12)
    edges = block_edges(511, 4)                       # block 1 spans the join at 300
    t0, t1 = edges[1], edges[2]
    keep_a = np.r_[0:t0, t1:300] if t1 < 300 else np.r_[0:t0]
    keep_b = np.r_[max(t1 - 300, 0):211]
    k = 3
    ta, tb = keep_a[keep_a + k < 300], keep_b[keep_b + k < 211]
    direct = (a[ta + k].T @ a[ta][:, [0]] + b[tb + k].T @ b[tb][:, [0]]) / (ta.size + tb.size)
    np.testing.assert_allclose(sums.without(1)[k], direct, atol=1e-12)


def test_random_decrement_of_segments_triggers_inside_each_segment_only():
    rng = np.random.default_rng(6)
    a, b = rng.standard_normal((400, 2)), rng.standard_normal((350, 2))
    pooled = random_decrement_sums([a, b], 10, 1.0, references=(0,), blocks=3)
    level = np.concatenate([a[:, 0], b[:, 0]]).std()
    total, count = np.zeros((10, 2)), 0
    for x in (a, b):
        above = x[:, 0] >= level
        k = np.flatnonzero(above[1:] != above[:-1])
        idx = k + (np.abs(x[k + 1, 0] - level) < np.abs(x[k, 0] - level))
        for i in idx[idx <= x.shape[0] - 10]:
            total += x[i:i + 10]
            count += 1
    np.testing.assert_allclose(pooled.total()[:, :, 0], total / count, atol=1e-12)


def test_identify_on_segments_finds_the_modes_of_a_known_structure(ten_minutes):
    """The record cut into three segments with gaps between them (as steady stretches of a
    service day): the modes and their uncertainty are still found, near the truth."""
    n = ten_minutes.data.shape[0]
    segments = [(0, n // 4), (n // 3, 2 * n // 3), (3 * n // 4, n)]
    ident = identify(ten_minutes.data, ten_minutes.fs_hz, band=(0.5, 3.0), uncertainty_blocks=10,
                     segments=segments)
    truth = ten_minutes.truth
    assert len(ident.modes) == len(truth.frequency_hz)
    for mode, f in zip(ident.modes, truth.frequency_hz):
        assert mode.replicates.blocks == 10
        assert abs(mode.frequency_hz - f) < 4 * mode.frequency_sigma_hz
    whole = identify(ten_minutes.data, ten_minutes.fs_hz, band=(0.5, 3.0), uncertainty_blocks=10)
    same = identify(ten_minutes.data, ten_minutes.fs_hz, band=(0.5, 3.0), uncertainty_blocks=10,
                    segments=[(0, n)])
    assert [m.frequency_hz for m in same.modes] == [m.frequency_hz for m in whole.modes]


@pytest.mark.parametrize("segments", [[(10, 5)], [(0, 50), (40, 90)], [(0, 10 ** 9)], []])
def test_bad_segments_are_one_line(ten_minutes, segments):
    with pytest.raises(InputError, match="segments"):
        identify(ten_minutes.data, ten_minutes.fs_hz, band=(0.5, 3.0), segments=segments)
