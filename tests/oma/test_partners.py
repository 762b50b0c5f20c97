"""The partner search: a heavily damped mode hidden beside a strong, lightly damped one."""

import numpy as np
import pytest

from damper_report.oma import identification_to_dict, identify, partners
from damper_report.oma.lsce import regression
from damper_report.oma.partners import deflated, why_not
from damper_report.oma.stabilisation import mac, normalise_shape
from damper_report.oma.values import Mode, OmaSettings
from damper_report.report.text import identification_text
from damper_report.simulate.mdof import simulate_modes

FREQ_HZ = [0.97, 1.47, 1.53, 2.3]            # 1.53 Hz: 4 % above a mode 5× less damped
DAMPING = [0.012, 0.009, 0.045, 0.015]
BAND = (0.5, 3.0)
ALONE = {"band": BAND, "estimate_cycles": 0}
"""The search over the IRF window, without the estimation fit. Over seeds 0–11 the default
identification (with the ERA estimation fit and the search over its window) finds the
partner in 1 of the 12 records (seed 0); it found it in 3 with the polyreference LSCE
estimation fit of version 0.6.3, where the strong mode's estimated shape (MAC 0.999 with
the truth, 1.000 from the detection fit) left it hidden in the others."""


def _record(seed):
    shapes = np.random.default_rng(0).uniform(-1.0, 1.0, (6, 4))
    shapes[:, 2] *= 0.7
    return simulate_modes(FREQ_HZ, DAMPING, shapes, 1200.0, 25.0, noise=0.1, seed=seed)


@pytest.fixture(scope="module")
def hidden():
    return _record(0)


def _near(ident, f_hz, tol=0.02):
    return [m for m in ident.modes if abs(m.frequency_hz / f_hz - 1) < tol]


def test_deflation_takes_out_exactly_the_shape_projected():
    rng = np.random.default_rng(1)
    u, v = rng.standard_normal(5), rng.standard_normal(5)
    t = np.arange(200) / 20.0
    decay = lambda f, xi: np.exp(-xi * 2 * np.pi * f * t) * np.cos(2 * np.pi * f * t)
    refs = rng.standard_normal((2, 3))
    irf = (u[None, :, None] * decay(1.0, 0.01)[:, None, None] * refs[0][None, None, :]
           + v[None, :, None] * decay(1.05, 0.04)[:, None, None] * refs[1][None, None, :])
    out = deflated(irf, u * 3.0)
    unit = u / np.linalg.norm(u)
    assert np.allclose(np.einsum("j,kjl->kl", unit, out), 0.0, atol=1e-12)
    kept = v - unit * (unit @ v)
    assert np.allclose(out, kept[None, :, None] * decay(1.05, 0.04)[:, None, None]
                       * refs[1][None, None, :], atol=1e-12)


def test_a_mode_hidden_beside_a_strong_one_is_found_and_nothing_else(hidden):
    without = identify(hidden.data, hidden.fs_hz, **ALONE, partner_search=False)
    assert not _near(without, 1.53)                      # the scalar diagram has no column

    ident = identify(hidden.data, hidden.fs_hz, **ALONE)
    assert ident.settings.partner_search is True
    assert len(ident.modes) == 4
    for mode, f, xi in zip(ident.modes, FREQ_HZ, DAMPING):
        assert mode.frequency_hz == pytest.approx(f, rel=0.01)
        assert mode.damping_ratio == pytest.approx(xi, rel=0.35)
    partner, parent = _near(ident, 1.53)[0], _near(ident, 1.47)[0]
    # its shape is the part orthogonal to the strong mode's shape
    true = hidden.truth.shapes[:, 2]
    unit = hidden.truth.shapes[:, 1] / np.linalg.norm(hidden.truth.shapes[:, 1])
    assert mac(partner.shape, true - unit * (unit @ true)) > 0.9
    parent_unit = normalise_shape(parent.shape).real
    parent_unit /= np.linalg.norm(parent_unit)
    assert abs(np.vdot(parent_unit, partner.shape)) < 1e-9 * np.linalg.norm(partner.shape)
    assert partner.beside_hz == parent.frequency_hz and parent.beside_hz is None
    assert any(f"{partner.frequency_hz:.4g} Hz" in n
               and f"found with the {parent.frequency_hz:.4g} Hz mode's shape" in n
               for n in ident.notes)


def test_the_default_search_runs_over_the_estimation_window():
    """With the estimation fit, the search runs over its shorter window, with the estimated
    shapes; in seed 0, the record where it finds the partner (``ALONE``)."""
    ident = identify(_record(0).data, 25.0, band=BAND)
    partner, parent = _near(ident, 1.53)[0], _near(ident, 1.47)[0]
    assert partner.beside_hz == parent.frequency_hz
    assert partner.frequency_hz == pytest.approx(1.53, rel=0.01)
    assert partner.damping_ratio == pytest.approx(0.045, rel=0.35)
    window = ident.settings.sub_bands[1].estimate_length_s
    assert window < ident.settings.sub_bands[1].irf_length_s
    assert any(f"partner search over {window:g} s: {partner.frequency_hz:.4g} Hz" in n
               for n in ident.notes)


def test_an_estimation_window_too_short_to_fit_is_not_searched_either(hidden):
    """The search runs over the window whose modes it sees: the IRF window when the
    estimation fit was not used (1 s: too few lags), never the unused window."""
    close = {"band": BAND, "irf_length_s": 8.0, "join_columns": True, "partner_search": True}
    short = identify(hidden.data, hidden.fs_hz, **close, estimate_length_s=1.0)
    assert any("estimate_length_s 1 s not used" in n for n in short.notes)
    assert short.settings.estimate_length_s is None
    assert any(n.startswith("partner search over 8 s: ") for n in short.notes)
    plain = identify(hidden.data, hidden.fs_hz, **close)
    assert [(m.frequency_hz, m.beside_hz) for m in short.modes] == \
        [(m.frequency_hz, m.beside_hz) for m in plain.modes]
    assert _near(short, 1.53)[0].beside_hz is not None


def test_a_partner_carries_its_jackknife_replicates(hidden):
    ident = identify(hidden.data, hidden.fs_hz, **ALONE, uncertainty_blocks=8)
    partner = _near(ident, 1.53)[0]
    assert partner.replicates is not None and partner.replicates.blocks == 8
    assert partner.replicates.found >= 6
    assert 0 < partner.frequency_sigma_hz < 0.02 * partner.frequency_hz


def test_partner_search_follows_the_close_mode_rules(hidden):
    explicit = identify(hidden.data, hidden.fs_hz, band=BAND, irf_length_s=8.0)
    assert explicit.settings.partner_search is False
    assert not any("partner" in n for n in explicit.notes)
    off = identify(hidden.data, hidden.fs_hz, band=BAND, partner_search=False)
    assert off.settings.partner_search is False and off.settings.join_columns is True


def test_the_output_marks_a_partner_and_says_why(hidden):
    ident = identify(hidden.data, hidden.fs_hz, **ALONE)
    text = identification_text(ident)
    assert "3*" in text and "3* found with the shape of mode 2 projected out" in text
    modes = identification_to_dict(ident)["modes"]
    assert [m["beside_hz"] is not None for m in modes] == [False, False, True, False]
    assert modes[2]["beside_hz"] == pytest.approx(modes[1]["frequency_hz"], rel=1e-5)


@pytest.mark.parametrize("columns, kw", [(slice(None), {"responses": (2,)}), ([0], {})])
def test_one_response_runs_no_search_and_says_why(hidden, columns, kw):
    data = hidden.data[:, columns]
    ident = identify(data, hidden.fs_hz, band=BAND, **kw)
    off = identify(data, hidden.fs_hz, band=BAND, partner_search=False, **kw)
    assert [m.frequency_hz for m in ident.modes] == [m.frequency_hz for m in off.modes]
    assert ident.modes and any("partner search not run" in n and "one response" in n
                               for n in ident.notes)


def test_no_search_where_the_lags_hold_too_few_orders():
    s = OmaSettings(order_min=4, order_step=10)
    mode = [Mode(None, 1.0, 0.02, 0.0, 0.0, np.ones(6, complex), ())]
    assert why_not((200, 6, 6), mode, s, (0.5, 2.0)) is None
    assert "fewer than 3 model orders" in why_not((12, 6, 6), mode, s, (0.5, 2.0))  # order 11
    assert "one response" in why_not((200, 1, 6), mode, s, (0.5, 2.0))
    assert "no mode in 1.5–2 Hz" in why_not((200, 6, 6), mode, s, (1.5, 2.0))


def test_an_all_zero_response_adds_nothing_to_the_recurrence_fit():
    irf = np.random.default_rng(2).standard_normal((60, 3, 2))
    with_zero = irf.copy()
    with_zero[:, 1, 0] = 0.0
    without = np.delete(with_zero.reshape(60, 6), 2, axis=1).reshape(60, 5, 1)
    assert np.allclose(regression(with_zero, 0.1, 8).gram, regression(without, 0.1, 8).gram)


def test_copies_of_one_channel_leave_nothing_to_search(monkeypatch):
    t = np.arange(200) / 10.0
    h = np.exp(-0.02 * 2 * np.pi * t) * np.cos(2 * np.pi * t)
    copies = np.repeat(h[:, None, None], 2, axis=1).repeat(2, axis=2)
    parent = Mode(None, 1.0, 0.02, 0.0, 0.0, np.array([1.0, 1.0], complex), ())
    assert np.linalg.norm(deflated(copies, parent.shape)) < 1e-12      # roundoff only

    def no_fit(*args):
        raise AssertionError("a diagram fitted to roundoff")
    monkeypatch.setattr(partners, "regression", no_fit)
    assert partners.search(copies, 10.0, [parent], OmaSettings(band_hz=(0.5, 2.0)),
                           (0.5, 2.0)) == ()


def test_a_partner_may_lie_inside_the_projected_modes_half_power_band_only():
    """Clear of the projected 2 Hz mode (5 %) beyond 1.5 %, even inside its half-power band;
    never inside another mode's (2.3 Hz, 4 %)."""
    def mode(f, xi):
        return Mode(None, f, xi, 0.0, 0.0, np.ones(2, complex), ())
    parent, other = mode(2.0, 0.05), mode(2.3, 0.04)
    known = [parent, other]
    assert partners._clear(2.06, parent, known, 0.01)          # 3 %: inside its band
    assert not partners._clear(2.02, parent, known, 0.01)      # 1 %: the parent itself
    assert not partners._clear(2.25, parent, known, 0.01)      # 2.2 % from the other mode
    assert not partners._clear(2.06, other, known, 0.01)       # inside 2 Hz's band


def _mode(f_hz, xi, shape):
    return Mode(None, f_hz, xi, 0.0, 0.0, np.asarray(shape, dtype=complex), ())


def test_a_column_with_a_known_neighbours_shape_is_that_neighbour_again():
    """Found with the parent's shape projected out, a column 2 % from another mode (outside
    its 1.2 % half-power band, inside twice that) with that mode's shape, as the projection
    leaves it, is that mode drawn toward the parent; with another shape it is a partner."""
    parent = _mode(0.640, 0.011, [1.0, 0.2, -0.3, 0.5])
    other = _mode(0.608, 0.012, [0.1, 1.0, 0.4, -0.6])
    unit = parent.shape.real / np.linalg.norm(parent.shape.real)
    left = other.shape - unit * (unit @ other.shape)
    echo = _mode(0.620, 0.04, left * (0.9 + 0.1j))
    assert partners._clear(echo.frequency_hz, parent, [parent, other], 0.01)
    assert partners._echo(echo, parent, [parent, other], 0.01)
    distinct = _mode(0.620, 0.04, [0.3, -0.2, 1.0, 0.4] - unit * (unit @ [0.3, -0.2, 1.0, 0.4]))
    assert not partners._echo(distinct, parent, [parent, other], 0.01)
    far = _mode(0.57, 0.04, left)                              # 6 % away: beyond 2 × 1.2 %
    assert not partners._echo(far, parent, [parent, other], 0.01)
    assert not partners._echo(echo, parent, [parent], 0.01)   # the parent itself is no echo
