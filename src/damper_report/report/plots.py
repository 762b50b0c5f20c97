"""Figures of the trip report (matplotlib, Agg, no pyplot state): the stabilisation diagram and
the channel spectra, and their rendering to PNG for the PDF."""

from __future__ import annotations

import io
from collections.abc import Sequence

import numpy as np
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from ..oma.values import Identification
from .template import Template

WIDTH_IN = 6.7
"""Figure width: the text width of an A4 or letter page with 2 cm margins (in)."""
DPI = 220
"""Raster resolution of the figures in the PDF (dots per inch): crisp in print."""

CODES = ("s", "v", "d", "f", "o")
_MARKERS = {"s": "o", "v": "^", "d": "s", "f": "D", "o": "."}
_SIZES = {"s": 22, "v": 18, "d": 16, "f": 12, "o": 10}


def _figure(height_in: float) -> Figure:
    fig = Figure(figsize=(WIDTH_IN, height_in), layout="constrained", facecolor="white")
    FigureCanvasAgg(fig)
    return fig


def _shade_bands(ax: Axes, identification: Identification, template: Template) -> None:
    for i, target in enumerate(identification.settings.targets):
        ax.axvspan(
            target.low_hz, target.high_hz, color=template.colours.band, alpha=0.35, lw=0,
            label=template.texts.band if i == 0 else None, zorder=0,
        )


def stabilisation_figure(identification: Identification, template: Template) -> Figure:
    """Model order against frequency, one marker per stability code, the background spectrum
    on a log axis at the right, the mode bands shaded and the picked modes marked."""
    colours, texts = template.colours, template.texts
    diagram = identification.diagram
    fig = _figure(3.9)
    ax = fig.add_subplot()
    low, high = identification.settings.band_hz
    _shade_bands(ax, identification, template)
    freq = np.array([p.frequency_hz for p in diagram.poles])
    order = np.array([p.order for p in diagram.poles])
    code = np.array([p.code for p in diagram.poles])
    for c in CODES:
        sel = code == c
        ax.scatter(
            freq[sel], order[sel], s=_SIZES[c], marker=_MARKERS[c], color=getattr(colours.codes, c),
            label=f"{c}: {getattr(texts.codes, c)} ({int(sel.sum())})", zorder=3, linewidths=0,
        )
    for mode in identification.modes:
        if mode.name is None:
            continue
        ax.axvline(mode.frequency_hz, color=colours.primary, lw=1.0, ls="--", zorder=2)
        ax.annotate(
            f"{template.mode_name(mode.name)}\n{mode.frequency_hz:.3f} Hz",
            xy=(mode.frequency_hz, 1.0), xycoords=("data", "axes fraction"), xytext=(3, -3),
            textcoords="offset points", va="top", ha="left", fontsize=7, color=colours.primary,
        )
    ax.set_xlim(low, high)
    if diagram.orders:
        ax.set_ylim(0, max(diagram.orders) + 2)
    ax.set_xlabel(f"{texts.frequency} (Hz)")
    ax.set_ylabel(texts.model_order)
    ax.grid(True, lw=0.3, alpha=0.5)
    sel = (diagram.spectrum_hz >= low) & (diagram.spectrum_hz <= high) & (diagram.spectrum > 0)
    if sel.any():
        right = ax.twinx()
        right.semilogy(diagram.spectrum_hz[sel], diagram.spectrum[sel], color=colours.spectrum, lw=1.0)
        right.set_ylabel(texts.spectrum_axis, color=colours.spectrum)
        right.tick_params(axis="y", colors=colours.spectrum, labelsize=7)
        ax.set_zorder(right.get_zorder() + 1)
        ax.patch.set_visible(False)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=3, fontsize=7, frameon=False)
    return fig


def spectra_figure(
    frequency_hz: np.ndarray,
    psd: np.ndarray,
    channels: Sequence[str],
    identification: Identification,
    template: Template,
) -> Figure:
    """Auto-spectra of every channel ((m/s²)²/Hz) on log-log axes, the mode bands shaded."""
    fig = _figure(3.0)
    ax = fig.add_subplot()
    _shade_bands(ax, identification, template)
    keep = frequency_hz > 0
    for j, name in enumerate(channels):
        ax.loglog(frequency_hz[keep], psd[keep, j], lw=0.9, label=name)
    ax.set_xlim(float(frequency_hz[keep][0]), float(frequency_hz[-1]))
    ax.set_xlabel(f"{template.texts.frequency} (Hz)")
    ax.set_ylabel(template.texts.psd_axis)
    ax.grid(True, which="major", lw=0.3, alpha=0.5)
    ax.legend(fontsize=7, loc="upper right")
    return fig


def png(fig: Figure, dpi: int = DPI) -> bytes:
    """The figure as PNG bytes at ``dpi``."""
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=dpi)
    return buffer.getvalue()
