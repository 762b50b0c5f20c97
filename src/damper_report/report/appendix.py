"""The identification settings a trip was analysed with, under the rule file's own keys and
units (Hz, %, s, channel names), as the appendix of the PDF and the Settings sheet show them:
the values used, which may differ from the file where the analysis adjusted them (the fit
starts no earlier than the track delay; the highest model order is what the lags support)."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace

from ..analysis import ModeFit, TripResult
from ..oma.values import OmaSettings, SubBand

Value = float | int | str | bool | tuple[float, float] | tuple[str, ...] | None
"""A setting's value: a number, a word, yes/no, a band (Hz) or channel names; ``None`` =
every channel."""


@dataclass(frozen=True)
class Setting:
    key: str
    """The key in the rule file (``identification.irf.start_s``), or the program's name of
    a setting the rule file has none for."""
    value: Value
    unit: str = ""


def identification_settings(r: TripResult, rate_label: str,
                            mode_name: Callable[[str], str] = str) -> list[Setting]:
    """Every identification setting of the trip, in rule-file keys and units, and last the
    sample rate the identification ran at (Hz, after decimation) under ``rate_label``. When
    the named modes come from fits over different stretches (``TripResult.fits``), a setting
    that differs between them is given once per fit, its key followed by the fit's modes
    (``mode_name`` words them)."""
    names = [c.name for c in r.channels]
    derived = r.identification.derived
    rows = _settings_rows(r.identification.settings, names, derived)
    if r.fits:
        per_fit = [(f, _settings_rows(f.settings, names, derived)) for f in r.fits]
        rows = [row for i, row in enumerate(rows) for row in _split(row, i, per_fit, mode_name)]
    return rows + [Setting(rate_label, r.identification.fs_hz, "Hz")]


def _split(row: Setting, i: int, per_fit: list[tuple[ModeFit, list[Setting]]],
           mode_name: Callable[[str], str]) -> list[Setting]:
    """``row`` (the ``i``-th setting), or one row per fit when the fits differ on it."""
    if all(rows[i].value == row.value for _, rows in per_fit):
        return [row]
    return [replace(rows[i], key=f"{row.key} ({', '.join(map(mode_name, f.modes))})")
            for f, rows in per_fit]


def _settings_rows(s: OmaSettings, names: list[str], derived: tuple[str, ...]
                   ) -> list[Setting]:
    """The settings ``s`` of one identification under the rule file's keys and units; of
    the settings that only derive others (``Identification.derived``) those that took
    effect, and the sub-bands when the band was split."""

    def channels(indices) -> tuple[str, ...] | None:
        return None if indices is None else tuple(names[i] for i in indices)

    def dash(value):          # None shows as "—": per sub-band, or no such fit
        return () if value is None else value

    rows = [
        Setting("identification.band_hz", tuple(s.band_hz), "Hz"),
        Setting("identification.decimate", s.decimate),
        Setting("identification.oversampling", s.oversampling),
        Setting("identification.irf.method", s.irf_method),
        Setting("identification.irf.start_s", s.irf_start_s, "s"),
        Setting("identification.irf.length_s", dash(s.irf_length_s), "s"),  # per sub-band
        Setting("identification.irf.estimate_length_s",   # None: no estimation fit
                dash(s.estimate_length_s), "s"),
        Setting("identification.irf.references", channels(s.references)),
        Setting("identification.irf.responses", channels(s.responses)),
        Setting("identification.irf.rd_trigger_std", s.rd_trigger_std, "σ"),
        Setting("identification.orders.min", s.order_min),
        Setting("identification.orders.max", dash(s.order_max)),
        Setting("identification.orders.step", s.order_step),
        Setting("identification.stability.frequency_pct", 100 * s.freq_tol, "%"),
        Setting("identification.stability.damping_pct", 100 * s.damping_tol, "%"),
        Setting("identification.stability.mac_min", s.mac_min),
        Setting("identification.stability.column_codes", tuple(s.column_codes)),
        Setting("identification.max_damping_pct", 100 * s.max_damping_ratio, "%"),
        Setting("identification.min_stable_poles", s.min_stable_poles),
        Setting("identification.min_fully_stable", s.min_fully_stable),
        Setting("identification.join_columns", s.join_columns),
        Setting("identification.partner_search", s.partner_search),
    ]
    for target in s.targets:
        rows.append(Setting(f"identification.modes.{target.name}.band_hz",
                            (target.low_hz, target.high_hz), "Hz"))
        if target.shape:
            rows.append(Setting(f"identification.modes.{target.name}.shape", target.shape))
    rows += [
        Setting("identification.shape_channels", channels(s.shape_channels) or ()),
        Setting("identification.uncertainty.blocks", s.uncertainty_blocks),
        Setting("identification.uncertainty.min_found_pct", 100 * s.min_replicates, "%"),
        Setting("column_reach", s.column_reach),
        Setting("min_energy", s.min_energy),
    ]
    rows += [Setting(key, value) for key, value, source in (
        ("identification.irf.cycles", s.irf_cycles, "irf_length_s"),
        ("identification.irf.estimate_cycles", s.estimate_cycles, "estimate_length_s"),
        ("identification.sub_band_ratio", s.sub_band_ratio, "sub_bands")) if source in derived]
    if s.sub_bands is not None:
        rows.append(Setting("identification.sub_bands",
                            tuple(_sub_band_text(b) for b in s.sub_bands)))
    return rows


def _sub_band_text(b: SubBand) -> str:
    """One fit of a split band: ``band (core) Hz: IRF / estimation window s; ≤ highest
    order`` (``—``: no estimation fit)."""
    def value(v) -> str:
        return "—" if v is None else f"{v:g}"
    return (f"{b.band_hz[0]:.3g}–{b.band_hz[1]:.3g} ({b.core_hz[0]:.3g}–{b.core_hz[1]:.3g}) Hz: "
            f"{value(b.irf_length_s)} / {value(b.estimate_length_s)} s; ≤ {value(b.order_max)}")


def setting_text(setting: Setting, number, yes: str, no: str, every: str,
                 say: Callable[[str], str] = str) -> str:
    """A setting's value as the report writes it, with its unit; ``number(value)`` writes a
    number, ``yes``/``no`` a switch, ``every`` a list of channels left to the default and
    ``say`` a word of the rule file (``in_phase``, ``next``)."""
    value, unit = setting.value, f" {setting.unit}" if setting.unit else ""
    if isinstance(value, bool):
        return yes if value else no
    if value is None:
        return every
    if isinstance(value, tuple) and value and not isinstance(value[0], str):
        return f"{number(value[0])}–{number(value[1])}{unit}"
    if isinstance(value, tuple):
        return ", ".join(value) or "—"
    if isinstance(value, float):
        return f"{number(value)}{unit}"
    return f"{say(value) if isinstance(value, str) else value}{unit}"

