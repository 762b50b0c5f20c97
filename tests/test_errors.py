"""One-line reasons and short quotations for messages."""

from __future__ import annotations

import errno

from damper_report.errors import InputError, excerpt, failure_reason, printable


def test_failure_reason_is_one_line_for_every_kind():
    assert failure_reason(InputError("a.yaml:1 x: bad\na.yaml:2 y: bad")) == \
        "a.yaml:1 x: bad; a.yaml:2 y: bad"
    assert failure_reason(OSError(errno.ENOSPC, "No space left on device", "/out/t.pdf")) == \
        "/out/t.pdf: No space left on device"
    assert failure_reason(MemoryError()) == "out of memory while analysing this trip"
    assert failure_reason(KeyError("x" * 10_000)).startswith("internal error (KeyError: ")
    assert len(failure_reason(KeyError("x" * 10_000))) < 250
    assert failure_reason("the process died") == "the process died"


def test_printable_and_excerpt_keep_one_line():
    assert printable("a\u2028b\x1ec\n d\x07") == "a b c d\\x07"
    assert excerpt("y" * 1000) == repr("y" * 40) + "…"
    assert excerpt("short") == "'short'"
