"""The analysis chain: speed-dependent fit start, excitation gate, determinism."""

from __future__ import annotations

import json

import pytest

from damper_report.analysis import analyse, trip_to_dict
from damper_report.assessment.ruleset import load_rules
from damper_report.simulate.trip import simulate_trip, states_for
from damper_report.simulate.vehicle import eigen_modes, find_mode


@pytest.fixture(scope="module")
def rules():
    return load_rules("sample-vehicle")


def _trip(vehicle, speed_kmh, seed=21, states=(1.0, 1.0, 1.0, 1.0)):
    return simulate_trip(vehicle, states, speed_kmh=speed_kmh, minutes=10, seed=seed)


def test_fit_starts_after_the_track_delay_at_low_speed(vehicle, rules):
    # 2·(8.25 + 1.25) m at 52 km/h = 1.315 s: the four wheelsets are correlated up to there
    result = analyse(_trip(vehicle, 52.0), rules)
    assert result.identification.settings.irf_start_s == pytest.approx(1.315, abs=1e-3)
    truth = eigen_modes(vehicle, (1.0, 1.0, 1.0, 1.0))
    for name in ("bounce", "pitch"):
        mode = result.identification.mode(name)
        assert mode is not None, name
        assert mode.frequency_hz == pytest.approx(find_mode(truth, name).frequency_hz, rel=0.01)


def test_rule_start_kept_at_high_speed(vehicle, rules):
    result = analyse(_trip(vehicle, 100.0), rules)
    assert result.identification.settings.irf_start_s == rules.identification.irf.start_s


def test_mode_not_excited_at_a_critical_speed_is_not_used(vehicle, rules):
    # near 60 km/h the bogie distance cancels the bounce input (domain note §2.2)
    result = analyse(_trip(vehicle, 58.0, states=states_for("zeta1", 0.5)), rules)
    factors = dict(result.excitation)
    assert factors["bounce"] < rules.excitation.refuse_below < factors["pitch"]
    assert any("bounce hardly excited at 58 km/h" in w for w in result.warnings)
    used = {e.mode for h in result.assessment.hypotheses for e in h.estimates}
    assert "bounce" not in used
    assert "mode 'bounce' not used: the track hardly excited it at this speed" in \
        result.assessment.warnings
    assert not any("bounce' not identified" in w for w in result.assessment.warnings)


def test_no_excited_mode_means_inconclusive(vehicle, rules):
    # at 60 km/h neither bounce (0.01) nor pitch (0.27) is excited enough to be trusted
    result = analyse(_trip(vehicle, 60.0, states=states_for("zeta1", 0.5)), rules)
    assert not result.conclusive
    assert "no mode of the rules was measured" in result.inconclusive_reason


def test_well_excited_modes_are_used_at_80_kmh(vehicle, rules):
    result = analyse(_trip(vehicle, 80.0), rules)
    assert min(dict(result.excitation).values()) > rules.excitation.warn_below
    assert not any("excited" in w for w in result.warnings)


def test_trip_json_is_deterministic_and_complete(vehicle, rules):
    recording = _trip(vehicle, 80.0, seed=5, states=states_for("zeta1", 0.5))
    first = json.dumps(trip_to_dict(analyse(recording, rules)))
    second = json.dumps(trip_to_dict(analyse(recording, rules)))
    assert first == second
    d = json.loads(first)
    assert d["schema"] == "damper-report/trip@2" and d["status"] == "ok"
    assert {m["name"] for m in d["identification"]["modes"]} >= {"bounce", "pitch"}
    assert d["assessment"]["selected"] in ("zeta1", "zeta2", "zeta3")
    assert d["assessment"]["method"] == "likelihood" and d["assessment"]["state"] == "worn"
    assert set(d["observed"]) == {"bounce", "pitch"} and d["refused"] is None
    assert all(d["observed"][m]["frequency_sigma_hz"] > 0 for m in ("bounce", "pitch"))
    assert d["comfort"]["nmv_z"] > 0
    assert set(d["spectra"]["psd"]) == {"carbody_lead", "carbody_trail", "bogie_lead",
                                        "axlebox_lead"}


def test_one_carbody_channel_says_what_it_cannot_tell(vehicle, rules):
    from damper_report.recording import Recording

    rec = _trip(vehicle, 80.0, states=states_for("zeta2", 0.4))
    keep = [0, 2, 3]  # carbody_lead, bogie_lead, axlebox_lead: the paper's sensors
    three = Recording(tuple(rec.channels[i] for i in keep), tuple(rec.roles[i] for i in keep),
                      rec.data[:, keep], rec.fs_hz, rec.meta)
    result = analyse(three, rules)
    assert result.identification.mode("bounce") and result.identification.mode("pitch")
    assert any(w.startswith("carbody_trail not recorded") for w in result.warnings)
    assert not any("not recorded" in w for w in analyse(rec, rules).warnings)


def test_an_interpolated_empty_cell_is_a_warning_of_the_trip(worn_trip_csv, rules, tmp_path):
    from damper_report.analysis import analyse_file

    lines = worn_trip_csv.read_text(encoding="utf-8").splitlines()
    header = next(i for i, line in enumerate(lines) if not line.startswith("#"))
    cells = lines[header + 500].split(",")
    cells[1] = ""
    lines[header + 500] = ",".join(cells)
    path = tmp_path / "gap.csv"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    warning = f"column 'carbody_lead': 1 empty cell interpolated linearly (row {header + 501})"
    assert warning in trip_to_dict(analyse_file(path, rules))["warnings"]
    assert warning not in analyse_file(worn_trip_csv, rules).warnings


def test_a_mode_measured_outside_the_calibrated_speeds_is_warned(rules):
    from damper_report.analysis import _speed_warnings, calibrated_speeds
    from damper_report.recording.stretches import Stretch

    assert calibrated_speeds(rules) == (70.0, 90.0)            # the sample rules' virtual test

    def at(kmh):
        return Stretch(0, 100, 0.0, 60.0, kmh, kmh - 2, kmh + 2, None)

    warned = _speed_warnings({"bounce": (at(40.0), at(49.0)), "pitch": (at(80.0),)},
                             {"bounce", "pitch"}, rules)
    assert warned == ["bounce measured at 40–49 km/h, outside the speeds these rules were "
                      "calibrated at (70–90 km/h): its models are extrapolated; calibrate "
                      "--speeds to cover it"]
    assert _speed_warnings({"bounce": (at(75.0),)}, {"bounce"}, load_rules()) == []  # no record
    tolerance = rules.stretches.speed_tolerance_kmh              # within it: the same speed
    assert _speed_warnings({"bounce": (at(70.0 - tolerance),)}, {"bounce"}, rules) == []
