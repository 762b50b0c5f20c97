"""Property: any rule file gives a RuleSet or RuleError lines, and ``rules check`` lists them
— never another exception (issue 9); any condition compiles or is refused in one line, and a
compiled one evaluates to a result or a RuleError. Inputs: the packaged rules with lines
replaced by hostile YAML, random YAML documents and text, random expressions."""

from __future__ import annotations

import tempfile
from pathlib import Path

import pytest
import yaml
from hypothesis import given
from hypothesis import strategies as st

from damper_report.assessment.actions import (
    EXTRA_NAMES, VERDICT_NAMES, ActionRule, compile_condition, evaluate_actions,
)
from damper_report.assessment.ruleset import RuleSet, check_rules, load_rules, packaged_rules_dir
from damper_report.errors import RuleError
from damper_report.yamlfile import first_problem

pytestmark = pytest.mark.filterwarnings("error")  # a warning would print on stderr


DEFAULT = (packaged_rules_dir() / "default.yaml").read_text(encoding="utf-8").splitlines()
SNIPPETS = [
    "&a [1, 2]", "*a", "!!timestamp 2026-13-45", "!!binary '%%%'", "!!int zz", "!!set {a}",
    "!!python/object:os.system ls", "[" * 50, "{a: {b: {c: [[[[1]]]]}}}", "\x0c", "\x00", "~",
    "1e999", "-.inf", ".nan", "'{epsilon.__class__}'", "'{epsilon:{epsilon}}'", "0x1F", "0o7",
    "2026-11-02", "yes", "<<: *a", '"\\ud800"', "|\n  text", ">-", "? [a]\n: 1", "- - -",
    "x" * 300, "1" + "0" * 5000, "'" + " or ".join(["epsilon < 1"] * 100) + "'",
    "'" + "+".join(["sigma"] * 200) + " > 1'", "'(' * 300", "[*a, *a, *a]",
]
scalars = st.one_of(st.none(), st.booleans(), st.integers(), st.floats(allow_nan=True),
                    st.text(max_size=20))
documents = st.recursive(scalars, lambda inner: st.lists(inner, max_size=4)
                         | st.dictionaries(st.text(max_size=8), inner, max_size=4), max_leaves=20)


@st.composite
def mutated_default(draw) -> str:
    lines = list(DEFAULT)
    for _ in range(draw(st.integers(1, 4))):
        i = draw(st.integers(0, len(lines) - 1))
        head = lines[i].partition(":")[0] if ":" in lines[i] else lines[i]
        value = draw(st.sampled_from(SNIPPETS) | st.text(max_size=30))
        lines[i] = draw(st.sampled_from([f"{head}: {value}", value, "", f"{head}:"]))
    return "\n".join(lines) + "\n"


def _accepts(text: str | bytes) -> None:
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "rules.yaml"
        path.write_bytes(text if isinstance(text, bytes) else text.encode("utf-8", "surrogatepass"))
        problems = check_rules(path)
        assert all(isinstance(p, str) and "\n" not in p and len(p) < 2000 for p in problems)
        try:
            rules = load_rules(path)
        except RuleError as exc:   # one line: the first problem, and how many more
            assert problems and str(exc) == first_problem(problems, "`damper-report rules check`")
            return
        assert isinstance(rules, RuleSet) and problems == [] and len(rules.sha256) == 64


@given(mutated_default())
def test_any_edit_of_the_packaged_rules(text):
    _accepts(text)


@given(documents)
def test_any_yaml_document(data):
    _accepts(yaml.safe_dump(data, allow_unicode=True))


@given(st.text(max_size=400) | st.binary(max_size=400))
def test_any_text(text):
    _accepts(text)


names = st.sampled_from([*VERDICT_NAMES, *EXTRA_NAMES, "bounce.frequency", "pitch.damping",
                         "bounce.ratio", "nope", "bounce.frequency.real", "__class__",
                         "abs", "min", "max"])
atoms = names | st.floats(allow_nan=False, allow_infinity=False).map(repr) \
    | st.sampled_from(["'zeta1'", "True", "None", "1e308", "0", "[1]", "{}", "()"])
expressions = st.recursive(atoms, lambda inner: st.one_of(
    st.tuples(inner, st.sampled_from(["+", "-", "*", "/", "<", "<=", "==", "!=", ">", "and",
                                      "or", "**", "%", "//", "<<", "if"]), inner)
    .map(" ".join),
    inner.map(lambda e: f"not {e}"), inner.map(lambda e: f"-({e})"),
    st.tuples(st.sampled_from(["abs", "min", "max", "open", "len"]), st.lists(inner, max_size=3))
    .map(lambda t: f"{t[0]}({', '.join(t[1])})"),
    inner.map(lambda e: f"({e})")), max_leaves=40)
values = st.dictionaries(st.sampled_from([*VERDICT_NAMES, *EXTRA_NAMES, "bounce.frequency"]),
                         st.one_of(st.none(), st.floats(), st.sampled_from(["zeta1", "zeta2"]),
                                   st.booleans()))


@given(expressions | st.text(max_size=200), values)
def test_any_condition_compiles_or_is_refused_and_evaluates_or_is_a_rule_error(text, given_values):
    try:
        condition = compile_condition(text)
    except ValueError as exc:
        assert "\n" not in str(exc) and len(str(exc)) < 2000
        return
    rule = ActionRule(condition, "a", "info", "{epsilon:.2f}")
    try:
        actions = evaluate_actions([rule], given_values)
    except RuleError as exc:
        assert "\n" not in str(exc)
        return
    assert len(actions) <= 1
