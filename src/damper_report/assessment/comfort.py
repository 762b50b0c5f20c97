"""Ride-comfort indices from the car-body floor vertical acceleration, and their checks.

Indices (all from one vertical channel, in m/s²): ISO 2631 weighted r.m.s. a_w with crest
factor, MTVV and VDV; EN 12299 continuous comfort Cc_z and the vertical part N_MV,z of the mean
comfort; Sperling Wz; the share of Wb-weighted variance by band and the dominant frequencies.
They describe ride comfort as context and for fleet trends; they do not classify dampers.
``Grade`` and ``ComfortRules`` are the contract with the rule file.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
from pydantic import ConfigDict

from damper_report.errors import InputError, RuleError
from damper_report.jsonable import plain
from damper_report.yamlfile import Text

Severity = Literal["ok", "info", "warning", "alarm"]


@dataclass(frozen=True)
class Grade:
    """One band of a comfort scale: values below ``upper`` (``None`` = no upper limit) get
    ``label`` and ``severity``. Scales list their grades in rising order."""

    __pydantic_config__ = ConfigDict(extra="forbid", allow_inf_nan=False)

    upper: float | None
    label: Text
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
UIC513_NMV = (
    Grade(1.0, "very good"),
    Grade(2.0, "good"),
    Grade(4.0, "medium", "info"),
    Grade(5.0, "poor", "warning"),
    Grade(None, "very poor", "alarm"),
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

    __pydantic_config__ = ConfigDict(extra="forbid", allow_inf_nan=False)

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

    def __post_init__(self) -> None:
        """Checked when a rule file is loaded, so that ``rules check`` finds what ``analyse``
        would refuse (ValueError: pydantic reports it with file, line and key)."""
        if not 0 < self.window_s <= self.section_s:
            raise ValueError(f"window_s ({self.window_s}) must be > 0 and at most section_s "
                             f"({self.section_s})")
        low, high = self.bending_band_hz
        if not 0 < low < high:
            raise ValueError(f"bending_band_hz {list(self.bending_band_hz)}: expected 0 < low < high")
        if not 0 < self.bending_share_limit <= 1:
            raise ValueError(f"bending_share_limit ({self.bending_share_limit}): expected 0-1")
        for name in ("cc_scale", "nmv_scale", "sperling_scale", "iso_scale"):
            uppers = [g.upper for g in getattr(self, name)]
            if not uppers or uppers[-1] is not None or None in uppers[:-1] or \
                    any(a >= b for a, b in zip(uppers[:-2], uppers[1:-1])):
                raise ValueError(f"{name}: grades must rise, with 'upper: null' on the last "
                                 f"only (got {uppers})")


_SCALE_NAMES = {
    EN12299_CC: "EN 12299:2009 (informative)",
    EN12299_NMV: "EN 12299:2009",
    UIC513_NMV: "UIC 513 (1994)",
    SPERLING_GB5599: "GB 5599",
    ISO2631_REACTION: "ISO 2631-1:1997 Annex C",
}

MTVV_WINDOW_S = 1.0
"""Running r.m.s. window of the ISO 2631-1 maximum transient vibration value (s)."""
CREST_LIMIT, MTVV_RATIO_LIMIT, VDV_RATIO_LIMIT = 9.0, 1.5, 1.75
"""ISO 2631-1 §6.3: above these the basic r.m.s. method underestimates; report MTVV and VDV."""
SUSPENSION_BAND_HZ = (0.5, 3.0)
"""Car-body rigid modes (bounce, pitch) on the secondary suspension (Hz)."""
SENSITIVE_BAND_HZ = (4.0, 8.0)
"""Where seated and standing people are most sensitive to vertical vibration (Hz)."""
WELCH_SEGMENT_S = 20.0
"""Welch segment length for the spectra (s): about 0.05 Hz resolution."""
N_DOMINANT = 3


def grade(value: float, scale: tuple[Grade, ...]) -> Grade:
    """The grade of ``value`` on ``scale``: the first whose ``upper`` exceeds it, so a value
    equal to a limit takes the higher grade."""
    for g in scale:
        if g.upper is None or value < g.upper:
            return g
    top = f"ends at {scale[-1].upper:g}" if scale else "is empty"
    raise RuleError(
        f"comfort scale {top} without an open top grade (upper: null); cannot grade {value:g}"
    )


def scale_text(scale: tuple[Grade, ...], unit: str = "") -> str:
    """The scale in words, e.g. ``< 0.2 m/s² very comfortable; 0.2–0.3 comfortable; …``."""
    u = f" {unit}" if unit else ""
    parts, lower = [], None
    for g in scale:
        if g.upper is None:
            parts.append(f"≥ {lower:g}{u} {g.label}" if lower is not None else g.label)
        elif lower is None:
            parts.append(f"< {g.upper:g}{u} {g.label}")
        else:
            parts.append(f"{lower:g}–{g.upper:g}{u} {g.label}")
        lower = g.upper
    return "; ".join(parts)


def _scale_name(scale: tuple[Grade, ...]) -> str:
    return _SCALE_NAMES.get(tuple(scale), "rule-file scale")


@dataclass(frozen=True)
class ComfortCheck:
    """One comfort figure as the report shows it: value, grade on its scale, and why."""

    name: str
    value: float
    unit: str
    grade: str
    severity: Severity
    standard: str
    """Which standard defines the index, and which scale graded it."""
    limits: str
    """The scale or limit, in words."""
    note: str = ""


@dataclass(frozen=True)
class BandShare:
    """Share (fraction) of the Wb-weighted variance between ``low_hz`` and ``high_hz``."""

    name: str
    low_hz: float
    high_hz: float
    share: float


@dataclass(frozen=True)
class ComfortResult:
    """Comfort indices of one car-body floor vertical acceleration record.

    Accelerations in m/s², VDV in m/s^1.75, frequencies in Hz, shares as fractions.
    """

    fs_hz: float
    duration_s: float
    aw_weighting: str
    """Weighting of the ISO 2631 a_w: ``Wb_iso2631_4`` or ``Wk``."""
    aw: float
    crest_factor: float
    mtvv: float
    vdv: float
    mtvv_ratio: float
    """MTVV / a_w."""
    vdv_ratio: float
    """VDV / (a_w · T^¼)."""
    basic_method_valid: bool
    """ISO 2631-1: crest ≤ 9, MTVV/a_w ≤ 1.5 and VDV ratio ≤ 1.75; otherwise MTVV and VDV are
    required alongside a_w."""
    cc_max: float
    cc_p95: float
    nmv_z: float
    """Largest N_MV,z over the sections: the vertical contribution 6·a_ZP95^Wb only, a lower
    bound of the EN 12299 mean comfort N_MV."""
    nmv_z_sections: tuple[float, ...]
    nmv_section_s: float
    """Length each N_MV,z section actually covers (s); below ``section_s`` for a short record."""
    wz: float
    bands: tuple[BandShare, ...]
    bending_share: float
    bending_peak_hz: float | None
    """Frequency of the largest Wb-weighted spectral line in the bending band (Hz)."""
    dominant_hz: tuple[float, ...]
    """Highest peaks of the unweighted car-body spectrum, strongest first (Hz)."""
    checks: tuple[ComfortCheck, ...]
    notes: tuple[str, ...]
    """Remarks on the record as a whole (sample rate, record length)."""

    def values(self) -> dict[str, float]:
        """The indices the action rules can test, by name."""
        return {
            "cc_max": self.cc_max,
            "cc_p95": self.cc_p95,
            "nmv_z": self.nmv_z,
            "wz": self.wz,
            "aw": self.aw,
            "crest_factor": self.crest_factor,
            "mtvv": self.mtvv,
            "vdv": self.vdv,
            "bending_share": self.bending_share,
        }


def _checked_signal(az: np.ndarray, fs_hz: float, rules: ComfortRules) -> np.ndarray:
    """``az`` as a float array after the checks a user's data can fail."""
    x = np.asarray(az, dtype=float)
    if x.ndim != 1:
        raise InputError(f"car-body acceleration: expected one channel, got shape {x.shape}")
    if not (np.isfinite(fs_hz) and fs_hz > 0):
        raise InputError(f"car-body acceleration: sample rate must be positive, got {fs_hz} Hz")
    bad = np.flatnonzero(~np.isfinite(x))
    if bad.size:
        raise InputError(
            f"car-body acceleration: {bad.size} non-finite samples (first at sample {bad[0]},"
            f" t = {bad[0] / fs_hz:.2f} s); expected numbers in m/s²"
        )
    if rules.window_s <= 0 or rules.section_s < rules.window_s:
        raise RuleError(
            f"comfort: window_s ({rules.window_s:g} s) must be positive and section_s"
            f" ({rules.section_s:g} s) at least as long"
        )
    shortest_s = max(rules.window_s, MTVV_WINDOW_S)
    if x.size < round(shortest_s * fs_hz):
        raise InputError(
            f"car-body acceleration: {x.size / fs_hz:.1f} s is shorter than the"
            f" {shortest_s:g} s comfort window"
        )
    if np.ptp(x) == 0:
        raise InputError("car-body acceleration is constant (dead sensor?): nothing to assess")
    return x


def _running_rms(x: np.ndarray, n: int) -> np.ndarray:
    """r.m.s. over every window of ``n`` consecutive samples (linear integration)."""
    c = np.concatenate(([0.0], np.cumsum(x * x)))
    return np.sqrt(np.maximum(c[n:] - c[:-n], 0.0) / n)


def _block_rms(x: np.ndarray, n: int) -> np.ndarray:
    """r.m.s. of each complete block of ``n`` consecutive samples."""
    k = x.size // n
    return np.sqrt(np.mean(x[: k * n].reshape(k, n) ** 2, axis=1))


def _mean_comfort(
    a_wb: np.ndarray, fs_hz: float, rules: ComfortRules
) -> tuple[tuple[float, ...], float, str]:
    """N_MV,z = 6·a_ZP95 per section, the section length used (s), and a note on coverage."""
    blocks = _block_rms(a_wb, round(rules.window_s * fs_hz))
    per_section = round(rules.section_s / rules.window_s)
    n_sections = blocks.size // per_section
    if n_sections == 0:
        used_s = blocks.size * rules.window_s
        note = (
            f"record shorter than one {rules.section_s:g} s section: N_MV,z from the"
            f" {blocks.size} complete {rules.window_s:g} s blocks ({used_s:g} s) there are,"
            f" instead of {per_section}; an indication only"
        )
        return (6.0 * float(np.percentile(blocks, 95)),), used_s, note
    sections = blocks[: n_sections * per_section].reshape(n_sections, per_section)
    values = tuple(6.0 * float(v) for v in np.percentile(sections, 95, axis=1))
    unused_s = a_wb.size / fs_hz - n_sections * rules.section_s
    note = (
        f"{n_sections} sections of {rules.section_s:g} s, the largest reported"
        if n_sections > 1
        else f"one section of {rules.section_s:g} s"
    )
    if unused_s >= rules.window_s:
        note += f"; the last {unused_s:.0f} s (less than a section) not used"
    return values, rules.section_s, note


def _welch(x: np.ndarray, fs_hz: float) -> tuple[np.ndarray, np.ndarray]:
    nperseg = min(x.size, 2 ** round(np.log2(WELCH_SEGMENT_S * fs_hz)))
    import scipy.signal

    return scipy.signal.welch(x, fs_hz, nperseg=nperseg)


def _band_share(f: np.ndarray, psd: np.ndarray, band: tuple[float, float]) -> float:
    inside = (f >= band[0]) & (f <= band[1])
    return float(psd[inside].sum() / psd.sum())


def _dominant(x: np.ndarray, fs_hz: float) -> tuple[float, ...]:
    """The strongest clear peaks of the unweighted spectrum between 0.3 Hz and fs/2.5: each
    stands at least half its height above the valleys around it (no noise ripple)."""
    f, psd = _welch(x, fs_hz)
    import scipy.signal

    peaks, props = scipy.signal.find_peaks(psd, prominence=0.0)
    clear = props["prominences"] >= 0.5 * psd[peaks]
    peaks = peaks[clear & (f[peaks] >= 0.3) & (f[peaks] <= fs_hz / 2.5)]
    strongest = peaks[np.argsort(psd[peaks], kind="stable")[::-1][:N_DOMINANT]]
    return tuple(float(v) for v in f[strongest])


def comfort_indices(az: np.ndarray, fs_hz: float, rules: ComfortRules) -> ComfortResult:
    """Comfort indices and graded checks from the car-body floor vertical acceleration ``az``
    (m/s², sampled at ``fs_hz`` Hz), with the settings and scales of ``rules``."""
    # the filters load with the first comfort computed: the rule files' comfort section
    # (ComfortRules) is read without them
    from damper_report.assessment.weighting import DEFINED_UP_TO_HZ, apply_weighting

    x = _checked_signal(az, fs_hz, rules)
    duration_s = x.size / fs_hz
    notes = []
    if fs_hz < 2 * DEFINED_UP_TO_HZ:
        notes.append(
            f"sampled at {fs_hz:g} Hz: the weightings are defined up to {DEFINED_UP_TO_HZ:g} Hz,"
            f" but the record holds vibration only up to about fs/2.5 = {fs_hz / 2.5:g} Hz"
            " (anti-alias filter); weighting above that is meaningless and weighted values"
            " miss any content there"
        )

    aw_name = "Wb_iso2631_4" if rules.weighting == "Wb" else "Wk"
    a_iso = apply_weighting(aw_name, x, fs_hz)
    aw = float(np.sqrt(np.mean(a_iso**2)))
    crest = float(np.max(np.abs(a_iso)) / aw)
    mtvv = float(np.max(_running_rms(a_iso, round(MTVV_WINDOW_S * fs_hz))))
    vdv = float(np.sum(a_iso**4) / fs_hz) ** 0.25
    mtvv_ratio, vdv_ratio = mtvv / aw, vdv / (aw * duration_s**0.25)
    basic_valid = (
        crest <= CREST_LIMIT and mtvv_ratio <= MTVV_RATIO_LIMIT and vdv_ratio <= VDV_RATIO_LIMIT
    )

    a_wb = apply_weighting("Wb_en12299", x, fs_hz)
    cc = _running_rms(a_wb, round(rules.window_s * fs_hz))
    cc_max, cc_p95 = float(cc.max()), float(np.percentile(cc, 95))
    nmv_sections, nmv_section_s, nmv_note = _mean_comfort(a_wb, fs_hz, rules)
    if nmv_section_s < rules.section_s:
        notes.append(nmv_note)

    wz = 4.42 * float(np.sqrt(np.mean(apply_weighting("Bz_sperling", x, fs_hz) ** 2))) ** 0.3

    f, psd = _welch(a_wb, fs_hz)
    bands = tuple(
        BandShare(name, float(lo), float(hi), _band_share(f, psd, (lo, hi)))
        for name, (lo, hi) in (
            ("suspension", SUSPENSION_BAND_HZ),
            ("human-sensitive", SENSITIVE_BAND_HZ),
            ("car-body bending", rules.bending_band_hz),
        )
    )
    in_bending = (f >= rules.bending_band_hz[0]) & (f <= rules.bending_band_hz[1])
    bending_peak = float(f[in_bending][np.argmax(psd[in_bending])]) if in_bending.any() else None

    indices = dict(
        fs_hz=float(fs_hz),
        duration_s=duration_s,
        aw_weighting=aw_name,
        aw=aw,
        crest_factor=crest,
        mtvv=mtvv,
        vdv=vdv,
        mtvv_ratio=mtvv_ratio,
        vdv_ratio=vdv_ratio,
        basic_method_valid=basic_valid,
        cc_max=cc_max,
        cc_p95=cc_p95,
        nmv_z=max(nmv_sections),
        nmv_z_sections=nmv_sections,
        nmv_section_s=nmv_section_s,
        wz=wz,
        bands=bands,
        bending_share=bands[2].share,
        bending_peak_hz=bending_peak,
        dominant_hz=_dominant(x, fs_hz),
    )
    checks = _checks(indices, nmv_note, rules)
    return ComfortResult(**indices, checks=checks, notes=tuple(notes))


def _graded(
    name: str, value: float, unit: str, scale: tuple[Grade, ...], standard: str, note: str
) -> ComfortCheck:
    """A check graded on ``scale``; ``standard`` names the index, the scale's name is added."""
    g = grade(value, scale)
    return ComfortCheck(
        name=name,
        value=value,
        unit=unit,
        grade=g.label,
        severity=g.severity,
        standard=f"{standard}; scale: {_scale_name(scale)}",
        limits=scale_text(scale, unit),
        note=note,
    )


def _iso_limit(name: str, value: float, unit: str, clause: str, above: bool, limits: str,
               note: str) -> ComfortCheck:
    """One of the three conditions of the ISO 2631-1 basic r.m.s. method (``limits``); when
    ``above`` it, the basic method alone is not sufficient."""
    return ComfortCheck(name=name, value=value, unit=unit,
                        grade="above limit" if above else "within limit",
                        severity="info" if above else "ok",
                        standard=f"ISO 2631-1:1997 {clause}", limits=limits, note=note)


def _checks(v: dict[str, Any], nmv_note: str, rules: ComfortRules) -> tuple[ComfortCheck, ...]:
    """The graded checks of the indices ``v`` (the fields of a ``ComfortResult``)."""
    ms2, running = "m/s²", f"{rules.window_s:g}-s running r.m.s. of Wb-weighted a_z"
    cc_std = "EN 12299:2009 continuous comfort"
    iso = "ISO 2631-4, Wb" if v["aw_weighting"] == "Wb_iso2631_4" else "ISO 2631-1, Wk"
    over_limits = [text for text, over in (
        (f"crest factor {v['crest_factor']:.1f} > {CREST_LIMIT:g}",
         v["crest_factor"] > CREST_LIMIT),
        (f"MTVV/a_w {v['mtvv_ratio']:.2f} > {MTVV_RATIO_LIMIT:g}",
         v["mtvv_ratio"] > MTVV_RATIO_LIMIT),
        (f"VDV/(a_w·T^¼) {v['vdv_ratio']:.2f} > {VDV_RATIO_LIMIT:g}",
         v["vdv_ratio"] > VDV_RATIO_LIMIT)) if over]
    lo, hi = rules.bending_band_hz
    over = v["bending_share"] > rules.bending_share_limit
    peak = v["bending_peak_hz"]
    at_peak = f" (largest line at {peak:.2f} Hz)" if peak is not None else ""
    return (
        _graded("Cc_z max", v["cc_max"], ms2, rules.cc_scale, cc_std, f"maximum of the {running}"),
        _graded(
            "Cc_z p95", v["cc_p95"], ms2, rules.cc_scale, cc_std,
            f"95th percentile of the {running}",
        ),
        _graded(
            "N_MV,z (vertical part)", v["nmv_z"], "", rules.nmv_scale,
            "EN 12299:2009 mean comfort, standard method, vertical term 6·a_ZP95^Wb only",
            "vertical contribution only: the lateral and longitudinal terms are not measured,"
            f" so this is a lower bound of N_MV; {nmv_note}",
        ),
        _graded(
            "Sperling Wz (vertical)", v["wz"], "", rules.sperling_scale,
            "Sperling ride index, DB/ORE filter form B_z: Wz = 4.42·a_rms^0.3",
            "over the whole record",
        ),
        _graded(
            f"a_w ({iso})", v["aw"], ms2, rules.iso_scale, f"ISO 2631 weighted r.m.s. ({iso})",
            "basic r.m.s. method valid (crest factor, MTVV and VDV ratios within their limits)"
            if not over_limits else
            f"basic r.m.s. method not sufficient ({'; '.join(over_limits)}): report MTVV and "
            "VDV with a_w",
        ),
        _iso_limit("crest factor", v["crest_factor"], "", "§6.3",
                   v["crest_factor"] > CREST_LIMIT, f"crest factor ≤ {CREST_LIMIT:g}",
                   "peak / r.m.s. of the weighted a_z"),
        _iso_limit("MTVV", v["mtvv"], ms2, "§6.3.1", v["mtvv_ratio"] > MTVV_RATIO_LIMIT,
                   f"MTVV/a_w ≤ {MTVV_RATIO_LIMIT:g}",
                   f"largest {MTVV_WINDOW_S:g}-s running r.m.s.; MTVV/a_w = {v['mtvv_ratio']:.2f}"),
        _iso_limit("VDV", v["vdv"], "m/s^1.75", "§6.3.2", v["vdv_ratio"] > VDV_RATIO_LIMIT,
                   f"VDV/(a_w·T^¼) ≤ {VDV_RATIO_LIMIT:g}",
                   f"over T = {v['duration_s']:.0f} s; VDV/(a_w·T^¼) = {v['vdv_ratio']:.2f}"),
        ComfortCheck(
            name=f"Wb share {lo:g}–{hi:g} Hz",
            value=100.0 * v["bending_share"],
            unit="%",
            grade="above limit" if over else "within limit",
            severity="warning" if over else "ok",
            standard="project check; design practice keeps the car-body first vertical bending"
            " above about 8–10 Hz",
            limits=f"> {100 * rules.bending_share_limit:g} % of the Wb-weighted variance",
            note=f"share of the Wb-weighted variance{at_peak}. A strong line here is most likely"
            " car-body bending, on the Wb maximum: not a suspension mode and not a damper"
            " symptom. No comfort standard defines a 'deficient' band; compare with the car's"
            " bending-frequency specification",
        ),
    )


def comfort_to_dict(result: ComfortResult) -> dict[str, Any]:
    """``result`` as plain JSON types (lists, floats, strings), in a fixed order."""
    return plain(result)


