"""JSON-ready, deterministic form of an ``Identification``."""

from __future__ import annotations

from dataclasses import asdict

import numpy as np

from damper_report.oma.stabilisation import normalise_shape
from damper_report.oma.values import Identification, Mode

DIGITS = 6
"""Significant digits of every float in the output."""


def _r(value: float) -> float | None:
    """``value`` rounded to ``DIGITS`` significant digits; None (JSON null) when not finite."""
    value = float(value)
    if not np.isfinite(value):
        return None
    return 0.0 if value == 0 else float(f"{value:.{DIGITS}g}")


def _plain(value):
    """Settings values as JSON types: tuples become lists, floats are rounded."""
    if isinstance(value, (tuple, list)):
        return [_plain(v) for v in value]
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, float):
        return _r(value)
    return value


def _shape(shape: np.ndarray, names: list[str]) -> list[dict]:
    phi = normalise_shape(shape)
    return [{"channel": name, "magnitude": _r(abs(c)), "phase_deg": _r(np.degrees(np.angle(c)))}
            for name, c in zip(names, phi)]


def _mode(m: Mode, names: list[str]) -> dict:
    return {"name": m.name, "frequency_hz": _r(m.frequency_hz),
            "damping_ratio": _r(m.damping_ratio),
            "frequency_spread_hz": _r(m.frequency_spread_hz),
            "damping_spread": _r(m.damping_spread), "n_poles": m.n_poles,
            "orders": list(m.orders), "shape": _shape(m.shape, names),
            "beside_hz": None if m.beside_hz is None else _r(m.beside_hz)}


def shape_names(ident: Identification, channel_names: list[str] | None = None) -> list[str]:
    """The channel of each entry of a mode shape, which has one per response: the names
    ``channel_names`` of the data's channels, or their numbers, at the responses."""
    if ident.settings.responses is not None:
        channels = list(ident.settings.responses)
    else:
        shapes = [m.shape for m in ident.modes] or [p.shape for p in ident.diagram.poles]
        channels = list(range(shapes[0].size if shapes else 0))
    return [str(i) if channel_names is None else channel_names[i] for i in channels]


def identification_to_dict(ident: Identification, channel_names: list[str] | None = None
                           ) -> dict:
    """Modes (shapes normalised to max |φ| = 1, largest component at phase 0), missing modes,
    every pole of the diagram, the background spectrum, every setting (the derived ones
    resolved, sub-bands included), which of them were derived, the sample rate the
    identification ran at (Hz; the highest sub-band's), its notes and, when no mode was
    found, why. Floats carry 6 significant digits, so output is stable."""
    names = shape_names(ident, channel_names)
    return {
        "modes": [_mode(m, names) for m in ident.modes],
        "missing": [{"name": m.name, "low_hz": _r(m.low_hz), "high_hz": _r(m.high_hz),
                     "reason": m.reason} for m in ident.missing],
        "poles": [{"order": p.order, "frequency_hz": _r(p.frequency_hz),
                   "damping_ratio": _r(p.damping_ratio), "code": p.code}
                  for p in ident.diagram.poles],
        "spectrum": {"frequency_hz": [_r(f) for f in ident.diagram.spectrum_hz],
                     "value": [_r(v) for v in ident.diagram.spectrum]},
        "settings": _plain(asdict(ident.settings)),
        "derived": list(ident.derived),
        "fs_hz": _r(ident.fs_hz),
        "notes": list(ident.notes),
        "no_mode_reason": ident.no_mode_reason,
    }
