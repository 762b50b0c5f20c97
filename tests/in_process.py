"""``damper-report`` run in this process by ``cli.main`` (fast: no interpreter start-up)."""

from __future__ import annotations

import signal
import sys

import pytest

from damper_report.cli import main


def run_main(argv: list, monkeypatch, capsys) -> tuple[int, str, str]:
    """Exit code, stdout and stderr of ``damper-report ARGV``."""
    monkeypatch.setattr(sys, "argv", ["damper-report", *map(str, argv)])
    handler = signal.getsignal(signal.SIGINT)
    try:
        with pytest.raises(SystemExit) as done:
            main()
    finally:
        signal.signal(signal.SIGINT, handler)
    captured = capsys.readouterr()
    return done.value.code, captured.out, captured.err
