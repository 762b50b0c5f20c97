"""The stabilisation diagram shows every pole under its code, the picked modes and the bands."""

from __future__ import annotations

import numpy as np

from damper_report.oma.values import Diagram, Identification, Mode, ModeTarget, OmaSettings, Pole
from damper_report.report.plots import png, stabilisation_figure
from damper_report.report.template import load_template


def _identification() -> Identification:
    shape = np.ones(2, dtype=complex)
    codes = ["s", "s", "v", "d", "f", "o", "o"]
    poles = tuple(Pole(4 + 2 * i, 1.5 + 0.01 * i, 0.03, shape, c) for i, c in enumerate(codes))
    mode = Mode("bounce", 1.53, 0.029, 0.002, 0.001, shape, poles[:2])
    f = np.linspace(0.5, 3.0, 50)
    diagram = Diagram(poles, tuple(range(4, 18, 2)), f, 1.0 / (1.0 + (f - 1.53) ** 2))
    settings = OmaSettings(targets=(ModeTarget("bounce", 1.3, 1.8), ModeTarget("pitch", 1.9, 2.5)))
    return Identification((mode,), (), diagram, settings, 12.5)


def test_every_pole_is_drawn_under_its_code():
    fig = stabilisation_figure(_identification(), load_template())
    ax = fig.axes[0]
    counts = {c.get_label()[0]: len(c.get_offsets()) for c in ax.collections}
    assert counts == {"s": 2, "v": 1, "d": 1, "f": 1, "o": 2}
    lines = [line.get_xdata()[0] for line in ax.get_lines()]
    assert lines == [1.53]
    assert "bounce φ2\n1.530 Hz" in [t.get_text() for t in ax.texts]
    assert len(ax.patches) == 2  # the two mode bands
    assert fig.axes[1].get_yscale() == "log"


def test_png_is_at_least_200_dpi():
    fig = stabilisation_figure(_identification(), load_template())
    data = png(fig)
    width = int.from_bytes(data[16:20], "big")
    assert width >= 200 * fig.get_size_inches()[0]
