"""Steady stretches from a known speed profile: what is kept, what is dropped and why, and
the one-line refusals."""

from __future__ import annotations

import numpy as np
import pytest

from damper_report.errors import InputError
from damper_report.recording.stretches import StretchSettings, check_steady, stretches

FS = 50.0
SETTINGS = StretchSettings(min_speed_kmh=20.0, speed_tolerance_kmh=5.0, min_duration_s=20.0)


def _profile(*phases: tuple[float, float, float]) -> np.ndarray:
    """Speed (km/h) ramping linearly through (duration s, from km/h, to km/h) phases."""
    return np.concatenate([np.linspace(a, b, int(d * FS), endpoint=False)
                           for d, a, b in phases]).astype(np.float32)


STATION = [(30, 0, 0), (18, 0, 65), (40, 65, 65), (18, 65, 0)]


def test_a_station_to_station_run_keeps_its_cruise_and_names_the_rest():
    found = stretches(_profile(*STATION, (25, 0, 0)), FS, SETTINGS)
    assert [s.start for s in found] == [0, *[s.stop for s in found[:-1]]]   # they tile it
    assert found[-1].stop == int(131 * FS)
    reasons = [s.reason for s in found]
    assert reasons == ["stopped", "slow", "accelerating", None, "braking", "slow", "stopped"]
    (cruise,) = [s for s in found if s.used]
    # the cruise and the ends of the ramps within the tolerance of its speed: 5/65 of 18 s each
    assert cruise.start_s == pytest.approx(48 - 18 * 5 / 65, abs=0.15)
    assert cruise.duration_s == pytest.approx(40 + 2 * 18 * 5 / 65, abs=0.3)
    assert cruise.min_speed_kmh >= 60 - 0.1 and cruise.max_speed_kmh <= 65
    assert cruise.mean_speed_kmh == pytest.approx((40 * 65 + 2 * 18 * 5 / 65 * 62.5) / (40 + 2 * 18 * 5 / 65), abs=0.05)


def test_a_slow_drift_is_cut_where_the_speed_leaves_the_tolerance():
    found = stretches(_profile((200, 40, 60)), FS, SETTINGS)     # 0.1 km/h per s
    steady = [s for s in found if s.used]
    assert len(steady) == 2
    for s in steady:
        assert s.max_speed_kmh - s.min_speed_kmh <= 10 + 1e-3
        assert s.duration_s == pytest.approx(100, abs=0.2)


def test_slow_running_and_short_cruises_are_not_steady_stretches():
    found = stretches(_profile((60, 15, 15), (10, 15, 50), (12, 50, 50), (10, 50, 15)), FS,
                      SETTINGS)
    assert not any(s.used for s in found)
    assert {s.reason for s in found} == {"slow", "accelerating", "short", "braking"}


def test_no_steady_stretch_says_what_the_longest_was():
    found = stretches(_profile(*STATION[:2], (12, 65, 65), STATION[3]), FS, SETTINGS)
    with pytest.raises(InputError) as err:
        check_steady(found, SETTINGS, 120.0, "day.csv")
    message = str(err.value)
    assert message.startswith("day.csv: no steady stretch of at least 20 s with the speed "
                              "within ±5 km/h above 20 km/h (rule file: stretches): the longest "
                              "is 14.")
    assert "at 65 km/h" in message and "\n" not in message


@pytest.mark.parametrize(("profile", "tail"), [
    ([(60, 0, 0), (60, 12, 12)], "the speed never reaches 20 km/h (highest 12.0 km/h)"),
    ([(30, 0, 90), (30, 90, 0)], "above 20 km/h the car only accelerates or brakes"),
])
def test_a_record_never_steady_above_the_minimum_speed(profile, tail):
    with pytest.raises(InputError, match=tail.replace("(", r"\(").replace(")", r"\)")):
        check_steady(stretches(_profile(*profile), FS, SETTINGS), SETTINGS, 120.0, "x.csv")


def test_steady_stretches_too_short_in_all_are_refused():
    found = stretches(_profile(*STATION), FS, SETTINGS)
    assert len(check_steady(found, SETTINGS, 30.0, "x")) == 1
    with pytest.raises(InputError, match=r"the 1 steady stretch\(es\) last 4\d\.\d s in all; at "
                                         r"least 120 s is needed \(recording.min_duration_s\)"):
        check_steady(found, SETTINGS, 120.0, "x")
