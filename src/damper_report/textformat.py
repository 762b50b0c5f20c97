"""Format texts written in rule files and templates: ``{name}`` or ``{name:spec}``.

A name is one word of a fixed vocabulary (dotted names such as ``bounce.frequency`` are single
words): there is no attribute or index access, no ``!r`` conversion and no field inside a
format spec, and a spec is a plain one of Python's mini-language whose width and precision are
bounded. ``check`` finds every problem when the file is loaded (by formatting a sample value
of each name); ``render`` never reaches into an object.
"""

from __future__ import annotations

import re
import string
from collections.abc import Callable, Mapping
from typing import Any

from .errors import excerpt

MAX_WIDTH = 80
"""Widest field (characters)."""
MAX_PRECISION = 15
"""Most digits after the point."""

_SPEC = re.compile(r"^(?:[^{}]?[<>=^])?[-+ ]?z?#?0?(?P<width>\d*)[,_]?(?:\.(?P<precision>\d+))?"
                   r"[bcdeEfFgGnosxX%]?$")


def fields(text: str) -> list[tuple[str, str]]:
    """The ``(name, spec)`` of every placeholder of ``text``; ValueError on a malformed one
    (unbalanced braces, a conversion, a field inside a spec, a spec out of bounds)."""
    try:
        parts = list(string.Formatter().parse(text))
    except ValueError as exc:
        raise ValueError(f"bad placeholder in {excerpt(text, 80)}: {exc}") from None
    found = []
    for _, name, spec, conversion in parts:
        if name is None:
            continue
        where = f"{{{excerpt(name, 40)[1:-1]}}} in {excerpt(text, 80)}"
        if conversion is not None:
            raise ValueError(f"bad placeholder {where}: no '!{conversion}' conversion allowed")
        if "{" in spec or "}" in spec:
            raise ValueError(f"bad placeholder {where}: no field inside a format spec")
        found.append((name, _checked_spec(spec, where)))
    return found


def _checked_spec(spec: str, where: str) -> str:
    match = _SPEC.match(spec)
    if match is None:
        raise ValueError(f"bad placeholder format {where}: {excerpt(spec, 20)} is not a format "
                         "spec such as '.2f'")
    if int(match["width"] or 0) > MAX_WIDTH or int(match["precision"] or 0) > MAX_PRECISION:
        raise ValueError(f"bad placeholder format {where}: width at most {MAX_WIDTH}, "
                         f"precision at most {MAX_PRECISION}")
    return spec


def check(text: str, sample: Callable[[str], Any] | Mapping[str, Any]) -> str:
    """``text`` if every placeholder names a word of the vocabulary and its spec formats that
    word's sample value; else ValueError (one line). ``sample`` maps a name to a sample value
    of its type, or to ``None`` for a name outside the vocabulary."""
    lookup = sample.get if isinstance(sample, Mapping) else sample
    for name, spec in fields(text):
        value = lookup(name)
        if value is None:
            known = sorted(sample) if isinstance(sample, Mapping) else []
            tail = f"; expected some of {', '.join('{' + n + '}' for n in known)}" if known else ""
            raise ValueError(f"unknown placeholder {{{excerpt(name, 40)[1:-1]}}} in "
                             f"{excerpt(text, 80)}{tail}")
        try:
            format(value, spec)
        except (ValueError, TypeError) as exc:
            raise ValueError(f"bad placeholder format {{{name}:{spec}}} in {excerpt(text, 80)}: "
                             f"{exc}") from None
    return text


def render(text: str, values: Mapping[str, Any], missing: str = "n/a") -> str:
    """``text`` with each placeholder replaced by ``format(values[name], spec)``; a name
    without a value (or ``None``) prints as ``missing``. ``text`` must have passed ``check``;
    this never reaches into an object, and never fails on a value of an unexpected type."""
    out = []
    for literal, name, spec, _ in string.Formatter().parse(text):
        out.append(literal)
        if name is not None:
            out.append(_field(values.get(name), spec, missing))
    return "".join(out)


def _field(value: Any, spec: str, missing: str) -> str:
    """One field; a value of another type than the checked sample is shown as is."""
    if value is None:
        return missing
    try:
        return format(value, spec)
    except (ValueError, TypeError):
        return str(value)
