"""Calls of the peer OMA libraries without their progress bars and log lines (benchmarks
only)."""

from __future__ import annotations

import contextlib
import io
import logging


def quiet(call, *args, **kwargs):
    """``call`` with stdout/stderr (progress bars) and library logging swallowed."""
    logging.disable(logging.WARNING)
    with contextlib.redirect_stderr(io.StringIO()), contextlib.redirect_stdout(io.StringIO()):
        try:
            return call(*args, **kwargs)
        finally:
            logging.disable(logging.NOTSET)
