"""A fleet run end to end on the simulated fleet: failures, ranking, prognosis, store reuse,
re-analysis when the rules change, and the Dask path."""

from __future__ import annotations

import hashlib
import json
import shutil
import sys
from pathlib import Path

import pytest
from fleet_fixtures import CORRUPT, SHORT, TRIPS, simulator_rules
from typer.testing import CliRunner

import damper_report.fleet.run as fleet_run
from damper_report.fleet.run import store_key
from damper_report.assessment.ruleset import load_rules
from damper_report.cli import app
from damper_report.errors import InputError
from damper_report.fleet import fleet_month, load_rows, open_store, run_fleet

N_TRIPS = sum(len(trips) for trips in TRIPS.values()) + 2


@pytest.fixture(scope="session")
def first_run(fleet_dir, rules_file, tmp_path_factory):
    """The command run once on the fresh fleet (2 worker processes): (CLI result, out dir)."""
    out = tmp_path_factory.mktemp("out")
    result = CliRunner().invoke(app, ["fleet", str(fleet_dir), "--month", "2026-11", "--workers",
                                      "2", "--rules", str(rules_file), "--out", str(out),
                                      "--json"])
    return result, out


@pytest.fixture()
def count_analyses(monkeypatch):
    """Counts the trips analysed in this process (runs with workers=1)."""
    calls = []
    real = fleet_run.analyse_file
    monkeypatch.setattr(fleet_run, "analyse_file",
                        lambda path, rules: calls.append(path) or real(path, rules))
    return calls


def _rows(out: Path):
    conn = open_store(out / "fleet.db")
    try:
        return load_rows(conn)
    finally:
        conn.close()


def test_run_finishes_and_reports_both_failures_with_their_reasons(first_run, fleet_dir):
    result, out = first_run
    assert result.exit_code == 2, result.output
    payload = json.loads((out / "fleet-2026-11.json").read_text(encoding="utf-8"))
    assert json.loads(result.stdout) == payload
    reasons = {f["path"]: f["reason"] for f in payload["failures"]}  # relative to the folder
    assert set(reasons) == {CORRUPT, SHORT}
    assert "60.0 s long; at least 120 s" in reasons[SHORT]
    assert "no column 'carbody_lead'" in reasons[CORRUPT]
    assert all("\n" not in reason for reason in reasons.values())
    assert payload["summary"]["failed"] == 2


def test_another_version_of_the_program_analyses_again(rules, monkeypatch):
    import damper_report

    key = store_key(rules)
    monkeypatch.setattr(damper_report, "__version__", "99.0.0")
    assert store_key(rules) != key


def test_store_holds_every_trip_found_and_nothing_else(first_run, fleet_dir, rules):
    rows = _rows(first_run[1])
    found = {Path(r.path).relative_to(fleet_dir).as_posix() for r in rows}
    expected = {f"{car}/{when[:10]}.csv" for car, trips in TRIPS.items() for when, _ in trips}
    assert found == expected | {CORRUPT, SHORT}
    for row in rows:
        assert row.content_sha256 == hashlib.sha256(Path(row.path).read_bytes()).hexdigest()
        assert row.rules_sha256 == store_key(rules)
        if row.status != "failed":
            assert (row.vehicle, row.month) == ("T-9", row.datetime[:7])
            stored = json.loads(row.trip_json)["assessment"]["epsilon"]
            assert stored is None if row.epsilon is None else \
                stored == pytest.approx(row.epsilon, rel=1e-5)


def test_ranking_is_worst_first_and_prognosis_points_the_right_way(first_run):
    payload = json.loads(first_run[0].stdout)
    ranking = payload["ranking"]
    assert [r["car"] for r in ranking][0] == "02"
    eps = [r["epsilon"] for r in ranking]
    assert eps == sorted(eps)
    trends = {t["car"]: t["prognosis"] for t in payload["trends"]}
    degrading = trends["02"]
    # the simulated truth crosses 0.6 on 2026-11-07, between the car's November trips: the
    # trend of its pooled months has crossed by the month's trips — now, not a past date
    assert degrading["status"] == "crossed" and degrading["slope_per_year"] < 0
    assert degrading["date"] is None and degrading["message"].endswith("now")
    assert trends["03"]["status"] == "not_enough_history"
    assert trends["01"]["status"] == "no_falling_trend"
    new = next(r for r in ranking if r["car"] == "03")
    assert new["previous_month"] is None and new["delta_epsilon"] is None


def test_a_month_without_trips_writes_no_report(first_run, fleet_dir, rules_file, tmp_path,
                                               count_analyses):
    store = tmp_path / "fleet.db"
    shutil.copy(first_run[1] / "fleet.db", store)
    out = tmp_path / "out"
    result = CliRunner().invoke(app, ["fleet", str(fleet_dir), "--month", "2025-01", "--workers",
                                      "1", "--rules", str(rules_file), "--out", str(out),
                                      "--store", str(store)])
    assert isinstance(result.exception, InputError) and result.exception.exit_code == 2
    assert str(result.exception) == (f"{fleet_dir}: no trips in 2025-01; months found: "
                                     "2026-09, 2026-10, 2026-11")
    assert count_analyses == [] and not out.exists()       # nothing written, no folder


def test_a_fleet_whose_every_trip_fails_lists_each_failure(tmp_path, rules_file):
    folder = tmp_path / "trips"
    folder.mkdir()
    (folder / "a.xlsx").write_text("x")
    (folder / "b.csv").write_text("x\n")
    result = CliRunner().invoke(app, ["fleet", str(folder), "--workers", "1", "--rules",
                                      str(rules_file), "--out", str(tmp_path / "out")])
    assert isinstance(result.exception, InputError)
    assert str(result.exception) == f"{folder}: no trip with a date; give --month YYYY-MM"
    failures = [line for line in result.stderr.splitlines() if "failed:" in line]
    assert len(failures) == 2 and "a.xlsx: not a valid .xlsx workbook" in failures[0]
    assert "b.csv: no data rows below the header" in failures[1]


def test_the_months_found_are_named_briefly():
    from types import SimpleNamespace

    from damper_report.fleet.shown import check_month_has_trips

    rows = [SimpleNamespace(month=m) for m in (None, *(f"2026-{i:02d}" for i in range(1, 13)))]
    check_month_has_trips(rows, "2026-05", Path("f"))
    with pytest.raises(InputError, match=r"^f: no trips in 2025-01; months found: 2026-01, "
                                         r"2026-02, …, 2026-11, 2026-12$"):
        check_month_has_trips(rows, "2025-01", Path("f"))
    with pytest.raises(InputError, match="^f: no trips in 2025-01; no trip has a date$"):
        check_month_has_trips(rows[:1], "2025-01", Path("f"))


def test_second_run_reuses_the_store(first_run, fleet_dir, rules, count_analyses):
    out = first_run[1]
    before = _rows(out)
    report = run_fleet(fleet_dir, rules, out / "fleet.db", workers=1)
    assert count_analyses == [] and report.analysed == ()
    assert _rows(out) == before
    assert report.exit_code == 2


def test_changed_rules_analyse_every_trip_again(first_run, fleet_dir, tmp_path, count_analyses):
    store = tmp_path / "fleet.db"
    shutil.copy(first_run[1] / "fleet.db", store)
    stricter = load_rules(simulator_rules(tmp_path / "k3.yaml", k=3.0))
    report = run_fleet(fleet_dir, stricter, store, workers=1)
    assert len(count_analyses) == N_TRIPS and len(report.analysed) == N_TRIPS
    assert {row.rules_sha256 for row in report.rows} == {store_key(stricter)}
    for row in report.rows:
        if row.status == "ok":
            assert row.epsilon_high - row.epsilon == pytest.approx(3 * row.sigma)
    assert fleet_month(report.store, "2026-11").summary.failed == 2


def test_dask_cluster_gives_the_same_rows(first_run, fleet_dir, rules, tmp_path):
    distributed = pytest.importorskip("dask.distributed")
    trips = tmp_path / "trips"
    for name in ("01/2026-11-03.csv", CORRUPT):
        (trips / name).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy(fleet_dir / name, trips / name)
    with distributed.LocalCluster(n_workers=1, processes=False, protocol="tcp",
                                  dashboard_address=None) as cluster:
        report = run_fleet(trips, rules, tmp_path / "fleet.db", scheduler=cluster.scheduler_address)
    local = {Path(r.path).relative_to(fleet_dir).as_posix(): r for r in _rows(first_run[1])}
    assert len(report.analysed) == 2
    for row in report.rows:
        same = local[Path(row.path).relative_to(trips.resolve()).as_posix()]
        assert (row.status, row.epsilon, row.reason is None) == (
            same.status, same.epsilon, same.reason is None)


def test_scheduler_without_dask_says_how_to_install(fleet_dir, rules, tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "dask.distributed", None)
    with pytest.raises(InputError, match=r'pip install "damper-report\[dask\]"'):
        run_fleet(fleet_dir, rules, tmp_path / "fleet.db", scheduler="tcp://127.0.0.1:8786")
    assert not (tmp_path / "fleet.db").exists()


def test_workers_below_one_is_refused(fleet_dir, rules, tmp_path):
    with pytest.raises(InputError, match="--workers 0: expected 1 or more"):
        run_fleet(fleet_dir, rules, tmp_path / "fleet.db", workers=0)
    assert not (tmp_path / "fleet.db").exists()
