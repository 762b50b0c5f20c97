"""Rules chosen by the recording's vehicle, refused for another vehicle, and the sample trip
judged with no --rules; a file in g read as m/s² is said."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest
from test_cli import one_line_error, run

from damper_report.analysis import analyse
from damper_report.assessment.rulebook import rule_choice
from damper_report.assessment.ruleset import load_rules, packaged_rules_dir
from damper_report.errors import InputError, RuleError
from damper_report.recording import save_recording
from damper_report.simulate.trip import simulate_trip, states_for
from damper_report.simulate.vehiclefile import load_vehicle

SAMPLE = Path(__file__).resolve().parent.parent / "samples" / "trip.xlsx"


@pytest.fixture(scope="module")
def other_car(tmp_path_factory) -> Path:
    """A 5-minute trip of a vehicle no rule set names."""
    path = tmp_path_factory.mktemp("trips") / "other.csv"
    rec = simulate_trip(load_vehicle(), states_for("zeta1", 0.6), minutes=5, seed=41,
                        vehicle_id="TRAM-9")
    save_recording(rec, path, digits=7)
    return path


def test_the_sample_trip_gets_its_vehicles_rules_and_its_true_state():
    proc = run("analyse", SAMPLE, "--json")
    assert proc.returncode == 0, proc.stderr
    d = json.loads(proc.stdout)
    assert d["meta"]["vehicle"] == "MAN-A" and d["rules"]["name"] == "sample-vehicle"
    a = d["assessment"]
    assert a["selected"] == "zeta1" and a["state"] == "worn" and a["dampers"] == [1, 2, 3, 4]
    assert abs(a["epsilon"] - 0.6) <= a["k"] * a["sigma"]            # the truth: 0.6
    assert [x["action"] for x in a["actions"]][0] == "replace_dampers"


def test_a_vehicle_no_rule_set_names_gets_no_verdict_and_is_told_what_to_do(other_car):
    proc = run("analyse", other_car, "--json")
    assert proc.returncode == 1
    d = json.loads(proc.stdout)
    assert d["status"] == "inconclusive" and d["refused"] == d["reason"]
    assert "vehicle 'TRAM-9'" in d["reason"] and "run damper-report calibrate" in d["reason"]
    assert {m["name"] for m in d["identification"]["modes"]} >= {"bounce", "pitch"}


def test_rules_made_for_another_vehicle_are_refused_unless_insisted(other_car):
    proc = run("analyse", other_car, "--rules", "sample-vehicle")
    assert proc.returncode == 2
    line = one_line_error(proc)
    assert "were made for MAN end car (paper_freq), MAN-A" in line and "--any-vehicle" in line
    assert run("analyse", other_car, "--rules", "sample-vehicle",
               "--any-vehicle").returncode in (0, 1)
    assert run("analyse", other_car, "--rules", "default").returncode == 1   # names none


def test_a_user_rule_folder_comes_before_the_packaged_sets(other_car, tmp_path):
    folder = tmp_path / "rules"
    folder.mkdir()
    text = (packaged_rules_dir() / "sample-vehicle.yaml").read_text(encoding="utf-8")
    mine = folder / "tram.yaml"
    mine.write_text(text.replace("name: sample-vehicle", "name: tram-rules")
                    .replace("- MAN-A\n", "- TRAM-9\n"), encoding="utf-8")
    choice = rule_choice(None, [folder])
    assert choice.for_vehicle("TRAM-9", "t")[0].name == "tram-rules"
    assert choice.for_vehicle("man-a", "t")[0].name == "sample-vehicle"   # case-insensitive
    proc = run("analyse", other_car, "--rules-dir", folder, "--json")
    assert json.loads(proc.stdout)["rules"]["name"] == "tram-rules"
    shutil.copy(mine, folder / "twice.yaml")
    with pytest.raises(RuleError, match="also named by"):
        rule_choice(None, [folder])
    with pytest.raises(InputError, match="not a folder"):
        rule_choice(None, [tmp_path / "nowhere"])


def test_a_file_in_g_read_as_m_s2_is_said():
    rules = load_rules("sample-vehicle")
    rec = simulate_trip(load_vehicle(), states_for("zeta1", 0.6), minutes=5, seed=42)
    in_g = type(rec)(rec.channels, rec.roles, rec.data / 9.80665, rec.fs_hz, rec.meta)
    assert any("implausibly low" in w and "units: g" in w for w in analyse(in_g, rules).warnings)
    assert not any("implausibly low" in w for w in analyse(rec, rules).warnings)
