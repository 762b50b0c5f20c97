"""Action rules: safe conditions, every matching rule in order, missing values, messages."""

import time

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


def test_type_error_is_found_when_compiled_and_division_by_zero_at_run_time():
    with pytest.raises(ValueError, match="'hypothesis > 0.5' cannot be evaluated: '>' not "
                       "supported between instances of 'str' and 'float'"):
        compile_condition("hypothesis > 0.5")
    with pytest.raises(RuleError, match="cannot evaluate 'when: 1 / .epsilon - sigma. > 2': "
                       "float division by zero"):
        evaluate_actions([_rule("1 / (epsilon - sigma) > 2")], {"epsilon": 0.3, "sigma": 0.3})


@pytest.mark.parametrize("text, match", [
    (" or ".join(["epsilon < 0.5"] * 3000), "condition of 50996 characters, at most 500"),
    (" or ".join(["sigma<1"] * 45), "more than 200 parts"),
    ("(" * 30 + "epsilon" + ")" * 30 + " > 0", None),
    ("-" * 60 + "epsilon < 1", "nested more than 50 levels deep"),
    ("epsilon < 1; sigma", "syntax error"),
    ("min(epsilon, key=sigma) < 1", "only the functions"),
])
def test_conditions_are_bounded_when_compiled(text, match):
    start = time.perf_counter()
    if match is None:  # brackets alone do not nest the tree
        assert compile_condition(text).names == {"epsilon"}
    else:
        with pytest.raises(ValueError, match=match):
            compile_condition(text)
    assert time.perf_counter() - start < 0.5


def test_the_largest_allowed_condition_evaluates_without_recursion_trouble():
    text = " + ".join(["sigma"] * 40) + " > 1"
    assert len(text) <= 500
    rule = _rule(text, "wide")
    assert [a.action for a in evaluate_actions([rule], {"sigma": 0.1})] == ["wide"]


@pytest.mark.parametrize("text, match", [
    ("{epsilon:{epsilon.__class__}}", "no field inside a format spec"),
    ("{epsilon.__class__}", "unknown placeholder"),
    ("{epsilon!r}", "no '!r' conversion"),
    ("{epsilon:999999999}", "width at most 80"),
    ("{epsilon:.99f}", "precision at most 15"),
    ("{hypothesis:.2f}", "bad placeholder format"),
    ("{}", "unknown placeholder"),
])
def test_messages_use_only_plain_named_fields(text, match):
    with pytest.raises(ValueError, match=match):
        check_message(text)
