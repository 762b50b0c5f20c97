"""A recording from service: the steady stretches pooled, checked against the simulator's
truth; a constant-speed trip is one stretch and gives exactly the result of the metadata
speed; the reports carry the stretches; a recording never steady is one line."""

from __future__ import annotations

import io
import json
from dataclasses import replace

import numpy as np
import openpyxl
import pytest

from damper_report.analysis import analyse, trip_to_dict
from damper_report.assessment.excitation import filter_factor
from damper_report.assessment.ruleset import load_rules
from damper_report.oma import identify
from damper_report.recording import save_recording
from damper_report.report import excel, pdf
from damper_report.report.template import load_template
from damper_report.simulate.service import ServiceProfile, simulate_service
from damper_report.simulate.trip import simulate_trip, states_for
from test_cli import one_line_error, run


@pytest.fixture(scope="module")
def rules():
    return load_rules("sample-vehicle")


@pytest.fixture(scope="module")
def day(vehicle):
    """40 minutes of service of a car with all four dampers at ε = 0.6 (seed 131)."""
    return simulate_service(vehicle, states_for("zeta1", 0.6), minutes=40, fs_hz=40.0,
                            seed=131)


@pytest.fixture(scope="module")
def result(day, rules):
    return analyse(day, rules)


def _without_stretches(d: dict) -> dict:
    return {k: v for k, v in d.items() if k not in ("stretches", "speed_profile")}


def test_a_constant_speed_channel_is_one_stretch_and_changes_nothing(vehicle, rules):
    trip = simulate_trip(vehicle, states_for("zeta2", 0.5), speed_kmh=75.0, minutes=4, seed=57)
    with_channel = replace(trip, speed_kmh=np.full(trip.data.shape[0], 75.0, np.float32),
                           meta=replace(trip.meta, speed_kmh=None))
    plain, channel = analyse(trip, rules), analyse(with_channel, rules)
    assert len(plain.stretches) == len(channel.stretches) == 1
    assert channel.stretches[0].used and channel.stretches[0].duration_s == trip.duration_s
    a, b = trip_to_dict(plain), trip_to_dict(channel)
    a["meta"]["speed_kmh"] = None
    assert _without_stretches(a) == _without_stretches(b)
    assert a["stretches"] == [{"start_s": 0.0, "duration_s": 240.0, "mean_speed_kmh": 75.0,
                               "min_speed_kmh": 75.0, "max_speed_kmh": 75.0, "used": True,
                               "reason": None, "weak_modes": []}]
    assert a["speed_profile"] is None and b["speed_profile"] is not None


def test_the_modes_of_a_service_day_are_the_simulators(result, day):
    for name in ("bounce", "pitch"):
        mode = result.identification.mode(name)
        truth = float(day.meta.get(f"{name}_frequency_hz"))
        assert abs(mode.frequency_hz - truth) < 4 * mode.frequency_sigma_hz, name
        assert mode.replicates.blocks == 10


def _mode_stretches(result, name):
    return [s for s in result.stretches if s.used and name not in s.weak]


def test_each_mode_is_identified_from_the_stretches_that_excite_it_pooled(result, day, rules):
    ex = rules.excitation
    for name in ("bounce", "pitch"):
        used = _mode_stretches(result, name)
        assert 3 <= len(used) < len(result.stretches)
        slowest = min(s.min_speed_kmh for s in used)
        start = round(2 * (ex.bogie_half_distance_m + ex.half_wheelbase_m) / (slowest / 3.6), 3)
        settings = replace(rules.oma_settings(day.channels),
                           irf_start_s=max(start, rules.identification.irf.start_s))
        again = identify(day.data, day.fs_hz, settings=settings,
                         segments=[(s.start, s.stop) for s in used])
        assert again.mode(name).frequency_hz == result.identification.mode(name).frequency_hz
        assert any(f"{name}: from the {len(used)} steady stretches" in n
                   for n in result.identification.notes)


def test_each_mode_leaves_out_the_stretches_at_its_notch_speeds(result, day, rules):
    ex = rules.excitation
    shapes = {"bounce": "in_phase", "pitch": "out_of_phase"}
    truth = {n: float(day.meta.get(f"{n}_frequency_hz")) for n in shapes}

    def factor(name, s):
        return filter_factor(shapes[name], truth[name], s.mean_speed_kmh,
                             ex.bogie_half_distance_m, ex.half_wheelbase_m)

    steady = [s for s in result.stretches if s.used or s.reason == "excitation"]
    assert any(s.reason == "excitation" for s in steady) and any(s.weak and s.used
                                                                for s in steady)
    for s in steady:
        assert (s.reason == "excitation") == (set(s.weak) == set(shapes))
        for name in shapes:
            if name in s.weak:
                assert factor(name, s) < ex.refuse_below + 0.05
            else:
                assert factor(name, s) > ex.refuse_below - 0.05


def test_the_stretches_tile_the_record_and_the_reports_carry_them(result, day):
    d = trip_to_dict(result)
    ends = [(s["start_s"], s["start_s"] + s["duration_s"]) for s in d["stretches"]]
    assert ends[0][0] == 0 and ends[-1][1] == pytest.approx(day.duration_s)
    assert all(b == pytest.approx(c) for (_, b), (c, _) in zip(ends[:-1], ends[1:]))
    assert {s["reason"] for s in d["stretches"]} >= {None, "stopped", "accelerating", "braking"}
    assert len(d["speed_profile"]["time_s"]) == pytest.approx(day.duration_s, abs=1)
    assert json.loads(json.dumps(d)) == d
    for name in ("default", "es"):
        t = load_template(name)
        book = openpyxl.load_workbook(io.BytesIO(excel.trip_xlsx(result, t)))
        ws = book[t.texts.stretches.sheet]
        assert ws.cell(1, 1).value == t.texts.stretches.start
        assert ws.max_row >= len(d["stretches"]) + 1
        assert [ws.cell(i + 2, 2).value for i in range(len(d["stretches"]))] == \
            [s["duration_s"] for s in d["stretches"]]
    from pypdf import PdfReader

    text = " ".join(p.extract_text() for p in PdfReader(io.BytesIO(pdf.trip_pdf(
        result, load_template("es")))).pages)
    assert "Velocidad y tramos estables" in text and "frenando" in text


def test_the_stretches_left_out_are_counted_by_reason_in_order(result):
    from collections import Counter

    from damper_report.report.stretches import others_text

    t = load_template("default")
    steady = [s for s in result.stretches if s.used or s.reason == "excitation"]
    assert 0 < len(steady) < len(result.stretches)        # the fixture has both kinds
    left_out = Counter(s.reason for s in result.stretches
                       if not s.used and s.reason != "excitation")
    text = others_text(result, t)
    for reason, n in left_out.items():
        assert f"{n} {getattr(t.texts.stretches.reasons, reason)}" in text
    assert text.index(t.texts.stretches.reasons.stopped) < text.index(
        t.texts.stretches.reasons.braking)


def test_a_recording_never_steady_is_one_line_and_writes_nothing(tmp_path, vehicle):
    crawl = simulate_service(vehicle, states_for("zeta1", 0.8), ServiceProfile(cruise_kmh=(12, 15)),
                             minutes=4, fs_hz=40.0, seed=3)
    save_recording(crawl, tmp_path / "crawl.csv", digits=7)
    out = tmp_path / "out"
    proc = run("analyse", tmp_path / "crawl.csv", "--out", out)
    assert proc.returncode == 2
    assert one_line_error(proc).endswith("crawl.csv: no steady stretch of at least 20 s with the "
                                         "speed within ±5 km/h above 20 km/h (rule file: "
                                         "stretches): the speed never reaches 20 km/h (highest "
                                         f"{crawl.speed_kmh.max():.1f} km/h)")
    assert not out.exists()                                # nothing written, no folder


def test_rules_whose_modes_have_no_shape_rule_pool_every_steady_stretch(tmp_path, day):
    path = tmp_path / "noshape.yaml"
    path.write_text("extends: sample-vehicle.yaml\nidentification:\n  modes:\n"
                    "    bounce: {band_hz: [1.3, 1.8], shape: null}\n"
                    "    pitch: {band_hz: [1.9, 2.5], shape: null}\n", encoding="utf-8")
    result = analyse(day, load_rules(path))
    assert all(s.reason != "excitation" and not s.weak for s in result.stretches)
    assert result.excitation == ()


def test_the_reports_say_which_fit_the_diagram_shows_and_each_fits_settings(result, rules):
    """Bounce and pitch fitted over different stretches: the diagram's note names its fit,
    the other mode's, and the appendix gives each fit's irf.start_s."""
    from damper_report.report.appendix import identification_settings
    from damper_report.report.words import diagram_notes

    assert len(result.fits) == 2 and sum(f.diagram for f in result.fits) == 1
    t = load_template("default")
    shown = next(f for f in result.fits if f.diagram)
    notes = diagram_notes(result, t)
    assert notes[0].startswith(f"This diagram is the fit for {t.mode_name(shown.modes[0])}: "
                               f"its {shown.stretches} steady stretches")
    other = next(f for f in result.fits if not f.diagram)
    assert notes[1].startswith(f"{t.mode_name(other.modes[0])}: from its own fit over the "
                               f"{other.stretches} steady stretches")
    starts = {s.key: s.value for s in identification_settings(result, "rate", t.mode_name)
              if s.key.startswith("identification.irf.start_s")}
    assert starts == {f"identification.irf.start_s ({t.mode_name(f.modes[0])})": f.settings.irf_start_s
                      for f in result.fits}
    assert len(set(starts.values())) == 2
    poles = openpyxl.load_workbook(io.BytesIO(excel.trip_xlsx(result, t)))["Poles"]
    assert [poles.cell(2 + excel.CHART_ROWS + i, 6).value for i in range(2)] == notes
