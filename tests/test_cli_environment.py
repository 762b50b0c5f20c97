"""The environment fails, not the input (issue 9): a file where a folder is expected, no
permission, a full disk, a broken results store, Ctrl-C. Each is one line and exit 2 (130 for
Ctrl-C), and a trip's reports appear together or not at all. A numerical failure of the fit
is one line too (exit 1: inconclusive)."""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

import damper_report

SRC = str(Path(damper_report.__file__).resolve().parent.parent)


def run(*args: str, patch: str = "", wait: bool = True):
    """``damper-report ARGS`` in a fresh process, after running the Python ``patch``."""
    code = f"import sys\n{patch}\nfrom damper_report.cli import main\nsys.argv = ['damper-report', *sys.argv[1:]]\nmain()\n"
    env = {**os.environ, "PYTHONPATH": SRC + os.pathsep + os.environ.get("PYTHONPATH", "")}
    command = [sys.executable, "-c", code, *map(str, args)]
    if not wait:
        return subprocess.Popen(command, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                text=True)
    return subprocess.run(command, capture_output=True, text=True, env=env, timeout=300)


def raising(module: str, name: str, error: str) -> str:
    """A ``run`` patch: ``module.name`` raises ``error`` (Python source) when called."""
    return (f"import errno, {module} as target\n"
            f"def fail(*a, **k): raise {error}\ntarget.{name} = fail")


def one_line(proc) -> str:
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in proc.stderr, proc.stderr
    return lines[0]


def test_out_naming_a_file_or_below_one(tmp_path, worn_trip_csv):
    (tmp_path / "file").write_text("x")
    proc = run("analyse", worn_trip_csv, "--out", tmp_path / "file")
    assert proc.returncode == 2 and "--out" in one_line(proc) and "is a file" in proc.stderr
    proc = run("fleet", tmp_path, "--month", "2026-11", "--out", tmp_path / "file" / "sub")
    assert proc.returncode == 2
    assert "a part of the path is a file; expected a folder" in one_line(proc)


def test_a_numerical_failure_of_the_fit_is_one_line_and_inconclusive(tmp_path, worn_trip_csv):
    patch = ("import numpy as np\nimport damper_report.oma.lsce as lsce\n"
             "lsce._GEEV = lambda a, **k: (np.zeros(len(a)), np.zeros(len(a)), None, None, 1)")
    proc = run("analyse", worn_trip_csv, "--out", tmp_path / "out", patch=patch)
    assert proc.returncode == 1
    assert "a numerical step of the fit failed (eigenvalues of order" in one_line(proc)
    assert not (tmp_path / "out").exists()


def test_a_bug_keeps_its_traceback_and_exits_3_not_inconclusive(tmp_path, worn_trip_csv):
    patch = raising("damper_report.analysis", "analyse_file", "ZeroDivisionError('a bug')")
    proc = run("analyse", worn_trip_csv, "--out", tmp_path / "out", patch=patch)
    assert proc.returncode == 3
    assert "Traceback" in proc.stderr and "ZeroDivisionError: a bug" in proc.stderr
    assert proc.stderr.strip().splitlines()[-1] == ("damper-report: internal error "
                                                    "(ZeroDivisionError: a bug); please report it")
    assert not (tmp_path / "out").exists()


def test_out_of_memory_is_one_line_and_exit_2(tmp_path, worn_trip_csv):
    patch = raising("damper_report.analysis", "analyse_file", "MemoryError()")
    proc = run("analyse", worn_trip_csv, "--out", tmp_path / "out", patch=patch)
    assert proc.returncode == 2 and one_line(proc).startswith("damper-report: out of memory: ")
    assert not (tmp_path / "out").exists()


def test_a_run_that_writes_nothing_leaves_no_folder(tmp_path):
    broken = tmp_path / "broken.xlsx"
    broken.write_bytes(b"not a workbook")
    proc = run("analyse", broken, "--out", tmp_path / "new" / "reports")
    assert proc.returncode == 2 and "not a valid .xlsx workbook" in one_line(proc)
    assert not (tmp_path / "new").exists()


def test_a_folder_in_place_of_a_report_leaves_none_of_the_others(tmp_path, worn_trip_csv):
    (tmp_path / "out" / "worn.json").mkdir(parents=True)
    proc = run("analyse", worn_trip_csv, "--out", tmp_path / "out")
    assert proc.returncode == 2
    assert one_line(proc) == (f"damper-report: {tmp_path / 'out' / 'worn.json'}: a folder "
                              "stands where the file goes")
    assert [p.name for p in (tmp_path / "out").iterdir()] == ["worn.json"]


@pytest.mark.parametrize("command", ["analyse", "fleet"])
def test_an_empty_out_is_refused_not_the_current_folder(tmp_path, worn_trip_csv, command):
    proc = run(command, worn_trip_csv if command == "analyse" else tmp_path, "--out", "")
    assert proc.returncode == 2
    assert "Invalid value for '--out': expected a folder, got an empty value" in one_line(proc)


def test_out_that_cannot_be_written(tmp_path, worn_trip_csv):
    patch = raising("tempfile", "mkstemp", "PermissionError(errno.EACCES, 'Permission denied')")
    proc = run("analyse", worn_trip_csv, "--out", tmp_path / "ro", patch=patch)
    assert proc.returncode == 2
    assert one_line(proc).endswith(f"--out {tmp_path / 'ro'}: cannot write there (Permission denied)")


def test_full_disk_while_writing_leaves_no_report(tmp_path, worn_trip_csv):
    patch = ("import errno, os\n"
             "real = os.fdopen\n"
             "class Full:\n"
             "    def __init__(self, f): self.f = f\n"
             "    def __enter__(self): return self\n"
             "    def __exit__(self, *a): self.f.close()\n"
             "    def write(self, b): raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))\n"
             "os.fdopen = lambda fd, *a, **k: Full(real(fd, *a, **k))")
    out = tmp_path / "out"
    proc = run("analyse", worn_trip_csv, "--rules", "sample-vehicle", "--out", out, patch=patch)
    assert proc.returncode == 2
    assert one_line(proc) == f"damper-report: {out / 'worn.pdf'}: No space left on device"
    assert list(out.iterdir()) == []


def test_store_that_is_a_folder(tmp_path, worn_trip_csv):
    trips = tmp_path / "trips"
    trips.mkdir()
    (tmp_path / "store.db").mkdir()
    proc = run("fleet", trips, "--month", "2026-11", "--out", tmp_path / "out", "--store",
               tmp_path / "store.db")
    assert proc.returncode == 2
    assert "store.db: cannot open the results store (SQLite: unable to open database file)" \
        in one_line(proc)


_XLSX_FAILS_FOR_A = (
    "import damper_report.report.excel as r\n"
    "real = r.trip_xlsx\n"
    "def xlsx(result, t):\n"
    "    if result.meta.source.endswith('a.csv'): raise ValueError('cannot be used in worksheets')\n"
    "    return real(result, t)\n"
    "r.trip_xlsx = xlsx")


def test_a_writer_failure_in_a_batch_writes_nothing_of_that_trip(tmp_path, worn_trip_csv):
    for name in ("a.csv", "b.csv"):
        shutil.copy(worn_trip_csv, tmp_path / name)
    out = tmp_path / "out"
    proc = run("analyse", tmp_path / "a.csv", tmp_path / "b.csv", "--rules", "sample-vehicle",
               "--out", out, patch=_XLSX_FAILS_FOR_A)
    assert proc.returncode == 2
    failure = [line for line in proc.stderr.splitlines() if line.startswith("damper-report:")]
    assert failure == [f"damper-report: {tmp_path / 'a.csv'}: internal error (ValueError: cannot "
                       "be used in worksheets); please report it"]
    assert sorted(p.name for p in out.iterdir()) == ["b.json", "b.pdf", "b.xlsx"]
    assert json.loads((out / "b.json").read_text())["status"] == "ok"


_SLOW_XLSX = (
    "import time\n"
    "import damper_report.report.excel as r\n"
    "real = r.trip_xlsx\n"
    "def xlsx(result, t):\n"
    "    print('rendering', file=sys.stderr, flush=True)\n"
    "    {swallow}\n"
    "    return real(result, t)\n"
    "r.trip_xlsx = xlsx")


def _interrupted(tmp_path, trip, swallow: str):
    out = tmp_path / "out"
    proc = run("analyse", trip, "--rules", "sample-vehicle", "--out", out, wait=False,
               patch=_SLOW_XLSX.format(swallow=swallow))
    line = proc.stderr.readline()
    assert line.strip() == "rendering", line + proc.stderr.read()
    time.sleep(0.3)
    proc.send_signal(signal.SIGINT)
    proc.wait(timeout=120)
    return proc, out


def test_ctrl_c_while_writing_exits_130_and_leaves_no_report(tmp_path, worn_trip_csv):
    proc, out = _interrupted(tmp_path, worn_trip_csv, "time.sleep(30)")
    assert proc.returncode == 130 and "Traceback" not in proc.stderr.read()
    assert not out.exists() or list(out.iterdir()) == []


def test_ctrl_c_swallowed_by_a_library_still_exits_non_zero(tmp_path, worn_trip_csv):
    swallow = "try:\n        time.sleep(30)\n    except KeyboardInterrupt:\n        pass"
    proc, out = _interrupted(tmp_path, worn_trip_csv, swallow)
    assert proc.returncode == 130


@pytest.mark.parametrize(("suffix", "module", "needs"), [
    (".mf4", "asammdf", 'MDF4 (.mf4) files needs asammdf: pip install "damper-report[mdf]"'),
    (".tdms", "nptdms", 'TDMS (.tdms) files needs npTDMS: pip install "damper-report[tdms]"')])
def test_simulate_to_a_format_whose_extra_is_missing(tmp_path, suffix, module, needs):
    patch = (f"sys.modules[{module!r}] = None\n"  # the import fails as when not installed
             "import damper_report.simulate.trip as trip\n"
             "trip.simulate_trip = None")           # and no simulation may start
    out = tmp_path / f"x{suffix}"
    proc = run("simulate", "-o", out, "--minutes", "3", patch=patch)
    assert proc.returncode == 2
    assert one_line(proc) == f"damper-report: {out}: writing {needs}"
    assert not out.exists()
