"""Calibration: the seed paper's virtual test (or recordings, or a modal table) → regression
fits → a rule file for one vehicle.

``calibrate(table, base, ...)`` fits a modal table; ``virtual_table`` / ``recordings_table`` /
``read_table`` make one; ``write_calibration`` writes the rules, the table (CSV, Excel) and
the PDF report beside each other.
"""

from __future__ import annotations

import datetime as _dt
from dataclasses import dataclass
from pathlib import Path

from .. import __version__
from ..atomic import atomic_path, content_sha256
from ..assessment.ruleset import Provenance, RuleSet, check_rules, load_rules
from ..yamlfile import first_problem
from ..simulate.vehicle import Vehicle, eigen_modes
from ..errors import InconclusiveError, InputError, RuleError
from .cases import (EPSILONS, RecordingsTable, VirtualTest, check_test, hypothesis_states,
                    recordings_table, virtual_table)
from .figure import report_title, write_report
from .fitting import ModelFit, best_fit, complete_parameters, fit_table
from .rulefile import fit_records, rules_yaml
from .table import ModalTable, read_table, write_table

__all__ = [
    "EPSILONS", "Calibration", "CalibrationFiles", "ModalTable", "ModelFit", "RecordingsTable",
    "VirtualTest",
    "best_fit", "calibrate", "check_test", "dampers_removed_frequencies", "hypothesis_states",
    "read_table",
    "recordings_table", "virtual_table", "write_calibration",
]


@dataclass(frozen=True, eq=False)
class Calibration:
    """A modal table, its fits and where it came from."""

    table: ModalTable
    fits: tuple[ModelFit, ...]
    provenance: Provenance


@dataclass(frozen=True)
class CalibrationFiles:
    """The files of a calibration: the rules and, beside them, the table and the report."""

    rules: Path
    table_csv: Path
    table_xlsx: Path
    report_pdf: Path

    @classmethod
    def beside(cls, rules: Path) -> CalibrationFiles:
        """The files of the calibration whose rule file is ``rules``."""
        return cls(rules, rules.with_suffix(".table.csv"), rules.with_suffix(".table.xlsx"),
                   rules.with_suffix(".report.pdf"))


def check_base(base: RuleSet) -> None:
    """InputError unless the base rules measure each trip's uncertainty, which calibration
    needs to tell a model's scatter from the identification's."""
    if base.identification.uncertainty.blocks < 2:
        raise InputError(f"calibrate: the base rules {base.source} have "
                         f"identification.uncertainty.blocks = "
                         f"{base.identification.uncertainty.blocks}; calibration needs the "
                         f"trips' uncertainty (blocks ≥ 2, e.g. 10)")


def calibrate(table: ModalTable, base: RuleSet, source: str, inputs: tuple[str, ...] = (),
              test: VirtualTest | None = None, date: str | None = None,
              forms: dict[str, tuple[str, ...]] | None = None,
              speed_kmh: float | None = None) -> Calibration:
    """Fit every (hypothesis, mode, parameter) of ``table`` with the base rules'
    ``calibration`` settings (left-out steady ones become expectations; a parameter that some
    hypothesis cannot describe is left out of all); ``forms`` (parameter → forms) narrows the
    candidate forms, e.g. the paper's {frequency: linear, damping: exponential}. ``date``
    defaults to today; ``speed_kmh`` is the recordings' speed for the provenance."""
    settings = base.calibration
    fits = []
    for parameter in ("frequency", "damping", "ratio"):
        allowed = (forms or {}).get(parameter) or settings.forms.get(parameter, ("linear",))
        sub = ModalTable(table.rows, tuple(k for k in table.keys if k[1] == parameter))
        fits += fit_table(sub, allowed, settings.min_r, settings.expect_k, settings.trend_p)
    order = {k: i for i, k in enumerate(table.keys)}
    hyps = {h: i for i, h in enumerate(table.hypotheses)}
    fits.sort(key=lambda f: (hyps[f.hypothesis], order[(f.mode, f.parameter)]))
    _check_informative(fits, base, source, inputs)
    fits = list(complete_parameters(fits, settings.expect_k))
    provenance = Provenance(
        tool=f"damper-report {__version__} calibrate", date=date or _dt.date.today().isoformat(),
        source=source, inputs=inputs,
        inputs_sha256=tuple(content_sha256(p) for p in inputs if Path(p).is_file()),
        speed_kmh=speed_kmh, speeds_kmh=test.speeds_kmh if test else (),
        track=test.track if test else None,
        seeds=test.seeds if test else (), minutes=test.minutes if test else None,
        epsilons=test.epsilons if test else tuple(sorted({r.epsilon for r in table.rows})),
        min_r=settings.min_r, fits=fit_records(fits))
    return Calibration(table, tuple(fits), provenance)


def _check_informative(fits: list[ModelFit], base: RuleSet, source: str,
                       inputs: tuple[str, ...]) -> None:
    """InputError (one line) when a hypothesis of ``base`` has runs only of parameters that
    are the same in every run: constants say nothing about ε, and more runs of the same
    table will not change that."""
    for hypothesis in base.hypotheses:
        own = [f for f in fits if f.hypothesis == hypothesis]
        if own and all(f.constant for f in own):
            what = inputs[0] if source == "table" and inputs else f"calibrate --{source}"
            values = ", ".join(f"{f.mode} {f.parameter} {float(f.x[0]):.6g}" for f in own)
            raise InputError(f"{what}: every parameter of hypothesis {hypothesis} is the same "
                             f"in every run ({values}); a value that does not change with ε "
                             f"carries no information about it, so there is nothing to "
                             f"calibrate")


def write_calibration(calibration: Calibration, base: RuleSet, out: Path, name: str,
                      vehicle: str, vehicles: tuple[str, ...] = ()
                      ) -> tuple[RuleSet, CalibrationFiles]:
    """Write ``out`` (the rules, for the recordings' ``vehicles``; ``vehicle`` describes it)
    and beside it ``<stem>.table.csv``, ``<stem>.table.xlsx`` and ``<stem>.report.pdf``, each
    atomically, once the rules are staged beside ``out`` and validate (RuleError, one line,
    nothing written otherwise). The table and report are written even when the rules cannot
    be (InconclusiveError)."""
    out = Path(out)
    files = CalibrationFiles.beside(out)
    try:
        text = rules_yaml(base, calibration.fits, calibration.provenance, name, vehicle,
                          vehicles, out.parent)
    except InconclusiveError:
        _write_table_and_report(calibration, files, name)
        raise
    with atomic_path(out) as staged:
        staged.write_bytes(text.encode("utf-8"))
        _check_staged(staged, out)
        _write_table_and_report(calibration, files, name)
    return load_rules(out), files


def _write_table_and_report(calibration: Calibration, files: CalibrationFiles, name: str) -> None:
    write_table(calibration.table, files.table_csv, files.table_xlsx)
    write_report(calibration.table, calibration.fits, files.report_pdf,
                 report_title(name, calibration.fits, calibration.provenance.source))


def _check_staged(staged: Path, out: Path) -> None:
    """RuleError (one line, naming ``out``) unless the rules ``staged`` for it validate."""
    found = check_rules(staged)
    if found:
        raise RuleError(f"calibration: the fitted rules do not validate, so {out} was not "
                        f"written: {first_problem(found).replace(str(staged), str(out))}")


def dampers_removed_frequencies(vehicle: Vehicle, names: tuple[str, ...]) -> dict[str, float]:
    """Eigenfrequencies (Hz) of the vehicle model with every damper removed (ε = 0, the
    paper's EMA condition) for the mode ``names`` it has (e.g. bounce, pitch)."""
    modes = eigen_modes(vehicle, (0.0, 0.0, 0.0, 0.0))
    found = {}
    for mode in modes:
        if mode.name in names and mode.name not in found:
            found[mode.name] = mode.frequency_hz
    return {n: found[n] for n in names if n in found}
