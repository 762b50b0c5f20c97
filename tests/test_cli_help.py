"""The command line as a user meets it: help without program types, a version, one line for a
missing or malformed option, a word on --out when no report is written."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

from damper_report import __version__
from damper_report.cli import app

ROOT = Path(__file__).resolve().parent.parent
COMMANDS = [["identify"], ["assess"], ["simulate"], ["calibrate"], ["analyse"], ["fleet"],
            ["rules"], ["rules", "check"], ["rules", "show"], ["rules", "validate"], []]
TYPE_NOISE = re.compile(r"<(?:path|bool|str|int|float|list\[[^>]*\]|[a-z]+,[a-z]+)>|\{[A-Z]")


def _run(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "damper_report", *args], cwd=ROOT,
                          capture_output=True, text=True, timeout=120)


@pytest.mark.parametrize("command", COMMANDS, ids=lambda c: " ".join(c) or "main")
def test_help_names_values_not_program_types(command):
    result = CliRunner().invoke(app, [*command, "--help"], prog_name="damper-report")
    assert result.exit_code == 0, result.output
    assert not TYPE_NOISE.findall(result.output), result.output
    assert "Usage: damper-report" in result.output


def test_every_option_with_a_value_says_what_value():
    result = CliRunner().invoke(app, ["calibrate", "--help"])
    for option in ("--speeds KM/H,…", "--epsilons ε,…", "--form PARAMETER=FORM", "-o, --output FILE"):
        assert option in result.output


def test_version():
    result = CliRunner().invoke(app, ["--version"])
    assert (result.exit_code, result.output) == (0, f"damper-report {__version__}\n")


@pytest.mark.parametrize("args, message", [
    (["fleet", "samples/fleet"], "damper-report fleet: Missing option '--out'. (see damper-report fleet --help)"),
    (["analyse"], "damper-report analyse: Missing argument 'TRIP...'. (see damper-report analyse --help)"),
    (["simulate", "-o", "x.csv", "--minutes", "many"], "damper-report simulate: Invalid value for '--minutes'"),
])
def test_a_missing_or_malformed_option_is_one_line(args, message):
    result = _run(*args)
    assert result.returncode == 2
    assert result.stdout == ""
    assert len(result.stderr.splitlines()) == 1 and result.stderr.startswith(message), result.stderr


def test_analyse_without_out_says_that_reports_need_it(tmp_path):
    result = _run("analyse", "samples/trip.csv")
    assert result.returncode == 0, result.stderr
    assert "no report written: give --out DIR" in result.stderr
    with_out = _run("analyse", "samples/trip.csv", "--out", str(tmp_path))
    assert "no report written" not in with_out.stderr


@pytest.mark.parametrize("command", ["identify", "analyse", "simulate", "fleet"])
def test_help_names_every_recording_type(command):
    from damper_report.filetypes import RECORDING_SUFFIXES

    text = " ".join(CliRunner().invoke(app, [command, "--help"]).output.split())
    assert all(suffix in text for suffix in RECORDING_SUFFIXES), text
    assert ".csv or .xlsx" not in text and ".xlsx or .csv" not in text


def test_the_readme_names_every_recording_type_where_it_lists_them():
    from damper_report.filetypes import RECORDING_SUFFIXES

    readme = " ".join((ROOT / "README.md").read_text(encoding="utf-8").split())
    for where in ("finds every trip under the folder", "written as a recording that `analyse` reads"):
        listed = readme[readme.index(where):][:200]
        assert all(f"`{suffix}`" in listed for suffix in RECORDING_SUFFIXES), listed
