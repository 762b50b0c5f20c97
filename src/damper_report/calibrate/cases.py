"""The cases of a calibration: simulated trips over damper states (the paper's virtual test)
or recordings whose damper states are known, each identified with ``analysis.analyse`` so
that calibration and analysis can never disagree."""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..analysis import TripResult, analyse, load_trip
from ..assessment.ruleset import RuleSet
from ..errors import InputError, excerpt
from ..filetypes import RECORDING_TYPES
from ..recording import Recording
from ..recording.cells import cell_number
from ..simulate.trip import simulate_trip
from ..simulate.vehicle import STATES, Vehicle, check_states, is_state
from .fitting import FEWEST_STATES, PARAMETERS
from .table import Key, ModalTable, Row, make_table

EPSILONS = tuple(round(0.1 * i, 1) for i in range(1, 11))
"""The paper's damper states ε1..ε10 (fraction of nominal)."""
Progress = Callable[[int, int], None]
"""Called with (cases done, cases in all) after each case."""


@dataclass(frozen=True)
class VirtualTest:
    """The virtual test: every hypothesis × ``epsilons`` × ``seeds`` (runs), trips of
    ``minutes`` (min) on the track spectrum ``track`` (e.g. ``erri_low``), the runs of each
    state at the ``speeds_kmh`` (km/h) in turn — so that the models and their scatter hold
    for service at any of them, not for one speed's identification bias."""

    speeds_kmh: tuple[float, ...] = (70.0, 80.0, 90.0)
    track: str = "erri_low"
    seeds: tuple[int, ...] = (1, 2, 3)
    minutes: float = 10.0
    epsilons: tuple[float, ...] = EPSILONS


def check_test(test: VirtualTest, rules: RuleSet) -> VirtualTest:
    """``test`` if it can calibrate ``rules`` (InputError naming the option otherwise, before
    any simulation): at least ``FEWEST_STATES`` distinct damper states ε ≥ 0, speeds above 0,
    trips no shorter than the rules' ``recording.min_duration_s``."""
    states = sorted(set(test.epsilons))
    given = ",".join(f"{e:g}" for e in test.epsilons)
    if len(states) < FEWEST_STATES:
        raise InputError(f"--epsilons {given}: {len(states)} damper state(s); a calibration needs "
                         f"at least {FEWEST_STATES}, e.g. 0.4,0.7,1.0")
    bad = next((e for e in states if not is_state(e)), None)
    if bad is not None:
        raise InputError(f"--epsilons {given}: {bad:g} is no damper state; expected each ε: "
                         f"{STATES}")
    if min(test.speeds_kmh) <= 0:
        raise InputError(f"--speeds {','.join(f'{v:g}' for v in test.speeds_kmh)}: expected "
                         "speeds above 0 km/h")
    shortest = rules.recording.min_duration_s
    if test.minutes * 60 < shortest:
        raise InputError(f"--minutes {test.minutes:g}: shorter than the {shortest:g} s a trip "
                         f"needs (recording.min_duration_s of {rules.name!r})")
    return test


def hypothesis_states(rules: RuleSet, hypothesis: str, epsilon: float) -> tuple[float, ...]:
    """Damper states ε1..ε4: the hypothesis' dampers at ``epsilon``, the others nominal."""
    dampers = rules.hypotheses[hypothesis].dampers
    return check_states(tuple(epsilon if d in dampers else 1.0 for d in (1, 2, 3, 4)))


Observed = tuple[dict[Key, float], dict[Key, float]]
"""(mode, parameter) → value, and → its standard uncertainty, in Hz, % or ratio."""


def observed_values(result: TripResult) -> Observed:
    """The modal parameters analyse used for a trip and their identification σ, (mode,
    parameter) → value in the rule file's units (Hz, %, ratio); NaN = not identified."""
    values, sigmas = {}, {}
    for name, modal in result.observed:
        for parameter in PARAMETERS:
            value, sigma = modal.parameter(parameter), modal.sigma(parameter)
            values[(name, parameter)] = math.nan if value is None else float(value)
            if sigma is not None:
                sigmas[(name, parameter)] = float(sigma)
    return values, sigmas


def _simulate_and_observe(vehicle: Vehicle, rules: RuleSet, test: VirtualTest,
                          states: tuple[float, ...], seed: int, speed_kmh: float) -> Observed:
    recording = simulate_trip(vehicle, states, speed_kmh=speed_kmh, track=test.track,
                              minutes=test.minutes, seed=seed)
    return observed_values(analyse(recording, rules))


def _run(tasks: list, function: Callable, workers: int, progress: Progress | None) -> list:
    """``function(*task)`` for every task, in a process pool when ``workers`` > 1; results in
    task order."""
    total = len(tasks)
    results: list = [None] * total
    if workers <= 1:
        for i, task in enumerate(tasks):
            results[i] = function(*task)
            if progress:
                progress(i + 1, total)
        return results
    with ProcessPoolExecutor(max_workers=workers) as pool:
        futures = {pool.submit(function, *task): i for i, task in enumerate(tasks)}
        for done, future in enumerate(as_completed(futures), start=1):
            results[futures[future]] = future.result()
            if progress:
                progress(done, total)
    return results


def case_seed(seed: int, hypothesis: int, epsilon: float) -> int:
    """The track seed of one case of the virtual test: every (hypothesis, ε, run) its own
    track realisation, so that no realisation's identification error is shared by all the
    states of a run (it would shift the fitted curve by an error its residuals cannot show);
    ε = 1 is the same nominal car for every hypothesis, so it keeps ``seed``."""
    if epsilon == 1.0:
        return int(seed)
    entropy = [int(seed), int(hypothesis), int(round(epsilon * 1_000_000))]
    return int(np.random.SeedSequence(entropy).generate_state(1)[0])


def virtual_table(vehicle: Vehicle, rules: RuleSet, test: VirtualTest, workers: int = 1,
                  progress: Progress | None = None) -> ModalTable:
    """The modal table of the virtual test (one simulation per case; see ``case_seed``)."""
    speeds = test.speeds_kmh
    cases = [(h, eps, run, case_seed(seed, k, eps), speeds[(i + run) % len(speeds)],
              hypothesis_states(rules, h, eps))
             for k, h in enumerate(rules.hypotheses) for i, eps in enumerate(test.epsilons)
             for run, seed in enumerate(test.seeds)]
    unique = list(dict.fromkeys((states, seed, speed) for *_, seed, speed, states in cases))
    tasks = [(vehicle, rules, test, *case) for case in unique]
    observed = dict(zip(unique, _run(tasks, _simulate_and_observe, workers, progress)))
    return make_table(Row(h, eps, run, *observed[(states, seed, speed)])
                      for h, eps, run, seed, speed, states in cases)


def known_states(recording: Recording, rules: RuleSet, where: str) -> list[tuple[str, float]]:
    """The (hypothesis, ε) a recording was made at, from its metadata: ``hypothesis`` +
    ``epsilon``, or ``damper_states: e1,e2,e3,e4``; a nominal car (ε = 1) counts for every
    hypothesis. InputError when the metadata says neither or names an unknown pattern."""
    meta = recording.meta
    hypothesis, epsilon, states = meta.get("hypothesis"), meta.get("epsilon"), meta.get("damper_states")
    if epsilon is not None:
        value = _state(epsilon, f"{where}: metadata epsilon {excerpt(epsilon)}")
        if value == 1.0:
            return [(h, 1.0) for h in rules.hypotheses]
        if hypothesis is not None:
            if hypothesis not in rules.hypotheses:
                raise InputError(f"{where}: metadata hypothesis {hypothesis!r} is not in the rules "
                                 f"(expected one of {', '.join(rules.hypotheses)})")
            return [(hypothesis, value)]
    if states is not None:
        what = f"{where}: metadata damper_states {excerpt(states)}"
        values = tuple(_state(v, what, each=True) for v in states.split(","))
        if len(values) != 4:
            raise InputError(f"{what}: expected four damper states ε1,ε2,ε3,ε4")
        return _pattern(values, rules, where)
    raise InputError(f"{where}: metadata has neither 'hypothesis' + 'epsilon' nor "
                     f"'damper_states' (the known damper states a calibration needs)")


def _state(text: str, what: str, each: bool = False) -> float:
    """A damper state of the metadata, read by the cells' rule (``cells.cell_number``: no
    underscores, NaN no number); InputError naming ``what`` unless a number that
    ``is_state``."""
    value = cell_number(text.strip(), ".")
    if value is None or not is_state(value):
        raise InputError(f"{what}: expected {'each ' if each else ''}ε: {STATES}")
    return value


def _pattern(values: tuple[float, ...], rules: RuleSet, where: str) -> list[tuple[str, float]]:
    check_states(values)
    if min(values) == max(values) == 1.0:
        return [(h, 1.0) for h in rules.hypotheses]
    degraded = {d for d, v in zip((1, 2, 3, 4), values) if v != 1.0}
    levels = {v for v in values if v != 1.0}
    for name, hyp in rules.hypotheses.items():
        if set(hyp.dampers) == degraded and len(levels) == 1:
            return [(name, levels.pop())]
    raise InputError(f"{where}: damper_states {', '.join(f'{v:g}' for v in values)} match no "
                     f"hypothesis of the rules ({', '.join(rules.hypotheses)})")


@dataclass(frozen=True, eq=False)
class RecordingsTable:
    """The modal table of recordings, and the vehicles and speeds (km/h) they name."""

    table: ModalTable
    vehicles: tuple[str, ...]
    speeds_kmh: tuple[float, ...]


def _observe_file(path: Path, rules: RuleSet
                  ) -> tuple[list[tuple[str, float]], Observed, str | None, float | None]:
    recording = load_trip(path, rules)
    return (known_states(recording, rules, str(path)), observed_values(analyse(recording, rules)),
            recording.meta.vehicle, recording.meta.speed_kmh)


def recordings_table(paths: Sequence[Path], rules: RuleSet, workers: int = 1,
                     progress: Progress | None = None) -> RecordingsTable:
    """The modal table of recordings with known damper states (see ``known_states``)."""
    if not paths:
        raise InputError(f"calibrate --recordings: no recordings ({RECORDING_TYPES}) found in the "
                         "folder or its subfolders")
    found = _run([(Path(p), rules) for p in paths], _observe_file, workers, progress)
    rows, runs = [], {}
    for states, values, _, _ in found:
        for hypothesis, eps in states:
            run = runs[(hypothesis, eps)] = runs.get((hypothesis, eps), -1) + 1
            rows.append(Row(hypothesis, eps, run, *values))
    return RecordingsTable(make_table(rows), tuple(sorted({v for *_, v, _ in found if v})),
                           tuple(sorted({s for *_, s in found if s is not None})))
