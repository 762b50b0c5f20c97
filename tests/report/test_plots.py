"""The stabilisation diagram shows every pole under its code, the picked modes and the bands;
charts are drawn as vector shapes, their labels outside the plotting box."""

from __future__ import annotations

import numpy as np

from damper_report.oma.values import Diagram, Identification, Mode, ModeTarget, OmaSettings, Pole
from damper_report.report import charts
from damper_report.report.plots import stabilisation_figure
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
    chart = stabilisation_figure(_identification(), load_template())
    (panel,) = chart.panels
    points = [i for i in panel.items if isinstance(i, charts.Points) and i.marker]
    assert {p.label.split(":")[0]: len(p.x) for p in points} == {"s": 2, "v": 1, "d": 1, "f": 1, "o": 2}
    rules = [i for i in panel.items if isinstance(i, charts.Rule)]
    assert [(r.at, r.note) for r in rules] == [(1.53, "bounce φ2\n1.530 Hz")]
    assert len([i for i in panel.items if isinstance(i, charts.Span)]) == 2  # the two mode bands
    assert panel.right is not None and panel.right.log


def test_the_chart_is_vector_shapes_with_the_legend_below_the_box():
    drawing = charts.draw(stabilisation_figure(_identification(), load_template()), 480,
                          lambda v, d: f"{v:.{d}f}")
    shapes = list(drawing.getContents())
    panel = shapes[0]
    frame = [s for s in panel.contents if type(s).__name__ == "Rect" and s.fillColor is None]
    assert len(frame) == 1
    legend_texts = [s for s in shapes[1:] if type(s).__name__ == "String"]
    assert {s.text.split(":")[0] for s in legend_texts} >= {"s", "v", "d", "f", "o"}
    assert all(s.y < frame[0].y for s in legend_texts)


def test_ticks_are_round_numbers_in_the_templates_format():
    ticks = charts.linear_ticks(0.5, 3.0, lambda v, d: f"{v:.{d}f}".replace(".", ","))
    assert ticks == ((0.5, "0,5"), (1.0, "1,0"), (1.5, "1,5"), (2.0, "2,0"), (2.5, "2,5"), (3.0, "3,0"))
    assert [t for _, t in charts.log_ticks(0.01, 10)] == ["10⁻²", "10⁻¹", "10⁰", "10¹"]
