"""Figures of the trip report, as vector ``charts``: the stabilisation diagram and the channel
spectra."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from ..oma.values import Identification
from .charts import Axis, Chart, Panel, Points, Rule, Span
from .template import Template

CODES = ("s", "v", "d", "f", "o")
MARKERS = {"s": "circle", "v": "triangle", "d": "square", "f": "diamond", "o": "dot"}
_SIZES = {"s": 4.6, "v": 4.4, "d": 3.8, "f": 3.4, "o": 3.0}
"""Marker diameter of each stability code (pt): the most stable the largest."""
CHANNEL_COLOURS = ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2",
                   "#7f7f7f", "#bcbd22", "#17becf")
BAND_OPACITY = 0.35


def decades(values: np.ndarray) -> tuple[float, float]:
    """The whole decades around the positive ``values`` (a log axis' range)."""
    positive = values[values > 0]
    if positive.size == 0:
        return 0.1, 1.0
    low, high = math.floor(math.log10(positive.min())), math.ceil(math.log10(positive.max()))
    return 10.0 ** low, 10.0 ** max(high, low + 1)


def _bands(identification: Identification, template: Template) -> list[Span]:
    return [Span(t.low_hz, t.high_hz, template.colours.band, BAND_OPACITY,
                 template.texts.band if i == 0 else None)
            for i, t in enumerate(identification.settings.targets)]


def stabilisation_figure(identification: Identification, template: Template) -> Chart:
    """Model order against frequency, one marker per stability code, the background spectrum
    on a log axis at the right, the mode bands shaded and the picked modes marked (named
    above the plot)."""
    colours, texts = template.colours, template.texts
    diagram = identification.diagram
    low, high = identification.settings.band_hz
    items: list = _bands(identification, template)
    sel = (diagram.spectrum_hz >= low) & (diagram.spectrum_hz <= high) & (diagram.spectrum > 0)
    right = None
    if sel.any():
        right = Axis(*decades(diagram.spectrum[sel]), label=texts.spectrum_axis, log=True,
                     colour=colours.spectrum)
        items.append(Points(diagram.spectrum_hz[sel], diagram.spectrum[sel], colours.spectrum,
                            marker=None, line=1.0, right=True))
    for c in CODES:
        poles = [p for p in diagram.poles if p.code == c]
        items.append(Points([p.frequency_hz for p in poles], [p.order for p in poles],
                            getattr(colours.codes, c), MARKERS[c], _SIZES[c],
                            label=f"{c}: {getattr(texts.codes, c)} ({len(poles)})"))
    items += [Rule(m.frequency_hz, colours.primary, vertical=True,
                   note=f"{template.mode_name(m.name)}\n{template.number(m.frequency_hz, '.3f')} Hz")
              for m in identification.modes if m.name is not None]
    top = max(diagram.orders) + 2 if diagram.orders else 10
    panel = Panel(Axis(low, high, f"{texts.frequency} (Hz)"), Axis(0, top, texts.model_order),
                  tuple(items), right=right)
    return Chart((panel,), height=200, font_size=template.font_size - 1.5, text=colours.text)


def spectra_figure(frequency_hz: np.ndarray, psd: np.ndarray, channels: Sequence[str],
                   identification: Identification, template: Template) -> Chart:
    """Auto-spectra of every channel ((m/s²)²/Hz) on log-log axes, the mode bands shaded, the
    channels named in a legend under the plot."""
    keep = frequency_hz > 0
    f = frequency_hz[keep]
    items: list = _bands(identification, template)
    items += [Points(f, psd[keep, j], CHANNEL_COLOURS[j % len(CHANNEL_COLOURS)], marker=None,
                     line=0.8, label=name) for j, name in enumerate(channels)]
    panel = Panel(Axis(float(f[0]), float(f[-1]), f"{template.texts.frequency} (Hz)", log=True),
                  Axis(*decades(psd[keep]), template.texts.psd_axis, log=True), tuple(items))
    return Chart((panel,), height=165, font_size=template.font_size - 1.5,
                 text=template.colours.text, legend_columns=5)
