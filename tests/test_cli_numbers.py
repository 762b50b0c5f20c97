"""Number options read by one strict rule: plain decimal numbers in ASCII digits, no '_',
finite (typer read what float() and int() read: ``--minutes 0_5`` ran 5 minutes, ``--seed
1_0`` was 10, ``--band 0_5 3`` 5 Hz, ``nan`` and ``inf`` passed), whole numbers in digits
alone, each within its range; a bad one is one line naming the option, exit 2, nothing
written."""

from __future__ import annotations


import pytest

from damper_report.cli import MAX_SEEDS, _Number
from damper_report.errors import excerpt
from in_process import run_main

FLOAT_EXPECTED = "expected a finite number in decimal digits (1.5, 2e-3; no '_')"
WHOLE_EXPECTED = "expected a whole number in decimal digits (3, 10; no '_')"

# option → the command line around it (the option under test comes last: click takes the last
# of a repeated option); each stops at a later check, quickly, should the number pass
SIMULATE = ["simulate", "-o", "{tmp}/s.csv", "--minutes", "0.5", "--fs", "20"]
CALIBRATE = ["calibrate", "-o", "{tmp}/r.yaml", "--epsilons", "1"]
FLOATS = {
    "simulate --minutes": [*SIMULATE, "--minutes"],
    "simulate --speed": [*SIMULATE, "--speed"],
    "simulate --fs": [*SIMULATE, "--fs"],
    "simulate --noise": [*SIMULATE, "--noise"],
    "simulate --acceleration": [*SIMULATE, "--profile", "service", "--acceleration"],
    "simulate --braking": [*SIMULATE, "--profile", "service", "--braking"],
    "simulate --dwell": [*SIMULATE, "--profile", "service", "--dwell"],
    "calibrate --minutes": [*CALIBRATE, "--minutes"],
    "identify --band": ["identify", "{tmp}/none.csv", "--band", "0.5"],  # HIGH; LOW below
}
WHOLES = {
    "simulate --seed": [*SIMULATE, "--seed"],
    "calibrate --seeds": [*CALIBRATE, "--seeds"],
    "calibrate --workers": [*CALIBRATE, "--workers"],
    "fleet --workers": ["fleet", "{tmp}/trips", "--out", "{tmp}/out", "--workers"],
}
BAD_FLOATS = ["0_5", "1_000", "nan", "inf", "-Infinity", "1e999", "１.５"]
BAD_WHOLES = ["1_0", "1.0", "2e1", "nan", "٣", ""]


def _run(argv: list[str], tmp_path, monkeypatch, capsys) -> tuple[int, str, str]:
    """``run_main`` with ``{tmp}`` in ARGV replaced by the test's folder."""
    return run_main([a.replace("{tmp}", str(tmp_path)) for a in argv], monkeypatch, capsys)


def _refused(argv, option, says, tmp_path, monkeypatch, capsys) -> None:
    code, out, err = _run(argv, tmp_path, monkeypatch, capsys)
    command = argv[0]
    assert (code, out) == (2, ""), err
    assert err == (f"damper-report {command}: Invalid value for '{option}': {says} "
                   f"(see damper-report {command} --help)\n")
    assert not any(tmp_path.iterdir())          # no recording, rules or output folder


@pytest.mark.parametrize("value", BAD_FLOATS)
@pytest.mark.parametrize("where", FLOATS)
def test_a_decimal_option_takes_plain_finite_decimal_numbers_only(
        where, value, tmp_path, monkeypatch, capsys):
    option = where.split()[1]
    _refused([*FLOATS[where], value], option, f"{excerpt(value)}: {FLOAT_EXPECTED}",
             tmp_path, monkeypatch, capsys)


@pytest.mark.parametrize("value", BAD_FLOATS)
def test_the_low_edge_of_band_is_read_by_the_same_rule(value, tmp_path, monkeypatch, capsys):
    _refused(["identify", "{tmp}/none.csv", "--band", value, "3"], "--band",
             f"{excerpt(value)}: {FLOAT_EXPECTED}", tmp_path, monkeypatch, capsys)


@pytest.mark.parametrize("value", BAD_WHOLES)
@pytest.mark.parametrize("where", WHOLES)
def test_a_whole_number_option_takes_decimal_digits_only(
        where, value, tmp_path, monkeypatch, capsys):
    option = where.split()[1]
    _refused([*WHOLES[where], value], option, f"{excerpt(value)}: {WHOLE_EXPECTED}",
             tmp_path, monkeypatch, capsys)


@pytest.mark.parametrize("where, value, says", [
    ("simulate --seed", "-1", "-1: expected a whole number of at least 0"),  # numpy: exit 3
    ("calibrate --seeds", "0", f"0: expected a whole number from 1 to {MAX_SEEDS}"),
    ("calibrate --seeds", str(MAX_SEEDS + 1),
     f"{MAX_SEEDS + 1}: expected a whole number from 1 to {MAX_SEEDS}"),
    ("calibrate --seeds", "99999999999999999999",                          # was exit 3
     f"1e+20: expected a whole number from 1 to {MAX_SEEDS}"),
    ("calibrate --workers", "0", "0: expected a whole number of at least 1"),
    ("fleet --workers", "0", "0: expected a whole number of at least 1"),  # before --out is made
])
def test_a_whole_number_option_keeps_its_range(where, value, says, tmp_path, monkeypatch,
                                               capsys):
    _refused([*WHOLES[where], value], where.split()[1], says, tmp_path, monkeypatch, capsys)


def test_the_rule_takes_what_people_write_and_leaves_defaults_alone():
    number, whole = _Number(), _Number(whole=True, low=1, high=10)
    assert [number(t) for t in ("1.5", " 2e-3 ", "+3", "-0.25", ".5", "1E2")] == \
        [1.5, 0.002, 3.0, -0.25, 0.5, 100.0]
    assert [whole(t) for t in ("3", "+7", " 10 ", "01")] == [3, 7, 10, 1]
    assert all(type(whole(t)) is int for t in ("3", "+7"))
    assert number(10.0) == 10.0 and whole(3) == 3   # a default is no text: taken as it is


def test_simulate_runs_with_numbers_written_in_every_plain_way(tmp_path, monkeypatch, capsys):
    code, _, err = _run(["simulate", "-o", "{tmp}/s.csv", "--minutes", "5e-1", "--fs", " 20 ",
                         "--seed", "+7", "--speed", "80.0"], tmp_path, monkeypatch, capsys)
    assert code == 0, err
    assert "wrote" in err and "30 s at 20 Hz" in err
    assert "\n# seed: 7\n" in (tmp_path / "s.csv").read_text(encoding="utf-8")
