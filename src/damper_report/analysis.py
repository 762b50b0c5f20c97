"""``analyse(recording, rules) -> TripResult``: the one place that wires the chain
load → steady stretches → identify (pooled over them) → excitation → comfort → assess. The CLI, the fleet run and calibrate all call it, so they
can never disagree.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
from scipy import signal

from . import __version__
from .assessment.comfort import ComfortResult, comfort_indices, comfort_to_dict
from .assessment.excitation import effective_factor, filter_factor
from .assessment.hypotheses import (
    Assessment,
    ModalValues,
    assess,
    assessment_to_dict,
    observed_from_identification,
)
from .assessment.rulebook import RuleChoice
from .assessment.ruleset import RuleSet
from .jsonable import plain
from .oma import Identification, identify
from .oma.values import OmaSettings
from .oma.serialize import identification_to_dict
from .recording import Recording, TripMeta, with_channel_overrides
from .recording.load import table_recording
from .recording.peek import table_vehicle
from .recording.stretches import Stretch, check_steady, stretches, whole_record
from .recording.tables import Table, read_table

JSON_SCHEMA = "damper-report/trip@2"
PROFILE_POINTS = 3600
"""Most points of the speed profile kept for the reports (one a second up to an hour)."""


@dataclass(frozen=True)
class ChannelStats:
    """Statistics of one channel over the whole record (m/s²)."""

    name: str
    role: str | None
    mean: float
    rms: float
    std: float
    peak: float


@dataclass(frozen=True, eq=False)
class Spectra:
    """Welch auto-spectra of every channel: ``psd`` is (n_freq, n_channels) in (m/s²)²/Hz."""

    frequency_hz: np.ndarray
    psd: np.ndarray


@dataclass(frozen=True)
class ModeFit:
    """One identification of a service trip whose modes are fitted over different stretches:
    the named ``modes`` taken from it, its ``stretches`` (count, total s) and ``settings``;
    ``diagram``: the fit the stabilisation diagram and the settings appendix show."""

    modes: tuple[str, ...]
    stretches: int
    duration_s: float
    settings: OmaSettings
    diagram: bool


@dataclass(frozen=True, eq=False)
class TripResult:
    """Everything known about one analysed trip; the reports only show what is here."""

    meta: TripMeta
    channels: tuple[ChannelStats, ...]
    fs_hz: float
    duration_s: float
    spectra: Spectra
    identification: Identification
    assessment: Assessment
    comfort: ComfortResult | None
    excitation: tuple[tuple[str, float], ...]
    """Geometric-filter factor of each named mode at the trip's speed (0 = not excited)."""
    observed: tuple[tuple[str, ModalValues], ...]
    """The modal values the assessment used (modes refused for poor excitation left out)."""
    refused: str | None
    """Why the trip gets no verdict whatever its modes (no rule set made for its vehicle)."""
    rules_name: str
    rules_sha256: str
    tool_version: str
    warnings: tuple[str, ...]
    stretches: tuple[Stretch, ...] = ()
    """Every part of the record, used or not and why (a constant-speed trip: one, used)."""
    speed_profile: tuple[np.ndarray, np.ndarray] | None = None
    """Time (s) and speed (km/h, mean over each step) of a recording with a speed channel,
    at most ``PROFILE_POINTS`` points."""
    fits: tuple[ModeFit, ...] = ()
    """The identifications the named modes come from, when they differ (empty: one fit,
    over every steady stretch, for all)."""

    @property
    def inconclusive_reason(self) -> str | None:
        return self.assessment.inconclusive_reason

    @property
    def conclusive(self) -> bool:
        return self.assessment.inconclusive_reason is None


def load_trip(path: str | Path, rules: RuleSet, *, sheet: str | None = None,
              channel_overrides: Sequence[str] | None = None, all_channels: bool = False,
              band_hz: tuple[float, float] | None = None, table: Table | None = None) -> Recording:
    """Read and check a recording as the rule file says; ``channel_overrides`` are
    ``KEY=COLUMN`` items, ``all_channels`` takes every numeric column, ``band_hz`` (Hz)
    replaces the rule file's band for the sample-rate check; ``table``: the file's table when
    it is read already."""
    settings = rules.load_settings()
    if all_channels:   # general OMA: no railway limits (the identification checks rate and length)
        settings = replace(settings, all_channels=True, min_fs_factor=2.0, min_duration_s=0.0,
                           flat_std=0.0, drop_constant=True)
    if channel_overrides:
        settings = with_channel_overrides(settings, channel_overrides)
    if band_hz is not None:
        settings = replace(settings, band_hz=band_hz)
    path = Path(path)
    return table_recording(read_table(path, sheet) if table is None else table, path, settings)


def steady_stretches(recording: Recording, rules: RuleSet
                     ) -> tuple[tuple[Stretch, ...], tuple[Stretch, ...]]:
    """Every stretch of the recording and the steady ones (see ``recording.stretches``); a
    recording without a speed channel is one stretch at its metadata speed. InputError when
    no stretch is steady long enough, saying what the longest was."""
    if recording.speed_kmh is None:
        whole = whole_record(recording.data.shape[0], recording.fs_hz, recording.meta.speed_kmh)
        return whole, whole
    settings = rules.stretch_settings()
    found = stretches(recording.speed_kmh, recording.fs_hz, settings)
    return found, check_steady(found, settings, rules.recording.min_duration_s,
                               recording.meta.source or "recording")


def identify_recording(recording: Recording, rules: RuleSet,
                       band_hz: tuple[float, float] | None = None,
                       used: Sequence[Stretch] | None = None) -> Identification:
    """OMA-LSCE of every channel of ``recording`` over the ``used`` stretches (default: the
    steady ones), their correlation functions pooled, with the rule file's settings; with
    ``band_hz`` (Hz) only the named modes whose band lies inside it are looked for. With the
    speed known, the fit starts no earlier than the largest track delay between the first
    and the last wheelset among the stretches, past which the correlation functions are
    free decays."""
    if used is None:
        used = steady_stretches(recording, rules)[1]
    settings = rules.oma_settings(recording.channels)
    delay = _track_delay_s(used, rules)
    if delay is not None and delay > settings.irf_start_s:
        settings = replace(settings, irf_start_s=round(delay, 3))
    if band_hz is not None:
        low, high = float(band_hz[0]), float(band_hz[1])
        targets = tuple(t for t in settings.targets if low <= t.low_hz and t.high_hz <= high)
        settings = replace(settings, band_hz=(low, high), targets=targets)
    return identify(recording.data, recording.fs_hz, settings=settings,
                    segments=[(s.start, s.stop) for s in used])


def _track_delay_s(used: Sequence[Stretch], rules: RuleSet) -> float | None:
    """Time (s) the last wheelset runs behind the first at the slowest speed of the
    stretches, or None when a speed is unknown."""
    speeds = [s.min_speed_kmh for s in used]
    if any(v is None or v <= 0 for v in speeds):
        return None
    ex = rules.excitation
    return 2.0 * (ex.bogie_half_distance_m + ex.half_wheelbase_m) / (min(speeds) / 3.6)


def _targets(ident: Identification):
    """The named modes with a shape rule and the frequency (Hz) to check them at: as
    identified, else their band's centre."""
    for target in ident.settings.targets:
        if target.shape is not None:
            mode = ident.mode(target.name)
            yield target, mode.frequency_hz if mode else 0.5 * (target.low_hz + target.high_hz)


def _mode_stretches(found: tuple[Stretch, ...], steady: tuple[Stretch, ...],
                    ident: Identification, rules: RuleSet
                    ) -> tuple[tuple[Stretch, ...], dict[str, tuple[Stretch, ...]]]:
    """The excitation check of each steady stretch at its own speed: each named mode is
    identified from the stretches at whose speed the wheelbase lets the track excite it
    (factor at least ``refuse_below`` at its frequency), as long as they last
    ``recording.min_duration_s``; otherwise from every steady stretch, and the trip's check
    judges it (as for a constant-speed trip). Returns every stretch — one no mode uses
    refused for ``excitation``, the others naming the modes not taken from them (``weak``)
    — and the stretches of each mode."""
    ex = rules.excitation
    targets = list(_targets(ident))
    if len(steady) < 2:
        return found, {t.name: steady for t, _ in targets}
    by_mode = {}
    for target, f in targets:
        kept = tuple(s for s in steady if filter_factor(
            target.shape, f, s.mean_speed_kmh, ex.bogie_half_distance_m,
            ex.half_wheelbase_m) >= ex.refuse_below)
        enough = kept and sum(s.duration_s for s in kept) >= rules.recording.min_duration_s
        by_mode[target.name] = kept if enough else steady
    marked = []
    for s in found:
        if s.used:
            weak = tuple(n for n, kept in by_mode.items() if s not in kept)
            s = replace(s, weak=weak, reason="excitation" if weak and len(weak) == len(
                by_mode) else None)
        marked.append(s)
    return tuple(marked), by_mode


def _pooled_identification(recording: Recording, rules: RuleSet, steady: tuple[Stretch, ...],
                           first: Identification, by_mode: dict[str, tuple[Stretch, ...]]
                           ) -> tuple[Identification, tuple[ModeFit, ...]]:
    """Each named mode from the identification over its own stretches (``first`` is the one
    over every steady stretch); the diagram, the settings and the unnamed modes of the
    longest of those, and a note per mode taken from another; with the fits when they
    differ (see ``ModeFit``)."""
    sets = {}
    for name, used in by_mode.items():
        sets.setdefault(tuple(s.start for s in used), (used, []))[1].append(name)
    if all(used == steady for used, _ in sets.values()):
        return first, ()
    fits = {key: (first if used == steady else identify_recording(recording, rules, used=used),
                  used, names) for key, (used, names) in sets.items()}
    main, main_used, _ = max(fits.values(), key=lambda v: sum(s.duration_s for s in v[1]))
    taken = {n: fit for fit, _, names in fits.values() for n in names}
    modes = [m for m in main.modes if m.name is None or m.name not in taken]
    modes += [m for n, fit in taken.items() if (m := fit.mode(n)) is not None]
    missing = [m for n, fit in taken.items() for m in fit.missing if m.name == n]
    missing += [m for m in main.missing if m.name not in taken]
    notes = [f"{', '.join(names)}: from the {len(used)} steady stretches that excite it "
             f"({sum(s.duration_s for s in used):.0f} s), fit from {fit.settings.irf_start_s:g} s"
             for fit, used, names in fits.values()]
    shown = tuple(ModeFit(tuple(names), len(used), sum(s.duration_s for s in used), fit.settings,
                          fit is main) for fit, used, names in fits.values())
    return replace(main, modes=tuple(sorted(modes, key=lambda m: m.frequency_hz)),
                   missing=tuple(missing), notes=(*main.notes, *notes)), shown


def _channel_stats(recording: Recording) -> tuple[ChannelStats, ...]:
    x = recording.data
    return tuple(
        ChannelStats(name, role, float(col.mean()), float(np.sqrt(np.mean(col**2))),
                     float(col.std()), float(np.abs(col).max()))
        for name, role, col in zip(recording.channels, recording.roles, x.T)
    )


WELCH_SEGMENTS = 128
"""Welch segments of the trip spectra computed at a time (bounds the memory of a long
record; a trip of up to about 20 minutes is one such chunk)."""


def _spectra(recording: Recording) -> Spectra:
    """Welch auto-spectra of the whole record, about 0.05 Hz resolution (Hz,
    (m/s²)²/Hz), averaged over chunks of ``WELCH_SEGMENTS`` segments weighted by their
    number."""
    x, n = recording.data, recording.data.shape[0]
    nperseg = min(n, int(2 ** np.ceil(np.log2(recording.fs_hz * 20))))
    step = nperseg - nperseg // 2
    span = (WELCH_SEGMENTS - 1) * step + nperseg
    total, count, f = 0.0, 0, None
    for start in range(0, n - nperseg + 1, WELCH_SEGMENTS * step):
        part = x[start:start + span]
        f, psd = signal.welch(part, fs=recording.fs_hz, nperseg=nperseg, axis=0)
        segments = (part.shape[0] - nperseg) // step + 1
        if count == 0 and start + span >= n:
            return Spectra(f, psd)
        total, count = total + psd.astype(np.float64) * segments, count + segments
    return Spectra(f, total / count)


def _speeds_text(speeds: list[float], single: str = ".0f") -> str:
    """The speed (km/h, format ``single``) of one stretch, or the range of several."""
    return f"{speeds[0]:{single}} km/h" if len(speeds) == 1 else \
        f"{min(speeds):.0f}–{max(speeds):.0f} km/h"


def _excitation(by_mode: dict[str, tuple[Stretch, ...]], ident: Identification,
                rules: RuleSet) -> tuple[tuple[tuple[str, float], ...], list[str], set[str]]:
    """Geometric-filter factor of each named mode over its stretches (each at its own speed,
    see ``effective_factor``), warnings, and the modes refused because the track hardly
    excited them."""
    targets = list(_targets(ident))
    if not targets:
        return (), [], set()
    if any(v is None or v <= 0 for used in by_mode.values() for v in
           (s.mean_speed_kmh for s in used)):
        return (), ["trip speed unknown: the excitation of the modes was not checked"], set()
    ex = rules.excitation
    factors, warnings, refused = [], [], set()
    for target, f in targets:
        used = by_mode[target.name]
        speeds = [s.mean_speed_kmh for s in used]
        at = _speeds_text(speeds, "g")
        factor = effective_factor(
            [filter_factor(target.shape, f, v, ex.bogie_half_distance_m, ex.half_wheelbase_m)
             for v in speeds], [s.duration_s for s in used])
        factors.append((target.name, factor))
        if factor < ex.refuse_below:
            refused.add(target.name)
            warnings.append(f"{target.name} hardly excited at {at} (geometric filter "
                            f"{factor:.2f} < {ex.refuse_below:g} at {f:.2f} Hz): not used")
        elif factor < ex.warn_below:
            warnings.append(f"{target.name} weakly excited at {at} (geometric filter "
                            f"{factor:.2f} < {ex.warn_below:g} at {f:.2f} Hz)")
    return tuple(factors), warnings, refused


def calibrated_speeds(rules: RuleSet) -> tuple[float, float] | None:
    """The lowest and highest speed (km/h) the rules were calibrated at, when they say."""
    p = rules.provenance
    speeds = () if p is None else (p.speeds_kmh or ((p.speed_kmh,) if p.speed_kmh else ()))
    return (min(speeds), max(speeds)) if speeds else None


def _speed_warnings(by_mode: dict[str, tuple[Stretch, ...]], measured: set[str],
                    rules: RuleSet) -> list[str]:
    """A measured mode whose stretches ran outside the calibrated speeds, by more than the
    rule file's steady-speed tolerance (``stretches.speed_tolerance_kmh``: closer is the same
    speed): its models are extrapolated there."""
    span = calibrated_speeds(rules)
    if span is None:
        return []
    tolerance = rules.stretches.speed_tolerance_kmh
    out = []
    for name in sorted(measured):
        speeds = [s.mean_speed_kmh for s in by_mode.get(name, ()) if s.mean_speed_kmh]
        if speeds and (min(speeds) < span[0] - tolerance or max(speeds) > span[1] + tolerance):
            out.append(f"{name} measured at {_speeds_text(speeds)}, outside the speeds these "
                       f"rules were calibrated at ({span[0]:g}–{span[1]:g} km/h): its models are "
                       "extrapolated; calibrate --speeds to cover it")
    return out


def _speed_profile(recording: Recording) -> tuple[np.ndarray, np.ndarray] | None:
    """Time (s, step starts) and mean speed (km/h) per step of at least 1 s."""
    speed = recording.speed_kmh
    if speed is None:
        return None
    step = max(int(round(recording.fs_hz)), -(-speed.size // PROFILE_POINTS), 1)
    starts = np.arange(0, speed.size, step)
    counts = np.diff(np.append(starts, speed.size))
    return starts / recording.fs_hz, np.add.reduceat(speed.astype(np.float64), starts) / counts


def _level_warnings(recording: Recording, rules: RuleSet) -> list[str]:
    """A car-body channel too quiet for a car in service: most likely a file in g read as
    m/s² (the OMA verdict does not depend on the scale, ride comfort does)."""
    least = rules.recording.min_carbody_rms_m_s2
    out = []
    for i in recording.by_role("carbody"):
        rms = float(np.sqrt(np.mean(recording.data[:, i] ** 2)))
        if rms < least:
            out.append(f"{recording.channels[i]}: r.m.s. {rms:.3g} m/s² is implausibly low for a "
                       f"car in service (recording.min_carbody_rms_m_s2 {least:g}): if the file "
                       f"is in g, say 'units: g' in its metadata or label the column "
                       f"'[g]'; read as m/s², ride comfort would be 9.81 times too low")
    return out


def _comfort(recording: Recording, rules: RuleSet) -> ComfortResult | None:
    carbody = recording.by_role("carbody")
    if not rules.comfort.enabled or not carbody:
        return None
    return comfort_indices(recording.data[:, carbody[0]], recording.fs_hz, rules.comfort)


def analyse(recording: Recording, rules: RuleSet, refuse: str | None = None) -> TripResult:
    """Identify, check the excitation, compute comfort and assess one recorded trip;
    ``refuse``: a reason to give no verdict (see ``assessment.assess``)."""
    found, steady = steady_stretches(recording, rules)
    first = identify_recording(recording, rules, used=steady)
    found, by_mode = _mode_stretches(found, steady, first, rules)
    ident, fits = _pooled_identification(recording, rules, steady, first, by_mode)
    factors, warnings, refused = _excitation(by_mode, ident, rules)
    warnings = [*recording.notes, *warnings, *_speed_warnings(by_mode, set(ident.named), rules),
                *_level_warnings(recording, rules)]
    settings = ident.settings
    observed = {name: values for name, values
                in observed_from_identification(ident, settings.shape_channels).items()
                if name not in refused}
    if settings.shape_channels is None and rules.identification.shape_channels is not None:
        lead, trail = rules.identification.shape_channels
        warnings.append(f"{trail if lead in recording.channels else lead} not recorded: without "
                        "the front/rear amplitude ratio, two worn dampers (zeta2, zeta3) and all "
                        "four (zeta1) are told apart by frequency and damping alone, which the "
                        "mirror symmetry of the car makes unreliable")
    comfort = _comfort(recording, rules)
    extra = {f"excitation.{name}": factor for name, factor in factors}
    if comfort is not None:
        extra.update({f"comfort.{k}": v for k, v in comfort.values().items()})
    unused = {name: "not used: the track hardly excited it at this speed" for name in refused}
    assessment = assess(observed, rules, extra, unavailable=unused, refuse=refuse)
    return TripResult(
        meta=recording.meta, channels=_channel_stats(recording), fs_hz=recording.fs_hz,
        duration_s=recording.duration_s, spectra=_spectra(recording), identification=ident,
        assessment=assessment, comfort=comfort, excitation=factors,
        observed=tuple(observed.items()), refused=refuse, rules_name=rules.name,
        rules_sha256=rules.sha256, tool_version=__version__, warnings=tuple(warnings),
        stretches=found, speed_profile=_speed_profile(recording), fits=fits,
    )


def analyse_file(path: str | Path, rules: RuleSet | RuleChoice, *, sheet: str | None = None,
                 channel_overrides: Sequence[str] | None = None,
                 progress: Callable[[str, int, int], None] | None = None) -> TripResult:
    """``analyse`` of the recording at ``path`` with ``rules``, or with the rules that
    ``RuleChoice`` gives for the vehicle the recording names; ``progress(stage, done,
    total)`` is told each stage (reading, analysing)."""
    path = Path(path)
    tell = progress or (lambda stage, done, total: None)
    tell(f"{path.name}: reading", 0, 2)
    table = read_table(path, sheet)
    refuse = None
    if isinstance(rules, RuleChoice):
        rules, refuse = rules.for_vehicle(table_vehicle(table, path), str(path))
    recording = load_trip(path, rules, sheet=sheet, channel_overrides=channel_overrides,
                          table=table)
    tell(f"{path.name}: steady stretches, identification, assessment", 1, 2)
    result = analyse(recording, rules, refuse)
    tell(f"{path.name}: analysed", 2, 2)
    return result


def trip_to_dict(result: TripResult) -> dict:
    """The documented JSON of a trip (``JSON_SCHEMA``): deterministic, floats rounded."""
    names = [c.name for c in result.channels]
    return {
        "schema": JSON_SCHEMA,
        "tool_version": result.tool_version,
        "status": "ok" if result.conclusive else "inconclusive",
        "reason": result.inconclusive_reason,
        "meta": plain(result.meta),
        "rules": {"name": result.rules_name, "sha256": result.rules_sha256},
        "recording": {"fs_hz": plain(result.fs_hz), "duration_s": plain(result.duration_s),
                      "channels": plain(result.channels)},
        "identification": identification_to_dict(result.identification, names),
        "assessment": assessment_to_dict(result.assessment),
        "comfort": None if result.comfort is None else comfort_to_dict(result.comfort),
        "excitation": {name: plain(f) for name, f in result.excitation},
        "observed": {name: plain(values) for name, values in result.observed},
        "refused": result.refused,
        "warnings": list(result.warnings),
        **stretches_to_dict(result),
        "spectra": {"frequency_hz": plain(result.spectra.frequency_hz),
                    "psd": {n: plain(result.spectra.psd[:, i]) for i, n in enumerate(names)}},
    }


def stretches_to_dict(result: TripResult) -> dict:
    """The stretches of a trip (start and length in s, speeds in km/h, used, why not, the
    modes weakly excited at its speed) and its speed profile (null without a speed
    channel), for the JSON."""
    profile = result.speed_profile
    return {
        "stretches": [{"start_s": plain(s.start_s), "duration_s": plain(s.duration_s),
                       "mean_speed_kmh": plain(s.mean_speed_kmh),
                       "min_speed_kmh": plain(s.min_speed_kmh),
                       "max_speed_kmh": plain(s.max_speed_kmh), "used": s.used,
                       "reason": s.reason, "weak_modes": list(s.weak)}
                      for s in result.stretches],
        "speed_profile": None if profile is None else {"time_s": plain(profile[0]),
                                                       "speed_kmh": plain(profile[1])},
    }
