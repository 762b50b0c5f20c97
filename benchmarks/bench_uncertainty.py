"""Is the trip's identification uncertainty (the delete-one-block jackknife) calibrated?

Run: PYTHONPATH=src python benchmarks/bench_uncertainty.py [--trips 40] [--workers 2]

Many simulated trips of one car in one state (the packaged vehicle, all four dampers at
ε = 0.6, 80 km/h, ERRI low, seeds 5000+) at 5, 10 and 20 minutes, identified with the
packaged rules' settings (10 jackknife blocks). Per mode and parameter: the observed standard
deviation over the trips, the median and r.m.s. predicted σ, the standard deviation of the
standardised errors z = (x − mean)/σ (1 when σ is right, below 1 when it is conservative) and
the share of |z| ≤ 2.
"""

from __future__ import annotations

import argparse
from concurrent.futures import ProcessPoolExecutor

import numpy as np

from damper_report.analysis import analyse
from damper_report.assessment.ruleset import load_rules
from damper_report.simulate.trip import simulate_trip, states_for
from damper_report.simulate.vehiclefile import load_vehicle

PARAMETERS = ("frequency", "damping", "ratio")


def _trip(minutes: float, seed: int) -> dict:
    rec = simulate_trip(load_vehicle(), states_for("zeta1", 0.6), minutes=minutes, seed=seed)
    observed = dict(analyse(rec, load_rules()).observed)
    return {(m, p): (v.parameter(p), v.sigma(p)) for m, v in observed.items() for p in PARAMETERS}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trips", type=int, default=40)
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()
    print("| minutes | mode | parameter | trips | observed std | predicted σ median / rms "
          "| std of z | share of abs z ≤ 2 |")
    print("|---|---|---|---|---|---|---|---|")
    for minutes in (5.0, 10.0, 20.0):
        with ProcessPoolExecutor(args.workers) as pool:
            trips = list(pool.map(_trip, [minutes] * args.trips,
                                  range(5000, 5000 + args.trips)))
        for mode in ("bounce", "pitch"):
            for parameter in PARAMETERS:
                pairs = [t[(mode, parameter)] for t in trips if (mode, parameter) in t
                         and t[(mode, parameter)][1] is not None]
                x = np.array([p[0] for p in pairs])
                sigma = np.array([p[1] for p in pairs])
                obs = x.std(ddof=1)
                z = (x - x.mean()) / sigma
                print(f"| {minutes:g} | {mode} | {parameter} | {len(pairs)} | {obs:.4g} | "
                      f"{np.median(sigma):.4g} / {np.sqrt(np.mean(sigma ** 2)):.4g} | "
                      f"{z.std(ddof=1):.2f} | {np.mean(np.abs(z) <= 2):.2f} |")


if __name__ == "__main__":
    main()
