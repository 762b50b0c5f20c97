"""``analyse(recording, rules) -> TripResult``: the one place that wires the chain
load → identify → comfort → assess. The CLI, the fleet run and calibrate all call it, so they
can never disagree.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
from scipy import signal

from . import __version__
from .assessment.comfort import ComfortResult, comfort_indices, comfort_to_dict
from .assessment.excitation import filter_factor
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
from .oma.serialize import identification_to_dict
from .recording import Recording, TripMeta, with_channel_overrides
from .recording.load import table_recording
from .recording.peek import table_vehicle
from .recording.tables import Table, read_table

JSON_SCHEMA = "damper-report/trip@2"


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
    if channel_overrides:
        settings = with_channel_overrides(settings, channel_overrides)
    if all_channels:
        settings = replace(settings, all_channels=True)
    if band_hz is not None:
        settings = replace(settings, band_hz=band_hz)
    path = Path(path)
    return table_recording(read_table(path, sheet) if table is None else table, path, settings)


def identify_recording(recording: Recording, rules: RuleSet,
                       band_hz: tuple[float, float] | None = None) -> Identification:
    """OMA-LSCE of every channel of ``recording`` with the rule file's settings; with
    ``band_hz`` (Hz) only the named modes whose band lies inside it are looked for. With the
    trip's speed known, the fit starts no earlier than the track delay between the first and
    the last wheelset, past which the correlation functions are free decays."""
    settings = rules.oma_settings(recording.channels)
    delay = _track_delay_s(recording, rules)
    if delay is not None and delay > settings.irf_start_s:
        settings = replace(settings, irf_start_s=round(delay, 3))
    if band_hz is not None:
        low, high = float(band_hz[0]), float(band_hz[1])
        targets = tuple(t for t in settings.targets if low <= t.low_hz and t.high_hz <= high)
        settings = replace(settings, band_hz=(low, high), targets=targets)
    return identify(recording.data, recording.fs_hz, settings=settings)


def _track_delay_s(recording: Recording, rules: RuleSet) -> float | None:
    """Time (s) the last wheelset runs behind the first at the trip's speed, or None."""
    speed = recording.meta.speed_kmh
    if speed is None or speed <= 0:
        return None
    ex = rules.excitation
    return 2.0 * (ex.bogie_half_distance_m + ex.half_wheelbase_m) / (speed / 3.6)


def _channel_stats(recording: Recording) -> tuple[ChannelStats, ...]:
    x = recording.data
    return tuple(
        ChannelStats(name, role, float(col.mean()), float(np.sqrt(np.mean(col**2))),
                     float(col.std()), float(np.abs(col).max()))
        for name, role, col in zip(recording.channels, recording.roles, x.T)
    )


def _spectra(recording: Recording) -> Spectra:
    """Welch auto-spectra, about 0.05 Hz resolution (Hz, (m/s²)²/Hz)."""
    nperseg = min(recording.data.shape[0], int(2 ** np.ceil(np.log2(recording.fs_hz * 20))))
    f, psd = signal.welch(recording.data, fs=recording.fs_hz, nperseg=nperseg, axis=0)
    return Spectra(f, psd)


def _excitation(recording: Recording, ident: Identification, rules: RuleSet
                ) -> tuple[tuple[tuple[str, float], ...], list[str], set[str]]:
    """Geometric-filter factor of each named mode at the trip's speed, warnings, and the
    modes refused because the track hardly excited them."""
    speed = recording.meta.speed_kmh
    targets = [t for t in ident.settings.targets if t.shape is not None]
    if not targets:
        return (), [], set()
    if speed is None or speed <= 0:
        return (), ["trip speed unknown: the excitation of the modes was not checked"], set()
    ex = rules.excitation
    factors, warnings, refused = [], [], set()
    for target in targets:
        mode = ident.mode(target.name)
        f = mode.frequency_hz if mode else 0.5 * (target.low_hz + target.high_hz)
        factor = filter_factor(target.shape, f, speed, ex.bogie_half_distance_m,
                               ex.half_wheelbase_m)
        factors.append((target.name, factor))
        if factor < ex.refuse_below:
            refused.add(target.name)
            warnings.append(f"{target.name} hardly excited at {speed:g} km/h (geometric filter "
                            f"{factor:.2f} < {ex.refuse_below:g} at {f:.2f} Hz): not used")
        elif factor < ex.warn_below:
            warnings.append(f"{target.name} weakly excited at {speed:g} km/h (geometric filter "
                            f"{factor:.2f} < {ex.warn_below:g} at {f:.2f} Hz)")
    return tuple(factors), warnings, refused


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
    ident = identify_recording(recording, rules)
    factors, warnings, refused = _excitation(recording, ident, rules)
    warnings += _level_warnings(recording, rules)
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
    )


def analyse_file(path: str | Path, rules: RuleSet | RuleChoice, *, sheet: str | None = None,
                 channel_overrides: Sequence[str] | None = None) -> TripResult:
    """``analyse`` of the recording at ``path`` with ``rules``, or with the rules that
    ``RuleChoice`` gives for the vehicle the recording names."""
    path = Path(path)
    table = read_table(path, sheet)
    refuse = None
    if isinstance(rules, RuleChoice):
        rules, refuse = rules.for_vehicle(table_vehicle(table, path), str(path))
    recording = load_trip(path, rules, sheet=sheet, channel_overrides=channel_overrides,
                          table=table)
    return analyse(recording, rules, refuse)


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
        "spectra": {"frequency_hz": plain(result.spectra.frequency_hz),
                    "psd": {n: plain(result.spectra.psd[:, i]) for i, n in enumerate(names)}},
    }
