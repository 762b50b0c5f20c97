"""Threshold rules → maintenance actions.

A rule is ``{when, action, severity, message}``. ``when`` is a Python-like expression over named
values, evaluated safely with simpleeval (never ``eval``): comparisons, ``and``/``or``/``not``,
arithmetic, ``abs``/``min``/``max``. Names (units as in the rule file: Hz, %):

- ``epsilon``, ``epsilon_low``, ``epsilon_high``, ``sigma`` (fractions of ε10), ``hypothesis``
  (e.g. ``"zeta1"``), ``inconclusive`` (true/false), ``rules_mismatch`` (true when there is no
  verdict because the rules do not describe this car: calibrating is the fix);
- ``<mode>.frequency`` (Hz), ``<mode>.damping`` (%), ``<mode>.ratio`` for each mode of the rule file;
- ``comfort.cc_max``, ``comfort.cc_p95``, ``comfort.nmv_z``, ``comfort.wz``, ``comfort.aw``,
  ``comfort.bending_share``, ``comfort.crest_factor``, ``comfort.mtvv``, ``comfort.vdv``,
  ``excitation.bounce``, ``excitation.pitch``;
- ``thresholds.inspect``, ``thresholds.replace``: the rule file's ε thresholds.

A rule whose condition names a value that is missing for this trip (a mode not identified, no
verdict, comfort not computed) does not apply. **Every** rule that applies yields its action, in
file order (threshold bands are written as ranges, e.g. ``0.6 <= epsilon < 0.8``). The message
may use ``{name}`` / ``{name:.2f}`` placeholders of the same names and ``{dampers}``; a missing
value prints as ``n/a``.
"""

from __future__ import annotations

import ast
import re
import typing
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from simpleeval import InvalidExpression, SimpleEval

from .. import textformat
from ..errors import RuleError, excerpt
from .comfort import Severity

Value = float | str | bool | None

VERDICT_NAMES = ("epsilon", "epsilon_low", "epsilon_high", "sigma", "hypothesis", "inconclusive",
                 "rules_mismatch")
EXTRA_NAMES = (
    "comfort.cc_max", "comfort.cc_p95", "comfort.nmv_z", "comfort.wz", "comfort.aw",
    "comfort.bending_share", "comfort.crest_factor", "comfort.mtvv", "comfort.vdv",
    "excitation.bounce", "excitation.pitch",
    "thresholds.inspect", "thresholds.replace",
)
_MODE_NAME = re.compile(r"^[A-Za-z_]\w*\.(frequency|damping|ratio)$")
_FUNCTIONS = {"abs": abs, "min": min, "max": max}
_ALLOWED_NODES = (
    ast.Expr, ast.BoolOp, ast.And, ast.Or, ast.UnaryOp, ast.Not, ast.USub, ast.UAdd, ast.BinOp,
    ast.Add, ast.Sub, ast.Mult, ast.Div, ast.Compare, ast.Eq, ast.NotEq, ast.Lt, ast.LtE, ast.Gt,
    ast.GtE, ast.Name, ast.Load, ast.Attribute, ast.Constant, ast.Call,
)
_SAMPLE = {"hypothesis": "zeta1", "inconclusive": False, "rules_mismatch": False,
           "dampers": "δ1, δ2, δ3, δ4"}


def known_name(name: str) -> bool:
    """Whether ``name`` can appear in a condition (mode names are checked by the rule set)."""
    return name in VERDICT_NAMES or name in EXTRA_NAMES or bool(_MODE_NAME.match(name))


@dataclass(frozen=True, eq=False)
class Condition:
    """A compiled ``when:`` expression and the dotted names it reads."""

    text: str
    names: frozenset[str]
    tree: ast.AST

    def __str__(self) -> str:
        return self.text


MAX_CONDITION_CHARS = 500
"""Longest ``when:`` text (characters)."""
MAX_CONDITION_NODES = 200
"""Most parts (names, numbers, operators) of one condition."""
MAX_CONDITION_DEPTH = 50
"""Deepest nesting of one condition (brackets, operators inside operators)."""
_SAMPLE_NUMBER = 0.5
"""Stands for every number when a condition or message is checked."""


def compile_condition(text: str) -> Condition:
    """Parse and check ``text``; ValueError (one line) on a syntax error, an unsupported
    construct, an unknown name, a condition larger than the limits above, or one that cannot
    be evaluated on sample values (text compared with a number)."""
    if not isinstance(text, str) or not text.strip():
        raise ValueError(f"expected a condition such as 'epsilon < 0.6', got {excerpt(text)}")
    quoted = excerpt(text, 80)
    if len(text) > MAX_CONDITION_CHARS:
        raise ValueError(f"{quoted}: condition of {len(text)} characters, at most "
                         f"{MAX_CONDITION_CHARS}; split it into several rules")
    try:
        tree = ast.parse(text.strip(), mode="eval").body
    except SyntaxError as exc:
        raise ValueError(f"syntax error in {quoted} at column {exc.offset}: {exc.msg}") from None
    except (RecursionError, MemoryError):
        raise ValueError(f"{quoted}: nested too deeply") from None
    _check_size(tree, quoted)
    names = frozenset(_names(tree, quoted))
    unknown = sorted(n for n in names if not known_name(n))
    if unknown:
        raise ValueError(
            f"unknown name {unknown[0]!r} in {quoted}; known: {', '.join(VERDICT_NAMES)}, "
            f"<mode>.frequency|damping|ratio, {', '.join(EXTRA_NAMES)}"
        )
    condition = Condition(text, names, tree)
    try:
        _evaluate(condition, SimpleEval(names=_nested({n: _sample(n) for n in names}),
                                        functions=_FUNCTIONS))
    except ArithmeticError:
        pass  # e.g. a division by a difference that the sample values make zero
    except (TypeError, ValueError, InvalidExpression) as exc:
        raise ValueError(f"{quoted} cannot be evaluated: {_one_line(exc)}") from None
    return condition


def _check_size(tree: ast.AST, quoted: str) -> None:
    """At most ``MAX_CONDITION_NODES`` nodes and ``MAX_CONDITION_DEPTH`` levels (walked
    without recursion)."""
    count, stack = 0, [(tree, 1)]
    while stack:
        node, depth = stack.pop()
        count += 1
        if count > MAX_CONDITION_NODES:
            raise ValueError(f"{quoted}: more than {MAX_CONDITION_NODES} parts; split it into "
                             "several rules")
        if depth > MAX_CONDITION_DEPTH:
            raise ValueError(f"{quoted}: nested more than {MAX_CONDITION_DEPTH} levels deep")
        stack.extend((child, depth + 1) for child in ast.iter_child_nodes(node))


def _names(tree: ast.AST, quoted: str) -> Iterable[str]:
    bases = {id(n.value) for n in ast.walk(tree) if isinstance(n, ast.Attribute)}
    for node in ast.walk(tree):
        if not isinstance(node, _ALLOWED_NODES):
            raise ValueError(f"{quoted}: {type(node).__name__} is not allowed in a condition")
        if isinstance(node, ast.Attribute):
            if not isinstance(node.value, ast.Name):
                raise ValueError(f"{quoted}: only names like 'bounce.frequency' are allowed")
            yield f"{node.value.id}.{node.attr}"
        elif isinstance(node, ast.Call):
            if not (isinstance(node.func, ast.Name) and node.func.id in _FUNCTIONS) or node.keywords:
                raise ValueError(f"{quoted}: only the functions {', '.join(_FUNCTIONS)} are allowed")
        elif isinstance(node, ast.Name) and id(node) not in bases and node.id not in _FUNCTIONS:
            yield node.id


def _sample(name: str) -> Value:
    return _SAMPLE.get(name, _SAMPLE_NUMBER)


def _one_line(exc: Exception) -> str:
    return excerpt(" ".join(str(exc).split()), 120)[1:-1]


def _nested(present: Mapping[str, Value]) -> dict[str, Any]:
    """Flat dotted names → the nested mappings simpleeval reads (``bounce.frequency``)."""
    nested: dict[str, Any] = {}
    for key, value in present.items():
        head, _, tail = key.partition(".")
        if tail:
            nested.setdefault(head, {})[tail] = value
        else:
            nested[key] = value
    return nested


def _evaluate(condition: Condition, evaluator: SimpleEval) -> Any:
    return evaluator.eval(condition.text, previously_parsed=condition.tree)


def check_message(text: str) -> str:
    """``text`` if every placeholder is a known name with a valid format; else ValueError."""
    return textformat.check(text, lambda f: _sample(f) if f == "dampers" or known_name(f) else None)


@dataclass(frozen=True)
class ActionRule:
    """One threshold rule of the rule file."""

    when: Condition
    action: str
    severity: Severity
    message: str


@dataclass(frozen=True)
class Action:
    """A maintenance action that applies to this trip."""

    action: str
    severity: Severity
    message: str


SEVERITIES: tuple[Severity, ...] = typing.get_args(Severity)
"""The severities, least severe first: ok, info, warning, alarm."""


def most_severe(actions: Iterable[Action]) -> Action | None:
    """The most severe of ``actions`` (the first on ties), or None when there is none."""
    return max(actions, key=lambda a: SEVERITIES.index(a.severity), default=None)


def evaluate_actions(
    rules: Sequence[ActionRule], values: Mapping[str, Value], dampers: str = ""
) -> tuple[Action, ...]:
    """Every rule whose condition holds for ``values`` (flat dotted names; None = missing), in
    rule order. RuleError when a condition cannot be evaluated (e.g. a division by zero)."""
    present = {k: v for k, v in values.items() if v is not None}
    evaluator = SimpleEval(names=_nested(present), functions=_FUNCTIONS)
    out = []
    for rule in rules:
        if not rule.when.names <= present.keys():
            continue
        try:
            holds = _evaluate(rule.when, evaluator)
        except (TypeError, ValueError, ArithmeticError, InvalidExpression) as exc:
            raise RuleError(f"actions: cannot evaluate 'when: {excerpt(rule.when.text, 80)[1:-1]}'"
                            f": {_one_line(exc)}") from None
        if holds:
            text = textformat.render(rule.message, {**values, "dampers": dampers})
            out.append(Action(rule.action, rule.severity, text))
    return tuple(out)
