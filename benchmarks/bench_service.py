"""Benchmark of recordings from commercial service (issue 11).

Run: PYTHONPATH=src python benchmarks/bench_service.py [accuracy|speed|formats|all]
       [--folder DIR] [--workers 2]

1. ``accuracy``: simulated 2-hour service days (stations every 1–2 km, cruise 60–80 km/h,
   1 m/s², 30 s dwell, 100 Hz) of the packaged vehicle in known states, against a 20-minute
   constant-speed trip (80 km/h) of the same car: |Δε| between them (target ≤ 0.03) and
   whether ε ± 2σ of the service day holds the truth. Seeds 70 000+ (no test or calibration
   used them). Rules: the packaged ``sample-vehicle``.
2. ``speed``: a 2-hour × 6-channel × 200 Hz CSV of a service day (the four simulated sensors
   and two more — the trailing bogie and axle box of a second simulation — mapped by a rule
   file extending ``sample-vehicle``) analysed to PDF + Excel + JSON by
   ``damper-report analyse`` in a fresh process: wall time (target ≤ 30 s) and peak memory
   (``VmHWM``, target ≤ 1 GB).
3. ``formats``: the same 2-hour data as MDF4, TDMS and Parquet (written from the recording
   the CSV reads back, so that the numbers are the same) give the same JSON as the CSV.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import replace
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
SRC = HERE.parent / "src"
STATES = (("zeta1", 0.6), ("zeta2", 0.5), ("zeta3", 0.7), ("zeta1", 0.9), ("zeta2", 0.8),
          ("zeta3", 0.4), ("zeta1", 0.4), ("zeta2", 0.7), ("zeta3", 0.5), ("zeta1", 0.75),
          ("zeta2", 0.6), ("zeta3", 0.85))
SEED = 70_000
SIX_CHANNELS = """extends: sample-vehicle.yaml
name: sample-vehicle-6ch
channels:
  bogie_trail:   {column: bogie_trail,   role: bogie,   required: true}
  axlebox_trail: {column: axlebox_trail, role: axlebox, required: true}
"""


def _case(args: tuple[str, float, int]) -> dict:
    from damper_report.analysis import analyse
    from damper_report.assessment.ruleset import load_rules
    from damper_report.simulate.service import simulate_service
    from damper_report.simulate.trip import simulate_trip, states_for
    from damper_report.simulate.vehiclefile import load_vehicle

    hypothesis, epsilon, seed = args
    vehicle, rules = load_vehicle(None), load_rules("sample-vehicle")
    states = states_for(hypothesis, epsilon)
    out = {"hypothesis": hypothesis, "epsilon": epsilon, "seed": seed}
    t0 = time.perf_counter()
    day = analyse(simulate_service(vehicle, states, minutes=120, fs_hz=100.0, seed=seed), rules)
    trip = analyse(simulate_trip(vehicle, states, speed_kmh=80.0, minutes=20, fs_hz=100.0,
                                 seed=seed + 1), rules)
    out["seconds"] = time.perf_counter() - t0
    used = [s for s in day.stretches if s.used]
    out["used_s"] = sum(s.duration_s for s in used)
    out["used"] = len(used)
    out["refused_excitation"] = sum(s.reason == "excitation" for s in day.stretches)
    out["notes"] = [n for n in day.identification.notes if "steady stretches" in n]
    for name, r in (("day", day), ("trip", trip)):
        a = r.assessment
        out[name] = {"epsilon": a.epsilon, "sigma": a.sigma, "selected": a.selected,
                     "reason": a.inconclusive_reason,
                     "holds": None if a.epsilon is None else
                     bool(a.epsilon_low <= epsilon <= a.epsilon_high)}
    return out


def accuracy(workers: int) -> list[dict]:
    cases = [(h, e, SEED + 10 * i) for i, (h, e) in enumerate(STATES)]
    with ProcessPoolExecutor(workers) as pool:
        rows = list(pool.map(_case, cases))
    print("| truth | seed | day: stretches used (s) | refused (no mode excited) | day ε ± 2σ | "
          "20-min trip ε ± 2σ | Δε | day holds the truth |")
    print("|---|---|---|---|---|---|---|---|")
    for r in rows:
        d, t = r["day"], r["trip"]
        text = lambda x: "—" if x["epsilon"] is None else \
            f"{x['epsilon']:.3f} ± {2 * x['sigma']:.3f} ({x['selected']})"
        delta = "—" if d["epsilon"] is None or t["epsilon"] is None else \
            f"{d['epsilon'] - t['epsilon']:+.3f}"
        print(f"| {r['hypothesis']} {r['epsilon']:g} | {r['seed']} | {r['used']} "
              f"({r['used_s']:.0f}) | {r['refused_excitation']} | {text(d)} | {text(t)} | "
              f"{delta} | {d['holds']} |")
        for x in (d, t):
            if x["reason"]:
                print(f"|  | | | | {x['reason']} | | | |")
    both = [r for r in rows if r["day"]["epsilon"] is not None and r["trip"]["epsilon"] is not None]
    deltas = sorted(abs(r["day"]["epsilon"] - r["trip"]["epsilon"]) for r in both)
    day = [r for r in rows if r["day"]["epsilon"] is not None]
    trip = [r for r in rows if r["trip"]["epsilon"] is not None]
    err = lambda rs, k: np.median([abs(r[k]["epsilon"] - r["epsilon"]) for r in rs])
    print(f"\nconclusive: day {len(day)}/{len(rows)}, trip {len(trip)}/{len(rows)}; |Δε| over "
          f"{len(both)} cases with both: median {np.median(deltas):.3f}, max {max(deltas):.3f}, "
          f"≤ 0.03 in {sum(d <= 0.03 for d in deltas)}; ε ± 2σ holds the truth: day "
          f"{sum(r['day']['holds'] for r in day)}/{len(day)}, trip "
          f"{sum(r['trip']['holds'] for r in trip)}/{len(trip)}; median |ε − truth|: day "
          f"{err(day, 'day'):.3f}, trip {err(trip, 'trip'):.3f}; right hypothesis: day "
          f"{sum(r['day']['selected'] == r['hypothesis'] for r in day)}/{len(day)}, trip "
          f"{sum(r['trip']['selected'] == r['hypothesis'] for r in trip)}/{len(trip)}")
    return rows


def _service_csv(folder: Path) -> Path:
    """The 2-hour × 6-channel × 200 Hz CSV (written once)."""
    path = folder / "service-2h-6ch-200hz.csv"
    if path.exists():
        return path
    from damper_report.recording import save_recording
    from damper_report.simulate.service import simulate_service
    from damper_report.simulate.trip import states_for
    from damper_report.simulate.vehiclefile import load_vehicle

    vehicle, states = load_vehicle(None), states_for("zeta1", 0.6)
    day = simulate_service(vehicle, states, minutes=120, fs_hz=200.0, seed=SEED + 500,
                           vehicle_id="MAN-A")
    other = simulate_service(vehicle, states, minutes=120, fs_hz=200.0, seed=SEED + 501)
    data = np.column_stack([day.data, other.data[:, 2:4]]).astype(np.float32)
    six = replace(day, channels=(*day.channels, "bogie_trail", "axlebox_trail"),
                  roles=(*day.roles, "bogie", "axlebox"), data=data)
    save_recording(six, path, digits=9)
    return path


_MEASURE = """
import runpy, sys, time
start = time.perf_counter()
sys.argv = ["damper-report", *sys.argv[1:]]
try:
    runpy.run_module("damper_report", run_name="__main__")
except SystemExit as exc:
    code = exc.code
line = next(l for l in open("/proc/self/status") if l.startswith("VmHWM"))
print(f"BENCH {time.perf_counter() - start:.2f} {int(line.split()[1]) / 1024:.0f} {code}",
      file=sys.stderr)
"""


def _command(args: list[str]) -> tuple[float, float, int]:
    env = {**os.environ, "PYTHONPATH": str(SRC)}
    proc = subprocess.run([sys.executable, "-c", _MEASURE, *args], capture_output=True,
                          text=True, env=env)
    line = next(l for l in proc.stderr.splitlines() if l.startswith("BENCH"))
    _, seconds, mb, code = line.split()
    return float(seconds), float(mb), int(code) if code != "None" else 0


def speed(folder: Path) -> None:
    t0 = time.perf_counter()
    path = _service_csv(folder)
    print(f"data: {path.name}, {path.stat().st_size / 1e6:.0f} MB (written in "
          f"{time.perf_counter() - t0:.0f} s)")
    rules = folder / "sample-vehicle-6ch.yaml"
    rules.write_text(SIX_CHANNELS, encoding="utf-8")
    with tempfile.TemporaryDirectory() as out:
        seconds, mb, code = _command(["analyse", str(path), "--rules", str(rules), "--out", out])
        d = json.loads((Path(out) / f"{path.stem}.json").read_text())
    a = d["assessment"]
    used = [s for s in d["stretches"] if s["used"]]
    print(f"damper-report analyse (fresh process, PDF + Excel + JSON): {seconds:.1f} s, peak "
          f"{mb:.0f} MB, exit {code}; {len(d['recording']['channels'])} channels, "
          f"{len(d['stretches'])} stretches, {len(used)} used "
          f"({sum(s['duration_s'] for s in used):.0f} s); ε = {a['epsilon']} ± "
          f"{None if a['sigma'] is None else round(2 * a['sigma'], 3)} ({a['selected']})")


def formats(folder: Path) -> None:
    from damper_report.recording import load_recording, save_recording

    path = _service_csv(folder)
    rules = folder / "sample-vehicle-6ch.yaml"
    rules.write_text(SIX_CHANNELS, encoding="utf-8")
    from damper_report.assessment.ruleset import load_rules

    recording = load_recording(path, load_rules(rules).load_settings())
    outputs = {}
    for suffix in (".csv", ".mf4", ".tdms", ".parquet"):
        target = path if suffix == ".csv" else path.with_suffix(suffix)
        if suffix != ".csv":
            t0 = time.perf_counter()
            save_recording(recording, target)
            written = time.perf_counter() - t0
        else:
            written = 0.0
        with tempfile.TemporaryDirectory() as out:
            seconds, mb, code = _command(["analyse", str(target), "--rules", str(rules),
                                          "--out", out, "--no-pdf", "--no-excel"])
            d = json.loads((Path(out) / f"{target.stem}.json").read_text())
        d["meta"].pop("source")
        outputs[suffix] = d
        same = "—" if suffix == ".csv" else ("same JSON as the CSV" if d == outputs[".csv"]
                                              else "DIFFERENT: " + ", ".join(
                                                  k for k in d if d[k] != outputs[".csv"][k]))
        print(f"| {suffix} | {target.stat().st_size / 1e6:.0f} MB | {written:.1f} s | "
              f"{seconds:.1f} s | {mb:.0f} MB | {same} |")


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("what", nargs="?", default="all",
                        choices=("accuracy", "speed", "formats", "all"))
    parser.add_argument("--folder", type=Path, default=Path("/tmp/damper-report-bench-service"))
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()
    args.folder.mkdir(parents=True, exist_ok=True)
    if args.what in ("accuracy", "all"):
        accuracy(args.workers)
    if args.what in ("speed", "all"):
        speed(args.folder)
    if args.what in ("formats", "all"):
        formats(args.folder)


if __name__ == "__main__":
    main()
