"""One bad trip never stops a fleet (issue 9): every kind of failure of one trip — a hostile
file, an unreadable path, a bug, a worker process that dies — is that trip's listed and stored
failure, the run finishes with its reports, and the workers die with their parent."""

from __future__ import annotations

import json
import os
import shutil
import signal
import sqlite3
import subprocess
import sys
import time
from pathlib import Path

import openpyxl
import pytest
from typer.testing import CliRunner

import damper_report.fleet.run as fleet_run
from damper_report.cli import app
from damper_report.errors import InputError
from damper_report.fleet import run_fleet

GOOD = ("01/2026-11-03.csv", "01/2026-11-17.csv", "03/2026-11-04.csv")


@pytest.fixture()
def small_fleet(fleet_dir, tmp_path) -> Path:
    """Three good trips of November 2026, copied."""
    root = tmp_path / "fleet"
    for name in GOOD:
        (root / name).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy(fleet_dir / name, root / name)
    return root


def _with_line(source: Path, target: Path, line: int, edit) -> None:
    lines = source.read_text(encoding="utf-8").splitlines()
    lines[line - 1] = edit(lines[line - 1])
    target.write_text("\n".join(lines) + "\n", encoding="utf-8")


def _bad_trips(root: Path) -> dict[str, str]:
    """Every hostile trip of the issue in car folder 09, and what its reason must say."""
    good = root / GOOD[0]
    bad = root / "09"
    bad.mkdir()
    text = good.read_text(encoding="utf-8").splitlines()
    data_line = next(i for i, line in enumerate(text, 1) if line.startswith("time")) + 50
    _with_line(good, bad / "huge.csv", data_line, lambda l: l.split(",", 1)[0] + ",1e300"
               + "," + l.split(",", 2)[2])
    _with_line(good, bad / "absurd.csv", data_line, lambda l: l.split(",", 1)[0] + ",1e30"
               + "," + l.split(",", 2)[2])
    _with_line(good, bad / "bell.csv", next(i for i, l in enumerate(text, 1) if "car:" in l),
               lambda l: l + "\x07")
    book = openpyxl.Workbook()
    book.active.append(["time", "carbody_lead"])
    book.active["XFD1048576"] = 1.0
    book.save(bad / "far.xlsx")
    (bad / "dangling.csv").symlink_to(bad / "nowhere.csv")
    (bad / "loop.csv").symlink_to(bad / "loop.csv")
    return {
        "09/huge.csv": f"row {data_line}: expected a finite number, found '1e300'",
        "09/absurd.csv": f"row {data_line}: 1e+30 m/s² is beyond the plausible range",
        "09/bell.csv": "holds the control character U+0007",
        "09/far.xlsx": "A1:XFD1048576",
        "09/dangling.csv": "cannot read the file (No such file or directory)",
        "09/loop.csv": "cannot read the file (Too many levels of symbolic links)",
    }


def test_a_fleet_with_every_bad_trip_finishes_and_lists_each(small_fleet, rules_file, tmp_path):
    expected = _bad_trips(small_fleet)
    out = tmp_path / "out"
    result = CliRunner().invoke(app, ["fleet", str(small_fleet), "--month", "2026-11",
                                      "--workers", "2", "--rules", str(rules_file), "--out",
                                      str(out), "--json"])
    assert result.exit_code == 2, result.output
    assert (f"{len(GOOD) + 6} trip files in {small_fleet}: {len(GOOD) + 4} analysed now, 0 taken "
            "from the store, 2 could not be read") in result.output   # the two links
    assert (out / "fleet-2026-11.pdf").stat().st_size > 0
    assert (out / "fleet-2026-11.xlsx").stat().st_size > 0
    payload = json.loads((out / "fleet-2026-11.json").read_text(encoding="utf-8"))
    reasons = {f["path"]: f["reason"] for f in payload["failures"]}  # relative to the folder
    assert set(reasons) == set(expected)
    for name, text in expected.items():
        assert text in reasons[name] and "\n" not in reasons[name], (name, reasons[name])
    assert payload["summary"]["trips"] == len(GOOD)


def test_a_worker_that_dies_costs_only_its_trip(small_fleet, rules, tmp_path, monkeypatch,
                                                 capfd):
    real = fleet_run.analyse_file
    killer = (small_fleet / GOOD[1]).resolve().as_posix()

    def dies_on_one(path, rules):
        if path == killer:
            os.write(2, b"thread panicked: a native crash dump\n")   # as a native library would
            os.kill(os.getpid(), signal.SIGKILL)  # as the kernel's out-of-memory killer would
        return real(path, rules)

    monkeypatch.setattr(fleet_run, "analyse_file", dies_on_one)  # inherited by forked workers
    report = run_fleet(small_fleet, rules, tmp_path / "fleet.db", workers=2)
    status = {row.path: (row.status, row.reason) for row in report.rows}
    assert status.pop(killer) == ("failed", "the analysis process died while analysing this "
                                  "trip (out of memory, a crash, or killed; `damper-report "
                                  "analyse` of this file alone shows a crash)")
    assert "native crash dump" not in capfd.readouterr().err
    assert {s for s, _ in status.values()} <= {"ok", "inconclusive"} and len(status) == 2


def test_a_bug_in_one_trip_is_listed_and_the_others_go_on(small_fleet, rules, tmp_path,
                                                          monkeypatch):
    real = fleet_run.analyse_file
    buggy = (small_fleet / GOOD[0]).resolve().as_posix()
    monkeypatch.setattr(fleet_run, "analyse_file",
                        lambda path, rules: 1 / 0 if path == buggy else real(path, rules))
    report = run_fleet(small_fleet, rules, tmp_path / "fleet.db", workers=1)
    rows = {row.path: row for row in report.rows}
    assert rows[buggy].status == "failed"
    assert rows[buggy].reason == ("internal error (ZeroDivisionError: division by zero); "
                                  "please report it")
    assert sum(row.status != "failed" for row in report.rows) == 2


def test_a_known_bad_unchanged_file_is_retried_only_when_asked(small_fleet, rules, tmp_path,
                                                               monkeypatch):
    (small_fleet / "09").mkdir()
    (small_fleet / "09" / "bad.csv").write_text("time,x\n1,2\n", encoding="utf-8")
    store = tmp_path / "fleet.db"
    run_fleet(small_fleet, rules, store, workers=1)
    calls = []
    real = fleet_run.analyse_file
    monkeypatch.setattr(fleet_run, "analyse_file",
                        lambda path, rules: calls.append(Path(path).name) or real(path, rules))
    again = run_fleet(small_fleet, rules, store, workers=1)
    assert calls == [] and again.analysed == () and again.exit_code == 2
    retried = run_fleet(small_fleet, rules, store, workers=1, retry_failed=True)
    assert calls == ["bad.csv"] and len(retried.analysed) == 1


def test_out_inside_the_fleet_folder_does_not_list_its_own_workbook(small_fleet, rules_file):
    out = small_fleet / "reports"
    args = ["fleet", str(small_fleet), "--month", "2026-11", "--workers", "1", "--rules",
            str(rules_file), "--out", str(out)]
    first = CliRunner().invoke(app, args)
    assert first.exit_code in (0, 1), first.output
    assert (out / "fleet-2026-11.xlsx").exists()
    second = CliRunner().invoke(app, [*args, "--json"])
    assert second.exit_code in (0, 1), second.output
    assert json.loads(second.stdout)["failures"] == []


_SLOW_FLEET = """
import sys, time
import damper_report.fleet.run as r
from damper_report.assessment.ruleset import load_rules
r.analyse_file = lambda path, rules: time.sleep(120)
r.run_fleet(sys.argv[1], load_rules(sys.argv[2]), sys.argv[3], workers=2)
"""


def _children(pid: int) -> list[int]:
    try:
        text = Path(f"/proc/{pid}/task/{pid}/children").read_text()
    except FileNotFoundError:
        return []
    return [int(p) for p in text.split()]


def _alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except FileNotFoundError:
        return False
    return state not in ("Z", "X")


@pytest.mark.skipif(not Path("/proc/self/task").exists(), reason="needs Linux /proc")
def test_workers_die_with_their_parent(small_fleet, rules_file, tmp_path):
    parent = subprocess.Popen([sys.executable, "-c", _SLOW_FLEET, str(small_fleet),
                               str(rules_file), str(tmp_path / "fleet.db")])
    try:
        deadline = time.monotonic() + 60
        while len(workers := _children(parent.pid)) < 2 and time.monotonic() < deadline:
            time.sleep(0.2)
        assert len(workers) >= 2
        parent.kill()
        parent.wait()
        deadline = time.monotonic() + 10
        while any(_alive(w) for w in workers) and time.monotonic() < deadline:
            time.sleep(0.1)
        assert not any(_alive(w) for w in workers)
    finally:
        parent.kill()


@pytest.mark.parametrize("column, value", [
    ("trip_json", "{not json"), ("trip_json", "[1, 2, 3]"), ("trip_json", "[" * 100_000),
    ("datetime", "2026-99-99T99:99:99"), ("month", "2026-13"),
])
def test_a_store_row_damaged_outside_the_tool_is_one_line(small_fleet, rules, tmp_path,
                                                          column, value):
    store = tmp_path / "fleet.db"
    run_fleet(small_fleet, rules, store, workers=1)
    with sqlite3.connect(store) as conn:
        conn.execute(f"UPDATE trips SET {column} = ?", (value,))
    with pytest.raises(InputError, match=r"the results store cannot be used \(the row of .* is "
                                         r"damaged \(.*\); delete the store to rebuild it"):
        run_fleet(small_fleet, rules, store, workers=1)
