"""Action rules: safe conditions, every matching rule in order, missing values, messages."""

import pytest

from damper_report.assessment.actions import (
    ActionRule,
    check_message,
    compile_condition,
    evaluate_actions,
)
from damper_report.errors import RuleError


def _rule(when, action="a", severity="info", message=""):
    return ActionRule(compile_condition(when), action, severity, message)


BANDS = [
    _rule("epsilon >= 0.8", "keep", "ok"),
    _rule("0.6 <= epsilon < 0.8", "inspect", "warning"),
    _rule("epsilon < 0.6", "replace", "alarm", "replace {dampers}: ε = {epsilon:.2f}"),
    _rule("epsilon_high - epsilon_low > 0.3", "confirm"),
]


@pytest.mark.parametrize("eps, expected", [(0.85, ["keep"]), (0.8, ["keep"]), (0.7, ["inspect"]),
                                           (0.6, ["inspect"]), (0.59, ["replace"])])
def test_threshold_bands(eps, expected):
    values = {"epsilon": eps, "epsilon_low": eps - 0.1, "epsilon_high": eps + 0.1}
    assert [a.action for a in evaluate_actions(BANDS, values)] == expected


def test_every_matching_rule_applies_in_order():
    got = evaluate_actions(BANDS, {"epsilon": 0.5, "epsilon_low": 0.3, "epsilon_high": 0.7}, "δ1, δ2")
    assert [(a.action, a.severity) for a in got] == [("replace", "alarm"), ("confirm", "info")]
    assert got[0].message == "replace δ1, δ2: ε = 0.50"


def test_missing_value_means_the_rule_does_not_apply():
    comfort = [_rule("comfort.nmv_z >= 2.5 or epsilon < 0", "comfort")]
    assert evaluate_actions(comfort, {"epsilon": 0.7}) == ()
    assert evaluate_actions(comfort, {"epsilon": 0.7, "comfort.nmv_z": None}) == ()
    assert [a.action for a in evaluate_actions(comfort, {"epsilon": 0.7, "comfort.nmv_z": 2.6})] == ["comfort"]
    assert evaluate_actions(BANDS, {"epsilon": None}) == ()


def test_dotted_names_strings_and_booleans():
    rules = [_rule('hypothesis == "zeta2" and bounce.damping < 2.0 and not inconclusive', "x",
                   message="{bounce.frequency:.2f} Hz, {pitch.damping:.1f} %")]
    values = {"hypothesis": "zeta2", "inconclusive": False, "bounce.damping": 1.5,
              "bounce.frequency": 1.534, "pitch.damping": None}
    (action,) = evaluate_actions(rules, values)
    assert action.message == "1.53 Hz, n/a %"
    assert evaluate_actions(rules, {**values, "hypothesis": "zeta1"}) == ()


def test_functions():
    rules = [_rule("abs(epsilon - 0.7) < 0.05 and max(sigma, 0.01) == 0.04")]
    assert len(evaluate_actions(rules, {"epsilon": 0.72, "sigma": 0.04})) == 1


@pytest.mark.parametrize(
    "text, match",
    [
        ("epsilon <", "syntax error"),
        ("epsilom < 0.5", "unknown name 'epsilom'"),
        ("epsilon << 0.5", "LShift is not allowed"),
        ("open('x')", "only the functions"),
        ("bounce.frequency.real > 1", "only names like"),
        ("[x for x in sigma]", "not allowed"),
        ("", "expected a condition"),
    ],
)
def test_bad_conditions_are_refused_when_compiled(text, match):
    with pytest.raises(ValueError, match=match):
        compile_condition(text)


def test_condition_names():
    c = compile_condition("epsilon < 0.6 and pitch.frequency > 2 and abs(sigma) < 1")
    assert c.names == {"epsilon", "pitch.frequency", "sigma"}


@pytest.mark.parametrize("text, match", [("{foo}", "unknown placeholder"),
                                         ("{epsilon:.2q}", "bad placeholder format"),
                                         ("{epsilon", "bad placeholder")])
def test_bad_messages(text, match):
    with pytest.raises(ValueError, match=match):
        check_message(text)
    assert check_message("ε {epsilon:.2f}, {dampers}, {comfort.wz:.1f}") == "ε {epsilon:.2f}, {dampers}, {comfort.wz:.1f}"


def test_runtime_type_error_is_a_rule_error():
    with pytest.raises(RuleError, match="cannot evaluate 'when: hypothesis > 0.5'"):
        evaluate_actions([_rule("hypothesis > 0.5")], {"hypothesis": "zeta1"})
