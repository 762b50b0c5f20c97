"""Time of the virtual-test calibration and accuracy of the end-to-end loop.

Run: PYTHONPATH=src python benchmarks/bench_calibrate.py [--rules FILE] [--workers N]
       [--seeds 3] [--minutes 10] [--skip-calibration]

1. ``calibrate`` of the packaged vehicle: 3 hypotheses × 10 states × seeds at ``--minutes``
   (skipped with ``--skip-calibration``; then ``--rules`` is used, default sample-vehicle.yaml).
2. End-to-end: trips at held-out seeds (101…) for every hypothesis × ε in 0.2, 0.4, 0.6, 0.8,
   analysed with the calibrated rules: mean and worst |ε error|, hypothesis hit rate and what
   the misses chose, how often the true hypothesis was refused by its own expectations, how
   often the right one of ζ2/ζ3 beats the other, and the ζ2/ζ3 hit rate at ε ≤ 0.6.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from collections import Counter
from pathlib import Path

import numpy as np

from damper_report.analysis import analyse
from damper_report.assessment.ruleset import load_rules
from damper_report.calibrate import VirtualTest, calibrate, hypothesis_states, virtual_table, write_calibration
from damper_report.simulate.trip import simulate_trip
from damper_report.simulate.vehiclefile import DEFAULT_VEHICLE, load_vehicle, packaged_vehicle

HELD_OUT_SEEDS = (101, 102, 103, 104)
STATES = (0.2, 0.4, 0.6, 0.8)


def calibrate_vehicle(workers: int, seeds: int, minutes: float, out: Path):
    base, vehicle = load_rules(), load_vehicle()
    test = VirtualTest(seeds=tuple(range(1, seeds + 1)), minutes=minutes)
    start = time.perf_counter()
    table = virtual_table(vehicle, base, test, workers)
    result = calibrate(table, base, "vehicle", (str(packaged_vehicle(DEFAULT_VEHICLE)),), test)
    rules, _ = write_calibration(result, base, out, "bench", vehicle.name)
    elapsed = time.perf_counter() - start
    cases = len(base.hypotheses) * len(test.epsilons) * len(test.seeds)
    print(f"calibrate: {cases} cases × {minutes:g} min, {workers} workers: {elapsed:.1f} s; "
          f"{sum(f.used for f in result.fits)} of {len(result.fits)} models kept")
    return rules


def end_to_end(rules, minutes: float) -> None:
    vehicle = load_vehicle()
    rows = []
    for hypothesis in rules.hypotheses:
        for eps in STATES:
            for seed in HELD_OUT_SEEDS:
                rec = simulate_trip(vehicle, hypothesis_states(rules, hypothesis, eps),
                                    minutes=minutes, seed=seed)
                a = analyse(rec, rules).assessment
                rows.append((hypothesis, eps, seed, a))
    print("| true hypothesis | verdicts | selected right | mean abs ε error | worst abs ε error "
          "| true one refused |")
    print("|---|---|---|---|---|---|")
    for hypothesis in rules.hypotheses:
        mine = [r for r in rows if r[0] == hypothesis]
        done = [r for r in mine if r[3].epsilon is not None]
        hits = [r for r in done if r[3].selected == hypothesis]
        wrong = Counter(r[3].selected for r in done if r[3].selected != hypothesis)
        where = ", ".join(f"{n} → {h}" for h, n in sorted(wrong.items()))
        err = np.array([abs(r[3].epsilon - r[1]) for r in done])
        refused = sum(r[3].hypothesis(hypothesis).refused for r in mine)
        print(f"| {hypothesis} | {len(done)}/{len(mine)} | {len(hits)}/{len(done)}"
              f"{f' ({where})' if where else ''} | "
              + (f"{err.mean():.3f} | {err.max():.3f}" if done else "- | -")
              + f" | {refused}/{len(mine)} |")
    pairs = [r for r in rows if r[0] in ("zeta2", "zeta3")]
    other = {"zeta2": "zeta3", "zeta3": "zeta2"}
    right = [r for r in pairs if r[3].hypothesis(r[0]).std is not None
             and r[3].hypothesis(other[r[0]]).std is not None
             and r[3].hypothesis(r[0]).std < r[3].hypothesis(other[r[0]]).std]
    print(f"\nζ2/ζ3 trips where the true one has the smaller σ of the two: {len(right)}/{len(pairs)}")
    clear = [r for r in pairs if r[1] <= 0.6]
    print(f"ζ2/ζ3 trips at ε ≤ 0.6 selected right: "
          f"{sum(r[3].selected == r[0] for r in clear)}/{len(clear)}")
    for r in rows:
        a = r[3]
        if a.selected != r[0] or a.epsilon is None or abs(a.epsilon - r[1]) > 0.1:
            print(f"  miss: true {r[0]} ε {r[1]} seed {r[2]} → {a.selected} ε "
                  f"{'-' if a.epsilon is None else f'{a.epsilon:.2f}'}")


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--rules", default="sample-vehicle")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--seeds", type=int, default=3)
    parser.add_argument("--minutes", type=float, default=10.0)
    parser.add_argument("--skip-calibration", action="store_true")
    args = parser.parse_args()
    if args.skip_calibration:
        rules = load_rules(args.rules)
    else:
        with tempfile.TemporaryDirectory() as folder:
            rules = calibrate_vehicle(args.workers, args.seeds, args.minutes,
                                      Path(folder) / "bench.yaml")
    end_to_end(rules, args.minutes)


if __name__ == "__main__":
    main()
