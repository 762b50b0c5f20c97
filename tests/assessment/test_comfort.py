"""Comfort indices on constructed signals whose answer is known analytically."""

import json

import numpy as np
import pytest

from damper_report.assessment.comfort import (
    EN12299_CC,
    EN12299_NMV,
    ComfortRules,
    Grade,
    comfort_indices,
    comfort_to_dict,
    grade,
    scale_text,
)
from damper_report.errors import InputError, RuleError

FS = 200.0
RULES = ComfortRules()
# tabulated |W| (railway-domain §3.1): Wb EN 12299 at 8 Hz and 2 Hz, 10 Hz; Wk at 4 Hz
WB_8, WB_2, WB_10, WK_4 = 1.056, 0.437, 1.048, 0.967


def sine(f_hz, amplitude, duration_s, fs=FS):
    t = np.arange(round(duration_s * fs)) / fs
    return amplitude * np.sin(2 * np.pi * f_hz * t)


def test_pure_sine_gives_the_weighted_rms_everywhere():
    a = 0.3
    r = comfort_indices(sine(8.0, a, 300.0), FS, RULES)
    rms = a * WB_8 / np.sqrt(2)
    assert r.cc_max == pytest.approx(rms, rel=1e-3)
    assert r.cc_p95 == pytest.approx(rms, rel=1e-3)
    assert r.nmv_z == pytest.approx(6 * rms, rel=1e-3)
    assert r.nmv_z_sections == pytest.approx((6 * rms,), rel=1e-3)
    assert r.nmv_section_s == 300.0


def test_iso_indices_of_a_sine_with_wk():
    a, duration = 0.5, 120.0
    r = comfort_indices(sine(4.0, a, duration), FS, ComfortRules(weighting="Wk"))
    peak = a * WK_4
    assert r.aw_weighting == "Wk"
    assert r.aw == pytest.approx(peak / np.sqrt(2), rel=1e-3)
    assert r.crest_factor == pytest.approx(np.sqrt(2), rel=1e-3)
    assert r.mtvv == pytest.approx(r.aw, rel=1e-3)
    # ∫ sin⁴ over whole cycles = 3T/8
    assert r.vdv == pytest.approx(peak * (3 * duration / 8) ** 0.25, rel=1e-3)
    assert r.basic_method_valid


def test_burst_sets_running_maxima_and_fails_the_basic_method():
    a, b = 0.1, 1.0
    x = sine(8.0, a, 600.0)
    burst = slice(round(100 * FS), round(110 * FS))  # 10 s at 10× the level
    x[burst] *= b / a
    r = comfort_indices(x, FS, RULES)
    assert r.cc_max == pytest.approx(b * WB_8 / np.sqrt(2), rel=2e-3)
    # the MTVV ratio needs no weight; the filter's ring at the burst edges adds up to 1 %
    assert r.mtvv_ratio == pytest.approx((b / a) / np.sqrt(1 + 99 * 10 / 600), rel=1e-2)
    assert not r.basic_method_valid
    checks = {c.name: c for c in r.checks}
    assert (checks["MTVV"].grade, checks["MTVV"].severity) == ("above limit", "info")
    # each condition is graded on its own limit; the a_w note names those exceeded
    for name, ratio, limit in (("VDV", r.vdv_ratio, 1.75), ("crest factor", r.crest_factor, 9)):
        assert checks[name].grade == ("above limit" if ratio > limit else "within limit")
    aw = next(c for c in r.checks if c.name.startswith("a_w"))
    assert aw.note.startswith("basic r.m.s. method not sufficient (")
    assert f"MTVV/a_w {r.mtvv_ratio:.2f} > 1.5" in aw.note
    assert aw.note.endswith("): report MTVV and VDV with a_w")


def test_a_steady_record_grades_each_iso_condition_within_its_limit():
    r = comfort_indices(sine(8.0, 0.1, 600.0), FS, RULES)
    assert r.basic_method_valid
    grades = {c.name: c.grade for c in r.checks}
    assert grades["MTVV"] == grades["VDV"] == grades["crest factor"] == "within limit"
    aw = next(c for c in r.checks if c.name.startswith("a_w"))
    assert aw.note.startswith("basic r.m.s. method valid")


def test_nmv_is_the_95th_percentile_of_5s_blocks_per_section():
    a, b = 0.1, 0.4
    x = sine(8.0, a, 600.0)
    # first section: 6 contiguous blocks (10 %) at level b, so P95 = b; second stays at a
    x[round(100 * FS) : round(130 * FS)] *= b / a
    r = comfort_indices(x, FS, RULES)
    expected = (6 * b * WB_8 / np.sqrt(2), 6 * a * WB_8 / np.sqrt(2))
    assert r.nmv_z_sections == pytest.approx(expected, rel=5e-3)
    assert r.nmv_z == pytest.approx(expected[0], rel=5e-3)


def test_record_shorter_than_a_section_uses_what_there_is_and_says_so():
    a, b = 0.1, 0.3
    x = sine(8.0, a, 102.0)
    x[round(50 * FS) : round(60 * FS)] *= b / a  # 2 of the 20 blocks (10 %): P95 = b
    r = comfort_indices(x, FS, RULES)
    assert r.nmv_section_s == 100.0  # 20 complete 5-s blocks
    assert r.nmv_z == pytest.approx(6 * b * WB_8 / np.sqrt(2), rel=5e-3)
    assert any("shorter than one 300 s section" in n for n in r.notes)
    nmv = next(c for c in r.checks if c.name.startswith("N_MV"))
    assert "lower bound" in nmv.note and "20 complete" in nmv.note


@pytest.mark.parametrize(("f_hz", "wz"), [(1.0, 1.611), (5.0, 1.876), (10.0, 1.615)])
def test_sperling_sines_10_cm_s2(f_hz, wz):
    r = comfort_indices(sine(f_hz, 0.10, 60.0), FS, RULES)
    assert r.wz == pytest.approx(wz, abs=0.0015)


def test_band_shares_bending_flag_and_peaks():
    a2, a10 = 0.5, 0.3
    x = sine(2.0, a2, 300.0) + sine(10.0, a10, 300.0)
    r = comfort_indices(x, FS, RULES)
    v2, v10 = (a2 * WB_2) ** 2, (a10 * WB_10) ** 2
    assert r.bending_share == pytest.approx(v10 / (v2 + v10), abs=0.01)
    shares = {b.name: b.share for b in r.bands}
    assert shares["suspension"] == pytest.approx(v2 / (v2 + v10), abs=0.01)
    assert shares["human-sensitive"] < 0.01
    assert r.bending_peak_hz == pytest.approx(10.0, abs=0.05)
    assert r.dominant_hz[:2] == pytest.approx((2.0, 10.0), abs=0.05)
    check = next(c for c in r.checks if c.name.startswith("Wb share"))
    assert (check.severity, check.unit) == ("warning", "%")
    assert check.value == pytest.approx(100 * r.bending_share)
    assert "not a damper symptom" in check.note


def test_bending_band_below_limit_is_not_flagged():
    x = sine(2.0, 0.5, 60.0) + sine(10.0, 0.05, 60.0)
    r = comfort_indices(x, FS, RULES)
    check = next(c for c in r.checks if c.name.startswith("Wb share"))
    assert r.bending_share < RULES.bending_share_limit and check.severity == "ok"


def test_low_sample_rate_note():
    x50 = comfort_indices(sine(2.0, 0.5, 60.0, fs=50.0), 50.0, RULES)
    assert any("50 Hz" in n and "20 Hz" in n for n in x50.notes)
    x200 = comfort_indices(sine(2.0, 0.5, 60.0), FS, RULES)
    assert not any("sampled at" in n for n in x200.notes)


def test_values_keys_and_checks_are_graded_on_the_rule_scales():
    r = comfort_indices(sine(8.0, 0.3, 60.0), FS, RULES)
    assert set(r.values()) == {
        "cc_max", "cc_p95", "nmv_z", "wz", "aw", "crest_factor", "mtvv", "vdv", "bending_share",
    }
    cc = next(c for c in r.checks if c.name == "Cc_z max")
    assert cc.grade == "comfortable"  # 0.224 m/s² on the EN 12299 Cc scale
    assert "EN 12299" in cc.standard and cc.limits.startswith("< 0.2 m/s²")


def test_json_is_plain_and_deterministic():
    x = np.random.default_rng(3).normal(scale=0.3, size=round(70 * FS))
    d1 = comfort_to_dict(comfort_indices(x, FS, RULES))
    d2 = comfort_to_dict(comfort_indices(x.copy(), FS, RULES))
    text = json.dumps(d1, ensure_ascii=False)
    assert text == json.dumps(d2, ensure_ascii=False)
    assert json.loads(text)["checks"][0]["name"] == "Cc_z max"


def test_grade_boundaries():
    assert grade(0.1999, EN12299_CC).label == "very comfortable"
    assert grade(0.20, EN12299_CC).label == "comfortable"  # equal to a limit: the higher grade
    assert grade(0.40, EN12299_CC).severity == "warning"
    assert grade(1e6, EN12299_NMV).label == "very uncomfortable"
    with pytest.raises(RuleError, match="open top grade"):
        grade(2.0, (Grade(1.0, "fine"),))
    assert scale_text((Grade(1.0, "fine"), Grade(None, "bad", "alarm")), "m/s²") == (
        "< 1 m/s² fine; ≥ 1 m/s² bad"
    )


@pytest.mark.parametrize(
    ("signal", "message"),
    [
        (np.r_[np.zeros(5), np.nan, np.ones(2000)], "non-finite samples \\(first at sample 5"),
        (np.ones(2000), "constant"),
        (np.random.default_rng(0).normal(size=500), "shorter than the 5 s"),
        (np.zeros((2000, 2)), "one channel"),
    ],
)
def test_bad_input_is_one_clear_input_error(signal, message):
    with pytest.raises(InputError, match=message):
        comfort_indices(signal, FS, RULES)
