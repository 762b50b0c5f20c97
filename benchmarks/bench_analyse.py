"""Benchmark: ``analyse`` of a 10-minute 100 Hz workbook to PDF + Excel + JSON, and a fleet
re-run over a full store.

Times each stage in one process (read, identify, comfort + assess, PDF, workbook, JSON), the
whole command as a user runs it (``damper-report analyse samples/trip.xlsx --out DIR``, a
fresh process, imports included; target ≤ 2 s, median of ``--repeat``), and ``damper-report
fleet samples/fleet --out DIR`` fresh and again over the store it filled.

Run: ``PYTHONPATH=src python benchmarks/bench_analyse.py [--repeat 5]``.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
SAMPLE = HERE.parent / "samples" / "trip.xlsx"
FLEET = HERE.parent / "samples" / "fleet"
ENV = {**{k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"},
       "PYTHONPATH": str(HERE.parent / "src")}
"""The user's environment: Python writes its bytecode caches (a sandbox that forbids them makes
every run compile the package's modules again, ~0.3 s)."""


def _best(fn, repeat: int) -> tuple[float, object]:
    best, value = float("inf"), None
    for _ in range(repeat):
        t0 = time.perf_counter()
        value = fn()
        best = min(best, time.perf_counter() - t0)
    return best, value


def stages(repeat: int) -> dict[str, float]:
    from damper_report.analysis import (analyse, identify_recording, load_trip,
                                        trip_to_dict)
    from damper_report.assessment.ruleset import load_rules
    from damper_report.report import excel, pdf
    from damper_report.report.template import load_template

    rules = load_rules("sample-vehicle")
    template = load_template()
    times = {}
    times["read"], recording = _best(lambda: load_trip(SAMPLE, rules), repeat)
    times["identify"], _ = _best(lambda: identify_recording(recording, rules), repeat)
    t_all, result = _best(lambda: analyse(recording, rules), repeat)
    times["comfort + assess + spectra"] = max(t_all - times["identify"], 0.0)
    times["pdf"], _ = _best(lambda: pdf.trip_pdf(result, template), repeat)
    times["workbook"], _ = _best(lambda: excel.trip_xlsx(result, template), repeat)
    times["json"], _ = _best(lambda: json.dumps(trip_to_dict(result)), repeat)
    return times


def _seconds(args: list[str]) -> float:
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-m", "damper_report", *args], env=ENV,
                   capture_output=True, check=False)
    return time.perf_counter() - t0


def command(repeat: int) -> list[float]:
    """Wall times of the fresh ``analyse`` process (as the user types it: the rules chosen by
    the trip's vehicle)."""
    with tempfile.TemporaryDirectory() as out:
        _seconds(["analyse", str(SAMPLE), "--out", out])   # warm-up: the bytecode caches
        return [_seconds(["analyse", str(SAMPLE), "--out", out]) for _ in range(repeat)]


def fleet(repeat: int) -> tuple[float, list[float]]:
    """The sample fleet into a new store, then ``repeat`` re-runs over it (every trip reused)."""
    with tempfile.TemporaryDirectory() as out:
        fresh = _seconds(["fleet", str(FLEET), "--out", out])
        return fresh, [_seconds(["fleet", str(FLEET), "--out", out]) for _ in range(repeat)]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    repeat = parser.parse_args().repeat
    times = stages(repeat)
    print("| stage | best of %d (s) |\n|---|---|" % repeat)
    for name, seconds in times.items():
        print(f"| {name} | {seconds:.3f} |")
    print(f"| sum of stages | {sum(times.values()):.3f} |")
    runs = command(repeat)
    print(f"| `damper-report analyse samples/trip.xlsx --out DIR` (fresh process), median of "
          f"{repeat} | {statistics.median(runs):.3f} (min {min(runs):.3f}, max {max(runs):.3f}) |")
    fresh, again = fleet(repeat)
    print(f"| `damper-report fleet samples/fleet --out DIR`, new store | {fresh:.3f} |")
    print(f"| the same over the full store, median of {repeat} | {statistics.median(again):.3f} |")


if __name__ == "__main__":
    main()
