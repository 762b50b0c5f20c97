"""Which rule set judges a trip: the one made for the vehicle the recording names.

Rule sets declare the vehicles they were made for (``vehicles:``, written by ``calibrate``).
Without ``--rules`` a trip takes the rule set that names its ``vehicle`` metadata, looked up
first in the user's rule folders (``--rules-dir``, or the folders in the environment
variable ``DAMPER_REPORT_RULES``, separated by the path separator), then among the packaged
rule sets; a trip whose vehicle no rule set names gets no verdict (the paper's rules only read
it), with a reason that says what to do. With ``--rules`` every trip takes that rule set, and
one made for other vehicles than the trip's is refused unless ``--any-vehicle`` is given.
"""

from __future__ import annotations

import hashlib
import os
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from ..errors import InputError, RuleError
from .ruleset import RuleSet, load_rules, packaged_rules_dir

ENVIRONMENT = "DAMPER_REPORT_RULES"
"""Environment variable with the user's rule folders (path-separator separated)."""


def _same(a: str, b: str) -> bool:
    return a.strip().casefold() == b.strip().casefold()


@dataclass(frozen=True, eq=False)
class RuleChoice:
    """How each trip gets its rules: ``explicit`` for every trip, or by vehicle among
    ``candidates`` (user folders first, then the packaged sets); ``fallback`` (the paper's
    rules) reads a trip that no rule set names."""

    explicit: RuleSet | None
    candidates: tuple[RuleSet, ...]
    folders: tuple[str, ...]
    fallback: RuleSet
    any_vehicle: bool = False

    @property
    def sha256(self) -> str:
        """Fingerprint of every rule set this choice can give (a change re-analyses trips):
        the explicit rules' own, or one over every candidate's."""
        if self.explicit is not None:
            return self.explicit.sha256
        text = "\n".join(r.sha256 for r in (*self.candidates, self.fallback))
        return hashlib.sha256(text.encode()).hexdigest()

    @property
    def rule_sets(self) -> tuple[RuleSet, ...]:
        """Every rule set a trip can be judged by."""
        if self.explicit is not None:
            return (self.explicit,)
        return (*self.candidates, self.fallback)

    def for_vehicle(self, vehicle: str | None, where: str) -> tuple[RuleSet, str | None]:
        """The rules for a trip of ``vehicle`` (``where``: the file, for messages) and, when
        none was made for it, the reason it gets no verdict. InputError when explicit rules
        were made for other vehicles (unless ``any_vehicle``)."""
        if self.explicit is not None:
            made_for = self.explicit.vehicles
            if (vehicle and made_for and not self.any_vehicle
                    and not any(_same(vehicle, v) for v in made_for)):
                raise InputError(
                    f"{where}: the rules {self.explicit.name!r} were made for "
                    f"{', '.join(made_for)}, the recording is of vehicle {vehicle!r}; give the "
                    f"rules of this vehicle, or --any-vehicle to use these anyway")
            return self.explicit, None
        if vehicle:
            for rules in self.candidates:
                if any(_same(vehicle, v) for v in rules.vehicles):
                    return rules, None
        looked = ", ".join([*self.folders, "the packaged rule sets"])
        what = f"vehicle {vehicle!r}" if vehicle else "no vehicle (metadata 'vehicle')"
        return self.fallback, (
            f"the recording names {what} and no rule set was made for it (looked in {looked}): "
            f"run damper-report calibrate for this vehicle and put the rules in a rule folder "
            f"(--rules-dir or {ENVIRONMENT}), or give --rules")

    def by_sha(self, sha256: str) -> RuleSet | None:
        """The rule set of this choice with the fingerprint ``sha256``, if any."""
        return next((r for r in self.rule_sets if r.sha256 == sha256), None)


def _folder_rules(folder: Path) -> list[RuleSet]:
    if not folder.is_dir():
        raise InputError(f"rule folder {folder}: not a folder")
    return [load_rules(p) for p in sorted(folder.glob("*.yaml"))]


def _check_unique(sets: Sequence[RuleSet]) -> None:
    """RuleError when two rule sets of one folder name the same vehicle."""
    seen: dict[str, RuleSet] = {}
    for rules in sets:
        for vehicle in rules.vehicles:
            key = vehicle.strip().casefold()
            if key in seen:
                raise RuleError(f"{rules.source}: vehicle {vehicle!r} is also named by "
                                f"{seen[key].source}; one rule set per vehicle in a folder")
            seen[key] = rules


def rule_choice(rules: str | Path | None, folders: Sequence[Path] = (),
                any_vehicle: bool = False) -> RuleChoice:
    """The choice of rules for the CLI: ``rules`` (a file or packaged name) for every trip,
    or by vehicle among ``folders`` (default: those in ``DAMPER_REPORT_RULES``) and the
    packaged sets."""
    fallback = load_rules(None)
    if rules is not None:
        return RuleChoice(load_rules(rules), (), (), fallback, any_vehicle)
    if not folders and os.environ.get(ENVIRONMENT):
        folders = [Path(p) for p in os.environ[ENVIRONMENT].split(os.pathsep) if p]
    candidates: list[RuleSet] = []
    for folder in folders:
        found = _folder_rules(Path(folder))
        _check_unique(found)
        candidates += found
    packaged = [load_rules(p) for p in sorted(packaged_rules_dir().glob("*.yaml"))]
    _check_unique(packaged)
    return RuleChoice(None, (*candidates, *packaged), tuple(str(f) for f in folders), fallback,
                      any_vehicle)
