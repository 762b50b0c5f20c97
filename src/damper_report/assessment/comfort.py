"""Ride-comfort indices from the car-body floor vertical acceleration, and their checks.

(Under construction: ``Grade`` and ``ComfortRules`` below are the contract with the rule file.)
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from pydantic import ConfigDict

Severity = Literal["ok", "info", "warning", "alarm"]


@dataclass(frozen=True)
class Grade:
    """One band of a comfort scale: values below ``upper`` (``None`` = no upper limit) get
    ``label`` and ``severity``. Scales list their grades in rising order."""

    __pydantic_config__ = ConfigDict(extra="forbid")

    upper: float | None
    label: str
    severity: Severity = "ok"


EN12299_CC = (
    Grade(0.20, "very comfortable"),
    Grade(0.30, "comfortable"),
    Grade(0.40, "medium", "info"),
    Grade(None, "uncomfortable", "warning"),
)
EN12299_NMV = (
    Grade(1.5, "very comfortable"),
    Grade(2.5, "comfortable"),
    Grade(3.5, "medium", "info"),
    Grade(4.5, "uncomfortable", "warning"),
    Grade(None, "very uncomfortable", "alarm"),
)
SPERLING_GB5599 = (
    Grade(2.5, "excellent"),
    Grade(2.75, "good"),
    Grade(3.0, "acceptable", "info"),
    Grade(None, "not acceptable", "warning"),
)
ISO2631_REACTION = (
    Grade(0.315, "not uncomfortable"),
    Grade(0.63, "a little uncomfortable"),
    Grade(1.0, "fairly uncomfortable", "info"),
    Grade(1.6, "uncomfortable", "warning"),
    Grade(2.5, "very uncomfortable", "alarm"),
    Grade(None, "extremely uncomfortable", "alarm"),
)


@dataclass(frozen=True)
class ComfortRules:
    """Settings and scales of the comfort checks (the ``comfort`` section of a rule file)."""

    __pydantic_config__ = ConfigDict(extra="forbid")

    enabled: bool = True
    weighting: Literal["Wb", "Wk"] = "Wb"
    """Vertical weighting of the ISO 2631 r.m.s.: Wb (ISO 2631-4, rail) or Wk (ISO 2631-1)."""
    window_s: float = 5.0
    """Running r.m.s. window of the EN 12299 continuous comfort (s)."""
    section_s: float = 300.0
    """Length of one EN 12299 mean-comfort section (s)."""
    cc_scale: tuple[Grade, ...] = EN12299_CC
    nmv_scale: tuple[Grade, ...] = EN12299_NMV
    sperling_scale: tuple[Grade, ...] = SPERLING_GB5599
    iso_scale: tuple[Grade, ...] = ISO2631_REACTION
    bending_band_hz: tuple[float, float] = (8.0, 12.0)
    """The paper's "deficient" range: car-body bending, on the Wb maximum (Hz)."""
    bending_share_limit: float = 0.30
    """Flag when this share of the Wb-weighted variance lies in ``bending_band_hz``."""
