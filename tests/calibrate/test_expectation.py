"""Expectations from a calibration: a left-out fit whose values stay put across ε becomes an
``expect`` entry (mean ± k·std of its runs); a trend or a single run per state does not."""

import numpy as np
import pytest

from damper_report.assessment.hypotheses import ModalValues, assess
from damper_report.assessment.ruleset import load_rules
from damper_report.calibrate import calibrate
from damper_report.calibrate.expectation import steadiness
from damper_report.calibrate.rulefile import rules_yaml
from damper_report.calibrate.summary import fits_dict, fits_text
from damper_report.calibrate.table import ModalTable, Row, make_table

STATES = np.round(np.arange(0.1, 1.01, 0.1), 1)


def test_flat_noisy_values_are_steady_with_k_sigma_tolerance():
    rng = np.random.default_rng(3)
    eps = np.repeat(STATES, 4)
    x = 1.0 + 0.01 * rng.standard_normal(eps.size)
    s = steadiness(x, eps, 3.0)
    assert s.steady and s.between <= s.within
    assert s.mean == pytest.approx(x.mean()) and s.tolerance == pytest.approx(3 * x.std(ddof=1))
    assert s.tolerance == pytest.approx(0.03, rel=0.3)   # 3 × the 0.01 drawn
    assert s.note() == f"steady: expect {s.mean:.4g} ± {s.tolerance:.2g}"


def test_a_trend_larger_than_the_scatter_is_not_steady():
    rng = np.random.default_rng(4)
    eps = np.repeat(STATES, 3)
    # non-monotone (peaks mid-range, like Maxwell damping): no model, and no expectation
    x = 3.0 + 3.0 * np.sin(np.pi * eps) + 0.2 * rng.standard_normal(eps.size)
    s = steadiness(x, eps, 3.0)
    assert not s.steady and s.tolerance is None and s.between > s.within
    assert s.note().startswith("not steady")


def test_one_run_per_state_cannot_be_judged():
    s = steadiness(np.full(STATES.size, 1.0) + 0.001 * np.arange(STATES.size), STATES, 3.0)
    assert s.within is None and not s.steady
    assert s.note() == "one run per state: steadiness unknown, no expectation"


def _virtual_like_table(seed: int = 5, runs: int = 3) -> ModalTable:
    """Frequencies that fall with wear; under zeta1 a ratio ≈ 1.00 ± 0.01 at every ε, under
    zeta2 a ratio that rises as the leading pair wears (it gets a model, not an expectation),
    under zeta3 one that falls."""
    rng = np.random.default_rng(seed)
    rows = []
    for hypothesis, ratio_slope in (("zeta1", 0.0), ("zeta2", -0.3), ("zeta3", 0.3)):
        for eps in STATES:
            for run in range(runs):
                noise = rng.standard_normal(3)
                rows.append(Row(hypothesis, float(eps), run, {
                    ("bounce", "frequency"): 1.47 + 0.09 * eps + 0.002 * noise[0],
                    ("pitch", "frequency"): 2.10 + 0.15 * eps + 0.004 * noise[1],
                    ("bounce", "ratio"): 1.0 + ratio_slope * (eps - 1.0) + 0.01 * noise[2]}))
    return make_table(rows)


def test_calibrate_writes_expectations_that_assess_uses(tmp_path):
    base = load_rules()
    result = calibrate(_virtual_like_table(), base, "table", date="2026-12-14")
    out = tmp_path / "cal.yaml"
    out.write_text(rules_yaml(base, result.fits, result.provenance, "cal", "test car"),
                   encoding="utf-8")
    rules = load_rules(out)
    (expect,) = rules.hypotheses["zeta1"].expect
    assert (expect.mode, expect.parameter) == ("bounce", "ratio")
    assert expect.value == pytest.approx(1.0, abs=0.005)
    assert expect.tolerance == pytest.approx(0.03, rel=0.3)
    assert rules.hypotheses["zeta2"].expect == ()
    assert ("bounce", "ratio") in {(m.mode, m.parameter) for m in rules.hypotheses["zeta2"].models}
    # provenance and the summaries say where it came from
    record = next(r for r in rules.provenance.fits
                  if (r.hypothesis, r.mode, r.parameter) == ("zeta1", "bounce", "ratio"))
    assert record.used is False and record.expect == expect
    assert record.note.startswith("no significant trend")
    assert "(a significant trend with ε), 1 left-out ones expected" in fits_text(result.fits, 0.96)
    summary = {(d["hypothesis"], d["parameter"], d["mode"]): d for d in fits_dict(result.fits)}
    assert summary[("zeta1", "ratio", "bounce")]["expect"] == {"value": expect.value,
                                                               "tolerance": expect.tolerance}
    assert summary[("zeta2", "ratio", "bounce")]["expect"] is None
    # a leading-pair trip at ε = 0.3 (ratio 1.21): its frequencies fit zeta1 as well as zeta2
    # (same laws in this table); the ratio expectation (1.00, its χ² term) rules zeta1 out
    trip = {"bounce": ModalValues(1.47 + 0.09 * 0.3, 0.03, 1.21, 0.002, 0.001, 0.01),
            "pitch": ModalValues(2.10 + 0.15 * 0.3, 0.03, 1.0, 0.004, 0.001, 0.01)}
    a = assess(trip, rules)
    zeta1 = a.hypothesis("zeta1")
    assert zeta1.checks[0].status == "fitted" and zeta1.checks[0].chi2 > 100
    assert a.selected == "zeta2" and a.hypothesis("zeta2").probability > 0.99
    assert a.epsilon == pytest.approx(0.3, abs=0.05)
