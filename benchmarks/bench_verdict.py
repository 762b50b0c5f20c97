"""Held-out verdict benchmark: is ε ± 2σ a 95 % interval, is the hypothesis right, is the
verdict fail-safe — on vehicles, seeds, speeds and tracks that no calibration saw.

Run: PYTHONPATH=src python benchmarks/bench_verdict.py [--cache DIR] [--workers 2]
       [--trips 48] [--fresh]

For each vehicle of ``benchmarks/vehicles/`` (both differ from the sample vehicle):

1. rules from the virtual test (``calibrate --vehicle``: 70/80/90 km/h, ERRI low, 3 runs per
   state, 10 min, ε 0.1 … 1.0) and from recordings with known states (``calibrate
   --recordings``: 84 simulated recordings, each its own track seed 200 000+, speeds 70/80/90
   km/h, ERRI low);
2. test trips at seeds 10 000+ (never calibrated): random ε in [0.3, 1] under the three
   hypotheses in turn, speed uniform in [60, 100] km/h, ERRI B176 low and FRA class 6 track
   alternately (two spectral shapes), 5, 10 and 20 minutes, analysed with each rule set;
3. fleet months (10-minute trips): cars in one state with four trips each, the month's verdict
   pooled over the four against the latest trip alone.

Per case: median and 95th percentile of |Δε| (conclusive trips), the right hypothesis (ML
choice) and the right dampers named (trips with ε ≤ 0.85), coverage of ε ± 2σ, inconclusive
trips, and the fail-safe counts (replace at ε ≥ 0.9, keep in service at ε ≤ 0.5).

Simulations and identifications are cached in ``--cache`` (default
/tmp/damper-report-bench-verdict) as modal tables and observed modal values, so that the
statistics can be re-run in seconds; ``--fresh`` starts over.
"""

from __future__ import annotations

import argparse
import json
import math
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from damper_report.analysis import analyse
from damper_report.assessment.actions import most_severe
from damper_report.assessment.hypotheses import Assessment, ModalValues, assess
from damper_report.assessment.pooling import pool_observed
from damper_report.assessment.ruleset import RuleSet, load_rules
from damper_report.atomic import write_text
from damper_report.calibrate import (Calibration, VirtualTest, calibrate, hypothesis_states,
                                     read_table, virtual_table, write_calibration)
from damper_report.calibrate.cases import observed_values
from damper_report.calibrate.table import Row, make_table, write_table
from damper_report.simulate.trip import simulate_trip
from damper_report.simulate.vehiclefile import load_vehicle

HERE = Path(__file__).resolve().parent
VEHICLES = sorted((HERE / "vehicles").glob("*.yaml"))
EPSILONS = tuple(round(0.1 * i, 1) for i in range(1, 11))
HYPOTHESES = ("zeta1", "zeta2", "zeta3")
LENGTHS_MIN = (5.0, 10.0, 20.0)
TEST_SEED = 10_000
FLEET_SEED = 50_000
RECORDING_SEED = 200_000
RUNS = 3
TRACKS = ("erri_low", "fra6")
RECORDING_SPEEDS = (70.0, 80.0, 90.0)


@dataclass(frozen=True)
class Trip:
    """A test trip: its truth and what ``analyse`` observed (name → ModalValues)."""

    hypothesis: str
    epsilon: float
    speed_kmh: float
    track: str
    minutes: float
    seed: int
    observed: dict


def _modal_json(values: ModalValues) -> dict:
    return dict(vars(values))


def _observe(vehicle_file: str, states, speed, track, minutes, seed) -> dict:
    """Simulate and analyse one trip with the base rules; its observed modal values."""
    rules = load_rules()
    rec = simulate_trip(load_vehicle(vehicle_file), states, speed_kmh=speed, track=track,
                        minutes=minutes, seed=seed)
    result = analyse(rec, rules)
    return {name: _modal_json(v) for name, v in result.observed}


def _recording_row(vehicle_file: str, hypothesis: str, eps: float, run: int, seed: int,
                   speed: float) -> Row:
    rules = load_rules()
    rec = simulate_trip(load_vehicle(vehicle_file), hypothesis_states(rules, hypothesis, eps),
                        speed_kmh=speed, minutes=10.0, seed=seed)
    return Row(hypothesis, eps, run, *observed_values(analyse(rec, rules)))


def _tables(vehicle_file: Path, cache: Path, workers: int) -> dict[str, Path]:
    """The two calibration tables of a vehicle (cached)."""
    base = load_rules()
    out = {}
    virtual = cache / f"{vehicle_file.stem}.virtual.table.csv"
    if not virtual.exists():
        test = VirtualTest(seeds=(1, 2, 3), minutes=10.0)
        table = virtual_table(load_vehicle(vehicle_file), base, test, workers)
        write_table(table, virtual, virtual.with_suffix(".xlsx"))
    out["vehicle"] = virtual
    recorded = cache / f"{vehicle_file.stem}.recordings.table.csv"
    if not recorded.exists():
        # ε = 1 is the same car for every hypothesis: one recording per seed, shared
        tasks = []
        for k in range(RUNS):
            for i, eps in enumerate(EPSILONS):
                speed = RECORDING_SPEEDS[(i + k) % len(RECORDING_SPEEDS)]
                for h in (HYPOTHESES if eps < 1 else HYPOTHESES[:1]):
                    tasks.append((str(vehicle_file), h, eps, k, RECORDING_SEED + len(tasks),
                                  speed))
        with ProcessPoolExecutor(workers) as pool:
            rows = list(pool.map(_recording_row, *zip(*tasks)))
        rows += [Row(h, r.epsilon, r.run, r.values, r.sigmas) for r in rows
                 if r.epsilon == 1.0 for h in HYPOTHESES[1:]]
        table = make_table(rows)
        write_table(table, recorded, recorded.with_suffix(".xlsx"))
    out["recordings"] = recorded
    return out


def _rules(vehicle_file: Path, tables: dict[str, Path], cache: Path) -> dict[str, RuleSet]:
    """Rules calibrated from each table (re-fitted every run: the fit is fast)."""
    base = load_rules()
    vehicle = load_vehicle(vehicle_file)
    rules = {}
    for source, path in tables.items():
        table = read_table(path, tuple(base.hypotheses))
        test = VirtualTest(seeds=(1, 2, 3), minutes=10.0) if source == "vehicle" else None
        result: Calibration = calibrate(table, base, source, (str(vehicle_file),), test,
                                        date="2026-12-15")
        out = cache / f"{vehicle_file.stem}.{source}.yaml"
        rules[source], _ = write_calibration(result, base, out, f"bench-{source}",
                                             vehicle.name, (vehicle.name,))
    return rules


def _test_cases(n: int) -> list[tuple]:
    rng = np.random.default_rng(2026)
    cases = []
    for minutes in LENGTHS_MIN:
        for i in range(n):
            cases.append((HYPOTHESES[i % 3], round(float(rng.uniform(0.3, 1.0)), 3),
                          round(float(rng.uniform(60.0, 100.0)), 1),
                          TRACKS[i % 2], minutes, TEST_SEED + len(cases)))
    return cases


def _cached_trips(path: Path, vehicle_file: Path, cases: list[tuple], workers: int
                  ) -> list[Trip]:
    """The trips of ``cases`` (hypothesis, ε, speed, track, minutes, seed) simulated and
    analysed once, then read from ``path``."""
    stored = json.loads(path.read_text()) if path.exists() else []
    if len(stored) != len(cases):
        base = load_rules()
        tasks = [(str(vehicle_file), hypothesis_states(base, h, e), v, t, m, s)
                 for h, e, v, t, m, s in cases]
        with ProcessPoolExecutor(workers) as pool:
            observed = list(pool.map(_observe, *zip(*tasks)))
        stored = [dict(zip(("hypothesis", "epsilon", "speed_kmh", "track", "minutes", "seed"),
                           case), observed=obs) for case, obs in zip(cases, observed)]
        write_text(path, json.dumps(stored))
    return [Trip(**t) for t in stored]


def _trips(vehicle_file: Path, cache: Path, workers: int, n: int) -> list[Trip]:
    return _cached_trips(cache / f"{vehicle_file.stem}.trips.json", vehicle_file,
                         _test_cases(n), workers)


def _fleet(vehicle_file: Path, cache: Path, workers: int, cars: int) -> list[list[Trip]]:
    """``cars`` cars in one random state, four 10-minute trips each at random speeds."""
    rng = np.random.default_rng(7)
    cases = []
    for c in range(cars):
        h, eps = HYPOTHESES[c % 3], round(float(rng.uniform(0.3, 1.0)), 3)
        for k in range(4):
            cases.append((h, eps, round(float(rng.uniform(65.0, 100.0)), 1),
                          TRACKS[k % 2], 10.0, FLEET_SEED + len(cases)))
    trips = _cached_trips(cache / f"{vehicle_file.stem}.fleet.json", vehicle_file, cases,
                          workers)
    return [trips[4 * c:4 * c + 4] for c in range(cars)]


def _observed(trip: Trip) -> dict[str, ModalValues]:
    return {name: ModalValues(**values) for name, values in trip.observed.items()}


@dataclass(frozen=True)
class Score:
    """One verdict against its truth."""

    trip: Trip
    a: Assessment
    rules: RuleSet

    @property
    def conclusive(self) -> bool:
        return self.a.state != "inconclusive"

    @property
    def error(self) -> float:
        return abs(self.a.epsilon - self.trip.epsilon)

    @property
    def covered(self) -> bool:
        return self.error <= self.a.k * self.a.sigma

    @property
    def true_dampers(self) -> tuple[int, ...]:
        return self.rules.hypotheses[self.trip.hypothesis].dampers

    @property
    def action(self) -> str | None:
        top = most_severe(x for x in self.a.actions
                          if x.action in ("keep_in_service", "plan_inspection", "replace_dampers"))
        return None if top is None else top.action


def _row(label: str, scores: list[Score]) -> str:
    done = [s for s in scores if s.conclusive]
    errors = np.array([s.error for s in done]) if done else np.array([math.nan])
    worn = [s for s in done if s.trip.epsilon <= 0.85]
    right_h = sum(s.a.selected == s.trip.hypothesis for s in worn)
    right_d = sum(s.a.state == "worn" and s.a.dampers == s.true_dampers for s in worn)
    covered = sum(s.covered for s in done)
    bad_replace = sum(s.action == "replace_dampers" for s in done if s.trip.epsilon >= 0.9)
    bad_keep = sum(s.action == "keep_in_service" for s in done if s.trip.epsilon <= 0.5)
    early_keep = sum(s.action == "keep_in_service" for s in done if s.trip.epsilon < 0.8)
    return (f"| {label} | {len(scores)} | {len(scores) - len(done)} | {np.median(errors):.3f} | "
            f"{np.percentile(errors, 95):.3f} | {right_h}/{len(worn)} | {right_d}/{len(worn)} | "
            f"{covered}/{len(done)} ({100 * covered / max(1, len(done)):.0f} %) | {bad_replace} | "
            f"{bad_keep} | {early_keep} |")


HEADER = ("| case | trips | inconclusive | median abs Δε | p95 abs Δε | right hypothesis (ε ≤ 0.85) "
          "| right dampers named | coverage ε ± 2σ | replace at ε ≥ 0.9 | keep at ε ≤ 0.5 "
          "| keep at ε < 0.8 |\n|---|---|---|---|---|---|---|---|---|---|---|")


def _why(scores: list[Score]) -> str:
    """The inconclusive trips by reason, and the conclusive ones whose most probable
    hypothesis is wrong (ε ≤ 0.85) with the relative probabilities."""
    kinds = {"no mode of the rules was measured": "no mode measured (speed notch)",
             "wider than decision.max_width": "interval too wide",
             "do not describe this car": "χ² improbable", "outside the range": "outside range"}
    counts: dict[str, int] = {}
    for s in scores:
        if not s.conclusive:
            kind = next((v for k, v in kinds.items() if k in s.a.inconclusive_reason), "other")
            counts[kind] = counts.get(kind, 0) + 1
    wrong = [s for s in scores if s.conclusive and s.trip.epsilon <= 0.85
             and s.a.selected != s.trip.hypothesis]
    lines = ["inconclusive: " + ", ".join(f"{n} {k}" for k, n in sorted(counts.items()))]
    lines += [f"wrong hypothesis: true {s.trip.hypothesis} ε {s.trip.epsilon:.2f} → "
              + ", ".join(f"{h.name} {h.probability or 0:.2f}" for h in s.a.hypotheses)
              for s in wrong]
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cache", type=Path, default=Path("/tmp/damper-report-bench-verdict"))
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--trips", type=int, default=48, help="test trips per vehicle and length")
    parser.add_argument("--cars", type=int, default=12, help="fleet cars per vehicle")
    parser.add_argument("--fresh", action="store_true")
    args = parser.parse_args()
    args.cache.mkdir(parents=True, exist_ok=True)
    if args.fresh:
        for p in args.cache.iterdir():
            p.unlink()
    print(HEADER)
    totals: dict[str, list[Score]] = {}
    fleet_lines = []
    for vehicle_file in VEHICLES:
        tables = _tables(vehicle_file, args.cache, args.workers)
        rule_sets = _rules(vehicle_file, tables, args.cache)
        trips = _trips(vehicle_file, args.cache, args.workers, args.trips)
        cars = _fleet(vehicle_file, args.cache, args.workers, args.cars)
        for source, rules in rule_sets.items():
            for minutes in LENGTHS_MIN:
                scores = [Score(t, assess(_observed(t), rules), rules) for t in trips
                          if t.minutes == minutes]
                totals.setdefault(f"{minutes:g} min", []).extend(scores)
                print(_row(f"{vehicle_file.stem}, rules from {source}, {minutes:g} min", scores))
            pooled, latest = [], []
            for car in cars:
                month = assess(pool_observed([_observed(t) for t in car]).values, rules)
                pooled.append(Score(car[-1], month, rules))
                latest.append(Score(car[-1], assess(_observed(car[-1]), rules), rules))
            fleet_lines.append(_row(f"{vehicle_file.stem}, {source}: month pooled (4 trips)", pooled))
            fleet_lines.append(_row(f"{vehicle_file.stem}, {source}: latest trip only", latest))
    for label, scores in totals.items():
        print(_row(f"**all, {label}**", scores))
    print()
    for label, scores in totals.items():
        print(f"{label}: {_why(scores)}")
    print()
    print(HEADER)
    print("\n".join(fleet_lines))


if __name__ == "__main__":
    main()
