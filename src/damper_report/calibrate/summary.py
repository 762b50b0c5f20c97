"""A calibration as text for people and as JSON for machines (CLI output)."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from .fitting import ModelFit
from .rulefile import expectation_entry

MIN_STATES = 4
"""A model kept from fewer distinct damper states is warned about: its curve is hardly
constrained (three points fit a quadratic exactly)."""


def fit_warnings(fits: Sequence[ModelFit], hypotheses: Sequence[str]) -> list[str]:
    """What makes the new rules weak: a parameter left out because it is the same in every
    run of a hypothesis (no information about ε) or because no candidate form could be
    fitted to it without overflowing, a hypothesis left with fewer than two
    models (its ε rests on one parameter, or none), a model kept from fewer than
    ``MIN_STATES`` states."""
    out = []
    for f in fits:
        if f.constant:
            others = sorted({g.hypothesis for g in fits if (g.mode, g.parameter) == (f.mode, f.parameter)
                             and not g.constant and g.x.size >= 2})
            also = (f" (and of {', '.join(others)}: hypotheses compare on the same parameters)"
                    if others else "")
            out.append(f"{f.hypothesis} {f.mode} {f.parameter} is {float(f.x[0]):.6g} in every "
                       f"run: a value that does not change with ε carries no information about "
                       f"it, so it is left out of the rules{also}")
    for f in fits:
        if f.fit is None and f.unfitted:
            out.append(f"{f.hypothesis} {f.mode} {f.parameter}: {', '.join(f.unfitted)} "
                       f"cannot be fitted to its values ({float(f.x.min()):.7g} to "
                       f"{float(f.x.max()):.7g}; the fit overflows), so it is left out as a "
                       f"model; give another --form")
    for name in hypotheses:
        kept = [f"{f.mode} {f.parameter}" for f in fits if f.hypothesis == name and f.used]
        if len(kept) < 2:
            what = f"a single model ({kept[0]})" if kept else "no model"
            out.append(f"{name} keeps {what}: its ε rests on {'one parameter' if kept else 'nothing'}"
                       " and the likelihood can hardly tell it from the other hypotheses; give "
                       "more states or runs, or recordings with both car-body sensors (the "
                       "front/rear amplitude ratio)")
    for f in fits:
        states = np.unique(np.round(f.epsilon, 9)).size
        if f.used and states < MIN_STATES:
            out.append(f"{f.hypothesis} {f.mode} {f.parameter}: kept from {states} damper "
                       f"states only; give at least {MIN_STATES} (--epsilons)")
    return out


def fits_text(fits: tuple[ModelFit, ...], min_r: float) -> str:
    """One line per fit: hypothesis, mode, parameter, form, R, runs, r.m.s. ε error of the
    single runs, the scatter beyond the runs' σ (x units), used or why not (and the
    expectation written instead)."""
    rows = [("hypothesis", "mode", "parameter", "form", "R", "n", "rms ε", "scatter", "")]
    rows += [(f.hypothesis, f.mode, f.parameter, f.form or "-",
              "-" if f.r is None else f"{f.r:.4f}", str(f.n),
              "-" if f.rms_epsilon is None else f"{f.rms_epsilon:.3f}",
              "-" if f.scatter is None else f"{f.scatter:.3g}",
              "used" if f.used else f.note)
             for f in fits]
    widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
    lines = ["  ".join(c.ljust(w) for c, w in zip(row, widths)).rstrip() for row in rows]
    used = sum(f.used for f in fits)
    expected = sum(f.expected is not None for f in fits)
    forward = any(f.form == "forward" for f in fits)
    rule = "a significant trend with ε" if forward else f"|R| ≥ {min_r:g}"
    return "\n".join([*lines, f"{used} of {len(fits)} models kept ({rule}), "
                              f"{expected} left-out ones expected"])


def fits_dict(fits: tuple[ModelFit, ...]) -> list[dict]:
    """Per fit; ``expect`` is {value, tolerance} (Hz, %, ratio, as written in the rules) for a
    left-out steady fit."""
    return [{"hypothesis": f.hypothesis, "mode": f.mode, "parameter": f.parameter,
             "form": f.form, "r": f.r, "n": f.n,
             "rms_epsilon": f.rms_epsilon, "scatter": f.scatter, "id_sigma": f.id_sigma,
             "used": f.used, "note": f.note,
             "expect": _expect(f)} for f in fits]


def _expect(fit: ModelFit) -> dict | None:
    entry = expectation_entry(fit)
    return None if entry is None else {"value": entry.value, "tolerance": entry.tolerance}
