"""Immutable values of the operational modal analysis.

Frequencies are in Hz, damping ratios are fractions of critical (0.029 = 2.9 %), shapes are
complex vectors with one entry per channel of the analysed data. Nothing here knows of
railways: a mode is named only because the caller asked for a band with that name.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

import numpy as np

StabilityCode = Literal["s", "v", "d", "f", "o"]
"""Stability of a pole against the previous model order, as in the seed paper:
``s`` frequency, damping and shape stable; ``v`` frequency and shape (MAC); ``d`` frequency and
damping; ``f`` frequency only; ``o`` not stable (or the first order)."""

ShapeRule = Literal["in_phase", "out_of_phase"]


@dataclass(frozen=True)
class ModeTarget:
    """A named mode to look for: the best stable cluster in ``[low_hz, high_hz]``.

    ``shape`` optionally confirms the label from two channels (``OmaSettings.shape_channels``):
    ``in_phase`` (bounce: both ends move together) or ``out_of_phase`` (pitch).
    """

    name: str
    low_hz: float
    high_hz: float
    shape: ShapeRule | None = None


@dataclass(frozen=True)
class SubBand:
    """One fit of a split band: LSCE fitted in ``band_hz``, its modes kept in ``core_hz``
    (Hz; the cores tile the whole band), with an IRF window of ``irf_length_s`` (s), model
    orders up to ``order_max`` and an estimation window of ``estimate_length_s`` (s;
    ``None`` = derived, as ``OmaSettings`` says for the whole band)."""

    band_hz: tuple[float, float]
    core_hz: tuple[float, float]
    irf_length_s: float | None = None
    order_max: int | None = None
    estimate_length_s: float | None = None


@dataclass(frozen=True)
class OmaSettings:
    """Every setting of one identification. ``None`` marks a setting that follows the data
    (``oma.derive``); ``Identification.settings`` holds the values used, so that they can be
    given back to reproduce it. Explicit values always win."""

    band_hz: tuple[float, float] = (0.5, 3.0)
    decimate: bool = True
    """Low-pass and decimate to about ``oversampling`` times the band's upper edge."""
    oversampling: float = 4.0
    irf_method: Literal["next", "rd"] = "next"
    """``next``: correlation functions (natural excitation technique); ``rd``: random decrement."""
    irf_length_s: float | None = None
    """Length of the impulse-response window fitted by LSCE (s), from ``irf_start_s``;
    ``None`` = ``irf_cycles`` periods of the lower edge of the (sub-)band. Not longer than the
    modes need: the estimation noise of a correlation function does not decay with lag while
    the modes do, so a long tail adds noise and biases damping low (benchmarks/README.md;
    the car-body rules set 4 s, about 1.5 decay times of their modes)."""
    irf_cycles: float = 7.0
    """Periods of the lower band edge in a derived IRF window."""
    estimate_cycles: float = 3.5
    """With a derived IRF window, the (sub-)band is fitted a second time with a window of this
    many periods of its lower edge, by ERA (``era.era_poles``, the orders
    ``identify.ESTIMATE_BLOCKS`` and ``ESTIMATE_ORDER`` say, within what the lags support); a mode of the first
    fit that the second one finds too (one mode within ``freq_tol`` or, when wider, the
    mode's half-power band ±ξ) takes its values from it. The shorter window holds less of
    the correlation functions' estimation noise, the longer one resolves close modes
    (benchmarks/README.md). 0 = no second fit."""
    estimate_length_s: float | None = None
    """Window of that estimation fit (s), from ``irf_start_s``; ``None`` = ``estimate_cycles``
    periods with a derived IRF window, no estimation fit with an explicit one. Used only when
    shorter than the IRF window."""
    irf_start_s: float = 0.0
    """First lag fitted by LSCE (s). A correlation function is a free decay only at lags beyond
    the memory of the excitation: 0 for independent white forces, at least the largest delay
    when the inputs are delayed copies of one another (a vehicle on a track)."""
    references: tuple[int, ...] | None = None
    """Reference channel indices for the correlation functions; ``None`` = every channel."""
    responses: tuple[int, ...] | None = None
    """Channel indices whose correlation functions with the references enter LSCE; ``None`` =
    every channel. Leave out channels that carry the excitation rather than the modes: their
    correlations are no free decays, yet weigh in the fit as much as the others."""
    rd_trigger_std: float = 1.0
    """Random decrement: level-crossing trigger at this many standard deviations."""
    order_min: int = 4
    order_max: int | None = None
    order_step: int = 2
    """Model orders (number of poles of the AR model) from ``order_min`` to ``order_max``.
    ``None``: grown from 40 in steps of 10 until the modes (stable columns) stop changing,
    within what the impulse responses support; an explicit ``order_max`` is lowered to that
    support. Both are said in ``Identification.notes``."""
    sub_band_ratio: float = 2.5
    """With a derived IRF window, a band whose edges are further apart than this ratio is
    split into overlapping sub-bands of about this ratio, each fitted with its own window and
    decimation (``sub_bands``); an explicit ``irf_length_s`` fits the whole band at once."""
    sub_bands: tuple[SubBand, ...] | None = None
    """The fits of a split band; ``None`` = derived from ``band_hz`` and ``sub_band_ratio``
    (and left ``None`` when the band is fitted whole)."""
    max_damping_ratio: float = 0.20
    """Poles with damping above this (fraction) are not physical for this purpose."""
    freq_tol: float = 0.01
    """Relative frequency change allowed against the previous order (1 %)."""
    damping_tol: float = 0.05
    """Relative damping change allowed against the previous order (5 %)."""
    mac_min: float = 0.98
    """Least modal assurance criterion for a shape-stable pole."""
    column_codes: tuple[StabilityCode, ...] = ("s", "v")
    """Stability codes of the poles that form the stable columns (clusters). Frequency and
    shape (``s``, ``v``) by default: damping estimates scatter between orders by more than any
    useful damping tolerance, and the mode's damping is the median of its column anyway."""
    min_stable_poles: int = 4
    """Least number of column poles (codes ``column_codes``) a cluster needs to count as a
    physical mode."""
    min_fully_stable: int = 2
    """Least number of those that must be ``s`` (damping stable too)."""
    column_reach: float = 0.5
    """A column must reach the top ``column_reach`` fraction of the model orders: a physical
    pole, once fitted, stays at every higher order, while a pole that stands for two close
    modes at low orders splits and ends."""
    min_energy: float = 1e-3
    """Least energy of a column's poles in the impulse responses (|residues|²/(2ξω), median
    over the column), as a fraction of the strongest column of the same fit: high orders fit
    the estimation noise with stable but weak poles."""
    energy_floor_hz: tuple[float, float] | None = None
    """The columns whose median frequency lies in this band (Hz) set that strongest energy;
    ``None`` = every column of the fit. A sub-band's fit takes its core, so that a strong mode
    in its overlap (kept by the next sub-band) does not push the core's modes under the
    floor."""
    join_columns: bool | None = None
    """Column rules for close modes: groups of poles at different orders, within
    ``freq_tol`` and with alike mean shapes, are pieces of one column and are joined (the
    shape of a weak mode drifts over the orders); a column within the half-power band of a
    larger one and with an alike shape (MAC ≥ ``mac_min``) is that mode (the poles of a
    heavily damped mode scatter over its band). ``None`` = on with a derived IRF window, off
    with an explicit one (the rule files set the window, so ``analyse`` is unchanged)."""
    partner_search: bool | None = None
    """Look for modes hidden by the modes found: with each one's shape in turn projected
    out of the responses, a diagram of the (sub-)band's core, 8 % wider on both sides
    (``oma.partners``), over the estimation window; the modes it finds are never named.
    ``None`` = as ``join_columns`` (resolved)."""
    targets: tuple[ModeTarget, ...] = ()
    shape_channels: tuple[int, int] | None = None
    """Indices of two channels (e.g. car-body floor over the leading and the trailing bogie)
    whose relative phase confirms ``ModeTarget.shape``; ``None`` = no shape check."""
    uncertainty_blocks: int = 0
    """Delete-one-block jackknife of the estimation uncertainty of every mode: the record in
    this many contiguous blocks, the identification repeated with each block left out
    (``oma.uncertainty``); 0 = no uncertainty."""
    min_replicates: float = 0.8
    """Least fraction of the jackknife replicates that must find a mode for its uncertainty to
    be known; below it the mode carries ``Replicates`` with ``sigma`` None."""

    @property
    def orders(self) -> range:
        """The model orders of the diagram (``order_max`` resolved)."""
        return range(self.order_min, self.order_max + 1, self.order_step)

    def shape_position(self, channel: int) -> int:
        """Where data channel ``channel`` stands in a mode shape, which has one entry per
        response channel (every channel when ``responses`` is None)."""
        return channel if self.responses is None else self.responses.index(channel)


@dataclass(frozen=True, eq=False)
class Pole:
    """One physical pole of one model order."""

    order: int
    frequency_hz: float
    damping_ratio: float
    shape: np.ndarray
    code: StabilityCode = "o"


@dataclass(frozen=True, eq=False)
class Diagram:
    """The stabilisation diagram: every physical pole of every order, and its background
    spectrum (first singular value of the cross-spectral matrix, in (unit)²/Hz)."""

    poles: tuple[Pole, ...]
    orders: tuple[int, ...]
    spectrum_hz: np.ndarray
    spectrum: np.ndarray


@dataclass(frozen=True, eq=False)
class Replicates:
    """A mode as the delete-one-block jackknife replicates found it: ``blocks`` replicates
    were run, ``frequency_hz``, ``damping_ratio`` and ``shapes`` (found, n_responses) hold
    those that found it. ``enough`` says whether they were at least ``min_replicates`` of
    them; only then is ``sigma`` a number."""

    blocks: int
    frequency_hz: np.ndarray
    damping_ratio: np.ndarray
    shapes: np.ndarray
    enough: bool

    @property
    def found(self) -> int:
        return int(self.frequency_hz.size)

    def sigma(self, values: np.ndarray) -> float | None:
        """Jackknife standard error of a statistic whose replicate values are ``values``:
        √((n − 1)/n · Σ (θ_i − θ̄)²), n = replicates that found the mode; None when too few
        (or any value not finite)."""
        values = np.asarray(values, dtype=float)
        n = values.size
        if not self.enough or n < 2 or not np.all(np.isfinite(values)):
            return None
        return float(np.sqrt((n - 1) / n * np.sum((values - values.mean()) ** 2)))


@dataclass(frozen=True, eq=False)
class Mode:
    """A mode picked from a cluster of stable poles. Spreads are the cluster's standard
    deviations over the model orders (a diagnostic of the column, not an uncertainty: the
    orders fit the same data); ``replicates`` carry the estimation uncertainty."""

    name: str | None
    frequency_hz: float
    damping_ratio: float
    frequency_spread_hz: float
    damping_spread: float
    shape: np.ndarray
    poles: tuple[Pole, ...] = field(repr=False)
    replicates: Replicates | None = field(default=None, repr=False)
    beside_hz: float | None = None
    """Found by the partner search (``oma.partners``) with the shape of the mode at this
    frequency (Hz) projected out: its shape is the part orthogonal to the real part of that
    mode's normalised shape, and its poles are those of that search's diagram. In a split
    band that mode can be one a neighbouring sub-band keeps, at a slightly other frequency.
    None: a column of the diagram."""

    @property
    def frequency_sigma_hz(self) -> float | None:
        """Standard uncertainty of the frequency (Hz), None when not estimated."""
        return None if self.replicates is None else self.replicates.sigma(
            self.replicates.frequency_hz)

    @property
    def damping_sigma(self) -> float | None:
        """Standard uncertainty of the damping ratio (fraction), None when not estimated."""
        return None if self.replicates is None else self.replicates.sigma(
            self.replicates.damping_ratio)

    @property
    def n_poles(self) -> int:
        return len(self.poles)

    @property
    def orders(self) -> tuple[int, ...]:
        return tuple(sorted({p.order for p in self.poles}))


@dataclass(frozen=True)
class Missing:
    """A named mode that could not be identified, and why (for the engineer)."""

    name: str
    low_hz: float
    high_hz: float
    reason: str


@dataclass(frozen=True, eq=False)
class Identification:
    """Result of ``oma.identify``: every physical mode found in the band (stable clusters,
    named or not), the named modes that could not be found, the diagram and the settings."""

    modes: tuple[Mode, ...]
    missing: tuple[Missing, ...]
    diagram: Diagram
    settings: OmaSettings
    fs_hz: float
    """Sample rate the identification ran at (after decimation), Hz."""
    notes: tuple[str, ...] = ()
    """What the identification derived or changed of the settings, and why (for the
    engineer)."""
    no_mode_reason: str | None = None
    """When no mode at all was found: why, in words for an engineer; else None."""
    derived: tuple[str, ...] = ()
    """The settings that followed the data (``oma.derive.derived``): ``irf_length_s``,
    ``estimate_length_s``, ``order_max``, ``sub_bands``, ``join_columns``,
    ``partner_search``; ``irf_cycles``, ``estimate_cycles`` and ``sub_band_ratio`` took
    effect only through the first, second and fourth of them."""

    def mode(self, name: str) -> Mode | None:
        """The mode named ``name``, or ``None`` when it was not identified."""
        return next((m for m in self.modes if m.name == name), None)

    @property
    def named(self) -> dict[str, Mode]:
        return {m.name: m for m in self.modes if m.name is not None}
