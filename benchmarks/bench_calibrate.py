"""Time of the virtual-test calibration, and what it keeps.

Run: PYTHONPATH=src python benchmarks/bench_calibrate.py [--workers N] [--seeds 3]
       [--minutes 10]

``calibrate`` of the packaged vehicle as the command runs it (3 hypotheses × 10 states ×
runs at 70/80/90 km/h, ERRI low), timed; then the fits it keeps, their scatter and the
runs' identification σ. How well the calibrated rules judge held-out trips is
``bench_verdict.py``.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

from damper_report.assessment.ruleset import load_rules
from damper_report.calibrate import VirtualTest, calibrate, virtual_table, write_calibration
from damper_report.calibrate.summary import fits_text
from damper_report.simulate.vehiclefile import DEFAULT_VEHICLE, load_vehicle, packaged_vehicle


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--seeds", type=int, default=3)
    parser.add_argument("--minutes", type=float, default=10.0)
    args = parser.parse_args()
    base, vehicle = load_rules(), load_vehicle()
    test = VirtualTest(seeds=tuple(range(1, args.seeds + 1)), minutes=args.minutes)
    start = time.perf_counter()
    table = virtual_table(vehicle, base, test, args.workers)
    result = calibrate(table, base, "vehicle", (str(packaged_vehicle(DEFAULT_VEHICLE)),), test)
    with tempfile.TemporaryDirectory() as folder:
        write_calibration(result, base, Path(folder) / "bench.yaml", "bench", vehicle.name)
    elapsed = time.perf_counter() - start
    cases = len(base.hypotheses) * len(test.epsilons) * len(test.seeds)
    print(f"calibrate: {cases} cases × {args.minutes:g} min, {args.workers} workers: "
          f"{elapsed:.1f} s")
    print(fits_text(result.fits, base.calibration.min_r))


if __name__ == "__main__":
    main()
