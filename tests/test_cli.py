"""The command line as a user meets it: exit codes, one-line errors, JSON contracts."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

import damper_report

SRC = str(Path(damper_report.__file__).resolve().parent.parent)


def run(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONPATH": SRC + os.pathsep + os.environ.get("PYTHONPATH", "")}
    return subprocess.run([sys.executable, "-m", "damper_report", *map(str, args)], cwd=cwd,
                          capture_output=True, text=True, env=env, timeout=300)


def one_line_error(proc: subprocess.CompletedProcess) -> str:
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in proc.stderr, proc.stderr
    return lines[0]


def test_assess_reproduces_table4_as_json():
    proc = run("assess", "--mode", "bounce=1.53,2.90", "--mode", "pitch=2.18,2.20", "--json")
    assert proc.returncode == 0, proc.stderr
    d = json.loads(proc.stdout)
    table = {h: [round(e["epsilon"], 2) for e in d["hypotheses"][h]["estimates"]]
             for h in ("zeta1", "zeta2", "zeta3")}
    assert table == {"zeta1": [0.70, 0.70, 0.77, 0.67], "zeta2": [0.57, 0.58, 0.61, 0.75],
                     "zeta3": [0.48, 0.42, 0.62, 0.72]}
    assert [round(d["hypotheses"][h]["mean"], 2) for h in table] == [0.71, 0.63, 0.56]
    assert [round(d["hypotheses"][h]["std"], 2) for h in table] == [0.04, 0.08, 0.14]
    assert d["selected"] == "zeta1" and round(d["epsilon"], 2) == 0.71
    assert round(d["k"] * d["sigma"], 2) == 0.09 and round(d["confidence"], 4) == 0.9545


def test_assess_takes_the_amplitude_ratio_with_its_sigma():
    proc = run("assess", "--rules", "sample-vehicle", "--json",
               "--mode", "bounce=1.518,3.74,0.006,0.21,0.982,0.010",
               "--mode", "pitch=2.219,3.68,0.009,0.54,1.002,0.012")
    assert proc.returncode == 0, proc.stderr
    d = json.loads(proc.stdout)
    assert d["selected"] == "zeta1" and 0.45 < d["epsilon"] < 0.7
    assert d["warnings"] == []          # the ratio models and expectations were all evaluated
    bad = run("assess", "--rules", "sample-vehicle", "--mode", "bounce=1.5,3,0.1")
    assert bad.returncode == 2 and "NAME=HZ,PCT,σHZ,σPCT,RATIO,σRATIO" in one_line_error(bad)


def test_rules_validate_prints_table3():
    proc = run("rules", "validate", "--ema", "bounce=1.47", "--ema", "pitch=2.10")
    assert proc.returncode == 0, proc.stderr
    rows = {line.split()[0]: line.split()[-2:] for line in proc.stdout.splitlines()[2:]}
    assert rows["OMA"] == ["1.46", "2.09"] and rows["error"] == ["0.91", "0.39"]


def test_bad_mode_argument_is_one_line_and_exit_2():
    proc = run("assess", "--mode", "bounce=1.53")
    assert proc.returncode == 2
    assert "--mode 'bounce=1.53': expected NAME=HZ,PCT, NAME=HZ,PCT,σHZ,σPCT or " \
        in one_line_error(proc)
    # a σ whose square overflows the likelihood (was an OverflowError, exit 3)
    proc = run("assess", "--rules", "sample-vehicle", "--mode", "bounce=1.53,2.9,1e200,0.2")
    assert proc.returncode == 2
    assert "each number finite and at most 1e+06 in size" in one_line_error(proc)
    proc = run("assess", "--rules", "sample-vehicle", "--mode", "bounce=1.53,2.9,-0.005,0.2")
    assert proc.returncode == 2
    assert "--mode bounce: a standard uncertainty σ is negative" in one_line_error(proc)


@pytest.mark.parametrize("args, says", [
    (["assess", "--mode", "bounce=1.5,2", "--mode", "pitch=2.18,2.2", "--mode", "bounce=1.6,2"],
     "--mode bounce: given twice ('bounce=1.5,2' and 'bounce=1.6,2'); expected each NAME once"),
    (["assess", "--mode", "bounce=1.53,2.9", "--mode", "bounce=1.53,2.9,0.01,0.2"],
     "--mode bounce: given twice"),                   # two shapes of one mode, parsed apart
    (["rules", "validate", "--ema", "bounce=1.47", "--ema", " bounce=1.3"],
     "--ema bounce: given twice"),
    (["calibrate", "-o", "x.yaml", "--form", "frequency=linear", "--form", "frequency=power"],
     "--form frequency: given twice"),
    (["identify", "t.csv", "--channel", "time=t", "--channel", "time=T"],
     "--channel 'time=T': the time is mapped already by 'time=t'"),
])
def test_a_name_given_twice_is_refused_not_taken_last(tmp_path, args, says):
    proc = run(*args, cwd=tmp_path)
    assert proc.returncode == 2 and says in one_line_error(proc)
    assert not (tmp_path / "x.yaml").exists()


def test_missing_file_is_one_line_and_exit_2(tmp_path):
    proc = run("analyse", tmp_path / "nope.xlsx")
    assert proc.returncode == 2
    assert "nope.xlsx" in one_line_error(proc)


def test_rules_check_lists_problems_and_exits_2(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("extends: default.yaml\ndecision: {k: two}\nthreshold: {inspect: 0.7}\n")
    proc = run("rules", "check", bad)
    assert proc.returncode == 2
    assert one_line_error(proc) == (f"damper-report: {bad}: not a valid rule file (2 problems, "
                                    "listed on stdout)")
    first, second = proc.stdout.splitlines()
    assert first.startswith(f"{bad}:2 decision.k:") and "did you mean 'thresholds'?" in second
    assert run("rules", "check", Path(SRC) / "damper_report/rules/example-tuned.yaml"
               ).returncode == 0


def test_rules_show_loads_back_to_the_same_rules(tmp_path):
    shown = run("rules", "show", "example-tuned")
    assert shown.returncode == 0, shown.stderr
    copy = tmp_path / "shown.yaml"
    copy.write_text(shown.stdout)
    from damper_report.assessment.ruleset import load_rules

    assert load_rules(copy).sha256 == load_rules("example-tuned").sha256


def test_simulate_then_identify_json(tmp_path):
    trip = tmp_path / "t.csv"
    proc = run("simulate", "--state", "0.5", "--hypothesis", "zeta2", "--minutes", "5",
               "--seed", "3", "-o", trip)
    assert proc.returncode == 0, proc.stderr
    proc = run("identify", trip, "--json")
    assert proc.returncode == 0, proc.stderr
    d = json.loads(proc.stdout)
    assert {"modes", "poles", "settings"} <= d.keys()
    named = {m["name"]: m for m in d["modes"] if m["name"]}
    assert set(named) == {"bounce", "pitch"}
    for m in d["modes"]:
        assert {"name", "frequency_hz", "damping_ratio", "frequency_spread_hz",
                "damping_spread", "n_poles", "shape"} <= m.keys()
    assert {p["code"] for p in d["poles"]} <= set("svdfo")
    assert all({"order", "frequency_hz", "damping_ratio", "code"} <= p.keys() for p in d["poles"])


def test_identify_as_a_general_oma_tool(tmp_path):
    # any structure: every numeric column, a band of the user's choice, no railway names
    from damper_report.recording import Recording, TripMeta, save_recording
    from damper_report.simulate.mdof import simulate_modes

    rec = simulate_modes([6.0, 11.0], [0.02, 0.015], [[1.0, 0.5], [0.6, -1.0], [-0.4, 0.8]],
                         duration_s=300, fs_hz=100, seed=2)
    path = tmp_path / "bridge.csv"
    save_recording(Recording(("s1", "s2", "s3"), (None, None, None), rec.data, 100.0,
                             TripMeta()), path)
    proc = run("identify", path, "--channels", "all", "--band", "4", "14", "--json")
    assert proc.returncode == 0, proc.stderr
    d = json.loads(proc.stdout)
    found = sorted(m["frequency_hz"] for m in d["modes"])
    assert found == [pytest.approx(6.0, rel=0.005), pytest.approx(11.0, rel=0.005)]
    assert d["settings"]["targets"] == [] and d["settings"]["sub_bands"]   # derived, no names
    text = run("identify", path, "--channels", "all", "--band", "4", "14")
    assert text.returncode == 0 and "(derived)" in text.stdout
    assert not any(word in text.stdout for word in ("bounce", "pitch", "not identified"))
    # modes numbered by frequency, then their shapes under the channel names
    rows = [line.split() for line in text.stdout.splitlines()]
    assert [r[0] for r in rows if len(r) == 7 and r[0].isdigit()] == ["1", "2"]
    shapes = text.stdout.split("mode shapes")[1].splitlines()
    assert shapes[1].split() == ["mode", "s1", "s2", "s3"]
    first = [float(v) for v in shapes[3].split()[1:]]     # 6 Hz: shape (1, 0.6, −0.4)
    assert first == [pytest.approx(1.0, abs=0.02), pytest.approx(0.6, abs=0.05),
                     pytest.approx(-0.4, abs=0.05)]
    # a band without a mode is a result: the reason on stdout, exit code 1
    empty = run("identify", path, "--channels", "all", "--band", "15", "25")
    assert empty.returncode == 1, empty.stderr
    assert "no stable mode in the band: " in empty.stdout and not empty.stderr


def test_analyse_writes_three_files_and_a_batch_goes_on(tmp_path, worn_trip_csv):
    broken = tmp_path / "broken.xlsx"
    broken.write_bytes(b"not a workbook")
    out = tmp_path / "reports"
    proc = run("analyse", worn_trip_csv, broken, "--rules", "sample-vehicle", "--out", out)
    assert proc.returncode == 2  # the worst of the batch: one file could not be read
    assert "broken.xlsx" in proc.stderr and "Traceback" not in proc.stderr
    assert sorted(p.name for p in out.iterdir()) == ["worn.json", "worn.pdf", "worn.xlsx"]
    assert "hypothesis zeta1" in proc.stdout
    d = json.loads((out / "worn.json").read_text())
    assert d["status"] == "ok" and abs(d["assessment"]["epsilon"] - 0.6) < 0.1


def test_analyse_json_of_a_batch_names_the_trips_that_failed(tmp_path, worn_trip_csv):
    empty = tmp_path / "empty.csv"
    empty.write_text("")
    proc = run("analyse", worn_trip_csv, empty, "--rules", "sample-vehicle", "--json")
    assert proc.returncode == 2
    d = json.loads(proc.stdout)
    assert [t["meta"]["source"] for t in d["trips"]] == [str(worn_trip_csv)]
    assert d["failures"] == [{"path": str(empty),
                              "reason": f"{empty}: file is empty (no header row of column names)"}]
    assert f"damper-report: {d['failures'][0]['reason']}" in proc.stderr


def test_an_unknown_track_lists_the_names_as_the_command_line_spells_them(tmp_path):
    proc = run("simulate", "-o", tmp_path / "x.csv", "--track", "erri-mid")
    assert proc.returncode == 2
    assert one_line_error(proc) == ("damper-report: --track 'erri-mid': unknown track spectrum; "
                                    "expected one of erri-low, erri-high, fra1, fra2, fra3, fra4, "
                                    "fra5, fra6")
    assert run("simulate", "-o", tmp_path / "x.csv", "--track", "erri_high", "--minutes", "2"
               ).returncode == 0  # the simulator's own spelling still works


def test_unknown_mode_nan_and_zero_ema_are_refused():
    proc = run("assess", "--mode", "bounc=1.53,2.9", "--mode", "pitch=2.18,2.2")
    assert proc.returncode == 2 and "no mode of that name" in one_line_error(proc)
    proc = run("assess", "--mode", "bounce=nan,2.9")
    assert proc.returncode == 2 and "NAME=NUMBER,NUMBER" in one_line_error(proc)
    proc = run("rules", "validate", "--ema", "bounce=0")
    assert proc.returncode == 2 and "above 0 Hz" in one_line_error(proc)


@pytest.mark.parametrize("args", [
    ["assess", "--mode", "bounce=1_5,2"],          # float() reads 15
    ["assess", "--mode", "bounce=１.５,2"],         # float() reads 1.5 in any script's digits
    ["rules", "validate", "--ema", "bounce=infinity"],
    ["rules", "validate", "--ema", "bounce=0x1p0"],
    ["simulate", "-o", "s.csv", "--state", "0_5"],
    ["calibrate", "-o", "r.yaml", "--speeds", "7_0,80"],
])
def test_numbers_in_options_are_plain_decimal_numbers(tmp_path, args):
    proc = run(*args, cwd=tmp_path)
    assert proc.returncode == 2
    assert "in decimal digits (1.53, 2e-3; no '_')" in one_line_error(proc)
    assert not any(tmp_path.iterdir())


def test_same_named_trips_would_overwrite_and_are_refused(tmp_path, worn_trip_csv):
    for folder in ("a", "b"):
        (tmp_path / folder).mkdir()
        (tmp_path / folder / "trip.csv").write_bytes(worn_trip_csv.read_bytes())
    proc = run("analyse", tmp_path / "a/trip.csv", tmp_path / "b/trip.csv", "--out",
               tmp_path / "out")
    assert proc.returncode == 2 and "would overwrite each other" in one_line_error(proc)
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("command", ["identify", "analyse"])
def test_sheet_with_a_recording_that_is_no_workbook_is_refused(worn_trip_csv, command):
    proc = run(command, worn_trip_csv, "--sheet", "run2")
    assert proc.returncode == 2 and not proc.stdout
    assert one_line_error(proc) == (f"damper-report: --sheet 'run2': --sheet applies to .xlsx "
                                    f"workbooks only; {worn_trip_csv} is not one")


def test_bad_template_stops_before_any_output(tmp_path, worn_trip_csv):
    proc = run("analyse", worn_trip_csv, "--out", tmp_path / "out", "--template",
               tmp_path / "missing.yaml")
    assert proc.returncode == 2 and "missing.yaml" in one_line_error(proc)
    assert not (tmp_path / "out").exists()


def test_bad_template_is_refused_without_out_too(tmp_path, worn_trip_csv):
    # no report is written, yet the template given is read: a typo is reported, not ignored
    proc = run("analyse", worn_trip_csv, "--template", tmp_path / "nonexist.yaml")
    assert proc.returncode == 2 and not proc.stdout
    assert one_line_error(proc) == f"damper-report: {tmp_path / 'nonexist.yaml'}: file not found"


def test_same_input_gives_byte_identical_json_across_processes(worn_trip_csv):
    first = run("analyse", worn_trip_csv, "--rules", "sample-vehicle", "--json")
    second = run("analyse", worn_trip_csv, "--rules", "sample-vehicle", "--json")
    assert first.returncode == 0, first.stderr
    assert first.stdout == second.stdout and json.loads(first.stdout)["status"] == "ok"


def test_simulate_says_the_service_ranges_as_people_write_them(tmp_path):
    proc = run("simulate", "--profile", "service", "--minutes", "2", "-o", tmp_path / "s.csv")
    assert proc.returncode == 0, proc.stderr
    assert "service, stations 1000–2000 m apart, cruise 60–80 km/h on erri-low" in proc.stderr


@pytest.mark.parametrize("args, says", [
    (["--datetime", "2026-13-01"], "--datetime '2026-13-01': expected an ISO 8601 date-time"),
    (["--speed", "600"], "--speed 600: expected a speed above 0 and at most 500 km/h"),
    (["--minutes", "0"], "--minutes 0: expected a duration of at least 0.333 min (20 s, the"),
    (["--minutes", "1e-9"], "--minutes 1e-09: expected a duration of at least 0.333 min"),
    (["--minutes", "0.3"], "--minutes 0.3: expected a duration of at least 0.333 min"),
    (["--fs", "1", "--minutes", "0.5"], "--minutes 0.5 at --fs 1 Hz is 30 samples per channel: "
     "at least 32 (four windows of 8 lags"),
    (["--minutes", "1e9"], "is 6e+12 samples per channel: at most 2000000 (the simulation"),
    (["--fs", "1e9", "--minutes", "2"], "--minutes 2 at --fs 1e+09 Hz is 1.2e+11 samples"),
    (["--minutes", "400"], "--minutes 400 at --fs 100 Hz is 2.4e+06 samples per channel"),
    (["--state", "0.5,0.5,1,1", "--hypothesis", "zeta3"],
     "--hypothesis zeta3: it says which dampers a single --state degrades"),
    # a damper's time constant ε·c_d/k_d of 1e-300 put infinities into the model (exit 3)
    (["--state", "1e-300"], "--state 1e-300: 1e-300 is no damper state; expected each ε: 0 "
     "(removed) or from 0.001 to 2 (1 = nominal)"),
    (["--state", "0.0005"], "--state 0.0005: 0.0005 is no damper state"),
    (["--state", "2.5"], "--state 2.5: 2.5 is no damper state"),
    (["--state", "-0.1"], "--state -0.1: -0.1 is no damper state"),
    (["--state", "0.5,1e-300,1,1"], "--state 0.5,1e-300,1,1: 1e-300 is no damper state"),
    (["--state", "1,1,1,3", "--profile", "service"], "--state 1,1,1,3: 3 is no damper state"),
])
def test_simulate_options_are_checked_in_the_options_words(tmp_path, args, says):
    proc = run("simulate", "-o", tmp_path / "s.csv", *args)
    assert proc.returncode == 2 and says in one_line_error(proc)
    assert not (tmp_path / "s.csv").exists()


TABLE2 = Path(__file__).parents[1] / "samples" / "paper_table2.csv"


def table_with(tmp_path: Path, column: str, value: str) -> Path:
    """The paper's Table 2 with one cell of its first data row replaced."""
    lines = [line for line in TABLE2.read_text(encoding="utf-8").splitlines()
             if not line.startswith("#")]
    cells = lines[1].split(",")
    cells[lines[0].split(",").index(column)] = value
    path = tmp_path / "table.csv"
    path.write_text("\n".join([lines[0], ",".join(cells), *lines[2:]]) + "\n", encoding="utf-8")
    return path


@pytest.mark.parametrize("column, value, expected", [
    ("zeta1.bounce.frequency_hz", "1e308", "expected a value above 0 and at most 1000 Hz"),
    ("epsilon", "-0.5", "expected a damper state ε: 0 (removed) or from 0.001 to 2 (1 = "
                        "nominal)")])
def test_calibrate_refuses_a_bad_table_number_in_one_line_and_writes_nothing(
        tmp_path, column, value, expected):
    table = table_with(tmp_path, column, value)
    proc = run("calibrate", "--table", table, "-o", tmp_path / "out" / "r.yaml")
    assert proc.returncode == 2
    assert one_line_error(proc) == (f"damper-report: {table}: column '{column}', row 2: "
                                    f"{expected}, got '{value}'")
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("state", ["0.001", "2"])
def test_simulate_takes_the_damper_states_at_the_ends_of_their_range(tmp_path, state):
    proc = run("simulate", "--state", state, "--minutes", "0.4", "-o", tmp_path / "s.csv")
    assert proc.returncode == 0, proc.stderr
    assert f"damper states {', '.join([state] * 4)}" in proc.stderr


def test_simulate_refuses_a_vehicle_beyond_its_physical_bounds(tmp_path):
    car = tmp_path / "car.yaml"
    car.write_text("extends: paper_man.yaml\nname: stiff\nprimary:\n  stiffness_n_per_m: 1.0e300\n",
                   encoding="utf-8")
    proc = run("simulate", "--vehicle", car, "--minutes", "1", "-o", tmp_path / "s.csv")
    assert proc.returncode == 2
    assert one_line_error(proc) == (f"damper-report: {car}:4 primary.stiffness_n_per_m: expected a "
                                    "stiffness from 100 to 1e+10 N/m, got 1e+300")
    assert not (tmp_path / "s.csv").exists()
    validated = run("rules", "validate", "--vehicle", car)   # no absurd EMA frequencies
    assert validated.returncode == 2 and "primary.stiffness_n_per_m" in one_line_error(validated)
