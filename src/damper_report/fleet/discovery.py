"""Finding the trips of a fleet folder and fingerprinting their content."""

from __future__ import annotations

import hashlib
import os
from pathlib import Path

from ..errors import InputError

TRIP_SUFFIXES = (".csv", ".xlsx")


def find_trips(root: str | Path) -> tuple[Path, ...]:
    """Every ``.csv`` and ``.xlsx`` under ``root`` (recursively, sorted, absolute); hidden
    files and folders (``.name``) and Excel lock files (``~$name``) are skipped."""
    root = Path(root)
    if not root.is_dir():
        raise InputError(f"{root}: not a folder; expected a folder of trips (.csv, .xlsx)")
    found = []
    for folder, subfolders, files in os.walk(root.resolve()):
        subfolders[:] = [name for name in subfolders if not name.startswith(".")]
        found += [Path(folder, name) for name in files
                  if not name.startswith((".", "~$"))
                  and Path(name).suffix.lower() in TRIP_SUFFIXES]
    return tuple(sorted(found))


def content_sha256(path: str | Path) -> str:
    """SHA-256 of the bytes of ``path`` (hex)."""
    with open(path, "rb") as handle:
        return hashlib.file_digest(handle, "sha256").hexdigest()
