"""The exception family. The CLI turns these into one line on stderr and an exit code.

Every message is written for a maintenance engineer: it names the file, sheet, column, row or
rule-file line at fault and says what was expected.
"""

import re
import reprlib

CONTROL_CHARACTERS = re.compile(r"[\x00-\x08\x0b-\x1f\x7f-\x9f]")
"""Control characters but tab and newline: a workbook or a PDF cannot hold them."""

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


def printable(text: str, limit: int = 200) -> str:
    """``text`` on one line: runs of white space as one space, other characters that are not
    printable (line and paragraph separators, control characters) escaped; cut after
    ``limit`` characters (``…``)."""
    text = " ".join(text.split())
    if not text.isprintable():
        text = "".join(c if c.isprintable() else c.encode("unicode_escape").decode("ascii")
                       for c in text)
    return text if len(text) <= limit else text[: limit - 1] + "…"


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


def failure_reason(exc: BaseException | str) -> str:
    """One line saying why a trip failed: the project's message (its lines joined), the file
    and the reason the system gave, or the kind of an unexpected error — a bug, which the line
    asks to report."""
    if isinstance(exc, str):
        return exc
    if isinstance(exc, DamperReportError):
        return "; ".join(line for line in str(exc).splitlines() if line.strip())
    if isinstance(exc, OSError):  # the environment: permissions, a full disk …
        where = f"{exc.filename}: " if exc.filename else ""
        return printable(f"{where}{exc.strerror or exc}")
    if isinstance(exc, MemoryError):
        return "out of memory while analysing this trip"
    detail = printable(str(exc)[:1000], 160)     # a bounded piece of a message of any size
    return f"internal error ({type(exc).__name__}: {detail}); please report it"
