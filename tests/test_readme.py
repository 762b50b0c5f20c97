"""The README is the front door: its rule-file reference names every field of the schema, its
quick start is the one CI runs, and every command it shows runs as written."""

from __future__ import annotations

import dataclasses
import os
import re
import shlex
import subprocess
import sys
import typing
from pathlib import Path

import pydantic
import pytest

from damper_report.assessment.ruleset import RuleSet

ROOT = Path(__file__).resolve().parent.parent
README = (ROOT / "README.md").read_text(encoding="utf-8")


def _inner(annotation):
    """The model or dataclass inside Optional / tuple[...] / dict[str, ...], and how the key
    path continues through it ('' plain, '[]' list item, '.<name>' mapping value)."""
    origin, args = typing.get_origin(annotation), typing.get_args(annotation)
    if origin is typing.Annotated:
        return _inner(args[0])
    if origin in (typing.Union, getattr(__import__("types"), "UnionType", None)):
        inner = [_inner(a) for a in args if a is not type(None)]
        return next((i for i in inner if i[0] is not None), (None, ""))
    if origin is tuple and args and args[-1] is Ellipsis:
        item, _ = _inner(args[0])
        return item, "[]"
    if origin is dict:
        item, _ = _inner(args[1])
        return item, ".<name>"
    # schema sections: pydantic models, and dataclasses validated as such (ComfortRules)
    if isinstance(annotation, type) and (issubclass(annotation, pydantic.BaseModel) or (
            dataclasses.is_dataclass(annotation) and hasattr(annotation, "__pydantic_config__"))):
        return annotation, ""
    return None, ""


def _fields(cls):
    if issubclass(cls, pydantic.BaseModel):
        return {(f.alias or name): f.annotation for name, f in cls.model_fields.items()}
    hints = typing.get_type_hints(cls)
    return {f.name: hints[f.name] for f in dataclasses.fields(cls)}


def _paths(cls, prefix=""):
    for name, annotation in _fields(cls).items():
        path = f"{prefix}{name}"
        inner, joint = _inner(annotation)
        if inner is None or path in ("provenance",) or name.endswith("_scale"):
            yield path  # documented as a whole
        else:
            yield from _paths(inner, f"{path}{joint}.")


PATHS = sorted(set(_paths(RuleSet)))


def _documented(path: str) -> bool:
    if f"`{path}`" in README:
        return True
    parent, _, leaf = path.rpartition(".")
    # a row naming siblings together: `a.b.min`, `.max`, `.step`
    return any(f"`.{leaf}`" in line and f"`{parent}." in line for line in README.splitlines())


@pytest.mark.parametrize("path", PATHS)
def test_every_rule_field_is_in_the_reference(path):
    assert _documented(path), f"README rule-file reference lacks `{path}`"


def test_the_walk_finds_the_nested_fields():
    assert {"identification.irf.start_s", "hypotheses.<name>.models[].b",
            "thresholds.replace", "comfort.bending_share_limit"} <= set(PATHS)


def test_quick_start_is_two_commands_and_ci_runs_them():
    block = re.search(r"## Quick start.*?```sh\n(.*?)```", README, re.S).group(1)
    commands = [line for line in block.splitlines() if line.strip()]
    assert len(commands) == 2
    assert "damper-report analyse samples/trip.xlsx" in commands[0]
    assert "pytest" in commands[1]
    ci = (ROOT / ".ci" / "run").read_text()
    assert "analyse" in ci and "samples/trip.xlsx" in ci and "pytest" in ci


def _readme_commands() -> list[str]:
    """Every ``damper-report`` command of the README's ``sh`` blocks (the part of a quick-start
    chain after the installation, which CI runs as written) and its inline examples."""
    found = []
    for block in re.findall(r"```sh\n(.*?)```", README, re.S):
        for line in block.splitlines():
            for part in line.split("&&"):
                part = part.split("#")[0].strip()
                if re.match(r"(\.venv/bin/)?damper-report ", part):
                    found.append(part)
    found += re.findall(r"e\.g\. `(damper-report [^`]*)`", README)
    found += re.findall(r"form, `(damper-report calibrate [^`]*)`", README)
    return found


COMMANDS = _readme_commands()


def test_the_readme_commands_are_found():
    assert len(COMMANDS) >= 9
    assert any(c.startswith("damper-report calibrate --vehicle samples/vehicle.yaml") for c in COMMANDS)


def test_every_readme_command_runs_as_written(tmp_path):
    """In the README's order, in a folder holding the checkout's samples, as a user would:
    each ends with 0 (or 1: a verdict the evidence does not support is a result), no
    traceback, and what a later command needs is written by an earlier one."""
    (tmp_path / "samples").symlink_to(ROOT / "samples")
    (tmp_path / "rules").mkdir()
    env = {**os.environ, "PYTHONPATH": str(ROOT / "src")}
    for command in COMMANDS:
        args = shlex.split(command)
        result = subprocess.run([sys.executable, "-m", "damper_report", *args[1:]], cwd=tmp_path,
                                env=env, capture_output=True, text=True, timeout=600)
        assert result.returncode in (0, 1), (command, result.stderr[-2000:])
        assert "Traceback" not in result.stderr, (command, result.stderr[-2000:])
    assert (tmp_path / "reports" / "trip.pdf").is_file()
    assert (tmp_path / "rules" / "man-a.yaml").is_file()
    assert (tmp_path / "fleet-report" / "fleet-2026-11.pdf").is_file()
