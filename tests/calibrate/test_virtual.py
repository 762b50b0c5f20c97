"""``calibrate --vehicle`` on a small grid and ``calibrate --recordings``; ``rules validate
--vehicle``."""

import json
from dataclasses import replace
from pathlib import Path

import pytest
from typer.testing import CliRunner

from damper_report.assessment.ruleset import load_rules
from damper_report.calibrate import read_table
from damper_report.calibrate.cases import known_states
from damper_report.cli import app
from damper_report.errors import InputError
from damper_report.recording import Recording, TripMeta, save_recording
from damper_report.simulate.trip import simulate_trip, states_for
from damper_report.simulate.vehiclefile import load_vehicle

import numpy as np


@pytest.fixture(scope="module")
def small_calibration(tmp_path_factory):
    """4 states × 3 hypotheses × 2 runs × 5 min (20 distinct simulations): the fewest runs
    that establish the frequency trends at the default significance (p < 0.001)."""
    out = tmp_path_factory.mktemp("cal") / "small.yaml"
    result = CliRunner().invoke(app, ["calibrate", "--epsilons", "0.1,0.4,0.7,1.0", "--seeds",
                                      "2", "--minutes", "5", "--date", "2026-12-01", "--json",
                                      "-o", str(out), "--workers", "2"])
    assert result.exit_code == 0, result.output
    return out, json.loads(result.stdout)


def test_small_virtual_test_writes_valid_rules_table_and_report(small_calibration):
    out, summary = small_calibration
    rules = load_rules(out)
    prov = rules.provenance
    assert (prov.source, prov.speeds_kmh, prov.track, prov.seeds, prov.minutes) == (
        "vehicle", (70.0, 80.0, 90.0), "erri_low", (1, 2), 5.0)
    assert prov.date == "2026-12-01" and len(prov.inputs_sha256[0]) == 64
    assert len(prov.fits) == len(summary["fits"]) and set(rules.hypotheses) == {"zeta1", "zeta2", "zeta3"}

    assert all(f.note.startswith("trend p = ") for f in prov.fits if f.used)
    assert rules.decision.method == "likelihood" and all(
        m.scatter is not None for h in rules.hypotheses.values() for m in h.models)
    # The frequencies rise with ε (dampers stiffen the suspension): every frequency model of
    # ζ1 must rise too.
    frequency = [m for m in rules.hypotheses["zeta1"].models if m.parameter == "frequency"]
    assert frequency and all(m.curve.slope(1.5 if m.mode == "bounce" else 2.2) > 0
                             for m in frequency)
    assert out.with_suffix(".report.pdf").read_bytes()[:4] == b"%PDF"
    table = read_table(out.with_suffix(".table.xlsx"))
    assert set(table.hypotheses) == {"zeta1", "zeta2", "zeta3"}


def test_validate_against_the_vehicle():
    vehicle = Path(__file__).parents[2] / "samples" / "vehicle.yaml"
    result = CliRunner().invoke(app, ["rules", "validate", "--vehicle", str(vehicle),
                                      "--rules", "sample-vehicle", "--json"])
    assert result.exit_code == 0, result.output
    rows = {r["mode"]: r for r in json.loads(result.stdout)["table3"]}
    # The packaged vehicle is tuned to the paper's EMA with dampers removed: 1.47 / 2.10 Hz.
    assert rows["bounce"]["ema_hz"] == pytest.approx(1.47, abs=1e-3)
    assert rows["pitch"]["ema_hz"] == pytest.approx(2.10, abs=1e-3)
    # the calibrated ζ1 frequency models extrapolated to ε = 0 (paper: errors < 1 %)
    assert rows["bounce"]["error_pct"] < 3.0 and rows["pitch"]["error_pct"] < 3.0
    text = CliRunner().invoke(app, ["rules", "validate", "--vehicle", str(vehicle), "--rules",
                                    "sample-vehicle"]).output
    assert "EMA (Hz)             1.47   2.10" in text


@pytest.mark.parametrize(("args", "message"), [
    (["--epsilons", "0.5"], "--epsilons 0.5: 1 damper state(s); a calibration needs at least 3"),
    (["--epsilons", "0.5,0.5,1"], "--epsilons 0.5,0.5,1: 2 damper state(s); a calibration needs"),
    (["--epsilons", "-0.1,0.5,1"], "--epsilons -0.1,0.5,1: -0.1 is no damper state; expected "
     "each ε: 0 (removed) or from 0.001 to 2 (1 = nominal)"),
    (["--epsilons", "1e-300,0.5,1"], "--epsilons 1e-300,0.5,1: 1e-300 is no damper state"),
    (["--epsilons", "0.1,0.5,1,2.5"], "--epsilons 0.1,0.5,1,2.5: 2.5 is no damper state"),
    (["--speeds", "0,80"], "--speeds 0,80: expected speeds above 0 km/h"),
    (["--minutes", "1"], "--minutes 1: shorter than the 120 s a trip needs"),
    (["--track", "erri-mid"], "--track 'erri-mid': unknown track spectrum; expected one of "
                              "erri-low, erri-high, fra1"),
])
def test_virtual_test_options_are_checked_before_any_simulation(tmp_path, monkeypatch, args,
                                                                message):
    import damper_report.calibrate as calibrate

    monkeypatch.setattr(calibrate, "virtual_table", None)  # a simulation would fail otherwise
    result = CliRunner().invoke(app, ["calibrate", *args, "-o", str(tmp_path / "r.yaml")])
    assert isinstance(result.exception, InputError), result.exception
    assert str(result.exception).startswith(message) and "\n" not in str(result.exception)
    assert list(tmp_path.iterdir()) == []


def test_recordings_with_known_states(tmp_path):
    """Found as fleet finds trips: in subfolders, of every recording type."""
    vehicle = load_vehicle()
    for eps, seed, name in ((0.2, 11, "a/zeta1.csv"), (0.5, 12, "b/zeta1.parquet"),
                            (0.8, 13, "b/c/zeta1.csv"), (1.0, 14, "zeta1.csv")):
        rec = simulate_trip(vehicle, states_for("zeta1", eps), minutes=5, seed=seed)
        (tmp_path / name).parent.mkdir(parents=True, exist_ok=True)
        save_recording(rec, tmp_path / name, digits=7)
    out = tmp_path / "rec.yaml"
    result = CliRunner().invoke(app, ["calibrate", "--recordings", str(tmp_path), "-o", str(out)])
    table = read_table(out.with_suffix(".table.csv"))
    assert sorted({r.epsilon for r in table.rows if r.hypothesis == "zeta1"}) == [0.2, 0.5, 0.8, 1.0]
    # the nominal trip (ε = 1) belongs to every hypothesis; only zeta1 has other states
    assert {r.hypothesis for r in table.rows if r.epsilon == 1.0} == {"zeta1", "zeta2", "zeta3"}
    # only zeta1 was recorded at several states: the others cannot be calibrated
    assert "zeta2 was identified at 1 damper state" in str(result.exception)


def test_recordings_are_searched_in_subfolders_but_not_the_own_table(tmp_path):
    rec = simulate_trip(load_vehicle(), states_for("zeta1", 1.0), minutes=3)
    (tmp_path / "car").mkdir()
    save_recording(replace(rec, meta=TripMeta()), tmp_path / "car" / "trip.parquet")
    (tmp_path / "rec.table.csv").write_text("not a recording\n")  # an earlier run's table
    result = CliRunner().invoke(app, ["calibrate", "--recordings", str(tmp_path), "-o",
                                      str(tmp_path / "rec.yaml")])
    assert isinstance(result.exception, InputError)
    assert str(result.exception) == (
        f"{tmp_path / 'car' / 'trip.parquet'}: metadata has neither 'hypothesis' + 'epsilon' nor "
        "'damper_states' (the known damper states a calibration needs)")


def test_known_states_from_metadata():
    rules = load_rules()
    def rec(**extra):
        return Recording(("a",), ("carbody",), np.zeros((2, 1)), 100.0,
                         TripMeta(extra=tuple((k, str(v)) for k, v in extra.items())))
    assert known_states(rec(hypothesis="zeta2", epsilon=0.7), rules, "f") == [("zeta2", 0.7)]
    assert known_states(rec(damper_states="1,1,0.3,0.3"), rules, "f") == [("zeta3", 0.3)]
    with pytest.raises(InputError, match="f: damper_states 0.3, 1, 1, 1 match no hypothesis"):
        known_states(rec(damper_states="0.3,1,1,1"), rules, "f")
    with pytest.raises(InputError, match="f: metadata has neither 'hypothesis'"):
        known_states(rec(), rules, "f")


@pytest.mark.parametrize("meta, message", [
    ({"hypothesis": "zeta2", "epsilon": "1e-300"}, "f: metadata epsilon '1e-300': expected ε: 0 "
     "(removed) or from 0.001 to 2 (1 = nominal)"),
    ({"hypothesis": "zeta2", "epsilon": "5"}, "f: metadata epsilon '5': expected ε: 0"),
    ({"hypothesis": "zeta2", "epsilon": "nan"}, "f: metadata epsilon 'nan': expected ε: 0"),
    ({"hypothesis": "zeta2", "epsilon": "0_5"}, "f: metadata epsilon '0_5': expected ε: 0"),
    ({"damper_states": "1,1,0.3,1e-300"}, "f: metadata damper_states '1,1,0.3,1e-300': expected "
     "each ε: 0 (removed) or from 0.001 to 2 (1 = nominal)"),
    ({"damper_states": "1,1,3,3"}, "f: metadata damper_states '1,1,3,3': expected each ε: 0"),
    ({"damper_states": "1,1,0.3"}, "f: metadata damper_states '1,1,0.3': expected four damper "
     "states ε1,ε2,ε3,ε4"),
])
def test_metadata_damper_states_are_damper_states(meta, message):
    """As simulate's --state: 0, or from 0.001 to 2 (an ε of 1e-300 reached the table)."""
    rec = Recording(("a",), ("carbody",), np.zeros((2, 1)), 100.0,
                    TripMeta(extra=tuple(meta.items())))
    with pytest.raises(InputError) as info:
        known_states(rec, load_rules(), "f")
    assert str(info.value).startswith(message)
