"""Hypotheses, selection and ε ± kσ: the seed paper's Table 4 and the documented edge cases."""

import json
import math

import numpy as np
import pytest

from damper_report.assessment.hypotheses import (
    ModalValues,
    assess,
    assessment_to_dict,
    observed_from_identification,
)
from damper_report.assessment.ruleset import load_rules
from damper_report.errors import RuleError
from damper_report.oma.values import Diagram, Identification, Mode, OmaSettings

PAPER = {"bounce": ModalValues(1.53, 0.0290), "pitch": ModalValues(2.18, 0.0220)}


@pytest.fixture(scope="module")
def rules():
    return load_rules()


def _extending(tmp_path, text):
    path = tmp_path / "rules.yaml"
    path.write_text("extends: default.yaml\n" + text, encoding="utf-8")
    return load_rules(path)


def test_table_4_digit_for_digit(rules):
    a = assess(PAPER, rules)
    # Table 4 of the paper (ζ3 pitch Ω: the paper prints 0.61, its coefficients give 0.616).
    table = {
        "zeta1": ([0.70, 0.70, 0.77, 0.67], 0.71, 0.04),
        "zeta2": ([0.57, 0.58, 0.61, 0.75], 0.63, 0.08),
        "zeta3": ([0.48, 0.42, 0.62, 0.72], 0.56, 0.14),
    }
    for name, (estimates, mean, std) in table.items():
        h = a.hypothesis(name)
        assert [(e.mode, e.parameter) for e in h.estimates] == [
            ("bounce", "frequency"), ("bounce", "damping"), ("pitch", "frequency"), ("pitch", "damping")]
        assert [round(e.epsilon, 2) for e in h.estimates] == estimates
        assert (round(h.mean, 2), round(h.std, 2), h.n) == (mean, std, 4)
    assert a.selected == "zeta1"
    assert round(a.epsilon, 2) == 0.71 and round(a.k * a.sigma, 2) == 0.09
    assert a.epsilon_high - a.epsilon == pytest.approx(2 * a.sigma)
    assert round(100 * a.confidence, 2) == 95.45
    assert a.inconclusive_reason is None and a.warnings == ()


def test_damping_is_given_to_the_rules_in_percent(rules):
    e = assess(PAPER, rules).hypothesis("zeta1").estimates[1]
    assert (e.parameter, e.unit, e.value) == ("damping", "%", pytest.approx(2.90))


def test_sample_std_uses_ddof_1(rules):
    h = assess(PAPER, rules).hypothesis("zeta2")
    eps = [e.epsilon for e in h.estimates]
    assert h.std == pytest.approx(math.sqrt(sum((x - h.mean) ** 2 for x in eps) / 3))


def test_default_actions_for_the_paper_case(rules):
    a = assess(PAPER, rules)
    assert [x.action for x in a.actions] == ["plan_inspection"]
    assert a.actions[0].severity == "warning"
    assert "δ1, δ2, δ3, δ4" in a.actions[0].message and "0.71" in a.actions[0].message


def test_missing_mode_evaluates_what_is_there(rules):
    a = assess({"bounce": PAPER["bounce"]}, rules)
    h = a.hypothesis("zeta1")
    assert h.n == 2 and h.missing == ("pitch.frequency", "pitch.damping")
    assert h.mean == pytest.approx((9.577 * 1.53 - 13.950 + 0.084 * math.exp(0.733 * 2.90)) / 2)
    assert "mode 'pitch' not identified" in a.warnings
    assert a.selected is not None


def test_estimates_that_agree_to_the_digit_warn_that_sigma_0_is_no_uncertainty(rules):
    a = assess({"bounce": PAPER["bounce"]}, rules)     # ζ1: 0.70 and 0.70
    assert round(a.k * a.sigma, 2) == 0
    assert "zeta1: its 2 estimates agree to the digit, so the paper's σ (their spread) is 0; " \
           "it is not a statistical uncertainty of ε" in a.warnings
    full = assess(PAPER, rules)                        # Table 4: σ 0.04, no such warning
    assert not any("agree to the digit" in w for w in full.warnings)


def test_rules_refused_for_the_car_are_not_evaluated(rules):
    a = assess(PAPER, rules, refuse="no rule set was made for vehicle 'XYZ-9'")
    assert a.state == "inconclusive" and a.hypotheses == () and a.selected is None
    assert a.inconclusive_reason.startswith("no rule set was made for vehicle 'XYZ-9'")
    assert not any("outside [0, 1]" in w or "not evaluated" in w for w in a.warnings)
    assert a.rules_mismatch and [x.action for x in a.actions] == ["calibrate_rules"]


def test_too_few_estimates_is_inconclusive(tmp_path):
    rules = _extending(tmp_path, "decision: {min_estimates: 3}\n")
    a = assess({"bounce": PAPER["bounce"]}, rules)
    assert a.selected is None and a.epsilon is None and a.sigma is None
    assert "fewer than 3 estimates" in a.inconclusive_reason
    assert not a.rules_mismatch                        # another trip may give a verdict
    assert [x.action for x in a.actions] == ["repeat_measurement"]
    assert assess({}, rules).hypothesis("zeta1").mean is None


def test_out_of_range_estimates_are_kept_and_flagged(rules):
    a = assess({"bounce": ModalValues(1.60, 0.029), "pitch": PAPER["pitch"]}, rules)
    e = a.hypothesis("zeta1").estimates[0]
    assert e.out_of_range and e.epsilon == pytest.approx(9.577 * 1.60 - 13.950)
    assert not a.hypothesis("zeta1").estimates[1].out_of_range
    assert any("outside [0, 1]" in w and "zeta1" in w for w in a.warnings)


TWIN = """
hypotheses:
  zeta4:
    description: same as zeta1
    dampers: [1, 2, 3, 4]
    models:
      - {mode: bounce, parameter: frequency, form: linear,      a: 9.577,     b: -13.950}
      - {mode: bounce, parameter: damping,   form: exponential, a: 0.084,     b: 0.733}
      - {mode: pitch,  parameter: frequency, form: linear,      a: 8.761,     b: -18.326}
      - {mode: pitch,  parameter: damping,   form: exponential, a: 7.207e-5,  b: 4.151}
"""


def test_tie_first_takes_file_order_and_warns(tmp_path):
    a = assess(PAPER, _extending(tmp_path, TWIN))
    assert a.selected == "zeta1"
    assert any("zeta1, zeta4 tie" in w for w in a.warnings)


def test_tie_inconclusive(tmp_path):
    a = assess(PAPER, _extending(tmp_path, TWIN + "decision: {tie: inconclusive}\n"))
    assert a.selected is None and "zeta1, zeta4 tie" in a.inconclusive_reason


def test_ratio_models_need_the_ratio(tmp_path):
    rules = _extending(tmp_path, """
hypotheses:
  zeta2:
    description: leading pair
    dampers: [1, 2]
    models:
      - {mode: bounce, parameter: ratio, form: linear, a: -2.0, b: 2.6}
      - {mode: bounce, parameter: frequency, form: linear, a: 13.161, b: -19.567}
""")
    without = assess(PAPER, rules).hypothesis("zeta2")
    assert without.n == 1 and without.missing == ("bounce.ratio",)
    with_ratio = {**PAPER, "bounce": ModalValues(1.53, 0.029, ratio=1.0)}
    e = assess(with_ratio, rules).hypothesis("zeta2").estimates[0]
    assert (e.parameter, e.value, e.epsilon) == ("ratio", 1.0, pytest.approx(0.6))


def test_observed_from_identification_ratio():
    modes = tuple(
        Mode(name, f, d, 0.0, 0.0, np.array(shape, complex), ())
        for name, f, d, shape in [
            ("bounce", 1.53, 0.029, [0.8, 0.1, 0.4]),
            ("pitch", 2.18, 0.022, [-0.5, 0.2, 1.0]),
            (None, 2.7, 0.05, [1.0, 1.0, 1.0]),
        ]
    )
    ident = Identification(modes, (), Diagram((), (), np.zeros(0), np.zeros(0)), OmaSettings(), 12.0)
    observed = observed_from_identification(ident, (0, 2))
    assert set(observed) == {"bounce", "pitch"}
    assert observed["bounce"] == ModalValues(1.53, 0.029, pytest.approx(2.0))
    assert observed["pitch"].ratio == pytest.approx(0.5)
    assert observed_from_identification(ident, None)["bounce"].ratio is None


def test_assessment_to_dict_is_json_and_deterministic(rules):
    a = assess(PAPER, rules, {"comfort.cc_max": 0.45, "comfort.nmv_z": 2.0})
    d = assessment_to_dict(a)
    text = json.dumps(d, sort_keys=True)
    assert text == json.dumps(assessment_to_dict(assess(PAPER, rules, {"comfort.cc_max": 0.45, "comfort.nmv_z": 2.0})), sort_keys=True)
    assert set(d["hypotheses"]) == {"zeta1", "zeta2", "zeta3"}
    z1 = d["hypotheses"]["zeta1"]
    assert z1["description"] == "all four secondary vertical dampers" and z1["dampers"] == [1, 2, 3, 4]
    assert z1["estimates"][0]["model"] == {"form": "linear", "a": 9.577, "b": -13.95, "formula": "ε = 9.577·Ω − 13.95"}
    assert (d["selected"], d["k"]) == ("zeta1", 2.0)
    assert (d["epsilon"], d["sigma"]) == (pytest.approx(a.epsilon, rel=1e-5),
                                          pytest.approx(a.sigma, rel=1e-5))
    assert len(repr(d["epsilon"])) <= 9  # rounded to 6 significant digits
    assert [x["action"] for x in d["actions"]] == ["plan_inspection", "check_ride_comfort"]
    assert d["inconclusive_reason"] is None and d["warnings"] == []


# --- expectations: values a hypothesis predicts for parameters it cannot invert -------------

EXPECT_RATIO = """
hypotheses:
  zeta1:
    expect:
      - {mode: bounce, parameter: ratio, value: 1.00, tolerance: 0.04}
"""


def _with_ratio(ratio):
    return {"bounce": ModalValues(1.53, 0.0290, ratio), "pitch": ModalValues(2.18, 0.0220, 1.0)}


def test_default_rules_expect_nothing(rules):
    assert all(h.expect == () for h in rules.hypotheses.values())
    assert all(h.checks == () and not h.refused for h in assess(PAPER, rules).hypotheses)


def test_expectation_that_holds_changes_nothing(tmp_path, rules):
    a = assess(_with_ratio(1.03), _extending(tmp_path, EXPECT_RATIO))
    (check,) = a.hypothesis("zeta1").checks
    assert (check.measured, check.expected, check.tolerance, check.status) == (1.03, 1.0, 0.04, "held")
    assert a.selected == "zeta1" and a.epsilon == assess(PAPER, rules).epsilon
    assert a.warnings == ()


def test_failed_expectation_refuses_and_the_least_sigma_of_the_rest_wins(tmp_path):
    a = assess(_with_ratio(1.24), _extending(tmp_path, EXPECT_RATIO))
    z1 = a.hypothesis("zeta1")
    assert z1.refused and z1.checks[0].status == "failed"
    assert round(z1.std, 2) == 0.04          # its estimates and σ are kept (Table 4) …
    assert a.selected == "zeta2"             # … but ζ2 (Table 4: X̄ 0.63, σ 0.08) is chosen
    assert (round(a.epsilon, 2), round(a.sigma, 2)) == (0.63, 0.08)
    assert "zeta1 refused: bounce.ratio = 1.24 outside the expected 1 ± 0.04" in a.warnings
    d = assessment_to_dict(a)["hypotheses"]["zeta1"]
    assert d["refused"] is True
    assert d["expectations"] == [{"mode": "bounce", "parameter": "ratio", "expected": 1.0,
                                  "tolerance": 0.04, "sigma": None, "unit": "",
                                  "measured": 1.24, "chi2": None, "status": "failed"}]
    assert assessment_to_dict(a)["hypotheses"]["zeta2"]["expectations"] == []


def test_just_inside_below_holds_and_just_outside_above_fails(tmp_path):
    rules = _extending(tmp_path, EXPECT_RATIO)
    assert assess(_with_ratio(0.961), rules).hypothesis("zeta1").checks[0].status == "held"
    assert assess(_with_ratio(1.041), rules).hypothesis("zeta1").checks[0].status == "failed"


def test_unmeasured_parameter_is_not_checked_and_does_not_refuse(tmp_path, rules):
    # no carbody_trail → no amplitude ratio: the expectation cannot be checked
    a = assess(PAPER, _extending(tmp_path, EXPECT_RATIO))
    (check,) = a.hypothesis("zeta1").checks
    assert check.measured is None and check.status == "not_checked"
    assert not a.hypothesis("zeta1").refused
    assert a.selected == "zeta1" and a.epsilon == assess(PAPER, rules).epsilon
    assert a.warnings == ("zeta1: expected bounce.ratio not checked (not measured)",)
    assert assessment_to_dict(a)["hypotheses"]["zeta1"]["expectations"][0]["status"] == "not_checked"


def test_every_hypothesis_refused_is_inconclusive(tmp_path):
    text = "hypotheses:\n" + "".join(
        f"  {h}:\n    expect:\n      - {{mode: pitch, parameter: frequency, value: 2.0, tolerance: 0.05}}\n"
        for h in ("zeta1", "zeta2", "zeta3"))
    a = assess(PAPER, _extending(tmp_path, text))
    assert a.selected is None and a.epsilon is None
    assert a.inconclusive_reason.startswith(
        "every hypothesis with 2+ estimates is refused by its expectations")
    assert "zeta3: pitch.frequency = 2.18 Hz outside the expected 2 ± 0.05 Hz" in a.inconclusive_reason
    assert a.rules_mismatch and [x.action for x in a.actions] == ["calibrate_rules"]


def test_child_file_replaces_the_expect_list(tmp_path):
    parent = tmp_path / "parent.yaml"
    parent.write_text("extends: default.yaml\n" + EXPECT_RATIO, encoding="utf-8")
    child = tmp_path / "child.yaml"
    child.write_text("extends: parent.yaml\nhypotheses:\n  zeta1:\n    expect: []\n", encoding="utf-8")
    assert load_rules(parent).hypotheses["zeta1"].expect[0].value == 1.0
    assert load_rules(child).hypotheses["zeta1"].expect == ()


@pytest.mark.parametrize("entry, message", [
    ("{mode: bounse, parameter: ratio, value: 1.0, tolerance: 0.04}",
     "hypotheses.zeta1.expect[0].mode: unknown mode 'bounse'; did you mean 'bounce'?"),
    ("{mode: bounce, parameter: ration, value: 1.0, tolerance: 0.04}",
     "hypotheses.zeta1.expect[0].parameter: expected 'frequency', 'damping' or 'ratio', got 'ration'"),
    ("{mode: bounce, parameter: ratio, value: 1.0, tolerence: 0.04}",
     "hypotheses.zeta1.expect[0].tolerence: unknown key 'tolerence'; did you mean 'tolerance'?"),
    ("{mode: bounce, parameter: ratio, value: 1.0, tolerance: 0}",
     "hypotheses.zeta1.expect[0].tolerance: input should be greater than 0, got 0"),
])
def test_bad_expectations_name_file_line_and_key(tmp_path, entry, message):
    path = tmp_path / "bad.yaml"
    path.write_text(f"extends: default.yaml\nhypotheses:\n  zeta1:\n    expect:\n      - {entry}\n",
                    encoding="utf-8")
    with pytest.raises(RuleError) as info:
        load_rules(path)
    assert f"{path}:5 {message}" in str(info.value).splitlines()


def test_an_expectation_given_twice_is_an_error(tmp_path):
    path = tmp_path / "twice.yaml"
    path.write_text("extends: default.yaml\nhypotheses:\n  zeta1:\n    expect:\n"
                    "      - {mode: bounce, parameter: ratio, value: 1.0, tolerance: 0.04}\n"
                    "      - {mode: bounce, parameter: ratio, value: 1.1, tolerance: 0.04}\n",
                    encoding="utf-8")
    with pytest.raises(RuleError, match=r"twice.yaml:6 hypotheses.zeta1.expect\[1\]: "
                                        r"bounce.ratio is expected twice"):
        load_rules(path)


def test_inconclusive_reason_names_the_missing_modes(rules):
    a = assess({}, rules, unavailable={"bounce": "not used: the track hardly excited it"})
    assert a.epsilon is None and a.selected is None
    assert a.inconclusive_reason.endswith(
        "; modes: bounce not used: the track hardly excited it, pitch not identified")


OVERFLOW = "{mode: bounce, parameter: frequency, form: exponential, a: 1, b: 1000}"   # e^1530


def _every_hypothesis(models, extra=""):
    lines = [f"  {name}:\n    models:\n" + "".join(f"      - {m}\n" for m in models)
             for name in ("zeta1", "zeta2", "zeta3")]
    return extra + "hypotheses:\n" + "".join(lines)


def test_an_estimate_that_overflows_is_left_out_and_named(tmp_path, rules):
    odd = _extending(tmp_path, "hypotheses:\n  zeta1:\n    models:\n      - " + OVERFLOW + "\n"
                     + "".join(f"      - {m}\n" for m in (
                         "{mode: bounce, parameter: damping, form: exponential, a: 0.084, b: 0.733}",
                         "{mode: pitch, parameter: frequency, form: linear, a: 8.761, b: -18.326}",
                         "{mode: pitch, parameter: damping, form: exponential, a: 7.207e-5, b: 4.151}")))
    a = assess(PAPER, odd)
    z1 = a.hypothesis("zeta1")
    assert (z1.n, z1.not_finite, z1.missing) == (3, ("bounce.frequency",), ())
    assert [round(e.epsilon, 2) for e in z1.estimates] == [0.70, 0.77, 0.67]    # Table 4's others
    assert "zeta1: ε from bounce.frequency is not finite at the measured value" in a.warnings[0]
    assert a.hypothesis("zeta2") == assess(PAPER, rules).hypothesis("zeta2")
    json.dumps(assessment_to_dict(a))


def test_only_overflowing_estimates_are_inconclusive_and_say_why(tmp_path):
    odd = _extending(tmp_path, _every_hypothesis(
        [OVERFLOW, "{mode: pitch, parameter: frequency, form: power, a: 1, b: 1.0e5}"]))
    a = assess(PAPER, odd)
    assert a.state == "inconclusive" and a.selected is None and a.rules_mismatch
    assert a.inconclusive_reason == (
        "fewer than 2 estimates for every hypothesis (at most 0); ε not finite (the model "
        "overflows at the measured value) from " + ", ".join(
            f"{h} {m}" for h in ("zeta1", "zeta2", "zeta3")
            for m in ("bounce.frequency", "pitch.frequency")))
    assert [x.action for x in a.actions] == ["calibrate_rules"]


def test_estimates_too_large_for_a_finite_sigma_are_inconclusive(tmp_path):
    huge = "{{mode: {}, parameter: frequency, form: linear, a: 5.0e+307, b: 0}}"
    odd = _extending(tmp_path, _every_hypothesis([huge.format("bounce"), huge.format("pitch")]))
    a = assess(PAPER, odd)
    assert all(h.n == 2 and not math.isfinite(h.std) for h in a.hypotheses)
    assert a.state == "inconclusive" and a.rules_mismatch
    assert a.inconclusive_reason.startswith("no hypothesis left has a finite σ")


def test_likelihood_with_only_overflowing_models_is_inconclusive(tmp_path):
    model = "{{mode: {}, parameter: frequency, form: exponential, a: 1, b: 1000, scatter: 0.01}}"
    odd = _extending(tmp_path, _every_hypothesis(
        [model.format("bounce"), model.format("pitch")],
        "decision: {method: likelihood}\nidentification: {uncertainty: {blocks: 10}}\n"))
    observed = {n: ModalValues(m.frequency_hz, m.damping_ratio, None, 0.01, 0.001)
                for n, m in PAPER.items()}
    a = assess(observed, odd)
    assert a.state == "inconclusive" and a.rules_mismatch
    assert a.inconclusive_reason.startswith("no model could be evaluated; ε not finite")


def test_an_overflowing_rule_file_on_a_real_trip_is_inconclusive(tmp_path):
    import subprocess
    import sys
    from pathlib import Path

    trip = Path(__file__).resolve().parents[2] / "samples" / "trip.csv"
    rules_file = tmp_path / "overflow.yaml"
    rules_file.write_text("extends: default.yaml\n" + _every_hypothesis(
        [OVERFLOW, OVERFLOW.replace("bounce", "pitch")]), encoding="utf-8")
    proc = subprocess.run([sys.executable, "-m", "damper_report", "analyse", str(trip),
                           "--rules", str(rules_file), "--any-vehicle", "--out",
                           str(tmp_path / "out")], capture_output=True, text=True, timeout=300)
    assert proc.returncode == 1 and "Traceback" not in proc.stderr, proc.stderr
    assert "INCONCLUSIVE: fewer than 2 estimates for every hypothesis (at most 0); ε not " \
           "finite (the model overflows at the measured value) from zeta1 bounce.frequency" \
           in proc.stdout
    assert (tmp_path / "out" / "trip.xlsx").is_file()
    report = json.loads((tmp_path / "out" / "trip.json").read_text(encoding="utf-8"))
    assert report["assessment"]["state"] == "inconclusive"
