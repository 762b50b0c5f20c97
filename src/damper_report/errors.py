"""The exception family. The CLI turns these into one line on stderr and an exit code.

Every message is written for a maintenance engineer: it names the file, sheet, column, row or
rule-file line at fault and says what was expected.
"""

import reprlib

EXCERPT_CHARS = 40
"""Longest quotation of a file's value (a cell, a YAML value) in a message, in characters."""

_REPR = reprlib.Repr()
_REPR.maxstring = _REPR.maxother = EXCERPT_CHARS
_REPR.maxlevel, _REPR.maxlist, _REPR.maxtuple, _REPR.maxdict = 2, 4, 4, 4


def excerpt(value: object, limit: int = EXCERPT_CHARS) -> str:
    """``repr(value)``, a text cut after ``limit`` characters (``…`` marks the cut); the work
    is bounded however large the value is."""
    if isinstance(value, str):
        return repr(value) if len(value) <= limit else repr(value[:limit]) + "…"
    text = _REPR.repr(value)
    return text if len(text) <= 2 * limit else text[: 2 * limit - 1] + "…"


class DamperReportError(Exception):
    """Base of every error the tool reports without a traceback."""

    exit_code = 2


class InputError(DamperReportError):
    """A recording, vehicle file or argument that cannot be used as given (exit code 2)."""


class RuleError(InputError):
    """A rule file that does not validate (exit code 2)."""


class InconclusiveError(DamperReportError):
    """The analysis ran but cannot support a verdict, e.g. a mode not identified (exit code 1)."""

    exit_code = 1
