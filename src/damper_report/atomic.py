"""Files: atomic output (a temporary file beside the target, then a rename: a failure or
Ctrl-C while writing leaves the previous file, or none, never half a file), a set of files
written together, the output folder checked before any work, and content hashes.
"""

from __future__ import annotations

import contextlib
import errno
import hashlib
import os
import tempfile
from collections.abc import Iterator, Sequence
from pathlib import Path

from .errors import InputError


@contextlib.contextmanager
def atomic_path(target: str | os.PathLike) -> Iterator[Path]:
    """Yield a temporary path in the target's folder; on success it replaces ``target``. On
    a failure the folders made for it are removed again (when still empty)."""
    target = Path(target)
    made = [f for f in (target.parent, *target.parent.parents) if not f.exists()]
    target.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".part", dir=target.parent)
    os.close(fd)
    tmp_path = Path(tmp)
    try:
        yield tmp_path
        tmp_path.chmod(0o666 & ~_umask())
        os.replace(tmp_path, target)
    except BaseException:
        tmp_path.unlink(missing_ok=True)
        for folder in made:          # deepest first; one that holds a file stays
            with contextlib.suppress(OSError):
                folder.rmdir()
        raise
    finally:
        tmp_path.unlink(missing_ok=True)


def _umask() -> int:
    """The process umask (read by setting and restoring it)."""
    mask = os.umask(0)
    os.umask(mask)
    return mask


def write_bytes(target: str | os.PathLike, payload: bytes) -> None:
    """Write ``payload`` to ``target`` atomically."""
    with atomic_path(target) as tmp:
        tmp.write_bytes(payload)


def write_text(target: str | os.PathLike, text: str) -> None:
    """Write UTF-8 ``text`` to ``target`` atomically."""
    write_bytes(target, text.encode("utf-8"))


def write_all(files: Sequence[tuple[Path, bytes]]) -> list[Path]:
    """Write every ``(path, payload)`` to a temporary file first, then rename them in order:
    a failure before the renames leaves none of the new files, so put the one that vouches
    for the others (the JSON) last. A folder standing where a file goes is found before the
    first rename. Every error names the target. Returns the paths."""
    staged: list[tuple[Path, Path]] = []
    try:
        for target, payload in files:
            try:
                target.parent.mkdir(parents=True, exist_ok=True)
                fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".part",
                                           dir=target.parent)
                staged.append((Path(tmp), target))
                with os.fdopen(fd, "wb") as handle:
                    handle.write(payload)
                Path(tmp).chmod(0o666 & ~_umask())
            except OSError as exc:  # name the file the disk or the folder refused
                raise OSError(exc.errno, exc.strerror or str(exc), str(target)) from None
        blocked = next((target for _, target in staged if target.is_dir()), None)
        if blocked is not None:
            raise OSError(errno.EISDIR, "a folder stands where the file goes", str(blocked))
        for tmp, target in staged:
            try:
                os.replace(tmp, target)
            except OSError as exc:
                raise OSError(exc.errno, exc.strerror or str(exc), str(target)) from None
    finally:
        for tmp, _ in staged:
            tmp.unlink(missing_ok=True)
    return [target for target, _ in files]


def output_folder(path: Path, option: str = "--out") -> Path:
    """``path`` as a folder to write into, checked before any work: InputError (one line)
    when a file stands in the way or the folder cannot be written. A folder that does not
    exist yet is not created here — its nearest existing parent is checked instead, and the
    writes create it — so a run that writes nothing leaves no empty folder."""
    existing = path
    while not existing.exists() and existing.parent != existing:
        existing = existing.parent
    if not existing.is_dir():
        what = "is a file" if existing == path else "a part of the path is a file"
        raise InputError(f"{option} {path}: {what}; expected a folder")
    try:
        fd, probe = tempfile.mkstemp(prefix=".write-test.", dir=existing)
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        raise InputError(f"{option} {path}: cannot write there ({exc.strerror})") from None
    return path


def content_sha256(path: str | os.PathLike) -> str:
    """SHA-256 of the bytes of ``path`` (hex)."""
    with open(path, "rb") as handle:
        return hashlib.file_digest(handle, "sha256").hexdigest()
