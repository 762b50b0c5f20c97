"""Benchmark: ``analyse`` of a 10-minute 100 Hz workbook to PDF + Excel + JSON.

Times each stage in one process (read, identify, comfort + assess, PDF, workbook, JSON) and the
whole command as a user runs it (a fresh process, imports included). Target: under 2 s in all.

Run: ``PYTHONPATH=src python benchmarks/bench_analyse.py [--repeat 5]``.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
SAMPLE = HERE.parent / "samples" / "trip.xlsx"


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


def command(repeat: int) -> float:
    env = {**os.environ, "PYTHONPATH": str(HERE.parent / "src")}
    with tempfile.TemporaryDirectory() as out:
        args = [sys.executable, "-m", "damper_report", "analyse", str(SAMPLE), "--rules",
                "sample-vehicle", "--out", out]
        best, _ = _best(lambda: subprocess.run(args, env=env, capture_output=True, check=True),
                        repeat)
    return best


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    repeat = parser.parse_args().repeat
    times = stages(repeat)
    print("| stage | best of %d (s) |\n|---|---|" % repeat)
    for name, seconds in times.items():
        print(f"| {name} | {seconds:.3f} |")
    print(f"| sum of stages | {sum(times.values()):.3f} |")
    print(f"| `damper-report analyse samples/trip.xlsx --out DIR` (fresh process) | "
          f"{command(repeat):.3f} |")


if __name__ == "__main__":
    main()
