"""The fleet month as a few lines for a terminal."""

from __future__ import annotations

from .trends import FleetMonth


def _number(value: float | None, spec: str = ".2f") -> str:
    return "n/a" if value is None else format(value, spec)


def fleet_text(month: FleetMonth) -> str:
    """Summary, ranking (worst first) with prognosis, and the failed trips of ``month``."""
    s = month.summary
    states = ", ".join(f"{n} {sev}" for sev, n in s.cars_by_severity) or "none"
    lines = [f"Fleet {month.month}: {s.cars} cars ({states}); {s.trips} trips analysed, "
             f"{s.inconclusive} inconclusive, {s.failed} could not be analysed"]
    trends = {(t.vehicle, t.car): t for t in month.trends}
    for rank in month.ranking:
        delta = ("new" if rank.previous_month is None else
                 f"{_number(rank.delta_epsilon, '+.2f')} since {rank.previous_month}")
        trend = trends[(rank.vehicle, rank.car)].prognosis.message
        name = " ".join(part for part in (rank.vehicle, rank.car) if part)
        lines.append(f"  {name}: ε {_number(rank.epsilon)} ({_number(rank.epsilon_low)}-"
                     f"{_number(rank.epsilon_high)}) {rank.hypothesis or '-'} "
                     f"{rank.action or '-'} [{delta}]; {trend}")
    lines += [f"  failed: {f.reason}" for f in month.failures]
    lines += [f"  undated {path}: in no month" for path in month.undated]
    return "\n".join(lines)
