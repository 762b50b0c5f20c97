"""Plain JSON values from the project's results: deterministic, floats rounded.

The same input and rules must give byte-identical JSON, so every float is rounded to
``DIGITS`` significant digits and non-finite values become ``null``.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np

DIGITS = 6


def rounded(value: float) -> float | None:
    """``value`` to ``DIGITS`` significant digits; ``None`` for NaN or infinity."""
    value = float(value)
    if not math.isfinite(value):
        return None
    return 0.0 if value == 0 else float(f"{value:.{DIGITS}g}")


def plain(obj: Any) -> Any:
    """Dataclasses, mappings, sequences and numpy values as JSON types, floats rounded."""
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        return {f.name: plain(getattr(obj, f.name)) for f in dataclasses.fields(obj)}
    if isinstance(obj, dict):
        return {str(k): plain(v) for k, v in obj.items()}
    if isinstance(obj, np.ndarray):
        return plain(obj.tolist())
    if isinstance(obj, (list, tuple)):
        return [plain(v) for v in obj]
    if isinstance(obj, (bool, np.bool_)):
        return bool(obj)
    if isinstance(obj, (int, np.integer)):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        return rounded(obj)
    return obj
