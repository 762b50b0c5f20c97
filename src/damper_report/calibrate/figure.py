"""The calibration report: the identified points and fitted models of every hypothesis, one
panel per mode × parameter, like the seed paper's Figures 5 and 6 (PDF, written atomically)."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np

from ..atomic import atomic_path
from .fitting import ModelFit
from .table import ModalTable

_LABELS = {"frequency": "Ω (Hz)", "damping": "ξ (%)", "ratio": "lead/trail amplitude"}
SOURCES = {"vehicle": "the virtual test of the vehicle model", "table": "a modal table",
           "recordings": "recordings of known damper states"}
"""What a calibration was made from (``provenance.source``), for the report's title."""
LOWEST = 0.0
"""Physical lower bound of every parameter (frequency, damping, amplitude ratio)."""
CAPTION = ("Points: identified runs. Solid line: a model the rules use; dashed: a fit left out "
           "(no significant trend, or |R| below calibration.min_r). Shaded band: the value a "
           "hypothesis expects instead of a left-out fit (mean ± tolerance), clipped at 0. "
           "'constant': the same value in every run, no information about ε, left out; 'not "
           "finite': the form overflows on the values, left out.")


def report_title(name: str, fits: Sequence[ModelFit], source: str) -> str:
    """The title by what is plotted: the modal parameters x against ε with the models, x(ε)
    for ``forward`` fits, ε(x) for the paper's forms; and what the calibration was made
    from."""
    forms = {f.form for f in fits if f.fit is not None}
    kinds = [kind for kind, present in (("x(ε)", "forward" in forms),
                                        ("ε(x)", bool(forms - {"forward"}))) if present]
    models = f", fitted models {' and '.join(kinds)}" if kinds else ""
    return (f"{name}: modal parameters x against damper state ε per hypothesis{models} — "
            f"from {SOURCES.get(source, source)}")


def band(value: float, tolerance: float) -> tuple[float, float]:
    """An expectation's shaded band, value ± tolerance, not below the physical bound."""
    return max(value - tolerance, LOWEST), value + tolerance


def write_report(table: ModalTable, fits: Sequence[ModelFit], path: Path, title: str) -> None:
    """A one-page PDF: identified value against ε (points) and the fitted model (solid when
    the rules use it, dashed when it is left out), with R in the legend; a shaded band for
    a left-out steady fit's expectation (``band``); the caption says so."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    modes = list(dict.fromkeys(m for m, _ in table.keys))
    parameters = [p for p in _LABELS if any(k[1] == p for k in table.keys)]
    fig, axes = plt.subplots(len(modes), len(parameters), squeeze=False,
                             figsize=(4.2 * len(parameters), 3.4 * len(modes) + 0.6))
    colours = dict(zip(table.hypotheses, plt.rcParams["axes.prop_cycle"].by_key()["color"]))
    for i, mode in enumerate(modes):
        for j, parameter in enumerate(parameters):
            ax = axes[i][j]
            for f in (f for f in fits if f.mode == mode and f.parameter == parameter):
                colour = colours[f.hypothesis]
                ax.plot(f.epsilon, f.x, "o", ms=3, color=colour, alpha=0.6)
                if f.expected is not None:
                    value, tolerance, _ = f.expected
                    ax.axhspan(*band(value, tolerance), color=colour, alpha=0.15,
                               label=f"{f.hypothesis} expects {value:.4g} ± {tolerance:.2g}")
                if f.constant:
                    ax.plot([], [], "o", ms=3, color=colour,
                            label=f"{f.hypothesis} constant {float(f.x[0]):.4g} (left out)")
                if f.fit is None and f.unfitted:
                    ax.plot([], [], "o", ms=3, color=colour,
                            label=f"{f.hypothesis} {', '.join(f.unfitted)} not finite (left out)")
                if f.fit is None or f.x.size == 0:
                    continue
                grid = np.linspace(f.x.min(), f.x.max(), 100)
                eps = np.array([f.fit.curve.evaluate(v) for v in grid])
                ax.plot(eps, grid, "-" if f.used else "--", color=colour,
                        label=f"{f.hypothesis} {f.form} R {f.r:.3f}" + ("" if f.used else " (left out)"))
            ax.set_title(f"{mode} {parameter}", fontsize=9)
            ax.set_xlabel("damper state ε", fontsize=8)
            ax.set_ylabel(_LABELS[parameter], fontsize=8)
            ax.set_xlim(0, 1.1)
            ax.tick_params(labelsize=7)
            ax.grid(alpha=0.3)
            if ax.get_legend_handles_labels()[0]:
                ax.legend(fontsize=6)
    fig.suptitle(title, fontsize=10)
    fig.text(0.5, 0.005, CAPTION, ha="center", va="bottom", fontsize=7, wrap=True)
    fig.tight_layout(rect=(0, 0.03, 1, 1))
    with atomic_path(path) as tmp:
        fig.savefig(tmp, format="pdf", metadata={"CreationDate": None, "ModDate": None})
    plt.close(fig)
