"""The ``damper-report`` command line: commands only.

Each command parses its arguments, calls the library and chooses the output. Errors of the
project's family become one line on stderr and the exit code they carry (2 bad input,
1 inconclusive); anything else is a bug: it keeps its traceback and exits with 3.
"""

from __future__ import annotations

import contextlib
import json
import math
import re
import signal
import sqlite3
import sys
import traceback
from pathlib import Path
from typing import Annotated, Optional

import typer

from .errors import DamperReportError, InconclusiveError, InputError, excerpt, failure_reason
from .filetypes import RECORDING_TYPES

def _argument_help(self, ctx) -> None:
    """No type after an argument's name in ``--help``: its metavar (``TRIP...``, ``DIR``)
    says what it is (typer 0.29 adds the Python type, ``<list[Path]>``)."""
    return None


def _argument_usage(self) -> str:
    """An argument in the usage line as click writes it: ``TRIP...``, ``[FILE]``."""
    name = self.display_name_raw
    return name if name.startswith("[") or self.required else f"[{name}]"


typer.core.TyperArgument.display_type_rich = _argument_help
typer.core.TyperArgument._usage_display_name = _argument_usage

app = typer.Typer(
    help="Technical state of railway secondary vertical dampers from in-service "
    "accelerations (OMA-LSCE).",
    no_args_is_help=True,
    pretty_exceptions_enable=False,
    add_completion=False,
    rich_markup_mode=None,
)
def _version(value: bool) -> None:
    if value:
        from . import __version__

        typer.echo(f"damper-report {__version__}")
        raise typer.Exit()


@app.callback()
def _options(version: Annotated[bool, typer.Option(
        "--version", help="Print the version and exit.", is_eager=True, callback=_version)] = False
             ) -> None:
    """Technical state of railway secondary vertical dampers from in-service accelerations
    (OMA-LSCE): analyse trips, write trip and monthly fleet reports, calibrate rules."""


rules_app = typer.Typer(help="Check, show and validate rule files.", no_args_is_help=True,
                        rich_markup_mode=None)
app.add_typer(rules_app, name="rules")

RulesOpt = Annotated[
    Optional[Path],
    typer.Option("--rules", metavar="FILE|NAME", help="Rule file (YAML), or a packaged rule set by name: default "
                 "(the paper's), example-tuned, sample-vehicle. Default: default."),
]
TripRulesOpt = Annotated[
    Optional[Path],
    typer.Option("--rules", metavar="FILE|NAME", help="Rule file (YAML) or packaged rule set for every trip. "
                 "Default: the rule set made for each recording's vehicle (see --rules-dir)."),
]
RulesDirOpt = Annotated[
    Optional[list[Path]],
    typer.Option("--rules-dir", metavar="DIR", help="Folder of rule sets to choose from by the recording's "
                 "vehicle, before the packaged ones; repeatable. Default: the folders in "
                 "DAMPER_REPORT_RULES."),
]
AnyVehicleOpt = Annotated[
    bool, typer.Option("--any-vehicle", help="Use --rules even for a recording of another "
                       "vehicle than the rules were made for.")]
JsonOpt = Annotated[bool, typer.Option("--json", help="Machine-readable JSON on stdout.")]
ChannelOpt = Annotated[
    Optional[list[str]],
    typer.Option("--channel", metavar="KEY=COLUMN", help="Map a column: ROLE=COLUMN or NAME=COLUMN, e.g. "
                 "carbody_lead=AccFront. Repeatable."),
]
SheetOpt = Annotated[Optional[str], typer.Option("--sheet", metavar="NAME", help="Workbook sheet to "
                                                 "read (.xlsx only).")]


def _check_sheet(sheet: str | None, trips: list[Path]) -> None:
    """InputError when ``--sheet`` is given with a recording that is no workbook, where it
    would be ignored."""
    other = [t for t in trips if t.suffix.lower() != ".xlsx"]
    if sheet is not None and other:
        raise InputError(f"--sheet {sheet!r}: --sheet applies to .xlsx workbooks only; "
                         f"{other[0]} is not one")


_interrupted = False


def _interrupt(signum, frame) -> None:
    global _interrupted
    _interrupted = True
    raise KeyboardInterrupt


def main() -> None:
    """Console entry point: runs the app and turns the project's errors, those of the
    environment (permissions, a full disk, a file where a folder is expected, the results
    store) and a missing or malformed option into one line and exit code 2. Ctrl-C exits
    with 130, even when a library swallowed the interrupt. Running out of memory is one line
    and exit code 2 too. Any other exception is a bug: its
    traceback, a line asking to report it, and exit code 3 (never 1, which says
    "inconclusive")."""
    signal.signal(signal.SIGINT, _interrupt)
    try:
        code = app(standalone_mode=False, prog_name="damper-report")
        sys.exit(130 if _interrupted else code or 0)
    except typer._click.exceptions.NoArgsIsHelpError as exc:
        exc.show()
        sys.exit(2)
    except typer._click.exceptions.UsageError as exc:  # a missing or malformed option: one line
        where = exc.ctx.command_path if exc.ctx is not None else "damper-report"
        typer.echo(f"{where}: {exc.format_message()} (see {where} --help)", err=True)
        sys.exit(2)
    except typer._click.exceptions.ClickException as exc:
        exc.show()
        sys.exit(exc.exit_code)
    except DamperReportError as exc:  # its lines joined, should a message have several
        typer.echo(f"damper-report: {failure_reason(exc)}", err=True)
        sys.exit(exc.exit_code)
    except OSError as exc:
        typer.echo(f"damper-report: {failure_reason(exc)}", err=True)
        sys.exit(2)
    except MemoryError:
        typer.echo("damper-report: out of memory: the work asks for more than this machine can "
                   "give (a shorter record, fewer channels or a lower sample rate?)", err=True)
        sys.exit(2)
    except sqlite3.Error as exc:
        typer.echo(f"damper-report: results store: {exc}", err=True)
        sys.exit(2)
    except SystemExit:
        if _interrupted:
            sys.exit(130)
        raise
    except Exception as exc:
        traceback.print_exc()
        typer.echo(f"damper-report: {failure_reason(exc)}", err=True)
        sys.exit(3)
    finally:  # from here on Ctrl-C ends the process at once, by the signal: never exit 0
        signal.signal(signal.SIGINT, signal.SIG_DFL)


def _emit_json(payload: dict) -> None:
    typer.echo(json.dumps(payload, indent=2, ensure_ascii=False, allow_nan=False))


def _rules(path: Path | None):
    from .assessment.ruleset import load_rules

    return load_rules(path)


MAX_OPTION_VALUE = 1e6
"""Largest magnitude of a number given in a ``NAME=v1,v2`` option (Hz, %, their σ, a ratio):
far beyond any car, small enough that squares and likelihoods stay finite."""


def _each_name_once(items: list[str] | None, option: str) -> None:
    """InputError when two ``NAME=…`` items of ``option`` give the same NAME (the last one
    would silently win)."""
    first: dict[str, str] = {}
    for item in items or []:
        name = item.partition("=")[0].strip()
        if name in first:
            raise InputError(f"{option} {name}: given twice ({first[name]!r} and {item!r}); "
                             "expected each NAME once")
        first[name] = item


def _decimal(text: str) -> float | None:
    """The number an option's text writes, None when it is none or not a finite one. Read by
    the cells' rule (``cells.cell_number``: no underscores, NaN no number) and in ASCII digits
    only (float() reads ``１.５`` too); the rule of every number option."""
    from .recording.cells import cell_number

    number = cell_number(text, ".") if text.isascii() else None
    return number if number is not None and math.isfinite(number) else None


def _whole(text: str) -> int | None:
    """The whole number an option's text writes (``3``, ``-2``), by the rule of ``_decimal``
    and in digits alone: None for ``1.0``, ``1e3``, ``1_0`` or ``١``."""
    digits = text.strip()
    if _decimal(digits) is None or not digits.lstrip("+-").isdigit():
        return None
    return int(digits)


class _Number:
    """The ``parser=`` of a number option: its text read by ``_decimal`` (or ``_whole``,
    ``whole=True``) within ``low``..``high``, else a BadParameter (click names the option:
    ``Invalid value for '--minutes': '0_5': expected …``). typer (by pydantic) read ``0_5``
    as 5, took ``nan``, ``inf`` and ``1e999``, an integer ``1.0`` as 1, and it drops ``min=``
    once a parser is given: the range is checked here. A default (no text) is taken as it
    is."""

    def __init__(self, whole: bool = False, low: float | None = None,
                 high: float | None = None) -> None:
        self.whole, self.low, self.high = whole, low, high

    def __call__(self, value: object) -> object:
        if not isinstance(value, str):
            return value
        number = (_whole if self.whole else _decimal)(value)
        kind = "a whole number" if self.whole else "a finite number"
        if number is None:
            example = "3, 10" if self.whole else "1.5, 2e-3"
            raise typer.BadParameter(f"{excerpt(value)}: expected {kind} in decimal digits "
                                     f"({example}; no '_')")
        if self.low is not None and number < self.low or \
                self.high is not None and number > self.high:
            within = (f"of at most {self.high:g}" if self.low is None else
                      f"of at least {self.low:g}" if self.high is None else
                      f"from {self.low:g} to {self.high:g}")
            raise typer.BadParameter(f"{number:g}: expected {kind} {within}")
        return number


def _parse_pairs(items: list[str] | None, option: str, n_values: int) -> dict[str, list[float]]:
    """``NAME=v1,v2`` items → {NAME: [v1, v2]}; a malformed item, or a NAME given twice, is an
    InputError. The numbers are read by the rule of every number option (``_decimal``)."""
    _each_name_once(items, option)
    parsed: dict[str, list[float]] = {}
    for item in items or []:
        name, sep, values = item.partition("=")
        numbers = [_decimal(v) for v in values.split(",")] if sep else []
        if not name or len(numbers) != n_values or not all(
                v is not None and abs(v) <= MAX_OPTION_VALUE for v in numbers):
            shape = ",".join(["NUMBER"] * n_values)
            raise InputError(f"{option} {item!r}: expected NAME={shape}, each number finite "
                             f"and at most {MAX_OPTION_VALUE:g} in size, in decimal digits "
                             "(1.53, 2e-3; no '_')")
        parsed[name.strip()] = numbers
    return parsed


@app.command()
def identify(
    trip: Annotated[Path, typer.Argument(metavar="TRIP", help=f"Recording ({RECORDING_TYPES}).")],
    rules: RulesOpt = None,
    json_out: JsonOpt = False,
    band: Annotated[
        Optional[tuple[float, float]],
        typer.Option("--band", metavar="LOW HIGH", parser=_Number(),
                     help="Band of interest LOW HIGH (Hz); overrides the rule file."),
    ] = None,
    channels: Annotated[
        Optional[str],
        typer.Option("--channels", metavar="all", help="'all': every numeric column (general OMA use)."),
    ] = None,
    channel: ChannelOpt = None,
    sheet: SheetOpt = None,
) -> None:
    """Identify the modes of a recording (OMA-LSCE) and print them; writes no file. With
    --channels all and no --rules, general OMA: settings follow the band and the data, no
    named modes. Exit 1 when no mode was found (the output says why)."""
    from .analysis import identify_recording, load_trip
    from .oma import identify as identify_modes
    from .oma.serialize import identification_to_dict
    from .report.text import identification_text

    if channels not in (None, "all"):
        raise InputError(f"--channels {channels!r}: the only value is 'all'")
    _check_sheet(sheet, [trip])
    ruleset = _rules(rules)
    recording = load_trip(trip, ruleset, sheet=sheet, channel_overrides=channel,
                          all_channels=channels == "all", band_hz=band)
    if channels == "all" and rules is None:
        ident = identify_modes(recording.data, recording.fs_hz, band=band)
    else:
        ident = identify_recording(recording, ruleset, band_hz=band)
    if json_out:
        out = identification_to_dict(ident, recording.channels)
        _emit_json({**out, "notes": [*recording.notes, *out["notes"]]})
    else:
        typer.echo(identification_text(ident, recording))
    if not ident.modes:
        raise typer.Exit(1)


@app.command()
def assess(
    mode: Annotated[
        list[str],
        typer.Option("--mode", metavar="NAME=HZ,PCT[,σHZ,σPCT[,RATIO,σRATIO]]",
                     help="Identified mode NAME=FREQUENCY_HZ,DAMPING_PCT, e.g. bounce=1.53,2.90; "
                     "with their standard uncertainties NAME=HZ,PCT,SIGMA_HZ,SIGMA_PCT (rules "
                     "with the likelihood method); and the front/rear amplitude ratio with its σ "
                     "NAME=HZ,PCT,SIGMA_HZ,SIGMA_PCT,RATIO,SIGMA_RATIO (calibrated rules tell ζ2 "
                     "from ζ3 by it). Repeatable."),
    ],
    rules: RulesOpt = None,
    json_out: JsonOpt = False,
) -> None:
    """Evaluate the rules on given modal parameters (Hz, %)."""
    from .assessment.hypotheses import ModalValues, assess as run_assess, assessment_to_dict
    from .report.text import assessment_text

    ruleset = _rules(rules)
    wrong = [m for m in mode if m.count(",") + 1 not in (2, 4, 6)]
    if wrong:
        raise InputError(f"--mode {wrong[0]!r}: expected NAME=HZ,PCT, NAME=HZ,PCT,σHZ,σPCT or "
                         "NAME=HZ,PCT,σHZ,σPCT,RATIO,σRATIO")
    _each_name_once(mode, "--mode")   # across the shapes, parsed apart below
    observed = {}
    for count in (2, 4, 6):
        items = [m for m in mode if m.count(",") == count - 1]
        for name, values in _parse_pairs(items, "--mode", count).items():
            f, pct, sf, spct, ratio, sr = [*values, *[None] * (6 - count)]
            if any(sigma is not None and sigma < 0 for sigma in (sf, spct, sr)):
                raise InputError(f"--mode {name}: a standard uncertainty σ is negative; "
                                 "expected σ >= 0")
            observed[name] = ModalValues(f, pct / 100.0, ratio, sf,
                                         None if spct is None else spct / 100.0, sr)
    unknown = sorted(set(observed) - set(ruleset.identification.modes))
    if unknown:
        raise InputError(f"--mode {unknown[0]}: the rules {ruleset.name!r} have no mode of that "
                         f"name; expected {', '.join(ruleset.identification.modes)}")
    result = run_assess(observed, ruleset)
    if json_out:
        _emit_json(assessment_to_dict(result))
    else:
        typer.echo(assessment_text(result))
    if result.inconclusive_reason is not None:
        raise typer.Exit(1)


@rules_app.command("check")
def rules_check(file: Annotated[Path, typer.Argument(metavar="FILE", help="Rule file to check.")]) -> None:
    """Validate a rule file: 'valid', or every problem on stdout, one a line (exit code 2)."""
    from .assessment.ruleset import check_rules
    from .yamlfile import count_problems

    problems = check_rules(file)
    for line in problems:
        typer.echo(line)
    if problems:
        raise InputError(f"{file}: not a valid rule file ({count_problems(len(problems))}, "
                         "listed on stdout)")
    typer.echo(f"{file}: valid")


@rules_app.command("show")
def rules_show(
    file: Annotated[Optional[Path], typer.Argument(metavar="[FILE]", help="Rule file (default: packaged).")] = None,
) -> None:
    """Print the effective rules: defaults and parent files merged."""
    from .assessment.ruleset import effective_yaml

    typer.echo(effective_yaml(_rules(file)), nl=False)


@rules_app.command("validate")
def rules_validate(
    ema: Annotated[
        Optional[list[str]],
        typer.Option("--ema", metavar="NAME=HZ", help="EMA frequency with dampers removed, NAME=HZ, e.g. "
                     "bounce=1.47. Repeatable."),
    ] = None,
    vehicle: Annotated[Optional[Path], typer.Option(
        "--vehicle", metavar="FILE", help="Vehicle file (YAML): compare with its own eigenfrequencies with "
        "the dampers removed instead of --ema.")] = None,
    rules: RulesOpt = None,
    json_out: JsonOpt = False,
) -> None:
    """Extrapolate the all-four (zeta1) frequency models to ε = 0 and compare with EMA
    frequencies, or with a vehicle model's dampers-removed eigenfrequencies (Table 3)."""
    from .assessment.validation import validate_against_ema
    from .jsonable import plain
    from .report.text import validation_text

    if (ema is None) == (vehicle is None):
        raise InputError("rules validate: give --ema NAME=HZ (repeatable) or --vehicle FILE")
    ruleset = _rules(rules)
    if vehicle is not None:
        from .calibrate import dampers_removed_frequencies
        from .simulate.vehiclefile import load_vehicle

        frequencies = dampers_removed_frequencies(load_vehicle(vehicle),
                                                  tuple(ruleset.identification.modes))
        if not json_out:
            typer.echo(f"EMA = eigenfrequencies of {vehicle} with the dampers removed")
    else:
        frequencies = {name: values[0] for name, values in _parse_pairs(ema, "--ema", 1).items()}
    rows = validate_against_ema(ruleset, frequencies, only_modelled=vehicle is not None)
    unmodelled = sorted(set(frequencies) - {r.mode for r in rows})
    if json_out:
        _emit_json({"table3": plain(rows), "no_model": unmodelled})
        return
    if rows:
        typer.echo(validation_text(rows))
    for mode in unmodelled:
        typer.echo(f"{mode}: the all-four hypothesis of {ruleset.name!r} has no frequency model "
                   "for it (left out by calibration): not validated")


def _span(bounds: tuple[float, float]) -> str:
    """A range as people write it: ``1000–2000``, or ``1500`` when both bounds are equal."""
    low, high = bounds
    return f"{low:g}" if low == high else f"{low:g}–{high:g}"


def _track(name: str) -> str:
    """The track spectrum of ``--track`` as the simulator names it (``erri-low`` →
    ``erri_low``); InputError listing the names as the command line spells them."""
    from .simulate.track import SPECTRA

    key = name.replace("-", "_")
    if key not in SPECTRA:
        raise InputError(f"--track {name!r}: unknown track spectrum; expected one of "
                         f"{', '.join(k.replace('_', '-') for k in SPECTRA)}")
    return key


def _write_trip(result, out: Path, stem: str, pdf: bool, excel: bool, template) -> list[Path]:
    """The reports and ``<stem>.json``, all rendered first and written together, the JSON
    last: a failure leaves none of them new."""
    from .analysis import trip_to_dict
    from .atomic import write_all
    from .report import render_trip_reports

    reports = render_trip_reports(result, out, stem, pdf=pdf, excel=excel, template=template)
    text = json.dumps(trip_to_dict(result), indent=2, ensure_ascii=False) + "\n"
    return write_all([*reports, (out / f"{stem}.json", text.encode("utf-8"))])


def _folder(value: str) -> Path:
    """An ``--out`` folder: an empty value (an unset shell variable) is refused, not taken
    as the current folder."""
    if not value.strip():
        raise typer.BadParameter("expected a folder, got an empty value (write . for the "
                                 "current folder)")
    return Path(value)


MAX_SIMULATED_SAMPLES = 2_000_000
"""Most samples per channel ``simulate`` writes: about 2.5 GB of memory (333 min at 100 Hz)."""
MIN_SIMULATED_S = 20.0
"""Shortest trip ``simulate`` writes (s): 10 periods (``oma.identify.MIN_RECORD_PERIODS``) of
0.5 Hz, the lower edge of the car-body band, the shortest record the identification takes
(the packaged rules' ``recording.min_duration_s`` is 120 s)."""


def _check_states(option: str, given: str, values: list[float]) -> None:
    """One line naming ``option`` unless every value is a damper state (0, or from
    ``MIN_STATE`` to ``MAX_STATE``)."""
    from .simulate.vehicle import STATES, is_state

    bad = next((v for v in values if not is_state(v)), None)
    if bad is not None:
        raise InputError(f"{option} {given}: {bad:g} is no damper state; expected each ε: "
                         f"{STATES}")


def _check_simulation(when: str, speed: float, minutes: float, fs: float, noise: float) -> None:
    """One line for a simulate option the recording could not carry."""
    from datetime import datetime

    from .oma.identify import MIN_LAGS
    from .recording.speed import MAX_SPEED_KMH

    try:
        datetime.fromisoformat(when)
    except ValueError:
        raise InputError(f"--datetime {when!r}: expected an ISO 8601 date-time, e.g. "
                         "2026-11-02T08:00:00") from None
    for option, value, ok, expected in (
            ("--speed", speed, 0 < speed <= MAX_SPEED_KMH, f"a speed above 0 and at most "
                                                            f"{MAX_SPEED_KMH:g} km/h"),
            ("--minutes", minutes, minutes * 60 >= MIN_SIMULATED_S,
             f"a duration of at least {MIN_SIMULATED_S / 60:.3g} min ({MIN_SIMULATED_S:g} s, "
             "the shortest record the identification takes)"),
            ("--fs", fs, fs > 0, "a sample rate above 0"),
            ("--noise", noise, noise >= 0, "a noise r.m.s. of at least 0")):
        if not (math.isfinite(value) and ok):
            raise InputError(f"{option} {value:g}: expected {expected}")
    if minutes * 60 * fs < 4 * MIN_LAGS:
        raise InputError(f"--minutes {minutes:g} at --fs {fs:g} Hz is {minutes * 60 * fs:.3g} "
                         f"samples per channel: at least {4 * MIN_LAGS} (four windows of "
                         f"{MIN_LAGS} lags, the fewest the identification takes)")
    if minutes * 60 * fs > MAX_SIMULATED_SAMPLES:
        raise InputError(f"--minutes {minutes:g} at --fs {fs:g} Hz is {minutes * 60 * fs:.3g} "
                         f"samples per channel: at most {MAX_SIMULATED_SAMPLES} (the simulation "
                         "holds about 1.2 kB a sample in memory; simulate shorter trips)")


@app.command()
def simulate(
    output: Annotated[Path, typer.Option("-o", "--output", metavar="FILE", help="Recording to write, of the "
                                         f"type its suffix names: {RECORDING_TYPES}.")],
    vehicle: Annotated[Optional[Path], typer.Option(
        "--vehicle", metavar="FILE", help="Vehicle file (YAML). Default: the packaged paper vehicle.")] = None,
    state: Annotated[str, typer.Option(
        "--state", metavar="ε|ε1,ε2,ε3,ε4", help="Damper state ε (fraction of nominal: 0 = removed, else 0.001 to 2) of the degraded dampers, or four "
        "values ε1,ε2,ε3,ε4 (δ1, δ2 leading; δ3, δ4 trailing).")] = "1.0",
    hypothesis: Annotated[Optional[str], typer.Option(
        "--hypothesis", metavar="NAME", help="Which dampers a single --state degrades: zeta1 (all four, the "
        "default), zeta2 (leading two), zeta3 (trailing two).")] = None,
    minutes: Annotated[float, typer.Option("--minutes", metavar="MIN", parser=_Number(),
                                           help="Duration (min).")] = 10.0,
    speed: Annotated[float, typer.Option("--speed", metavar="KM/H", parser=_Number(),
                                         help="Speed (km/h).")] = 80.0,
    track: Annotated[str, typer.Option(
        "--track", metavar="NAME", help="Track spectrum: erri-low, erri-high, fra1 … fra6.")] = "erri-low",
    seed: Annotated[int, typer.Option("--seed", metavar="N", parser=_Number(whole=True, low=0),
                                      help="Random seed of the track and noise, 0 or more.")] = 1,
    fs: Annotated[float, typer.Option("--fs", metavar="HZ", parser=_Number(),
                                      help="Sample rate (Hz).")] = 100.0,
    noise: Annotated[float, typer.Option("--noise", metavar="M/S²", parser=_Number(),
                                         help="Sensor noise r.m.s. (m/s²).")] = 0.005,
    car: Annotated[str, typer.Option("--car", metavar="NAME", help="Car number in the metadata.")] = "1",
    when: Annotated[str, typer.Option(
        "--datetime", metavar="ISO-8601", help="Trip start in the metadata (ISO 8601).")] = "2026-11-02T08:00:00",
    profile: Annotated[str, typer.Option(
        "--profile", metavar="NAME", help="constant (one speed, --speed) or service (a metro line: stations, "
        "acceleration, cruise, braking, dwell; writes the speed channel).")] = "constant",
    station_spacing: Annotated[str, typer.Option(
        "--station-spacing", metavar="MIN,MAX", help="--profile service: distance between stations (m), "
        "MIN,MAX (each run draws its own).")] = "1000,2000",
    cruise: Annotated[str, typer.Option(
        "--cruise", metavar="MIN,MAX", help="--profile service: cruise speed (km/h), MIN,MAX (each run draws "
        "its own).")] = "60,80",
    acceleration: Annotated[float, typer.Option(
        "--acceleration", metavar="M/S²", parser=_Number(),
        help="--profile service: acceleration (m/s²).")] = 1.0,
    braking: Annotated[float, typer.Option(
        "--braking", metavar="M/S²", parser=_Number(),
        help="--profile service: braking deceleration (m/s²).")] = 1.0,
    dwell: Annotated[float, typer.Option(
        "--dwell", metavar="S", parser=_Number(),
        help="--profile service: stop at each station (s).")] = 30.0,
) -> None:
    """Simulate a trip of the vertical vehicle model over a random track and write it as a
    recording that analyse reads, with the simulated truth in its metadata."""
    from .recording import save_recording
    from .recording.save import check_saveable
    from .simulate.trip import simulate_trip, states_for
    from .simulate.vehiclefile import load_vehicle

    check_saveable(output)  # before the simulation: a file type it cannot write stops at once
    if profile not in ("constant", "service"):
        raise InputError(f"--profile {profile!r}: expected constant or service")

    _check_simulation(when, speed, minutes, fs, noise)
    values = _parse_pairs([f"state={state}"], "--state", len(state.split(",")))["state"]
    _check_states("--state", state, values)
    if len(values) == 4:
        if hypothesis is not None:
            raise InputError(f"--hypothesis {hypothesis}: it says which dampers a single --state "
                             "degrades; four values already give each damper's state")
        states = tuple(values)
    elif len(values) == 1:
        states = states_for(hypothesis or "zeta1", values[0])
    else:
        raise InputError(f"--state {state!r}: expected one value or four (ε1,ε2,ε3,ε4)")
    if profile == "service":
        from .simulate.service import ServiceProfile, simulate_service

        line = ServiceProfile(
            tuple(_parse_pairs([f"x={station_spacing}"], "--station-spacing", 2)["x"]),
            tuple(_parse_pairs([f"x={cruise}"], "--cruise", 2)["x"]), acceleration, braking,
            dwell)
        recording = simulate_service(load_vehicle(vehicle), states, line,
                                     track=_track(track), minutes=minutes, fs_hz=fs,
                                     seed=seed, noise_rms=noise, car=car, datetime=when)
        running = (f"service, stations {_span(line.station_spacing_m)} m apart, cruise "
                   f"{_span(line.cruise_kmh)} km/h")
    else:
        recording = simulate_trip(load_vehicle(vehicle), states, speed_kmh=speed,
                                  track=_track(track), minutes=minutes, fs_hz=fs,
                                  seed=seed, noise_rms=noise, car=car, datetime=when)
        running = f"{speed:g} km/h"
    save_recording(recording, output)
    typer.echo(f"wrote {output}: {recording.duration_s:.0f} s at {fs:g} Hz, damper states "
               f"{', '.join(f'{v:g}' for v in states)}, {running} on {track}", err=True)


MAX_SEEDS = 1000
"""Most runs per state of ``calibrate --seeds``: with the default ten states 10 000 simulated
trips, days of work (a number beyond a C integer, 2⁶³, crashed making the runs, exit 3)."""


def _forms(items: list[str] | None) -> dict[str, tuple[str, ...]]:
    """``PARAMETER=FORM[,FORM]`` items → {parameter: forms}; InputError when malformed."""
    from .assessment.regression import FORMS

    _each_name_once(items, "--form")
    out = {}
    for item in items or []:
        parameter, _, forms = item.partition("=")
        names = tuple(f.strip() for f in forms.split(",") if f.strip())
        if parameter not in ("frequency", "damping", "ratio") or not names or not set(names) <= FORMS.keys():
            raise InputError(f"--form {item!r}: expected PARAMETER=FORM[,FORM] with PARAMETER "
                             f"frequency, damping or ratio and FORM one of {', '.join(FORMS)}")
        out[parameter] = names
    return out


def _recordings(folder: Path, exclude: tuple[Path, ...]) -> list[Path]:
    """The recordings of ``calibrate --recordings``, found as ``fleet`` finds trips (but not
    the files ``exclude``), named below ``folder`` as given."""
    from .fleet.discovery import find_trips

    root = folder.resolve()
    return [folder / path.relative_to(root) for path in find_trips(folder, exclude)]


def _bar(label: str):
    """A transient rich progress bar on a terminal (stderr) and its task, or (None, None)
    when piped."""
    if not sys.stderr.isatty():
        return None, None
    from rich.console import Console
    from rich.progress import Progress

    bar = Progress(console=Console(stderr=True), transient=True)
    return bar, bar.add_task(label, total=None)


def _progress_bar(label: str):
    """A rich progress callback on a terminal (stderr), None when piped."""
    bar, task = _bar(label)
    if bar is None:
        return None, None
    return bar, lambda done, total: bar.update(task, completed=done, total=total)


def _stage_bar():
    """A rich progress bar on a terminal (stderr) whose callback names the stage, and None
    when piped."""
    bar, task = _bar("")
    if bar is None:
        return None, None
    return bar, lambda stage, done, total: bar.update(task, description=stage, completed=done,
                                                      total=total)


@app.command()
def calibrate(
    output: Annotated[Path, typer.Option("-o", "--output", metavar="FILE", help="Rule file to write (YAML); "
                                         "the table (.table.csv/.xlsx) and the report "
                                         "(.report.pdf) are written beside it.")],
    vehicle: Annotated[Optional[Path], typer.Option(
        "--vehicle", metavar="FILE", help="Vehicle file (YAML) for the virtual test. Default: the packaged "
        "paper vehicle.")] = None,
    recordings: Annotated[Optional[Path], typer.Option(
        "--recordings", metavar="DIR", help=f"Folder of recordings ({RECORDING_TYPES}, searched "
        "recursively as by fleet) whose metadata give the damper states (hypothesis + "
        "epsilon, or damper_states).")] = None,
    table: Annotated[Optional[Path], typer.Option(
        "--table", metavar="FILE", help="Modal table (.csv/.xlsx) laid out like the paper's Table 2.")] = None,
    rules: Annotated[Optional[Path], typer.Option(
        "--rules", metavar="FILE|NAME", help="Base rules: identification, hypotheses, calibration.min_r. Default: "
        "the packaged paper rule set.")] = None,
    speeds: Annotated[str, typer.Option(
        "--speeds", metavar="KM/H,…", help="Speeds of the virtual test (km/h), comma-separated; the runs of "
        "each state take them in turn.")] = "70,80,90",
    track: Annotated[str, typer.Option(
        "--track", metavar="NAME", help="Track spectrum: erri-low, erri-high, fra1 … fra6.")] = "erri-low",
    seeds: Annotated[int, typer.Option("--seeds", metavar="N",
                                       parser=_Number(whole=True, low=1, high=MAX_SEEDS),
                                       help="Runs per state (each its own track realisation), "
                                       f"1 to {MAX_SEEDS}.")] = 3,
    minutes: Annotated[float, typer.Option("--minutes", metavar="MIN", parser=_Number(),
                                           help="Trip duration (min).")] = 10.0,
    epsilons: Annotated[str, typer.Option(
        "--epsilons", metavar="ε,…", help="Damper states ε of the virtual test, comma-separated (each 0, or 0.001 to 2).")] =
        "0.1,0.2,0.3,0.4,0.5,0.6,0.7,0.8,0.9,1.0",
    form: Annotated[Optional[list[str]], typer.Option(
        "--form", metavar="PARAMETER=FORM", help="Candidate forms of one parameter, e.g. frequency=linear or "
        "damping=exponential,power. Repeatable. Default: the rule file's calibration.forms.")]
        = None,
    name: Annotated[Optional[str], typer.Option("--name", metavar="NAME", help="Name of the new rules "
                                                "(default: the output file's stem).")] = None,
    workers: Annotated[int, typer.Option("--workers", metavar="N",
                                         parser=_Number(whole=True, low=1),
                                         help="Parallel processes, 1 or more.")] = 1,
    date: Annotated[Optional[str], typer.Option(
        "--date", metavar="YYYY-MM-DD", help="Date written in the provenance (default: today).")] = None,
    for_vehicle: Annotated[Optional[list[str]], typer.Option(
        "--for-vehicle", metavar="NAME", help="Vehicle name (a recording's 'vehicle' metadata) the rules are "
        "for; repeatable. Default: the vehicles the recordings name, or the vehicle file's "
        "name.")] = None,
    json_out: JsonOpt = False,
) -> None:
    """The paper's virtual test (or recordings, or a table) → regression fits → a rule file."""
    from .calibrate import (CalibrationFiles, VirtualTest, calibrate as run_calibrate,
                            check_base, check_test, read_table, recordings_table,
                            virtual_table, write_calibration)
    from .calibrate.summary import fit_warnings, fits_dict, fits_text
    from .simulate.vehiclefile import DEFAULT_VEHICLE, load_vehicle, packaged_vehicle

    if sum(x is not None for x in (vehicle, recordings, table)) > 1:
        raise InputError("calibrate: give one of --vehicle, --recordings, --table")
    base = _rules(rules)
    check_base(base)
    forms = _forms(form)
    steps = _parse_pairs([f"epsilons={epsilons}"], "--epsilons", len(epsilons.split(",")))
    test, named, speed_kmh = None, (), None
    if table is None and recordings is None:  # the virtual test: its options checked first
        test = check_test(VirtualTest(
            speeds_kmh=tuple(_parse_pairs([f"speeds={speeds}"], "--speeds",
                                          len(speeds.split(",")))["speeds"]),
            track=_track(track), seeds=tuple(range(1, seeds + 1)), minutes=minutes,
            epsilons=tuple(steps["epsilons"])), base)
    bar, progress = _progress_bar("calibrate")
    with bar or contextlib.nullcontext():
        if table is not None:
            modal = read_table(table, tuple(base.hypotheses), tuple(base.identification.modes))
            source, inputs, label = "table", (str(table),), table.stem
        elif recordings is not None:
            own = CalibrationFiles.beside(output)  # a table of an earlier run is no recording
            paths = _recordings(recordings, (own.table_csv, own.table_xlsx))
            found = recordings_table(paths, base, workers, progress)
            modal, named = found.table, found.vehicles
            speed_kmh = found.speeds_kmh[0] if len(found.speeds_kmh) == 1 else None
            source, inputs = "recordings", tuple(str(p) for p in paths)
            label = ", ".join(named) or recordings.name
        else:
            vehicle_path = vehicle or packaged_vehicle(DEFAULT_VEHICLE)
            model = load_vehicle(vehicle_path)
            modal = virtual_table(model, base, test, workers, progress)
            source, inputs, label, named = "vehicle", (str(vehicle_path),), model.name, (model.name,)
    result = run_calibrate(modal, base, source, inputs, test, date, forms, speed_kmh)
    try:
        new_rules, files = write_calibration(result, base, output, name or output.stem, label,
                                             tuple(for_vehicle or named))
    except InconclusiveError:   # no rules: what was measured and fitted still says why
        shown = CalibrationFiles.beside(output)
        for path in (shown.table_csv, shown.table_xlsx, shown.report_pdf):
            typer.echo(f"wrote {path}", err=True)
        typer.echo(fits_text(result.fits, base.calibration.min_r))
        raise
    for path in (files.table_csv, files.table_xlsx, files.report_pdf, files.rules):
        typer.echo(f"wrote {path}", err=True)
    warnings = fit_warnings(result.fits, tuple(base.hypotheses))
    for warning in warnings:
        typer.echo(f"warning: {warning}", err=True)
    if json_out:
        _emit_json({"rules": str(files.rules), "sha256": new_rules.sha256,
                    "table_csv": str(files.table_csv), "table_xlsx": str(files.table_xlsx),
                    "report_pdf": str(files.report_pdf), "fits": fits_dict(result.fits),
                    "warnings": warnings})
    else:
        typer.echo(fits_text(result.fits, base.calibration.min_r))


@app.command()
def analyse(
    trips: Annotated[list[Path], typer.Argument(metavar="TRIP...", help=f"Recordings ({RECORDING_TYPES}).")],
    rules: TripRulesOpt = None,
    rules_dir: RulesDirOpt = None,
    any_vehicle: AnyVehicleOpt = False,
    json_out: JsonOpt = False,
    out: Annotated[
        Optional[Path],
        typer.Option("--out", metavar="DIR", parser=_folder,
                     help="Write <trip>.pdf, <trip>.xlsx and <trip>.json here."),
    ] = None,
    pdf: Annotated[bool, typer.Option("--pdf/--no-pdf", help="Write the PDF report.")] = True,
    excel: Annotated[bool, typer.Option("--excel/--no-excel", help="Write the workbook.")] = True,
    template: Annotated[
        Optional[str],
        typer.Option("--template", metavar="NAME|FILE", help="Report template: a name (default, es) or a YAML file."),
    ] = None,
    channel: ChannelOpt = None,
    sheet: SheetOpt = None,
) -> None:
    """Load, identify, assess and check comfort of each trip: a verdict per trip, and the
    reports with --out. Exit 1 when any trip is inconclusive, 2 when any could not be read."""
    from .analysis import analyse_file, trip_to_dict
    from .assessment.rulebook import rule_choice
    from .report.template import load_template
    from .report.text import trip_text

    _check_sheet(sheet, trips)
    ruleset = rule_choice(rules, rules_dir or (), any_vehicle)
    template = load_template(template)  # a bad one stops before any trip, with --out or not
    if out is not None:
        from .atomic import output_folder

        stems = [t.stem for t in trips]
        twice = sorted({s for s in stems if stems.count(s) > 1})
        if twice:
            raise InputError(f"--out {out}: several trips are called {twice[0]!r}; their reports "
                             "would overwrite each other (analyse them into separate folders)")
        output_folder(out)
    worst = 0
    results, failures = [], []
    bar, progress = _stage_bar()
    for trip in trips:
        try:
            with bar or contextlib.nullcontext():
                result = analyse_file(trip, ruleset, sheet=sheet, channel_overrides=channel,
                                      progress=progress)
                if out is not None and progress:
                    progress(f"{trip.name}: writing the reports", 2, 2)
                written = [] if out is None else _write_trip(result, out, trip.stem, pdf,
                                                             excel, template)
        except Exception as exc:  # in a batch, one trip's failure of any kind is that trip's
            if len(trips) == 1:
                raise
            reason = failure_reason(exc)
            typer.echo(f"damper-report: {reason if str(trip) in reason else f'{trip}: {reason}'}",
                       err=True)
            failures.append({"path": str(trip), "reason": reason})
            worst = max(worst, getattr(exc, "exit_code", 2))
            continue
        results.append(result)
        for path in written:
            typer.echo(f"wrote {path}", err=True)
        if not json_out:
            typer.echo(trip_text(result))
        if not result.conclusive:
            worst = max(worst, 1)
    if json_out:
        payload = [trip_to_dict(r) for r in results]
        _emit_json(payload[0] if len(trips) == 1 else {"trips": payload, "failures": failures})
    if out is None and results:
        typer.echo("no report written: give --out DIR for the PDF, workbook and JSON of each "
                   "trip", err=True)
    if worst:
        raise typer.Exit(worst)


@app.command()
def fleet(
    folder: Annotated[Path, typer.Argument(metavar="DIR", help=f"Folder of trips ({RECORDING_TYPES}), "
                                           "searched recursively; hidden and ~$ lock files "
                                           "skipped.")],
    out: Annotated[Path, typer.Option("--out", metavar="DIR", parser=_folder,
                                      help="Write fleet-<month>.pdf, .xlsx and .json "
                                      "(and the store, by default) here.")],
    month: Annotated[Optional[str], typer.Option(
        "--month", metavar="YYYY-MM", help="Month of the report, YYYY-MM. Default: the latest month of the "
        "folder's trips.")] = None,
    workers: Annotated[
        Optional[int], typer.Option("--workers", metavar="N", parser=_Number(whole=True, low=1),
                                    help="Local processes, 1 or more (default: every core).")
    ] = None,
    store: Annotated[
        Optional[Path], typer.Option("--store", metavar="FILE", help="Results store (default: OUT/fleet.db).")
    ] = None,
    rules: TripRulesOpt = None,
    rules_dir: RulesDirOpt = None,
    any_vehicle: AnyVehicleOpt = False,
    scheduler: Annotated[
        Optional[str],
        typer.Option("--scheduler", metavar="URL", help="Run the trips on this Dask scheduler, e.g. "
                     "tcp://HOST:8786 (needs damper-report[dask]; files visible to workers)."),
    ] = None,
    template: Annotated[
        Optional[str],
        typer.Option("--template", metavar="NAME|FILE", help="Report template: a name (default, es) or a YAML file."),
    ] = None,
    retry_failed: Annotated[bool, typer.Option(
        "--retry-failed", help="Analyse again the trips that failed before, even when their "
        "file and the rules are unchanged.")] = False,
    json_out: JsonOpt = False,
) -> None:
    """Analyse every trip of a folder in parallel, keep each result in the store (a trip whose
    file and rules are unchanged is not analysed again) and write the month's fleet summary,
    ranking, trends and prognosis. Exit 2 when any trip could not be read, else 1 when any
    was inconclusive, else 0."""
    from rich.console import Console
    from rich.progress import Progress

    from .atomic import output_folder, write_all
    from .fleet import check_month, fleet_month, fleet_settings, fleet_to_dict, run_fleet
    from .fleet.shown import check_month_has_trips, latest_month, relative_month, relative_rows
    from .fleet.trends import most_used_rules
    from .report.fleet import render_fleet_reports
    from .report.template import load_template
    from .report.text import fleet_text
    from .assessment.rulebook import rule_choice

    if month is not None:
        check_month(month)
    choice = rule_choice(rules, rules_dir or (), any_vehicle)
    looks = load_template(template)  # a bad template stops before any trip is analysed
    output_folder(out)
    own = [p for p in out.glob("fleet-*.xlsx") if re.fullmatch(r"fleet-\d{4}-\d{2}\.xlsx", p.name)]
    with Progress(console=Console(stderr=True), transient=True,
                  disable=not sys.stderr.isatty()) as bar:
        task = bar.add_task("analysing trips", total=None)
        report = run_fleet(folder, choice, store or out / "fleet.db", workers=workers,
                           scheduler=scheduler, retry_failed=retry_failed, exclude=own,
                           progress=lambda done, total: bar.update(task, completed=done,
                                                                   total=total))
    failed = [r for r in report.rows if r.status == "failed"]
    try:
        if month is None:
            month = latest_month(report.rows)
            if month is None:
                raise InputError(f"{folder}: no trip with a date; give --month YYYY-MM")
            typer.echo(f"month {month}: the latest of the trips in {folder}", err=True)
        check_month_has_trips(report.store, month, folder)  # no empty report
    except InputError:
        for row in failed:       # why there is nothing to report: each failed trip's reason
            typer.echo(f"damper-report: failed: {row.reason}", err=True)
        raise

    def rules_for(row):
        return choice.by_sha(json.loads(row.trip_json)["rules"]["sha256"])

    usual = most_used_rules(report.store, month, rules_for) or choice.rule_sets[0]
    result = relative_month(fleet_month(report.store, month, fleet_settings(usual),
                                        rules_for=rules_for), folder)
    payload = fleet_to_dict(result)
    text = json.dumps(payload, indent=2, ensure_ascii=False) + "\n"
    written = write_all([*render_fleet_reports(result, out, trips=relative_rows(report.store, folder),
                                               template=looks),
                         (out / f"fleet-{month}.json", text.encode("utf-8"))])
    reused = len(report.rows) - len(report.analysed) - len(report.unread)
    unread = f", {len(report.unread)} could not be read" if report.unread else ""
    typer.echo(f"{len(report.rows)} trip files in {folder}: {len(report.analysed)} analysed now, "
               f"{reused} taken from the store{unread}", err=True)
    typer.echo(f"wrote {', '.join(str(p) for p in written)}", err=True)
    if json_out:
        _emit_json(payload)
    else:
        typer.echo(fleet_text(result))
    if report.exit_code:
        raise typer.Exit(report.exit_code)
