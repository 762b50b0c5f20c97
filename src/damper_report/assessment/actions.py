"""Threshold rules → maintenance actions.

A rule is ``{when, action, severity, message}``. ``when`` is a Python-like expression over named
values, evaluated safely with simpleeval (never ``eval``): comparisons, ``and``/``or``/``not``,
arithmetic, ``abs``/``min``/``max``. Names (units as in the rule file: Hz, %):

- ``epsilon``, ``epsilon_low``, ``epsilon_high``, ``sigma`` (fractions of ε10), ``hypothesis``
  (e.g. ``"zeta1"``), ``inconclusive`` (true/false);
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
import string
import typing
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from simpleeval import InvalidExpression, SimpleEval

from ..errors import RuleError
from .comfort import Severity

Value = float | str | bool | None

VERDICT_NAMES = ("epsilon", "epsilon_low", "epsilon_high", "sigma", "hypothesis", "inconclusive")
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
_SAMPLE = {"hypothesis": "zeta1", "inconclusive": False, "dampers": "δ1, δ2, δ3, δ4"}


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


def compile_condition(text: str) -> Condition:
    """Parse and check ``text``; ValueError (one line) on a syntax error, an unsupported
    construct or an unknown name."""
    if not isinstance(text, str) or not text.strip():
        raise ValueError(f"expected a condition such as 'epsilon < 0.6', got {text!r}")
    try:
        tree = SimpleEval.parse(text)
    except SyntaxError as exc:
        raise ValueError(f"syntax error in {text!r} at column {exc.offset}: {exc.msg}") from None
    except InvalidExpression as exc:
        raise ValueError(f"{text!r}: {exc}") from None
    names = frozenset(_names(tree, text))
    unknown = sorted(n for n in names if not known_name(n))
    if unknown:
        raise ValueError(
            f"unknown name {unknown[0]!r} in {text!r}; known: {', '.join(VERDICT_NAMES)}, "
            f"<mode>.frequency|damping|ratio, {', '.join(EXTRA_NAMES)}"
        )
    return Condition(text, names, tree)


def _names(tree: ast.AST, text: str) -> Iterable[str]:
    for node in ast.walk(tree):
        if isinstance(node, ast.Attribute):
            if not isinstance(node.value, ast.Name):
                raise ValueError(f"{text!r}: only names like 'bounce.frequency' are allowed")
            yield f"{node.value.id}.{node.attr}"
        elif isinstance(node, ast.Call):
            if not (isinstance(node.func, ast.Name) and node.func.id in _FUNCTIONS):
                raise ValueError(f"{text!r}: only the functions {', '.join(_FUNCTIONS)} are allowed")
        elif isinstance(node, ast.Name) and not _is_attribute_base(tree, node):
            if node.id not in _FUNCTIONS:
                yield node.id
        if not isinstance(node, _ALLOWED_NODES):
            raise ValueError(f"{text!r}: {type(node).__name__} is not allowed in a condition")


def _is_attribute_base(tree: ast.AST, name: ast.Name) -> bool:
    return any(isinstance(n, ast.Attribute) and n.value is name for n in ast.walk(tree))


class _Formatter(string.Formatter):
    """``{bounce.frequency:.2f}`` reads the flat key ``bounce.frequency``; None prints n/a."""

    def get_field(self, field_name: str, args: Sequence, kwargs: Mapping[str, Any]) -> tuple:
        return kwargs.get(field_name), field_name

    def format_field(self, value: Any, format_spec: str) -> str:
        return "n/a" if value is None else super().format_field(value, format_spec)


def check_message(text: str) -> str:
    """``text`` if every placeholder is a known name with a valid format; else ValueError."""
    try:
        fields = [f for _, f, _, _ in string.Formatter().parse(text) if f is not None]
    except ValueError as exc:
        raise ValueError(f"bad placeholder in {text!r}: {exc}") from None
    unknown = [f for f in fields if f != "dampers" and not known_name(f)]
    if unknown:
        raise ValueError(f"unknown placeholder {{{unknown[0]}}} in {text!r}")
    try:
        _Formatter().format(text, **{f: _SAMPLE.get(f, 0.5) for f in fields})
    except (ValueError, TypeError) as exc:
        raise ValueError(f"bad placeholder format in {text!r}: {exc}") from None
    return text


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
    rule order. RuleError when a condition cannot be evaluated (e.g. text compared to a number)."""
    present = {k: v for k, v in values.items() if v is not None}
    nested: dict[str, Any] = {}
    for key, value in present.items():
        head, _, tail = key.partition(".")
        if tail:
            nested.setdefault(head, {})[tail] = value
        else:
            nested[key] = value
    evaluator = SimpleEval(names=nested, functions=_FUNCTIONS)
    out = []
    for rule in rules:
        if not rule.when.names <= present.keys():
            continue
        try:
            holds = evaluator.eval(rule.when.text, previously_parsed=rule.when.tree)
        except (TypeError, ValueError, ArithmeticError, InvalidExpression) as exc:
            raise RuleError(f"actions: cannot evaluate 'when: {rule.when.text}': {exc}") from None
        if holds:
            text = _Formatter().format(rule.message, dampers=dampers, **dict(values))
            out.append(Action(rule.action, rule.severity, text))
    return tuple(out)
