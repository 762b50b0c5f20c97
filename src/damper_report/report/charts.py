"""Vector charts for the PDFs (reportlab graphics, no raster): a figure is described as a
``Chart`` of ``Panel``s — axes and what they show — by ``plots`` and ``fleet_plots``, and
``draw`` lays it out at the text width and draws it as shapes. Labels and legends sit outside
the plotting boxes, so they never hide data."""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Literal, Union

from reportlab.graphics.shapes import Circle, Drawing, Group, Line, PolyLine, Polygon, Rect, String
from reportlab.lib import colors

from .fonts import BOLD, FONT, register_fonts, text_width

Marker = Literal["circle", "triangle", "square", "diamond", "dot"]
DASH = (3.0, 2.0)


@dataclass(frozen=True)
class Axis:
    """One axis: its range, label and scale; explicit ``ticks`` (value, text) for dates and
    categories, else evenly spaced (linear) or decades (log)."""

    low: float
    high: float
    label: str = ""
    log: bool = False
    ticks: tuple[tuple[float, str], ...] | None = None
    colour: str | None = None
    """Of the tick labels and the axis label (default: the text colour)."""
    vertical_ticks: bool = False
    """Tick labels written upwards (many categories)."""


@dataclass(frozen=True)
class Points:
    """Markers at (x, y), or a line through them (``line`` > 0 and no marker), or both."""

    x: Sequence[float]
    y: Sequence[float]
    colour: str
    marker: Marker | None = "circle"
    size: float = 4.0
    """Marker diameter (pt)."""
    line: float = 0.0
    """Line width (pt); 0 draws no line."""
    dash: tuple[float, ...] | None = None
    label: str | None = None
    right: bool = False
    """On the panel's right axis."""


@dataclass(frozen=True)
class ErrorBar:
    """A marker at (x, y) with a bar from ``low`` to ``high`` and caps."""

    x: float
    y: float
    low: float
    high: float
    colour: str
    size: float = 4.0


@dataclass(frozen=True)
class Span:
    """A shaded range of x across the panel."""

    low: float
    high: float
    colour: str
    opacity: float = 1.0
    label: str | None = None


@dataclass(frozen=True)
class Rule:
    """A line across the panel at x = ``at`` (vertical) or y = ``at``; ``note`` is written
    above the panel at a vertical rule."""

    at: float
    colour: str
    vertical: bool = False
    width: float = 1.0
    dash: tuple[float, ...] | None = DASH
    label: str | None = None
    note: str = ""


@dataclass(frozen=True)
class Label:
    """A short text centred at (x, y) in data coordinates."""

    x: float
    y: float
    text: str
    colour: str


Item = Union[Points, ErrorBar, Span, Rule, Label]


@dataclass(frozen=True)
class Panel:
    """One plotting box with its axes and items (drawn in order); ``caption`` is written
    under it."""

    x: Axis
    y: Axis
    items: tuple[Item, ...]
    right: Axis | None = None
    title: str = ""
    caption: str = ""
    grid_x: bool = True


@dataclass(frozen=True)
class Chart:
    """Panels in ``columns`` columns, each plotting box ``height`` points high, and one
    legend under them of every labelled item."""

    panels: tuple[Panel, ...]
    height: float
    columns: int = 1
    font_size: float = 7.0
    text: str = "#222222"
    grid: str = "#d0d0d0"
    legend_columns: int = 3


def _blend(colour: str, opacity: float) -> colors.Color:
    """``colour`` at ``opacity`` over white (no transparency group in the PDF)."""
    c = colors.HexColor(colour)
    return colors.Color(*(1 - opacity + opacity * v for v in (c.red, c.green, c.blue)))


_SUPERSCRIPT = str.maketrans("0123456789-", "⁰¹²³⁴⁵⁶⁷⁸⁹⁻")


def linear_ticks(low: float, high: float, number: Callable[[float, int], str],
                 target: int = 6) -> tuple[tuple[float, str], ...]:
    """Evenly spaced ticks at 1, 2, 2.5 or 5 × 10ⁿ inside [low, high], each with as many
    decimals as the step needs."""
    raw = (high - low) / target if high > low else 1.0
    magnitude = 10.0 ** math.floor(math.log10(raw))
    step = next(m * magnitude for m in (1, 2, 2.5, 5, 10) if m * magnitude >= raw * 0.999)
    first = math.ceil(low / step - 1e-9)
    values = [round(k * step, 12) for k in range(first, math.floor(high / step + 1e-9) + 1)]
    decimals = next(d for d in range(0, 8) if all(abs(round(v, d) - v) < step * 1e-6 for v in values))
    return tuple((v, number(v + 0.0, decimals)) for v in values)


def log_ticks(low: float, high: float) -> tuple[tuple[float, str], ...]:
    """The decades inside [low, high] as 10ⁿ."""
    first, last = math.ceil(math.log10(low) - 1e-9), math.floor(math.log10(high) + 1e-9)
    return tuple((10.0 ** k, "10" + str(k).translate(_SUPERSCRIPT)) for k in range(first, last + 1))


def _minor(axis: Axis) -> list[float]:
    if not axis.log:
        return []
    first, last = math.floor(math.log10(axis.low)), math.ceil(math.log10(axis.high))
    return [m * 10.0 ** k for k in range(first, last) for m in range(2, 10)
            if axis.low <= m * 10.0 ** k <= axis.high]


class _Scale:
    """Data → drawing coordinates along one axis."""

    def __init__(self, axis: Axis, start: float, length: float) -> None:
        self.log = axis.log
        self.low, self.high = (math.log10(axis.low), math.log10(axis.high)) if axis.log else (axis.low, axis.high)
        self.start, self.length = start, length

    def __call__(self, value: float) -> float | None:
        if self.log:
            if not value > 0:
                return None
            value = math.log10(value)
        if not math.isfinite(value):
            return None
        return self.start + (value - self.low) / (self.high - self.low) * self.length


def _clip(p: tuple[float, float], q: tuple[float, float], box: tuple[float, float, float, float]):
    """The part of segment p–q inside ``box`` (x0, y0, x1, y1), or None (Liang–Barsky)."""
    (x0, y0), (x1, y1) = p, q
    dx, dy = x1 - x0, y1 - y0
    t0, t1 = 0.0, 1.0
    for edge_p, edge_q in ((-dx, x0 - box[0]), (dx, box[2] - x0), (-dy, y0 - box[1]), (dy, box[3] - y0)):
        if edge_p == 0:
            if edge_q < 0:
                return None
            continue
        t = edge_q / edge_p
        if edge_p < 0:
            t0 = max(t0, t)
        else:
            t1 = min(t1, t)
        if t0 > t1:
            return None
    return (x0 + t0 * dx, y0 + t0 * dy), (x0 + t1 * dx, y0 + t1 * dy)


def _marker(kind: Marker, x: float, y: float, size: float, colour) -> object:
    r = size / 2
    style = dict(fillColor=colour, strokeColor=None, strokeWidth=0)
    if kind == "circle":
        return Circle(x, y, r, **style)
    if kind == "dot":
        return Circle(x, y, r * 0.6, **style)
    if kind == "square":
        return Rect(x - r * 0.85, y - r * 0.85, 1.7 * r, 1.7 * r, **style)
    if kind == "triangle":
        return Polygon([x - r, y - 0.8 * r, x + r, y - 0.8 * r, x, y + 1.1 * r], **style)
    return Polygon([x, y - 1.15 * r, x + 0.8 * r, y, x, y + 1.15 * r, x - 0.8 * r, y], **style)


def _string(x: float, y: float, text: str, size: float, colour, anchor: str = "start",
            bold: bool = False) -> String:
    return String(x, y, text, fontName=BOLD if bold else FONT, fontSize=size, fillColor=colour,
                  textAnchor=anchor)


def _ticks(axis: Axis, number: Callable[[float, int], str]) -> tuple[tuple[float, str], ...]:
    if axis.ticks is not None:
        return axis.ticks
    return log_ticks(axis.low, axis.high) if axis.log else linear_ticks(axis.low, axis.high, number)


class _Margins:
    """Room around a plotting box for tick labels, axis labels, title, notes and caption."""

    def __init__(self, panels: Sequence[Panel], size: float,
                 number: Callable[[float, int], str]) -> None:
        def widest(axis: Axis | None) -> float:
            if axis is None:
                return 0.0
            return max((text_width(t, size) for _, t in _ticks(axis, number)), default=0.0)

        def side(axis: Axis | None) -> float:
            if axis is None:
                return 6.0
            return widest(axis) + 5 + (size + 5 if axis.label else 0)

        self.left = max(side(p.y) for p in panels)
        self.right = max(side(p.right) for p in panels)
        tick_height = max((widest(p.x) if p.x.vertical_ticks else size) for p in panels) + 4
        self.bottom = tick_height + max((size + 5 if p.x.label else 0) for p in panels) + max(
            (len(p.caption.splitlines()) * size * 1.2 + 3 for p in panels if p.caption), default=0)
        notes = max((2 for p in panels for i in p.items if isinstance(i, Rule) and i.note), default=0)
        self.top = max((size + 6 if p.title else 0) for p in panels) + notes * size * 1.15 + 4


def _legend_entries(chart: Chart) -> list[tuple[Item, str]]:
    found: dict[str, Item] = {}
    for panel in chart.panels:
        for item in panel.items:
            label = getattr(item, "label", None)
            if label and label not in found:
                found[label] = item
    return [(item, label) for label, item in found.items()]


def _legend_key(item: Item, x: float, y: float, size: float) -> list:
    if isinstance(item, Span):
        return [Rect(x, y - 3, 12, 7, fillColor=_blend(item.colour, item.opacity), strokeColor=None)]
    if isinstance(item, Rule) or (isinstance(item, Points) and item.marker is None):
        dash = item.dash if isinstance(item, (Rule, Points)) else None
        return [Line(x, y + 0.5, x + 12, y + 0.5, strokeColor=colors.HexColor(item.colour),
                     strokeWidth=1.0, strokeDashArray=list(dash) if dash else None)]
    return [_marker(item.marker, x + 6, y + 0.5, min(item.size, 5.0), colors.HexColor(item.colour))]


def draw(chart: Chart, width: float, number: Callable[[float, int], str]) -> Drawing:
    """The chart ``width`` points wide; ``number(value, decimals)`` writes a tick label."""
    register_fonts()
    size, text_colour = chart.font_size, colors.HexColor(chart.text)
    margins = _Margins(chart.panels, size, number)
    rows = math.ceil(len(chart.panels) / chart.columns)
    cell_w = width / chart.columns
    cell_h = margins.top + chart.height + margins.bottom
    entries = _legend_entries(chart)
    widest = max((text_width(label, size) for _, label in entries), default=0.0) + 24
    per_row = max(1, min(chart.legend_columns, len(entries), int(width // widest)))
    legend_rows = math.ceil(len(entries) / per_row) if entries else 0
    legend_h = legend_rows * (size * 1.5) + (4 if entries else 0)
    total_h = rows * cell_h + legend_h
    drawing = Drawing(width, total_h)
    for i, panel in enumerate(chart.panels):
        row, col = divmod(i, chart.columns)
        x0 = col * cell_w + margins.left
        y0 = total_h - row * cell_h - margins.top - chart.height
        w = cell_w - margins.left - margins.right
        drawing.add(_panel(panel, x0, y0, w, chart.height, chart, number))
    column_w = width / per_row
    for j, (item, label) in enumerate(entries):
        r, c = divmod(j, per_row)
        x, y = c * column_w + 4, legend_h - 4 - (r + 0.7) * size * 1.5
        for shape in _legend_key(item, x, y, size):
            drawing.add(shape)
        drawing.add(_string(x + 16, y - size * 0.3, label, size, text_colour))
    return drawing


def _panel(panel: Panel, x0: float, y0: float, w: float, h: float, chart: Chart,
           number: Callable[[float, int], str]) -> Group:
    size, text_colour = chart.font_size, colors.HexColor(chart.text)
    g = Group()
    sx, sy = _Scale(panel.x, x0, w), _Scale(panel.y, y0, h)
    sr = _Scale(panel.right, y0, h) if panel.right is not None else None
    box = (x0, y0, x0 + w, y0 + h)
    grid = colors.HexColor(chart.grid)
    for item in panel.items:
        if isinstance(item, Span):
            a, b = sx(max(item.low, panel.x.low)), sx(min(item.high, panel.x.high))
            if a is not None and b is not None and b > a:
                g.add(Rect(a, y0, b - a, h, fillColor=_blend(item.colour, item.opacity), strokeColor=None))
    x_ticks, y_ticks = _ticks(panel.x, number), _ticks(panel.y, number)
    for value, _ in x_ticks if panel.grid_x else ():
        x = sx(value)
        if x is not None:
            g.add(Line(x, y0, x, y0 + h, strokeColor=grid, strokeWidth=0.3))
    for value, _ in y_ticks:
        y = sy(value)
        if y is not None:
            g.add(Line(x0, y, x0 + w, y, strokeColor=grid, strokeWidth=0.3))
    on_right = [i for i in panel.items if isinstance(i, Points) and i.right]
    rest = [i for i in panel.items if not isinstance(i, Span) and not (isinstance(i, Points) and i.right)]
    for item in on_right:
        _item(g, item, sx, sr, box, size)
    for item in rest:
        _item(g, item, sx, sy, box, size)
    g.add(Rect(x0, y0, w, h, fillColor=None, strokeColor=text_colour, strokeWidth=0.6))
    _x_axis(g, panel, sx, x_ticks, x0, y0, w, size, text_colour)
    _y_axis(g, panel.y, sy, y_ticks, x0, y0, h, size, text_colour, right=False)
    if panel.right is not None and sr is not None:
        _y_axis(g, panel.right, sr, _ticks(panel.right, number), x0 + w, y0, h, size,
                colors.HexColor(panel.right.colour or chart.text), right=True)
    notes = [i for i in panel.items if isinstance(i, Rule) and i.note]
    top = y0 + h + 3
    for rule in notes:
        x = sx(rule.at)
        for k, line in enumerate(reversed(rule.note.splitlines())):
            g.add(_string(x, top + k * size * 1.15, line, size, colors.HexColor(rule.colour), "middle"))
    if panel.title:
        g.add(_string(x0, top + (2 if notes else 0) * size * 1.15 + 1, panel.title, size + 1,
                      text_colour, bold=True))
    return g


def _item(g: Group, item: Item, sx: _Scale, sy: _Scale, box, size: float) -> None:
    x0, y0, x1, y1 = box
    if isinstance(item, Rule):
        colour = colors.HexColor(item.colour)
        dash = list(item.dash) if item.dash else None
        at = (sx if item.vertical else sy)(item.at)
        if at is None:
            return
        line = Line(at, y0, at, y1) if item.vertical else Line(x0, at, x1, at)
        line.strokeColor, line.strokeWidth, line.strokeDashArray = colour, item.width, dash
        g.add(line)
    elif isinstance(item, Points):
        colour = colors.HexColor(item.colour)
        pts = [(sx(x), sy(y)) for x, y in zip(item.x, item.y)]
        pts = [(a, b) for a, b in pts if a is not None and b is not None]
        if item.line > 0:
            for run in _runs(pts, box):
                g.add(PolyLine([c for p in run for c in p], strokeColor=colour,
                               strokeWidth=item.line, strokeDashArray=list(item.dash) if item.dash else None))
        if item.marker is not None:
            for a, b in pts:
                if x0 - 0.01 <= a <= x1 + 0.01 and y0 - 0.01 <= b <= y1 + 0.01:
                    g.add(_marker(item.marker, a, b, item.size, colour))
    elif isinstance(item, ErrorBar):
        colour = colors.HexColor(item.colour)
        x, y, lo, hi = sx(item.x), sy(item.y), sy(item.low), sy(item.high)
        if None in (x, y, lo, hi):
            return
        lo, hi = max(lo, y0), min(hi, y1)
        g.add(Line(x, lo, x, hi, strokeColor=colour, strokeWidth=1.1))
        for end in (lo, hi):
            g.add(Line(x - 2.5, end, x + 2.5, end, strokeColor=colour, strokeWidth=1.1))
        g.add(_marker("circle", x, y, item.size, colour))
    elif isinstance(item, Label):
        x, y = sx(item.x), sy(item.y)
        if x is not None and y is not None:
            g.add(_string(x, y + 2, item.text, size, colors.HexColor(item.colour), "middle"))


def _runs(points: list[tuple[float, float]], box) -> list[list[tuple[float, float]]]:
    """The polyline through ``points`` cut to ``box``: the runs of connected visible parts."""
    runs: list[list[tuple[float, float]]] = []
    for p, q in zip(points, points[1:]):
        part = _clip(p, q, box)
        if part is None:
            continue
        a, b = part
        if runs and runs[-1][-1] == a:
            runs[-1].append(b)
        else:
            runs.append([a, b])
    return runs


def _x_axis(g: Group, panel: Panel, sx: _Scale, ticks, x0: float, y0: float, w: float,
            size: float, colour) -> None:
    for value in _minor(panel.x):
        x = sx(value)
        g.add(Line(x, y0, x, y0 - 1.5, strokeColor=colour, strokeWidth=0.4))
    lowest = y0
    for value, text in ticks:
        x = sx(value)
        if x is None or not x0 - 0.5 <= x <= x0 + w + 0.5:
            continue
        g.add(Line(x, y0, x, y0 - 3, strokeColor=colour, strokeWidth=0.6))
        if panel.x.vertical_ticks:
            label = _string(0, 0, text, size, colour, "end")
            holder = Group(label)
            holder.translate(x + size * 0.35, y0 - 5)
            holder.rotate(90)
            g.add(holder)
            lowest = min(lowest, y0 - 5 - text_width(text, size))
        else:
            g.add(_string(x, y0 - 4 - size, text, size, colour, "middle"))
            lowest = min(lowest, y0 - 4 - size)
    if panel.x.label:
        lowest -= size + 3
        g.add(_string(x0 + w / 2, lowest, panel.x.label, size + 0.5, colour, "middle"))
    for k, line in enumerate(panel.caption.splitlines()):
        g.add(_string(x0, lowest - 4 - (k + 1) * size * 1.2 + size * 0.2, line, size - 0.5, colour))


def _y_axis(g: Group, axis: Axis, sy: _Scale, ticks, x: float, y0: float, h: float, size: float,
            colour, right: bool) -> None:
    sign = 1 if right else -1
    for value in _minor(axis):
        y = sy(value)
        g.add(Line(x, y, x + sign * 1.5, y, strokeColor=colour, strokeWidth=0.4))
    widest = 0.0
    for value, text in ticks:
        y = sy(value)
        if y is None or not y0 - 0.5 <= y <= y0 + h + 0.5:
            continue
        g.add(Line(x, y, x + sign * 3, y, strokeColor=colour, strokeWidth=0.6))
        g.add(_string(x + sign * 5, y - size * 0.35, text, size, colour, "start" if right else "end"))
        widest = max(widest, text_width(text, size))
    if axis.label:
        holder = Group(_string(0, 0, axis.label, size + 0.5, colour, "middle"))
        holder.translate(x + sign * (widest + 7 + (size if right else 1)), y0 + h / 2)
        holder.rotate(90)
        g.add(holder)
