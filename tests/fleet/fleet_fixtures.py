"""The simulated fleet and rules fitted to the simulator, shared by the fleet tests."""

from __future__ import annotations

from datetime import date, timedelta
from pathlib import Path

import numpy as np
import yaml

from damper_report.assessment.ruleset import packaged_rules_dir
from damper_report.fleet import TripRow
from damper_report.simulate.trip import states_for
from damper_report.simulate.vehicle import eigen_modes, find_mode
from damper_report.simulate.vehiclefile import load_vehicle

VEHICLE = "T-9"
DAYS = ("2026-09-08", "2026-09-22", "2026-10-06", "2026-10-20", "2026-11-03", "2026-11-17")
DEGRADING_PER_DAY = 0.2 / 30
"""Car 02 loses 0.2 of ε per 30 days from 1.0 on 2026-09-08: the truth crosses 0.6 on
2026-11-07."""
# car → [(trip date-time, ε of all four dampers)]
TRIPS = {
    "01": [(f"{day}T08:00:00", 1.0) for day in DAYS],
    "02": [(f"{day}T09:00:00", 1.0 - DEGRADING_PER_DAY * 14 * i) for i, day in enumerate(DAYS)],
    "03": [("2026-11-04T08:00:00", 1.0), ("2026-11-18T08:00:00", 1.0)],
}
CORRUPT = "02/2026-11-10_broken.csv"
SHORT = "03/2026-11-20_short.csv"


SCATTER_HZ = 0.003
"""Scatter of the identified frequencies about the eigenfrequencies beyond a trip's own σ
(its identification bias, the order of benchmarks/README.md's tables)."""


def simulator_rules(path: Path, k: float = 2.0) -> Path:
    """The default rules with one hypothesis (all four dampers) whose bounce and pitch
    frequency models are straight lines fitted to the simulator's eigenfrequencies, judged by
    likelihood, and stability tolerances loose enough for 3-minute trips."""
    vehicle = load_vehicle(None)
    eps = np.linspace(0.3, 1.0, 8)
    models = []
    for mode in ("bounce", "pitch"):
        f = [find_mode(eigen_modes(vehicle, states_for("zeta1", e)), mode).frequency_hz
             for e in eps]
        a, b = np.polyfit(f, eps, 1)
        models.append({"mode": mode, "parameter": "frequency", "form": "linear",
                       "a": float(a), "b": float(b), "scatter": SCATTER_HZ})
    doc = yaml.safe_load((packaged_rules_dir() / "default.yaml").read_text(encoding="utf-8"))
    doc["name"] = "simulator"
    doc["identification"]["min_stable_poles"] = 3
    doc["identification"]["stability"].update(frequency_pct=2, damping_pct=10)
    doc["decision"].update(k=k, method="likelihood")
    doc["hypotheses"] = {"zeta1": {"description": "all four dampers", "dampers": [1, 2, 3, 4],
                                   "models": models}}
    path.write_text(yaml.safe_dump(doc, sort_keys=False, allow_unicode=True), encoding="utf-8")
    return path


START = date(2026, 1, 5)
"""Day 0 of the hand-made rows of ``row``."""


def row(car: str, day: int, eps: float | None, sigma: float = 0.05, *, status: str = "ok",
        action: str = "keep_in_service", severity: str = "ok", vehicle: str = "V") -> TripRow:
    """A store row of car ``car``, ``day`` days after START (failed rows have no date)."""
    when = START + timedelta(days=day)
    failed = status == "failed"
    return TripRow(
        path=f"/fleet/{car}/{day}.csv", content_sha256="c", rules_sha256="r", vehicle=vehicle,
        car=car, notes=None, datetime=None if failed else f"{when}T08:00:00",
        month=None if failed else f"{when:%Y-%m}", status=status,
        reason="bad file" if failed else None, epsilon=eps,
        epsilon_low=None if eps is None else eps - 2 * sigma,
        epsilon_high=None if eps is None else eps + 2 * sigma,
        sigma=None if eps is None else sigma, hypothesis=None if eps is None else "zeta1",
        action=None if failed else action, severity=None if failed else severity,
        trip_json=None)
