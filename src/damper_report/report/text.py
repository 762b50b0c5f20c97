"""Plain-text summaries for the terminal: the readable side of every command's ``--json``
(trips, identification, assessment, validation, the fleet month)."""

from __future__ import annotations

from typing import TYPE_CHECKING

from ..oma.serialize import shape_names
from ..oma.stabilisation import normalise_shape
from .template import Template, load_template
from .words import cell_text, dampers_text, parameter_rows, summary_rows, value_text

if TYPE_CHECKING:  # for annotations only: the fleet's summary loads no analysis
    from ..analysis import TripResult
    from ..assessment.hypotheses import Assessment
    from ..assessment.validation import EmaRow
    from ..fleet.trends import FleetMonth
    from ..oma.values import Identification
    from ..recording import Recording


def _table(header: list[str], rows: list[list[str]]) -> str:
    widths = [max(len(h), *(len(r[i]) for r in rows)) if rows else len(h)
              for i, h in enumerate(header)]
    lines = ["  ".join(h.ljust(w) for h, w in zip(header, widths)),
             "  ".join("-" * w for w in widths)]
    lines += ["  ".join(c.rjust(w) if i else c.ljust(w) for i, (c, w) in
                        enumerate(zip(r, widths))) for r in rows]
    return "\n".join(lines)


def _estimate(length_s: float | None) -> str:
    return "" if length_s is None else f" (estimated over {length_s:g} s)"


def _oma_settings_lines(ident: Identification) -> list[str]:
    """The band, the fits (one line per sub-band of a split band) and the notes."""
    s = ident.settings
    head = f"OMA-LSCE ({s.irf_method}) in {s.band_hz[0]:g}-{s.band_hz[1]:g} Hz"
    if s.sub_bands is None:
        lines = [f"{head} at {ident.fs_hz:.4g} Hz, IRF {s.irf_length_s:g} s from "
                 f"{s.irf_start_s:g} s{_estimate(s.estimate_length_s)}, orders "
                 f"{s.order_min}-{s.order_max}"]
    else:
        lines = [f"{head} in {len(s.sub_bands)} overlapping sub-bands:"]
        lines += [f"  fit {b.band_hz[0]:.3g}-{b.band_hz[1]:.3g} Hz, modes kept in "
                  f"{b.core_hz[0]:.3g}-{b.core_hz[1]:.3g} Hz: IRF {b.irf_length_s:g} s"
                  f"{_estimate(b.estimate_length_s)}, orders {s.order_min}-{b.order_max}"
                  for b in s.sub_bands]
    return lines + [f"note: {n}" for n in ident.notes]


def _labels(modes) -> list[str]:
    """Each mode's name, or its number among the unnamed ones (1, 2, … by frequency); ``*``
    marks a mode the partner search found."""
    numbers = iter(range(1, len(modes) + 1))
    return [(m.name or str(next(numbers))) + ("*" if m.beside_hz is not None else "")
            for m in modes]


def _partner_lines(modes, labels: list[str]) -> list[str]:
    """What ``*`` means, for each mode the partner search found."""
    by_hz = {m.frequency_hz: label for m, label in zip(modes, labels)}
    lines = []
    for m, label in zip(modes, labels):
        if m.beside_hz is not None:
            other = by_hz.get(m.beside_hz, f"{m.beside_hz:.4f} Hz")
            lines.append(f"{label} found with the shape of mode {other} projected out: no "
                         f"column of its own in the diagram; its shape is the part orthogonal "
                         f"to that of mode {other}")
    return ["", *lines] if lines else []


def _shape_cell(phi: complex) -> str:
    """A normalised shape entry as a signed magnitude: + within ±90° of the largest entry's
    phase, − beyond."""
    return f"{abs(phi) if phi.real >= 0 else -abs(phi):+.2f}"


def _shape_table(modes, labels: list[str], names: list[str]) -> list[str]:
    """The mode shapes, one row per mode, one column per channel (max |φ| = 1)."""
    rows = [[label, *(_shape_cell(c) for c in normalise_shape(m.shape))]
            for m, label in zip(modes, labels)]
    return ["", "mode shapes (max |φ| = 1; − = opposite phase to the largest entry):",
            _table(["mode", *names], rows)]


def identification_text(ident: Identification, recording: Recording | None = None) -> str:
    """The settings used, every mode found in the band (the named ones first, the others
    numbered by frequency) and the named ones not found; when no mode was found, why. In
    general use (no mode named, more than one channel) the mode shapes follow, with the
    channel names of ``recording``."""
    head = []
    if recording is not None:
        head.append(f"{recording.meta.source or 'recording'}: {len(recording.channels)} channels "
                    f"({', '.join(recording.channels)}), {recording.duration_s:.0f} s at "
                    f"{recording.fs_hz:g} Hz")
        head += [f"note: {n}" for n in recording.notes]
    head += _oma_settings_lines(ident)
    modes = sorted(ident.modes, key=lambda m: (m.name is None, m.frequency_hz))
    labels = _labels(modes)
    rows = [[label, f"{m.frequency_hz:.4f}", f"±{m.frequency_spread_hz:.4f}",
             f"{100 * m.damping_ratio:.2f}", f"±{100 * m.damping_spread:.2f}", str(m.n_poles),
             f"{min(m.orders)}-{max(m.orders)}"] for m, label in zip(modes, labels)]
    body = [_table(["mode", "frequency Hz", "spread", "damping %", "spread", "poles", "orders"],
                   rows) if rows else f"no stable mode in the band: {ident.no_mode_reason}"]
    if modes and not ident.settings.targets and modes[0].shape.size > 1:
        names = shape_names(ident, None if recording is None else list(recording.channels))
        body += _shape_table(modes, labels, names)
    body += _partner_lines(modes, labels)
    missing = [f"not identified: {m.name} ({m.low_hz:g}-{m.high_hz:g} Hz): {m.reason}"
               for m in ident.missing]
    return "\n".join([*head, "", *body, *missing])


def _fmt(value: float | None, spec: str = ".2f") -> str:
    return "n/a" if value is None else format(value, spec)


def assessment_text(a: Assessment, t: Template | None = None) -> str:
    """The hypothesis table laid out like the paper's Table 4 (values ± the trip's σ; under
    the likelihood method the fit's ε, σ, χ²/ν and probabilities, under the paper's the mean,
    σ and expectation checks), the verdict and the actions."""
    t = t or load_template(None)
    names = [h.name for h in a.hypotheses]
    params = parameter_rows(a)
    rows = [[f"{p.mode} {p.parameter} ({p.unit or '-'})", value_text(p, t),
             *[cell_text(c, t) for c in p.cells]] for p in params]
    rows += [[label, "", *cells] for label, cells in summary_rows(a, t)]
    lines = [_table(["mode parameter", "value", *names], rows)] if names else []
    if any(e.out_of_range for h in a.hypotheses for e in h.estimates):
        lines.append("* outside [0, 1]")
    lines.append("")
    if a.inconclusive_reason is not None:
        lines.append(f"INCONCLUSIVE: {a.inconclusive_reason}")
    else:
        chosen = a.hypothesis(a.selected)
        what = ("no worn dampers" if a.state == "not_worn" else
                f"hypothesis {a.selected} ({chosen.description})")
        if a.state == "worn" and a.dampers != chosen.dampers:
            what += f", dampers named {dampers_text(a.dampers)}"
        lines.append(f"{what}: ε = {a.epsilon:.2f} ε10 ± {a.k * a.sigma:.2f} "
                     f"({a.epsilon_low:.2f}-{a.epsilon_high:.2f}, "
                     f"{100 * a.confidence:.2f} % confidence; method {a.method})")
    lines += [f"[{act.severity}] {act.action}: {act.message}" for act in a.actions]
    lines += [f"warning: {w}" for w in a.warnings]
    return "\n".join(lines)


def validation_text(rows: tuple[EmaRow, ...]) -> str:
    """The paper's Table 3: EMA against the rules extrapolated to ε = 0."""
    modes = [r.mode for r in rows]
    return _table(["", *modes], [
        ["EMA (Hz)", *[f"{r.ema_hz:.2f}" for r in rows]],
        ["OMA at ε = 0 (Hz)", *[f"{r.oma_hz:.2f}" for r in rows]],
        ["error (%)", *[f"{r.error_pct:.2f}" for r in rows]],
    ])


def trip_text(result: TripResult) -> str:
    """One trip: what it is, the modes, the verdict, the comfort checks."""
    m = result.meta
    what = ", ".join(f"{k} {v}" for k, v in (("vehicle", m.vehicle), ("car", m.car),
                                             ("date", m.datetime), ("load", m.load))
                     if v) or "no trip metadata"
    speed = f", {m.speed_kmh:g} km/h" if m.speed_kmh is not None else ""
    lines = [f"== {m.source or 'trip'}: {what}{speed}; {result.duration_s:.0f} s at "
             f"{result.fs_hz:g} Hz; rules {result.rules_name} ({result.rules_sha256[:12]})"]
    ident = result.identification
    modes = ", ".join(f"{md.name} {md.frequency_hz:.3f} Hz {100 * md.damping_ratio:.2f} %"
                      for md in ident.modes if md.name) or "no named mode"
    lines += stretches_lines(result)
    lines.append(f"modes: {modes}")
    lines += [f"not identified: {md.name} ({md.low_hz:g}-{md.high_hz:g} Hz): {md.reason}"
              for md in ident.missing]
    lines.append(assessment_text(result.assessment))
    if result.comfort is not None:
        lines += [f"comfort {c.name}: {c.value:.3g} {c.unit} {c.grade} ({c.standard})"
                  for c in result.comfort.checks]
    lines += [f"warning: {w}" for w in result.warnings]
    return "\n".join(lines)


def stretches_lines(result: TripResult) -> list[str]:
    """How much of a recording with a speed channel was used (none without one)."""
    if result.speed_profile is None:
        return []
    used = [s for s in result.stretches if s.used]
    refused = [s for s in result.stretches if s.reason == "excitation"]
    partly = [s for s in used if s.weak]
    speeds = f" at {min(s.min_speed_kmh for s in used):.0f}–" \
             f"{max(s.max_speed_kmh for s in used):.0f} km/h" if used else ""
    return [f"stretches: {len(used)} steady used ({sum(s.duration_s for s in used):.0f} s of "
            f"{result.duration_s:.0f} s){speeds}, {len(partly)} of them not for every mode; "
            f"{len(refused)} refused for their speed (no mode excited there)"]


def fleet_text(month: FleetMonth) -> str:
    """Summary, ranking (worst first) with prognosis, and the failed trips of ``month``."""
    s = month.summary
    states = ", ".join(f"{n} {sev}" for sev, n in s.cars_by_severity) or "none"
    lines = [f"Fleet {month.month}: {s.cars} cars ({states}); {s.trips} trips of the month "
             f"analysed ({s.inconclusive} inconclusive), {s.failed} could not be analysed"]
    trends = {(t.vehicle, t.car): t for t in month.trends}
    for rank in month.ranking:
        delta = ("new" if rank.previous_month is None else
                 f"{_fmt(rank.delta_epsilon, '+.2f')} since {rank.previous_month}")
        trend = trends[(rank.vehicle, rank.car)].prognosis.message
        name = " ".join(part for part in (rank.vehicle, rank.car) if part)
        worn = (f"uncertain ({'/'.join(rank.plausible)})" if rank.plausible else
                "no worn dampers" if rank.state == "not_worn" else rank.hypothesis or "-")
        lines.append(f"  {name}: ε {_fmt(rank.epsilon)} ({_fmt(rank.epsilon_low)}-"
                     f"{_fmt(rank.epsilon_high)}) {worn} "
                     f"{rank.action or '-'} [{delta}]; {trend}")
    lines += [f"  failed: {f.reason if f.path in f.reason else f'{f.path}: {f.reason}'}"
              for f in month.failures]
    lines += [f"  undated {path}: in no month" for path in month.undated]
    return "\n".join(lines)
