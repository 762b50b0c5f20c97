"""Fleet computations on hand-made store rows with a known truth."""

from __future__ import annotations

import json
from datetime import timedelta

import numpy as np
import pytest
from fleet_fixtures import START, row

from damper_report.errors import InputError
from damper_report.fleet import FleetSettings, fleet_month, fleet_to_dict, prognosis
from damper_report.fleet.trends import MonthPoint, trip_days


def trip_points(rows):
    """Store rows as points of a trend, one trip each."""
    return [MonthPoint(r.month, 1, r.epsilon, r.sigma, trip_days(r.datetime)) for r in rows]

def test_exact_linear_wear_crosses_on_the_true_date():
    # ε = 1 − 0.005/day: 0.6 is reached 80 days after START
    rows = [row("07", d, 1 - 0.005 * d) for d in range(0, 75, 5)]
    p = prognosis(trip_points(rows), FleetSettings())
    assert p.status == "crossing" and p.months == 3
    assert p.date == str(START + timedelta(days=80))
    assert p.slope_per_year == pytest.approx(-0.005 * 365.25)
    assert p.date_low <= p.date <= p.date_high


def test_crossing_interval_covers_the_truth_about_as_often_as_k_says():
    rng = np.random.default_rng(3)
    days = np.arange(0, 61, 3)        # the last trip 2σ above the threshold crossed on day 80
    truth = str(START + timedelta(days=80))
    covered = 0
    for _ in range(300):
        eps = 1 - 0.005 * days + rng.normal(0, 0.05, days.size)
        p = prognosis(trip_points([row("07", int(d), float(e)) for d, e in zip(days, eps)]),
                      FleetSettings())
        covered += p.status == "crossing" and p.date_low <= truth <= p.date_high
    assert 0.90 <= covered / 300 <= 0.99   # k = 2: 95 %


def test_no_date_without_three_months_or_with_a_flat_or_rising_trend():
    short = prognosis(trip_points([row("07", d, 1 - 0.005 * d) for d in (0, 10, 40)]),
                      FleetSettings())
    assert short.status == "not_enough_history" and short.date is None
    rising = prognosis(trip_points([row("07", d, 0.7 + 0.001 * d) for d in range(0, 90, 10)]),
                       FleetSettings())
    assert rising.status == "no_falling_trend" and rising.date is None
    flat = prognosis(trip_points([row("07", d, 0.8 + (0.02 if d % 20 else -0.02))
                                  for d in range(0, 90, 10)]), FleetSettings())
    assert flat.status == "no_falling_trend"
    assert prognosis(trip_points([row("07", d, 1 - 0.005 * d) for d in (0, 10, 40)]),
                     FleetSettings(min_months=2)).status == "crossing"


def test_a_crossing_already_behind_the_last_trip_is_now_never_a_past_date():
    rows = [row("07", d, 0.9 - 0.005 * d) for d in range(0, 75, 5)]      # 0.6 on day 60
    p = prognosis(trip_points(rows), FleetSettings())
    assert p.status == "crossed" and p.date is None and p.message.endswith("now")


def _fleet() -> list[TripRow]:
    return [
        row("A", 0, 0.95), row("A", 31, 0.93), row("A", 45, 0.90), row("A", 50, None,
            status="inconclusive", action="repeat_measurement", severity="warning"),
        row("B", 2, 0.85), row("B", 33, 0.70, action="plan_inspection", severity="warning"),
        row("B", 40, 0.55, action="replace_dampers", severity="alarm"),
        row("C", 34, 0.75, action="plan_inspection", severity="warning"),
        row("D", 3, 0.99),                                            # nothing in February
        row("A", 70, 0.2, action="replace_dampers", severity="alarm"),  # March: after the month
        row("X", 0, None, status="failed"),
    ]


def test_month_ranks_worst_first_with_change_since_the_previous_month():
    month = fleet_month(_fleet(), "2026-02")
    assert [r.car for r in month.ranking] == ["B", "C", "A"]
    b, c, a = month.ranking
    assert (b.epsilon, b.action, b.band) == (0.55, "replace_dampers", "replace")
    assert b.delta_epsilon == pytest.approx(0.55 - 0.85) and b.previous_month == "2026-01"
    assert (c.delta_epsilon, c.previous_month, c.band) == (None, None, "inspect")
    assert a.epsilon == 0.90 and a.delta_epsilon == pytest.approx(-0.05)
    assert [t.car for t in month.trends] == ["B", "C", "A"]
    assert [(p.month, p.trips) for p in month.trends[2].points] == [("2026-01", 1),
                                                                      ("2026-02", 2)]
    assert month.trends[2].points[1].epsilon == pytest.approx(0.915)


def test_summary_counts_each_car_by_the_verdict_its_ranking_shows():
    month = fleet_month(_fleet(), "2026-02")
    s = month.summary
    assert (s.trips, s.inconclusive, s.failed, s.cars) == (6, 1, 1, 3)
    # without the rules at hand a car's month is its latest conclusive trip: A's (0.90, ok),
    # B's (an alarm), C's (a warning) — the same verdicts the ranking shows
    assert s.cars_by_severity == (("alarm", 1), ("warning", 1), ("ok", 1))
    assert [(r.car, r.severity) for r in month.ranking] == [("B", "alarm"), ("C", "warning"),
                                                             ("A", "ok")]
    assert s.cars_by_action == (("keep_in_service", 1), ("plan_inspection", 1),
                                ("replace_dampers", 1))


def test_failures_of_unknown_date_are_listed_and_json_is_deterministic():
    month = fleet_month(_fleet(), "2026-02")
    assert [(f.path, f.reason) for f in month.failures] == [("/fleet/X/0.csv", "bad file")]
    first = json.dumps(fleet_to_dict(month), allow_nan=False, sort_keys=False)
    again = json.dumps(fleet_to_dict(fleet_month(list(reversed(_fleet())), "2026-02")),
                       allow_nan=False)
    assert first == again
    payload = json.loads(first)
    assert payload["schema"] == "damper-report/fleet@1"
    assert payload["summary"]["cars_by_severity"] == {"alarm": 1, "warning": 1, "ok": 1}


@pytest.mark.parametrize("text", ["2026-13", "2026-1", "11-2026", "2026-11-03"])
def test_month_must_be_year_and_month(text):
    with pytest.raises(InputError, match=r"--month .*YYYY-MM"):
        fleet_month(_fleet(), text)


def test_fleet_settings_come_from_the_rule_file(tmp_path):
    from damper_report.assessment.ruleset import load_rules
    from damper_report.fleet import fleet_settings

    path = tmp_path / "r.yaml"
    path.write_text("extends: default.yaml\nthresholds: {replace: 0.5}\n"
                    "prognosis: {min_months: 4}\ndecision: {k: 3}\n")
    s = fleet_settings(load_rules(path))
    assert (s.replace_below, s.inspect_below, s.min_months, s.k, s.sigma_floor) == (
        0.5, 0.8, 4, 3.0, 0.05)


def test_a_change_within_the_month_is_not_pooled_away():
    """Three healthy trips then one of a car whose dampers failed: the month is the latest
    trip's verdict, with the change named — not a mean that keeps the car in service."""
    from damper_report.analysis import JSON_SCHEMA
    from damper_report.assessment.ruleset import load_rules
    from damper_report.fleet.store import TripRow

    rules = load_rules("sample-vehicle")
    model = {m.mode: m.curve for m in rules.hypotheses["zeta1"].models if m.parameter == "frequency"}

    def trip(day, eps):
        observed = {mode: {"frequency_hz": float(curve.predict(eps)), "damping_ratio": 0.035,
                           "ratio": 1.0, "frequency_sigma_hz": 0.004, "damping_sigma": 0.003,
                           "ratio_sigma": 0.01} for mode, curve in model.items()}
        doc = {"schema": JSON_SCHEMA, "rules": {"sha256": rules.sha256}, "observed": observed,
               "refused": None, "comfort": None}
        return TripRow(path=f"/f/{day}.csv", content_sha256="c", rules_sha256="r", vehicle="V",
                       car="9", notes=None, datetime=f"2026-11-{day:02d}T08:00:00",
                       month="2026-11", status="ok", reason=None, epsilon=eps,
                       epsilon_low=None, epsilon_high=None, sigma=0.05, hypothesis="zeta1",
                       action=None, severity=None, trip_json=json.dumps(doc))

    rows = [trip(2, 1.0), trip(9, 1.0), trip(16, 1.0), trip(23, 0.4)]
    (rank,) = fleet_month(rows, "2026-11", rules_for=lambda row: rules).ranking
    assert rank.trips == 1 and rank.epsilon == pytest.approx(0.4, abs=0.05)
    assert rank.action == "replace_dampers"
    assert any("disagree" in w and "changed during the month" in w for w in rank.warnings)
    steady = [trip(2, 0.7), trip(9, 0.7), trip(16, 0.7)]
    (same,) = fleet_month(steady, "2026-11", rules_for=lambda row: rules).ranking
    assert same.trips == 3 and not any("disagree" in w for w in same.warnings)


def test_plausible_hypotheses_when_the_worn_pair_is_uncertain():
    from damper_report.assessment.hypotheses import Assessment, HypothesisResult
    from damper_report.assessment.ruleset import load_rules
    from damper_report.fleet.trends import plausible_hypotheses

    def hyp(name, dampers, p):
        return HypothesisResult(name, name, dampers, (), 0.9, 0.1, 0, (), (), probability=p)

    def verdict(*probabilities, state="worn"):
        hyps = tuple(hyp(n, d, p) for n, d, p in zip(
            ("zeta1", "zeta2", "zeta3"), ((1, 2, 3, 4), (1, 2), (3, 4)), probabilities))
        best = max(hyps, key=lambda h: h.probability).name
        return Assessment("likelihood", hyps, best, 0.9, 0.7, 1.1, 0.1, 2.0, 0.9545, state,
                          (1, 2, 3, 4), (), None, ())

    rules = load_rules()   # decision.min_probability 0.9: plausible from 0.1
    assert plausible_hypotheses(verdict(0.24, 0.40, 0.36), rules) == ("zeta2", "zeta3", "zeta1")
    assert plausible_hypotheses(verdict(0.57, 0.08, 0.35), rules) == ("zeta1", "zeta3")
    assert plausible_hypotheses(verdict(0.95, 0.03, 0.02), rules) == ()
    assert plausible_hypotheses(verdict(0.24, 0.40, 0.36, state="not_worn"), rules) == ()
