"""The exception family. The CLI turns these into one line on stderr and an exit code.

Every message is written for a maintenance engineer: it names the file, sheet, column, row or
rule-file line at fault and says what was expected.
"""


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
