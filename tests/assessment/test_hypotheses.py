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


def test_too_few_estimates_is_inconclusive(tmp_path):
    rules = _extending(tmp_path, "decision: {min_estimates: 3}\n")
    a = assess({"bounce": PAPER["bounce"]}, rules)
    assert a.selected is None and a.epsilon is None and a.sigma is None
    assert "fewer than 3 estimates" in a.inconclusive_reason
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
