"""Speed of a fleet run: 42 cars × 30 trips (10-minute, 100 Hz CSV), 2 worker processes.

The trips are simulated once into a cache folder (default /tmp/damper-report-bench-fleet):
each car's dampers wear linearly from a car-specific ε over three months. Then: the timed
fleet run (fresh store), the re-run (everything reused), the fleet month with its JSON, PDF
and workbook ("render"), and a per-stage profile on a sample of trips in one process (read,
identify, assess = analyse − identify, trip JSON). Rules: the packaged ``sample-vehicle``,
calibrated for the simulated vehicle.

Run: PYTHONPATH=src python benchmarks/bench_fleet.py [cache-folder] [workers]
"""

from __future__ import annotations

import json
import os
import sys
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

from damper_report.analysis import analyse, identify_recording, load_trip, trip_to_dict
from damper_report.assessment.ruleset import load_rules
from damper_report.fleet import fleet_month, fleet_settings, fleet_to_dict, run_fleet
from damper_report.recording import save_recording
from damper_report.report.fleet import write_fleet_reports
from damper_report.simulate.trip import simulate_trip, states_for
from damper_report.simulate.vehiclefile import load_vehicle

CARS, TRIPS, MINUTES, SAMPLE = 42, 30, 10.0, 12
MONTHS = ("2026-09", "2026-10", "2026-11")


def _trip(args: tuple[int, int, Path]) -> None:
    car, trip, path = args
    if path.exists():
        return
    rng = np.random.default_rng(1000 * car + trip)
    month = MONTHS[trip // 10]
    day = 1 + 3 * (trip % 10)
    start = 1.0 - 0.3 * (car % 4) / 3          # 1.0, 0.9, 0.8, 0.7
    eps = float(np.clip(start - 0.004 * (car % 5) * trip + rng.normal(0, 0.01), 0.05, 1.0))
    rec = simulate_trip(load_vehicle(None), states_for("zeta1", eps), minutes=MINUTES,
                        seed=1000 * car + trip, vehicle_id="MAN", car=f"{car:02d}",
                        datetime=f"{month}-{day:02d}T08:00:00")
    save_recording(rec, path, digits=7)


def generate(cache: Path, workers: int) -> list[Path]:
    jobs = [(car, trip, cache / f"car{car:02d}" / f"trip{trip:02d}.csv")
            for car in range(CARS) for trip in range(TRIPS)]
    for _, _, path in jobs:
        path.parent.mkdir(parents=True, exist_ok=True)
    with ProcessPoolExecutor(workers) as pool:
        list(pool.map(_trip, jobs, chunksize=8))
    return [path for _, _, path in jobs]


def profile(paths: list[Path], rules) -> dict[str, float]:
    """Mean seconds per trip of each stage, in this process."""
    totals = dict.fromkeys(("read", "identify", "assess", "trip json"), 0.0)
    for path in paths:
        t0 = time.perf_counter()
        rec = load_trip(path, rules)
        t1 = time.perf_counter()
        identify_recording(rec, rules)
        t2 = time.perf_counter()
        result = analyse(rec, rules)
        t3 = time.perf_counter()
        json.dumps(trip_to_dict(result), separators=(",", ":"))
        t4 = time.perf_counter()
        for key, dt in zip(totals, (t1 - t0, t2 - t1, (t3 - t2) - (t2 - t1), t4 - t3)):
            totals[key] += dt
    return {key: value / len(paths) for key, value in totals.items()}


def main(cache: Path, workers: int) -> None:
    rules = load_rules("sample-vehicle")
    start = time.perf_counter()
    paths = generate(cache, workers)
    print(f"trips ready: {len(paths)} in {time.perf_counter() - start:.0f} s ({cache})")
    with tempfile.TemporaryDirectory() as tmp:
        store = Path(tmp) / "fleet.db"
        start = time.perf_counter()
        report = run_fleet(cache, rules, store, workers=workers)
        run_s = time.perf_counter() - start
        start = time.perf_counter()
        again = run_fleet(cache, rules, store, workers=workers)
        rerun_s = time.perf_counter() - start
        start = time.perf_counter()
        month = fleet_month(again.store, MONTHS[-1], fleet_settings(rules))
        text = json.dumps(fleet_to_dict(month), indent=2, ensure_ascii=False)
        write_fleet_reports(month, Path(tmp) / "out", trips=again.store)
        render_s = time.perf_counter() - start
        store_mb = store.stat().st_size / 1e6
    statuses = {s: sum(r.status == s for r in report.rows) for s in ("ok", "inconclusive", "failed")}
    print(f"fleet run ({workers} workers): {run_s:.0f} s for {len(report.analysed)} trips "
          f"({run_s / len(paths):.3f} s/trip wall), {statuses}; store {store_mb:.0f} MB")
    print(f"re-run (all reused): {rerun_s:.1f} s; fleet month + JSON ({len(text) / 1e3:.0f} kB)"
          f" + PDF + workbook: {render_s:.2f} s")
    stages = profile(paths[::len(paths) // SAMPLE][:SAMPLE], rules)
    print("per trip, one process: " + ", ".join(f"{k} {v:.3f} s" for k, v in stages.items()))


if __name__ == "__main__":
    folder = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(tempfile.gettempdir(),
                                                                 "damper-report-bench-fleet")
    main(folder, int(sys.argv[2]) if len(sys.argv) > 2 else os.cpu_count() or 1)
