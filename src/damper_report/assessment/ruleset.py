"""The rule file: schema, loading and validation.

A rule file is YAML in the seed paper's units (frequency Hz, damping %, tolerances %); the
settings handed to the rest of the tool are in the code's units (damping ratio as a fraction).
Every error names ``file:line key.path`` and what was expected. ``extends: parent.yaml`` merges a
parent file (next to the child, then the packaged rules folder) under the child.
"""

from __future__ import annotations

import difflib
import hashlib
import importlib.resources
import json
import math
from collections.abc import Sequence
from pathlib import Path
from typing import Annotated, Any, Literal

import yaml
from pydantic import (
    AfterValidator,
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Field,
    PlainSerializer,
    PrivateAttr,
    WithJsonSchema,
    model_validator,
)

from ..errors import InputError, RuleError
from ..oma.derive import cores_tile
from ..oma.values import ModeTarget, OmaSettings, ShapeRule, SubBand
from ..recording import ChannelSpec, LoadSettings
from ..recording.columns import column_key
from ..recording.speed import MOTION_ROLES
from ..recording.stretches import StretchSettings
from ..yamlfile import (
    LineMap, Text, first_problem, format_path, load_yaml_extending, plain_text, problems,
)
from .actions import ActionRule, Condition, check_message, compile_condition
from .comfort import ComfortRules, Severity
from .regression import FORMS, Curve, Polynomial

PARAMETER_UNITS = {"frequency": "Hz", "damping": "%", "ratio": ""}
MAX_COEFFICIENTS = 20
"""Most coefficients of a polynomial or forward model (degree 19)."""


def packaged_rules_dir() -> Path:
    """The folder of the rule files shipped with the package."""
    return Path(str(importlib.resources.files("damper_report") / "rules"))


class _Frozen(BaseModel):
    """Every number of a rule file is finite (subclasses inherit the config)."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


Band = tuple[float, float]


def _rising(band: Band) -> Band:
    if not 0 <= band[0] < band[1]:
        raise ValueError(f"expected [low, high] with 0 ≤ low < high, got {list(band)}")
    return band


RisingBand = Annotated[Band, AfterValidator(_rising)]


class ChannelRule(_Frozen):
    """A recording column under its canonical name (the key under ``channels``)."""

    column: Text
    role: Literal["carbody", "bogie", "axlebox", "speed", "distance"]
    """``speed`` and ``distance`` give the vehicle's motion, not a signal (at most one of them
    is read: see ``recording.DEFAULT_CHANNELS``)."""
    required: bool = True


class RecordingRules(_Frozen):
    """How recordings are read and checked (see ``recording.LoadSettings``)."""

    time_column: Text = "time"
    units: Literal["m/s2", "g"] = "m/s2"
    all_channels: bool = False
    max_gap_s: float = Field(0.1, ge=0)
    min_duration_s: float = Field(120.0, gt=0)
    min_fs_factor: float = Field(4.0, ge=2)
    flat_std: float = Field(1e-6, ge=0)
    clip_fraction: float = Field(0.01, gt=0, lt=1)
    min_carbody_rms_m_s2: float = Field(0.06, ge=0)
    """A car-body channel with a smaller r.m.s. (m/s²) is implausible for a car in service:
    warned (a file in g read as m/s² is 9.81× low; the OMA verdict does not depend on the
    scale, ride comfort does)."""
    max_abs_m_s2: float = Field(5000.0, gt=0, le=1e6)
    """Largest plausible acceleration (m/s²); a sample beyond it is refused on load."""


class StretchRules(_Frozen):
    """What a steady stretch of a recording with a speed channel is (see
    ``recording.stretches``): speeds in km/h, times in s."""

    min_speed_kmh: float = Field(20.0, ge=0)
    speed_tolerance_kmh: float = Field(5.0, gt=0)
    min_duration_s: float = Field(20.0, gt=0)


class IrfRules(_Frozen):
    """The impulse responses; ``length_s`` null = derived (``cycles`` periods of the (sub-)band's
    lower edge, then an estimation fit over ``estimate_cycles`` of them)."""

    method: Literal["next", "rd"] = "next"
    length_s: float | None = Field(4.0, gt=0)
    cycles: float = Field(OmaSettings.irf_cycles, gt=0)
    estimate_length_s: float | None = Field(None, gt=0)
    estimate_cycles: float = Field(OmaSettings.estimate_cycles, ge=0)
    start_s: float = Field(1.0, ge=0)
    references: tuple[Text, ...] | None = None
    responses: tuple[Text, ...] | None = None
    rd_trigger_std: float = Field(1.0, gt=0)


class OrderRules(_Frozen):
    """Model orders; ``max`` null = grown until the modes stop changing."""

    min: int = Field(4, ge=2)
    max: int | None = Field(40, ge=2)
    step: int = Field(2, ge=1)

    @model_validator(mode="after")
    def _ordered(self) -> OrderRules:
        if self.max is not None and self.max < self.min:
            raise ValueError(f"max ({self.max}) must be at least min ({self.min})")
        return self


class StabilityRules(_Frozen):
    frequency_pct: float = Field(1.0, gt=0)
    damping_pct: float = Field(5.0, gt=0)
    mac_min: float = Field(0.98, gt=0, le=1)
    column_codes: tuple[Literal["s", "v", "d", "f"], ...] = Field(("s", "v"), min_length=1)


class ModeRule(_Frozen):
    band_hz: RisingBand
    shape: ShapeRule | None = None


class SubBandRule(_Frozen):
    """One fit of a split band (``oma.SubBand``): fitted in ``band_hz``, its modes kept in
    ``core_hz``; null lengths and order follow the data."""

    band_hz: RisingBand
    core_hz: RisingBand
    irf_length_s: float | None = Field(None, gt=0)
    order_max: int | None = Field(None, ge=2)
    estimate_length_s: float | None = Field(None, gt=0)

    @model_validator(mode="after")
    def _core_inside(self) -> SubBandRule:
        if not self.band_hz[0] <= self.core_hz[0] < self.core_hz[1] <= self.band_hz[1]:
            raise ValueError(f"core_hz {list(self.core_hz)} must lie inside band_hz "
                             f"{list(self.band_hz)}")
        return self


class UncertaintyRules(_Frozen):
    """The delete-one-block jackknife of every mode's estimation uncertainty (oma.uncertainty):
    ``blocks`` contiguous blocks (0 = none); a mode found by fewer than ``min_found_pct`` %
    of the replicates has no known uncertainty."""

    blocks: int = Field(0, ge=0)
    min_found_pct: float = Field(80.0, gt=0, le=100)

    @model_validator(mode="after")
    def _blocks(self) -> UncertaintyRules:
        if self.blocks == 1:
            raise ValueError("blocks must be 0 (no uncertainty) or at least 2")
        return self


class IdentificationRules(_Frozen):
    """OMA settings in the file's units (Hz, %, s)."""

    band_hz: RisingBand = (0.5, 3.0)
    decimate: bool = True
    oversampling: float = Field(4.0, ge=2)
    irf: IrfRules = IrfRules()
    orders: OrderRules = OrderRules()
    stability: StabilityRules = StabilityRules()
    max_damping_pct: float = Field(20.0, gt=0, le=100)
    min_stable_poles: int = Field(4, ge=1)
    min_fully_stable: int = Field(2, ge=0)
    sub_band_ratio: float = Field(OmaSettings.sub_band_ratio, gt=1)
    sub_bands: tuple[SubBandRule, ...] | None = Field(None, min_length=1)
    join_columns: bool | None = None
    partner_search: bool | None = None
    modes: dict[Text, ModeRule]
    shape_channels: tuple[Text, Text] | None = None
    uncertainty: UncertaintyRules = UncertaintyRules()


class ModelRule(_Frozen):
    """One regression model ε(x) of a hypothesis; x in the file's units (Hz, %, ratio)."""

    mode: Text
    parameter: Literal["frequency", "damping", "ratio"]
    form: Literal["linear", "exponential", "power", "polynomial", "forward"]
    a: float | None = None
    b: float | None = None
    coefficients: tuple[float, ...] | None = Field(None, max_length=MAX_COEFFICIENTS)
    domain: RisingBand | None = None
    """Polynomial: the x range (file units) on which the model is monotone; inverting
    (e.g. ε = 0 for validation) takes the solution inside it. Forward: the ε range it was
    calibrated on (monotone there)."""
    r: float | None = Field(None, ge=-1, le=1)
    """Fit quality (correlation coefficient √R²), informative."""
    scatter: float | None = Field(None, ge=0)
    """Standard deviation (x units: Hz, %, ratio) of the parameter about the model beyond
    the trip's own identification uncertainty, as calibration measured it; needed by
    ``decision.method: likelihood``."""

    @model_validator(mode="after")
    def _coefficients(self) -> ModelRule:
        if self.form in ("polynomial", "forward"):
            if self.coefficients is None or len(self.coefficients) < 2:
                raise ValueError(f"a {self.form} model needs 'coefficients' (at least two, rising powers)")
            if self.a is not None or self.b is not None:
                raise ValueError(f"a {self.form} model takes 'coefficients', not 'a'/'b'")
            if self.form == "forward" and self.domain is None:
                raise ValueError("a forward model needs its 'domain' (the calibrated ε range)")
        else:
            if self.a is None or self.b is None:
                raise ValueError(f"a {self.form} model needs both 'a' and 'b'")
            if self.coefficients is not None:
                raise ValueError(f"a {self.form} model takes 'a' and 'b', not 'coefficients'")
            if self.domain is not None:
                raise ValueError(f"a {self.form} model takes no 'domain' (polynomials only)")
            if self.form in ("exponential", "power") and self.a <= 0:
                raise ValueError(f"a {self.form} model needs a > 0, got {self.a}")
            if self.a == 0 or (self.b == 0 and self.form != "linear"):
                raise ValueError(f"a {self.form} model with a zero coefficient cannot be inverted")
        if self.form in ("polynomial", "forward") and self.domain is not None \
                and not self.curve.monotone():
            raise ValueError(f"the {self.form} model is not monotone on its domain "
                             f"{list(self.domain)}: it cannot be inverted there")
        return self

    @property
    def curve(self) -> Curve:
        if self.form in ("polynomial", "forward"):
            return FORMS[self.form](self.coefficients, self.domain)
        return FORMS[self.form](self.a, self.b)

    @property
    def unit(self) -> str:
        return PARAMETER_UNITS[self.parameter]


class ExpectationRule(_Frozen):
    """A value a hypothesis predicts for a parameter it has no model for, in the file's units
    (Hz, %, ratio). ``decision.method: paper``: a measurement outside ``value`` ±
    ``tolerance`` refuses the hypothesis. ``likelihood``: the measurement is one more term of
    the fit, with ``scatter`` (the std of the parameter about ``value`` beyond the trip's
    identification uncertainty)."""

    mode: Text
    parameter: Literal["frequency", "damping", "ratio"]
    value: float
    tolerance: float | None = Field(None, gt=0)
    scatter: float | None = Field(None, ge=0)

    @model_validator(mode="after")
    def _spread(self) -> ExpectationRule:
        if self.tolerance is None and self.scatter is None:
            raise ValueError("an expectation needs a 'tolerance' (method paper) or a 'scatter' "
                             "(method likelihood)")
        return self

    @property
    def unit(self) -> str:
        return PARAMETER_UNITS[self.parameter]


class HypothesisRule(_Frozen):
    description: Text
    dampers: tuple[Annotated[int, Field(ge=1, le=4)], ...] = Field(min_length=1)
    models: tuple[ModelRule, ...] = Field(min_length=1)
    expect: tuple[ExpectationRule, ...] = ()
    """Values expected under this hypothesis (a list, so a child file replaces it whole)."""


class DecisionRules(_Frozen):
    method: Literal["paper", "likelihood"] = "paper"
    """``paper``: the seed paper's §8 — mean and sample σ of the estimates, least σ wins.
    ``likelihood``: maximum likelihood per hypothesis from every measured parameter with its
    uncertainty, the hypothesis by likelihood (needs each model's ``scatter`` and
    ``identification.uncertainty``)."""
    k: float = Field(2.0, gt=0)
    """Coverage factor: ε = X̄ ± k·σ; the confidence follows from k (normal distribution)."""
    min_estimates: int = Field(2, ge=2)
    tie: Literal["first", "inconclusive"] = "first"
    tie_tolerance: float = Field(0.001, ge=0)
    epsilon_range: RisingBand = (0.0, 1.5)
    """ε (fraction of ε10) the rules can give; a verdict outside is no verdict (the rules were
    not made for this vehicle)."""
    max_width: float = Field(0.4, gt=0)
    """Widest ε interval (ε+kσ − (ε−kσ)) that still gives a verdict."""
    min_p_value: float = Field(0.001, ge=0, lt=1)
    """``likelihood``: below this p-value of the best hypothesis' χ² the rules do not describe
    the car: no verdict."""
    min_probability: float = Field(0.9, gt=0, le=1)
    """``likelihood``: the worn pair is named only when its hypothesis has at least this
    relative probability; otherwise the dampers of every hypothesis above 1 − this share
    are named."""
    digits: int = Field(2, ge=0, le=6)
    """Decimals of ε in reports and messages; the actions are decided on ε so rounded, so
    that equal printed values never lead to different actions."""

    @property
    def confidence(self) -> float:
        """Two-sided normal coverage of ±k·σ, fraction (k = 2 → 0.9545)."""
        return math.erf(self.k / math.sqrt(2.0))


def _condition(value: Any) -> Condition:
    if isinstance(value, Condition):
        return value
    return compile_condition(plain_text(value) if isinstance(value, str) else value)


ConditionField = Annotated[
    Condition,
    BeforeValidator(_condition),
    PlainSerializer(str, return_type=str),
    WithJsonSchema({"type": "string"}),
]


class ActionRuleModel(_Frozen):
    model_config = ConfigDict(arbitrary_types_allowed=True)

    when: ConditionField
    action: Text
    severity: Severity
    message: Annotated[Text, AfterValidator(check_message)]

    @property
    def rule(self) -> ActionRule:
        return ActionRule(self.when, self.action, self.severity, self.message)


class ExcitationRules(_Frozen):
    """Vehicle geometry of the geometric-filter check (m) and its limits (factor 0–1)."""

    bogie_half_distance_m: float = Field(8.25, gt=0)
    half_wheelbase_m: float = Field(1.25, gt=0)
    warn_below: float = Field(0.5, ge=0, le=1)
    refuse_below: float = Field(0.3, ge=0, le=1)


class ThresholdRules(_Frozen):
    """ε thresholds (fractions of ε10) named in the action rules as ``thresholds.inspect`` and
    ``thresholds.replace``; the fleet prognosis predicts when ε crosses ``replace``."""

    inspect: float = Field(0.8, gt=0, le=1)
    replace: float = Field(0.6, gt=0, le=1)

    @model_validator(mode="after")
    def _ordered(self) -> ThresholdRules:
        if self.replace >= self.inspect:
            raise ValueError(f"replace ({self.replace}) must be below inspect ({self.inspect})")
        return self


FormName = Literal["linear", "exponential", "power", "polynomial", "forward"]


class CalibrationRules(_Frozen):
    """How ``calibrate`` turns a modal table into models. ``forward`` (the default): the
    parameter x as a polynomial of ε (degree 1 or 2) fitted to every run with ε exact, kept as
    a model when its trend is significant (p < ``trend_p``), else an ``expect`` entry (mean ±
    ``expect_k`` × the std of the runs). The paper's forms (linear, exponential, power,
    polynomial ε(x), fitted through the state means as the paper did) are kept when |R| ≥
    ``min_r``; a left-out steady one becomes an expectation."""

    min_r: float = Field(0.96, ge=0, le=1)
    trend_p: float = Field(0.001, gt=0, lt=1)
    expect_k: float = Field(3.0, gt=0)
    forms: dict[Literal["frequency", "damping", "ratio"],
                Annotated[tuple[FormName, ...], Field(min_length=1)]] = {
        "frequency": ("forward",), "damping": ("forward",), "ratio": ("forward",)}

    @model_validator(mode="after")
    def _forward_alone(self) -> CalibrationRules:
        for parameter, forms in self.forms.items():
            if "forward" in forms and len(forms) > 1:
                raise ValueError(f"forms.{parameter}: 'forward' is fitted on its own (x of ε), "
                                 f"not among the paper's forms ε(x)")
        return self


class FitRecord(_Frozen):
    """One (hypothesis, mode, parameter) fit of a calibration: the chosen form (None when no
    form could be fitted), its R and number of points, and whether the rules use it."""

    hypothesis: Text
    mode: Text
    parameter: Literal["frequency", "damping", "ratio"]
    form: FormName | None
    r: float | None
    n: int
    """Runs (trips) with the mode identified; the fit goes through their mean per state."""
    used: bool
    note: Text = ""
    rms_epsilon: float | None = None
    """R.m.s. ε error of the single runs under the fitted model."""
    scatter: float | None = None
    """Std of the runs about the model beyond their identification σ (x units)."""
    id_sigma: float | None = None
    """R.m.s. of the runs' identification σ (x units)."""
    expect: ExpectationRule | None = None
    """The expectation written for a left-out fit whose values are steady across ε."""


class Provenance(_Frozen):
    """Where generated rules came from (written by ``calibrate``, informative)."""

    tool: Text
    date: Text
    source: Literal["vehicle", "recordings", "table"]
    inputs: tuple[Text, ...] = ()
    """Vehicle file, recording files or table file."""
    inputs_sha256: tuple[Text, ...] = ()
    speed_kmh: float | None = None
    """The recordings' speed (km/h), when they share one."""
    speeds_kmh: tuple[float, ...] = ()
    """The speeds of the virtual test's runs (km/h)."""
    track: Text | None = None
    seeds: tuple[int, ...] = ()
    minutes: float | None = None
    epsilons: tuple[float, ...] = ()
    min_r: float
    fits: tuple[FitRecord, ...] = ()


class PrognosisRules(_Frozen):
    """The fleet prognosis of when a car's ε crosses ``thresholds.replace``: the months of
    history it needs, and the smallest trip σ used as a weight (a trip σ comes from 2–4
    estimates and can be near 0 by chance). Its interval is ± ``decision.k`` σ."""

    min_months: int = Field(3, ge=2)
    sigma_floor: float = Field(0.05, gt=0)


class RuleSet(_Frozen):
    """A validated rule file. ``source`` is where it came from; ``sha256`` identifies its
    effective content (after ``extends``)."""

    schema_: Literal[1] = Field(alias="schema")
    name: Text
    description: Text = ""
    vehicle: Text = ""
    vehicles: tuple[Text, ...] = ()
    """The vehicle names (a recording's ``vehicle`` metadata) these rules were made for;
    ``analyse`` picks the rule set by them. Empty: made for no named vehicle (chosen only
    explicitly)."""
    channels: dict[Text, ChannelRule]
    recording: RecordingRules = RecordingRules()
    stretches: StretchRules = StretchRules()
    identification: IdentificationRules
    hypotheses: dict[Text, HypothesisRule] = Field(min_length=1)
    decision: DecisionRules = DecisionRules()
    thresholds: ThresholdRules = ThresholdRules()
    prognosis: PrognosisRules = PrognosisRules()
    actions: tuple[ActionRuleModel, ...] = ()
    comfort: ComfortRules = ComfortRules()
    excitation: ExcitationRules = ExcitationRules()
    calibration: CalibrationRules = CalibrationRules()
    provenance: Provenance | None = None

    model_config = ConfigDict(populate_by_name=True)
    _source: str = PrivateAttr("")

    @property
    def source(self) -> str:
        return self._source

    @property
    def sha256(self) -> str:
        """SHA-256 of the canonical JSON of the effective rules."""
        text = json.dumps(self.model_dump(mode="json", by_alias=True), sort_keys=True,
                          separators=(",", ":"), ensure_ascii=False)
        return hashlib.sha256(text.encode("utf-8")).hexdigest()

    @property
    def action_rules(self) -> tuple[ActionRule, ...]:
        return tuple(a.rule for a in self.actions)

    def load_settings(self) -> LoadSettings:
        """The ``channels`` and ``recording`` sections as ``recording.LoadSettings``."""
        r = self.recording
        return LoadSettings(
            channels=tuple(ChannelSpec(c.column, c.role, c.required, name=n)
                           for n, c in self.channels.items()),
            time_column=r.time_column,
            all_channels=r.all_channels,
            units=r.units,
            max_gap_s=r.max_gap_s,
            band_hz=self.identification.band_hz,
            min_fs_factor=r.min_fs_factor,
            min_duration_s=r.min_duration_s,
            flat_std=r.flat_std,
            clip_fraction=r.clip_fraction,
            max_abs_m_s2=r.max_abs_m_s2,
        )

    def stretch_settings(self) -> StretchSettings:
        """The ``stretches`` section as ``recording.stretches.StretchSettings``."""
        return StretchSettings(**self.stretches.model_dump())

    def oma_settings(self, channel_names: Sequence[str]) -> OmaSettings:
        """The ``identification`` section for a recording with ``channel_names`` (canonical
        names, in column order): % → fractions, names → indices. ``shape_channels`` is None when
        one of them is not recorded; a missing reference channel is an InputError; response
        channels not recorded are left out, and when none is recorded every channel responds."""
        ident = self.identification
        index = {n: i for i, n in enumerate(channel_names)}
        refs = ident.irf.references
        if refs is not None and not set(refs) <= index.keys():
            missing = next(r for r in refs if r not in index)
            raise InputError(
                f"{self.source}: identification.irf.references: channel {missing!r} is not in "
                f"the recording (has {', '.join(channel_names)})"
            )
        shape = ident.shape_channels
        responses = [index[r] for r in ident.irf.responses or () if r in index]
        return OmaSettings(
            band_hz=ident.band_hz,
            decimate=ident.decimate,
            oversampling=ident.oversampling,
            irf_method=ident.irf.method,
            irf_length_s=ident.irf.length_s,
            irf_cycles=ident.irf.cycles,
            estimate_length_s=ident.irf.estimate_length_s,
            estimate_cycles=ident.irf.estimate_cycles,
            irf_start_s=ident.irf.start_s,
            references=None if refs is None else tuple(index[r] for r in refs),
            responses=tuple(responses) or None,
            rd_trigger_std=ident.irf.rd_trigger_std,
            order_min=ident.orders.min,
            order_max=ident.orders.max,
            order_step=ident.orders.step,
            sub_band_ratio=ident.sub_band_ratio,
            sub_bands=None if ident.sub_bands is None else tuple(
                SubBand(b.band_hz, b.core_hz, b.irf_length_s, b.order_max, b.estimate_length_s)
                for b in ident.sub_bands),
            join_columns=ident.join_columns,
            partner_search=ident.partner_search,
            max_damping_ratio=ident.max_damping_pct / 100.0,
            freq_tol=ident.stability.frequency_pct / 100.0,
            damping_tol=ident.stability.damping_pct / 100.0,
            mac_min=ident.stability.mac_min,
            column_codes=ident.stability.column_codes,
            min_stable_poles=ident.min_stable_poles,
            min_fully_stable=ident.min_fully_stable,
            targets=tuple(ModeTarget(n, m.band_hz[0], m.band_hz[1], m.shape)
                          for n, m in ident.modes.items()),
            shape_channels=(index[shape[0]], index[shape[1]])
            if shape is not None and set(shape) <= index.keys() else None,
            uncertainty_blocks=ident.uncertainty.blocks,
            min_replicates=ident.uncertainty.min_found_pct / 100.0,
        )


def _cross_problems(rules: RuleSet) -> list[tuple[tuple, str]]:
    """Checks between sections: (key path, problem)."""
    modes = rules.identification.modes
    channels = {n: c for n, c in rules.channels.items() if c.role not in MOTION_ROLES}
    found: list[tuple[tuple, str]] = []
    readers = {column_key(rules.recording.time_column): "recording.time_column"}
    for name, rule in rules.channels.items():
        first = readers.setdefault(column_key(rule.column), f"channel {name}")
        if first != f"channel {name}":
            found.append((("channels", name, "column"),
                          f"column {rule.column!r} is read by {first} already; expected a "
                          "distinct column for each channel (names match without case and "
                          "unit)"))
    for name, hyp in rules.hypotheses.items():
        for i, model in enumerate(hyp.models):
            if model.mode not in modes:
                found.append((("hypotheses", name, "models", i, "mode"),
                              f"unknown mode {model.mode!r}; expected one of {', '.join(modes)}"))
        seen = set()
        for i, rule in enumerate(hyp.expect):
            where = ("hypotheses", name, "expect", i)
            if rule.mode not in modes:
                found.append((where + ("mode",), _unknown("mode", rule.mode, list(modes))))
            elif (rule.mode, rule.parameter) in seen:
                found.append((where, f"{rule.mode}.{rule.parameter} is expected twice"))
            seen.add((rule.mode, rule.parameter))
    names = [("shape_channels",), ("irf", "references"), ("irf", "responses")]
    for key in names:
        value = rules.identification
        for part in key:
            value = getattr(value, part)
        for i, ch in enumerate(value or ()):
            if ch not in channels:
                found.append((("identification", *key, i),
                              f"unknown channel {ch!r}; expected one of {', '.join(channels)}"))
    ident = rules.identification
    if ident.shape_channels and ident.irf.responses and \
            set(ident.shape_channels) <= set(channels) and \
            not set(ident.shape_channels) <= set(ident.irf.responses):
        found.append((("identification", "shape_channels"),
                      f"{list(ident.shape_channels)} must be among identification.irf.responses "
                      f"{list(ident.irf.responses)}: a mode shape has entries for responses only"))
    low, high = ident.band_hz
    for i, sub in enumerate(ident.sub_bands or ()):
        if not (low <= sub.band_hz[0] and sub.band_hz[1] <= high):
            found.append((("identification", "sub_bands", i, "band_hz"),
                          f"{list(sub.band_hz)} Hz must lie inside identification.band_hz "
                          f"{[low, high]}"))
        if sub.order_max is not None and sub.order_max < ident.orders.min:
            found.append((("identification", "sub_bands", i, "order_max"),
                          f"{sub.order_max} is below identification.orders.min "
                          f"{ident.orders.min}"))
    if ident.sub_bands and not cores_tile(ident.sub_bands, ident.band_hz):
        found.append((("identification", "sub_bands"),
                      f"the cores {[list(b.core_hz) for b in ident.sub_bands]} Hz must tile "
                      f"identification.band_hz {[low, high]} in rising order, each starting where "
                      "the one before ends (a mode is kept from one core only)"))
    found += _likelihood_problems(rules)
    for i, action in enumerate(rules.actions):
        for n in sorted(action.when.names):
            head, _, param = n.partition(".")
            if param in PARAMETER_UNITS and head not in modes and head not in ("comfort", "excitation"):
                found.append((("actions", i, "when"), f"unknown mode {head!r} in {action.when.text!r}; "
                              f"expected one of {', '.join(modes)}"))
    return found


def _likelihood_problems(rules: RuleSet) -> list[tuple[tuple, str]]:
    """What ``decision.method: likelihood`` needs: the trip's uncertainty, every model's and
    expectation's scatter, a domain for polynomials, and the same measured parameters
    (models or expectations) in every hypothesis, so that their likelihoods compare."""
    if rules.decision.method != "likelihood":
        return [(("hypotheses", name, "expect", i),
                 "decision.method paper refuses a hypothesis by an expectation's 'tolerance': "
                 "give one")
                for name, hyp in rules.hypotheses.items() for i, rule in enumerate(hyp.expect)
                if rule.tolerance is None]
    found: list[tuple[tuple, str]] = []
    if rules.identification.uncertainty.blocks < 2:
        found.append((("identification", "uncertainty", "blocks"),
                      "decision.method likelihood needs the trip's uncertainty: blocks ≥ 2"))
    keys = {}
    for name, hyp in rules.hypotheses.items():
        for part, entries in (("models", hyp.models), ("expect", hyp.expect)):
            for i, entry in enumerate(entries):
                if entry.scatter is None:
                    found.append((("hypotheses", name, part, i),
                                  "decision.method likelihood needs its 'scatter' (run calibrate)"))
                if getattr(entry, "form", None) == "polynomial" and entry.domain is None:
                    found.append((("hypotheses", name, part, i),
                                  "decision.method likelihood needs the polynomial's 'domain'"))
        keys[name] = sorted({f"{e.mode}.{e.parameter}" for e in (*hyp.models, *hyp.expect)})
    first, *others = rules.hypotheses
    for name in others:
        if keys[name] != keys[first]:
            found.append((("hypotheses", name),
                          f"decision.method likelihood compares hypotheses on the same "
                          f"parameters: {name} has {', '.join(keys[name])}, {first} has "
                          f"{', '.join(keys[first])}"))
    return found


def _unknown(kind: str, got: str, allowed: Sequence[str]) -> str:
    hint = difflib.get_close_matches(got, allowed, n=1)
    tail = f"did you mean {hint[0]!r}?" if hint else f"expected one of {', '.join(allowed)}"
    return f"unknown {kind} {got!r}; {tail}"


def resolve_rules_path(path: str | Path | None) -> Path:
    """The rule file ``path``; a bare name that is no file here (``sample-vehicle`` or
    ``sample-vehicle.yaml``) is looked up among the packaged rule files; None = default.yaml."""
    if path is None:
        return packaged_rules_dir() / "default.yaml"
    path = Path(path)
    if path.exists() or path.parent != Path("."):
        return path
    for candidate in (packaged_rules_dir() / path.name, packaged_rules_dir() / f"{path.name}.yaml"):
        if candidate.is_file():
            return candidate
    known = ", ".join(sorted(p.stem for p in packaged_rules_dir().glob("*.yaml")))
    raise RuleError(f"rule file {str(path)!r} not found, and no packaged rule set of that name "
                    f"(packaged: {known})")


def _problems(path: str | Path | None) -> tuple[RuleSet | None, list[str]]:
    name = str(resolve_rules_path(path))
    data, lines = load_yaml_extending(name, (packaged_rules_dir(),), RuleError)
    rules, found = problems(RuleSet, data, name, lines)
    if rules is None:
        return None, found
    cross = [_at(lines, key, text) for key, text in _cross_problems(rules)]
    if cross:
        return None, cross
    rules._source = name
    return rules, []


def _at(lines: LineMap, key: tuple, text: str) -> str:
    file, line = lines.where(key)
    return f"{file}:{line} {format_path(key)}: {text}"


def load_rules(path: str | Path | None = None) -> RuleSet:
    """Load and validate a rule file (None = the packaged ``default.yaml``; a bare name may
    be a packaged rule file, see ``resolve_rules_path``). RuleError of one line: the first
    problem as ``file:line key.path: what was expected``, and how many more."""
    rules, found = _problems(path)
    if rules is None:
        raise RuleError(first_problem(found, "`damper-report rules check`"))
    return rules


def check_rules(path: str | Path) -> list[str]:
    """Every problem of a rule file, one line each (empty when it is valid), for
    ``rules check``."""
    try:
        return _problems(path)[1]
    except RuleError as exc:
        return [str(exc)]


def effective_yaml(rules: RuleSet) -> str:
    """The effective rules (after ``extends``) as YAML, for ``rules show``; loads back to the
    same rules."""
    header = (f"# effective rules {rules.name!r} from {rules.source}\n"
              f"# sha256 {rules.sha256}\n# units: frequency Hz, damping %, ε fraction of ε10\n")
    body = yaml.safe_dump(rules.model_dump(mode="json", by_alias=True), sort_keys=False,
                          allow_unicode=True, width=100)
    return header + body
