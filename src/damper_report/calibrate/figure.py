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


def write_report(table: ModalTable, fits: Sequence[ModelFit], path: Path, title: str) -> None:
    """A one-page PDF: identified value against ε (points) and the fitted ε(x) (solid when
    the rules use it, dashed when it is left out), with R in the legend; a shaded band for
    a left-out steady fit's expectation (value ± tolerance)."""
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
                    ax.axhspan(value - tolerance, value + tolerance, color=colour, alpha=0.15,
                               label=f"{f.hypothesis} expects {value:.4g} ± {tolerance:.2g}")
                if f.fit is None or f.x.size == 0:
                    continue
                grid = np.linspace(f.x.min(), f.x.max(), 100)
                eps = np.array([f.fit.curve.evaluate(v) for v in grid])
                ax.plot(eps, grid, "-" if f.used else "--", color=colour,
                        label=f"{f.hypothesis} {f.form} R {f.r:.3f}")
            ax.set_title(f"{mode} {parameter}", fontsize=9)
            ax.set_xlabel("damper state ε", fontsize=8)
            ax.set_ylabel(_LABELS[parameter], fontsize=8)
            ax.set_xlim(0, 1.1)
            ax.tick_params(labelsize=7)
            ax.grid(alpha=0.3)
            if ax.get_legend_handles_labels()[0]:
                ax.legend(fontsize=6)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    with atomic_path(path) as tmp:
        fig.savefig(tmp, format="pdf", metadata={"CreationDate": None, "ModDate": None})
    plt.close(fig)
