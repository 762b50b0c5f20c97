"""Finding the trips of a fleet folder."""

from __future__ import annotations

import os
from collections.abc import Iterable
from pathlib import Path

from ..errors import InputError
from ..filetypes import RECORDING_SUFFIXES, RECORDING_TYPES


def find_trips(root: str | Path, exclude: Iterable[Path] = ()) -> tuple[Path, ...]:
    """Every recording (``RECORDING_SUFFIXES``) under ``root`` (recursively, sorted,
    absolute); hidden files and folders (``.name``), Excel lock files (``~$name``) and the
    files ``exclude`` are skipped."""
    root = Path(root)
    if not root.is_dir():
        raise InputError(f"{root}: not a folder; expected a folder of trips ({RECORDING_TYPES})")
    found = []
    for folder, subfolders, files in os.walk(root.resolve()):
        subfolders[:] = [name for name in subfolders if not name.startswith(".")]
        found += [Path(folder, name) for name in files
                  if not name.startswith((".", "~$"))
                  and Path(name).suffix.lower() in RECORDING_SUFFIXES]
    skip = {Path(p).resolve() for p in exclude}  # found paths lie in the resolved root
    return tuple(sorted(p for p in found if p not in skip))
