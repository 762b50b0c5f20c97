"""A fleet run: every trip of a folder analysed in parallel, each result kept in the store.

The per-trip function ``analyse_trip`` is the same for the local process pool and for a Dask
cluster; the store is written only where the run is driven, one transaction per trip.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import sqlite3
import stat
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass
from datetime import datetime
from functools import partial
from pathlib import Path
from typing import TYPE_CHECKING

from ..assessment.actions import most_severe
from ..assessment.rulebook import RuleChoice
from ..assessment.ruleset import RuleSet
from ..errors import DamperReportError, InputError, failure_reason
from ..atomic import content_sha256
from .discovery import find_trips
from .pool import run_isolated
from .scheduler import connect
from .store import (
    TripRow, failed_paths, forget_failed, load_rows, open_store, save_row, stored_keys,
)

if TYPE_CHECKING:
    from distributed import Client

    from ..analysis import TripResult

Progress = Callable[[int, int], None]
"""Called with (trips done, trips to analyse) at the start and after each trip."""


def analyse_file(path: str, rules: RuleSet | RuleChoice) -> TripResult:
    """``analysis.analyse_file``, loaded on first use: a run whose trips all come from the
    store never imports the analysis and its numerical libraries."""
    from ..analysis import analyse_file as analyse

    return analyse(path, rules)


def _trip_dict(result: TripResult) -> dict:
    from ..analysis import trip_to_dict

    return trip_to_dict(result)


@dataclass(frozen=True)
class Job:
    """One trip to analyse: its file and the fingerprint of its content."""

    path: str
    content_sha256: str


@dataclass(frozen=True)
class RunReport:
    """The outcome of a fleet run over one folder."""

    rows: tuple[TripRow, ...]
    """The row of every trip found, in path order."""
    analysed: tuple[str, ...]
    """Paths analysed by this run."""
    unread: tuple[str, ...]
    """Paths that could not even be read to be fingerprinted (no analysis, no reuse); the
    others were reused from the store."""
    store: tuple[TripRow, ...]
    """Every row of the store after the run (all folders, all months)."""

    @property
    def exit_code(self) -> int:
        """2 if any trip could not be read, else 1 if any was inconclusive, else 0."""
        return max((row.exit_code for row in self.rows), default=0)


def _identity(vehicle: str | None, car: str | None, path: Path) -> tuple[str, str, list[str]]:
    """(vehicle, car) from the metadata; a missing car is the file's folder name."""
    notes = []
    if not car:
        car = path.parent.name
        notes.append(f"car {car!r} taken from the folder name (no 'car' in the metadata)")
    return vehicle or "", car, notes


def _month(text: str | None) -> tuple[str | None, list[str]]:
    """``YYYY-MM`` of an ISO 8601 date-time, or ``None`` with a note saying why."""
    if not text:
        return None, ["no trip date ('datetime') in the metadata: not placed in a month"]
    try:
        return datetime.fromisoformat(text).strftime("%Y-%m"), []
    except ValueError:
        return None, [f"trip date {text!r} is not ISO 8601: not placed in a month"]


def _top_action(result: TripResult) -> tuple[str | None, str | None]:
    """The most severe action of the trip (the first one on ties)."""
    top = most_severe(result.assessment.actions)
    return (None, None) if top is None else (top.action, top.severity)


def _result_row(job: Job, result: TripResult, rules_key: str) -> TripRow:
    meta, a = result.meta, result.assessment
    vehicle, car, notes = _identity(meta.vehicle, meta.car, Path(job.path))
    month, date_notes = _month(meta.datetime)
    action, severity = _top_action(result)
    return TripRow(
        path=job.path, content_sha256=job.content_sha256, rules_sha256=rules_key,
        vehicle=vehicle, car=car, notes="; ".join(notes + date_notes) or None,
        datetime=meta.datetime, month=month,
        status="ok" if result.conclusive else "inconclusive",
        reason=result.inconclusive_reason, epsilon=a.epsilon, epsilon_low=a.epsilon_low,
        epsilon_high=a.epsilon_high, sigma=a.sigma, hypothesis=a.selected, action=action,
        severity=severity,
        trip_json=json.dumps(_trip_dict(result), ensure_ascii=False, separators=(",", ":")),
    )


def _error_row(job: Job, rules: RuleChoice, exc: BaseException | str) -> TripRow:
    vehicle, car, notes = _identity(None, None, Path(job.path))
    inconclusive = isinstance(exc, DamperReportError) and exc.exit_code == 1
    return TripRow(
        path=job.path, content_sha256=job.content_sha256, rules_sha256=store_key(rules),
        vehicle=vehicle, car=car, notes="; ".join(notes) or None, datetime=None, month=None,
        status="inconclusive" if inconclusive else "failed", reason=failure_reason(exc),
        epsilon=None, epsilon_low=None, epsilon_high=None, sigma=None, hypothesis=None,
        action=None, severity=None, trip_json=None,
    )


def analyse_trip(job: Job, rules: RuleChoice) -> TripRow:
    """The stored row of one trip (keyed on the fingerprint of the rule choice); any failure
    of the trip (bad input, numerics, a bug) becomes a row with its one-line reason instead of
    stopping the run."""
    try:
        return _result_row(job, analyse_file(job.path, rules), store_key(rules))
    except Exception as exc:  # one trip's failure of any kind is that trip's, never the run's
        return _error_row(job, rules, exc)


def _died_row(rules: RuleChoice, job: Job) -> TripRow:
    return _error_row(job, rules, "the analysis process died while analysing this trip "
                                  "(out of memory, a crash, or killed; `damper-report analyse` "
                                  "of this file alone shows a crash)")


def _inline(jobs: list[Job], rules: RuleChoice) -> Iterator[TripRow]:
    return (analyse_trip(job, rules) for job in jobs)


def _process_pool(jobs: list[Job], rules: RuleChoice, workers: int) -> Iterator[TripRow]:
    return run_isolated(partial(analyse_trip, rules=rules), jobs, workers,
                        partial(_died_row, rules))


def _dask_cluster(jobs: list[Job], rules: RuleChoice, client: Client) -> Iterator[TripRow]:
    """The rows as the cluster of ``client`` finishes them."""
    from dask.distributed import as_completed as dask_completed

    shared = client.scatter(rules, broadcast=True)
    futures = {client.submit(analyse_trip, job, shared, pure=False): job for job in jobs}
    try:
        for future in dask_completed(list(futures)):
            try:
                yield future.result()
            except Exception as exc:  # a worker lost, killed for memory …
                yield _error_row(futures[future], rules, exc)
    finally:
        client.cancel(list(futures))


def _local(jobs: list[Job], rules: RuleChoice, workers: int) -> Iterable[TripRow]:
    """In this process (one worker, or one trip), else on a pool of worker processes."""
    if workers == 1 or len(jobs) <= 1:
        return _inline(jobs, rules)
    return _process_pool(jobs, rules, min(workers, len(jobs)))


Analyse = Callable[[list[Job], RuleChoice], Iterable[TripRow]]
"""How a run analyses its trips: (jobs, rules) → their rows as they come."""


@contextlib.contextmanager
def _analyser(workers: int | None, scheduler: str | None) -> Iterator[Analyse]:
    """How the run analyses, ready before the store is opened: ``--workers`` checked, the
    scheduler connected (a wrong address or a missing Dask is reported even when nothing is
    left to analyse), so that a run refused for them leaves no store behind."""
    if scheduler is not None:
        with connect(scheduler) as client:
            yield partial(_dask_cluster, client=client)
        return
    if workers is None:
        workers = os.cpu_count() or 1
    if workers < 1:
        raise InputError(f"--workers {workers}: expected 1 or more")
    yield partial(_local, workers=workers)


@contextlib.contextmanager
def _opened(store: str | Path) -> Iterator[sqlite3.Connection]:
    """The results store, open for the run; a SQLite error of the run is one line naming
    it."""
    try:
        with contextlib.closing(open_store(store)) as conn:
            yield conn
    except sqlite3.Error as exc:
        raise InputError(f"{store}: the results store cannot be used ({exc})") from None


def _job(path: Path, rules: RuleChoice) -> Job | TripRow:
    """The job of a trip file, or its failure row when its content cannot be read (a
    dangling or looping link, no permission, not a regular file)."""
    try:
        if not stat.S_ISREG(path.stat().st_mode):
            raise InputError(f"{path}: not a regular file; expected a recording")
        return Job(path.as_posix(), content_sha256(path))
    except (OSError, InputError) as exc:
        reason = exc if isinstance(exc, InputError) else InputError(
            f"{path}: cannot read the file ({exc.strerror or type(exc).__name__})")
        return _error_row(Job(path.as_posix(), ""), rules, reason)


def store_key(rules: RuleSet | RuleChoice) -> str:
    """What a stored trip was analysed under (its row's ``rules_sha256``): the rule choice, the
    trip JSON's schema and the program's version, so that a store written by another version
    (whose analysis may differ) is analysed again."""
    from .. import __version__
    from ..analysis import JSON_SCHEMA  # on use: a re-run over a full store loads no analysis

    key = f"{_choice(rules).sha256}\n{JSON_SCHEMA}\n{__version__}"
    return hashlib.sha256(key.encode()).hexdigest()


def _choice(rules: RuleSet | RuleChoice) -> RuleChoice:
    """Rules for every trip as a choice (explicit rules, no vehicle check)."""
    if isinstance(rules, RuleChoice):
        return rules
    return RuleChoice(rules, (), (), rules, any_vehicle=True)


def run_fleet(root: str | Path, rules: RuleSet | RuleChoice, store: str | Path, *,
              workers: int | None = None, scheduler: str | None = None,
              progress: Progress | None = None, retry_failed: bool = False,
              exclude: Iterable[Path] = ()) -> RunReport:
    """Analyse every trip under ``root`` whose content or rule set changed since the store
    last saw it (and, with ``retry_failed``, every trip that failed), on ``workers`` local
    processes (default: every core; 1 = in this process) or on the Dask scheduler at
    ``scheduler`` (its workers must see the same paths). The files ``exclude`` (the run's own
    outputs) are no trips. Each result is stored as it arrives; failed rows of files no
    longer under ``root`` are dropped. ``rules``: the rules of every trip, or the choice by
    each trip's vehicle."""
    rules = _choice(rules)
    trips = find_trips(root, exclude)
    with _analyser(workers, scheduler) as analyse, _opened(store) as conn:
        known = stored_keys(conn)
        folder = f"{Path(root).resolve().as_posix()}/"
        found_paths = {path.as_posix() for path in trips}
        forget_failed(conn, [p for p in known if p.startswith(folder) and p not in found_paths])
        found = [_job(path, rules) for path in trips]
        for row in (r for r in found if isinstance(r, TripRow)):
            save_row(conn, row)
        jobs = [j for j in found if isinstance(j, Job)]
        again = failed_paths(conn) if retry_failed else set()
        todo = [job for job in jobs if job.path in again
                or known.get(job.path) != (job.content_sha256, store_key(rules))]
        done = 0
        if progress:
            progress(done, len(todo))
        for row in analyse(todo, rules):
            save_row(conn, row)
            done += 1
            if progress:
                progress(done, len(todo))
        everything = load_rows(conn)
    by_path = {row.path: row for row in everything}
    return RunReport(rows=tuple(by_path[path.as_posix()] for path in trips),
                     analysed=tuple(sorted(job.path for job in todo)),
                     unread=tuple(sorted(r.path for r in found if isinstance(r, TripRow))),
                     store=everything)
