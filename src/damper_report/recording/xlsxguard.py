"""Size checks of a workbook before a reader allocates anything for it.

An ``.xlsx`` file is a zip of XML parts. The workbook reader (calamine) allocates a cell for
every position of the rectangle from the first to the last cell of a sheet, so a 6-kB file
whose only extra cell is ``XFD1048576`` would claim 512 GiB. Here every XML part is
decompressed as a stream (never whole) and measured; a sheet about to be read must declare
(``<dimension>``) and hold a rectangle of at most ``MAX_CELLS`` cells, and at most
``SHEET_BYTES_PER_CELL`` bytes of XML per cell.
"""

from __future__ import annotations

import html
import posixpath
import re
import zipfile
import zlib

import numpy as np

from ..errors import InputError

MAX_CELLS = 12_000_000
"""Largest rectangle of cells a sheet may span (e.g. 1 048 576 rows × 11 columns)."""
MAX_PART_BYTES = 64_000_000
"""Largest decompressed XML part other than a sheet (shared strings, styles …)."""
SHEET_BYTES_PER_CELL = 128
SHEET_SLACK_BYTES = 16_000_000
"""A sheet's XML may hold ``SHEET_BYTES_PER_CELL`` bytes per cell plus this."""
_CHUNK = 1 << 22
_ATTR = re.compile(rb'([\w:]+)\s*=\s*"([^"]*)"')
_DIMENSION = re.compile(rb'<dimension\s+ref="([A-Z]{1,3})(\d{1,9})(?::([A-Z]{1,3})(\d{1,9}))?"')


def sheet_parts(book: zipfile.ZipFile, where: str) -> dict[str, str]:
    """Sheet name → zip part of its XML. Every other XML part is measured first
    (InputError beyond ``MAX_PART_BYTES``)."""
    for info in book.infolist():
        name = info.filename
        if name.endswith((".xml", ".rels")) and not name.startswith("xl/worksheets/"):
            size = _measure(book, name, MAX_PART_BYTES)
            if size > MAX_PART_BYTES:
                raise InputError(f"{where}: part {name!r} of the workbook decompresses to more "
                                 f"than {MAX_PART_BYTES // 1_000_000} MB; not a recording")
    targets = {attrs.get(b"Id"): attrs.get(b"Target", b"").decode("utf-8", "replace")
               for attrs in _tags(book, "xl/_rels/workbook.xml.rels", b"Relationship")}
    parts = {}
    for attrs in _tags(book, "xl/workbook.xml", b"sheet"):
        target = targets.get(attrs.get(b"r:id"))
        if target:
            part = target.lstrip("/") if target.startswith("/") else posixpath.normpath(
                f"xl/{target}")
            parts[html.unescape(attrs.get(b"name", b"").decode("utf-8", "replace"))] = part
    return parts


def _tags(book: zipfile.ZipFile, part: str, tag: bytes) -> list[dict[bytes, bytes]]:
    """Attributes of every ``<tag …>`` of a small part (absent part: none)."""
    try:
        text = book.read(part)
    except KeyError:
        return []
    return [dict(_ATTR.findall(m.group(1)))
            for m in re.finditer(rb"<(?:\w+:)?" + tag + rb"\b([^>]*)>", text)]


def _measure(book: zipfile.ZipFile, part: str, limit: int) -> int:
    """Decompressed bytes of ``part``, counted up to just past ``limit``."""
    size = 0
    with book.open(part) as stream:
        while size <= limit and (chunk := stream.read(_CHUNK)):
            size += len(chunk)
    return size


def check_sheet(book: zipfile.ZipFile, part: str, where: str) -> None:
    """InputError unless the sheet in ``part`` declares and holds a rectangle of at most
    ``MAX_CELLS`` cells in at most ``SHEET_BYTES_PER_CELL`` bytes of XML per cell."""
    scan = _Scan()
    size, carry = 0, b""
    with book.open(part) as stream:
        while chunk := stream.read(_CHUNK):
            if size == 0:
                _check_dimension(chunk, where)
            size += len(chunk)
            buf = carry + chunk
            cut = buf.rfind(b"<")
            cut = len(buf) if cut < 0 else cut
            scan.add(buf[:cut])
            carry = buf[cut:]
            if len(carry) > _CHUNK:
                raise InputError(f"{where}: a cell or tag of more than {_CHUNK >> 20} MB of XML "
                                 "(a very long text?); not a recording")
            scan.check(where)
            if size > SHEET_BYTES_PER_CELL * scan.cells + SHEET_SLACK_BYTES:
                raise InputError(f"{where}: more than {size // 1_000_000} MB of sheet XML for "
                                 f"{scan.cells} cells (a cell of very long text?); not a recording")
    scan.add(carry)
    scan.check(where)


def _check_dimension(head: bytes, where: str) -> None:
    found = _DIMENSION.search(head)
    if found is None:
        return
    c1, r1, c2, r2 = found.groups()
    rows = int(r2 or r1) - int(r1) + 1
    cols = _column_number(c2 or c1) - _column_number(c1) + 1
    if rows * cols > MAX_CELLS:
        ref = f"{c1.decode()}{r1.decode()}:{(c2 or c1).decode()}{(r2 or r1).decode()}"
        raise InputError(f"{where}: the sheet declares the range {ref} ({rows} rows × {cols} "
                         f"columns); at most {MAX_CELLS} cells can be read")


def _column_number(letters: bytes) -> int:
    n = 0
    for ch in letters:
        n = n * 26 + ch - 64
    return n


class _Scan:
    """The rectangle a sheet's cells span, from chunks of its XML (vectorised with numpy).

    A cell or row with an ``r="…"`` reference is placed there; one without is counted, since
    a reader places it one past the previous, so the rectangle is bounded by the largest
    reference plus the count of unreferenced ones."""

    def __init__(self) -> None:
        self.rows = self.cols = 0
        self.cells = self.row_tags = self.cell_refs = self.row_refs = 0

    def add(self, buf: bytes) -> None:
        if not buf:
            return
        a = np.frombuffer(buf + b"\0" * 16, np.uint8)
        opening = np.flatnonzero(a[:len(buf)] == ord("<"))
        self.cells += _count_tags(a, opening, b"c")
        self.row_tags += _count_tags(a, opening, b"row")
        quote = np.flatnonzero(a[3:len(buf)] == ord('"')) + 3
        ref = quote[(a[quote - 1] == ord("=")) & (a[quote - 2] == ord("r"))
                    & (a[quote - 3] == ord(" "))] + 1
        if not ref.size:
            return
        letters = np.zeros(ref.size, np.int64)
        col = np.zeros(ref.size, np.int64)
        going = np.ones(ref.size, bool)
        for k in range(3):
            ch = a[ref + k].astype(np.int64)
            going &= (ch >= 65) & (ch <= 90)
            if not going.any():
                break
            col = np.where(going, col * 26 + ch - 64, col)
            letters += going
        row = np.zeros(ref.size, np.int64)
        going = np.ones(ref.size, bool)
        for k in range(10):
            ch = a[ref + letters + k].astype(np.int64)
            going &= (ch >= 48) & (ch <= 57)
            if not going.any():
                break
            row = np.where(going, row * 10 + ch - 48, row)
        is_cell = letters > 0
        self.cell_refs += int(is_cell.sum())
        self.row_refs += int((~is_cell & (row > 0)).sum())
        self.rows = max(self.rows, int(row.max()))
        self.cols = max(self.cols, int(col.max()))

    def check(self, where: str) -> None:
        rows = self.rows + max(0, self.row_tags - self.row_refs)
        cols = self.cols + max(0, self.cells - self.cell_refs)
        if rows * cols > MAX_CELLS:
            raise InputError(f"{where}: the sheet's cells span {rows} rows × {cols} columns; at "
                             f"most {MAX_CELLS} cells can be read (a stray cell far away?)")


def _count_tags(a: np.ndarray, opening: np.ndarray, name: bytes) -> int:
    """How many of the ``<`` at positions ``opening`` of ``a`` open a ``name`` tag: ``name``
    followed by a space, ``>``, ``/``, a tab or a line break."""
    hit = np.ones(opening.size, bool)
    for k, ch in enumerate(name, 1):
        hit &= a[opening + k] == ch
    return int((hit & np.isin(a[opening + len(name) + 1], _TAG_ENDS)).sum())


_TAG_ENDS = np.frombuffer(b" >/\t\n\r", np.uint8)


CORRUPT = (zipfile.BadZipFile, zlib.error, EOFError, KeyError, ValueError, NotImplementedError,
           OSError)
"""What ``zipfile`` raises on a damaged or unsupported archive (an offset before the start of
the file is an ``OSError``)."""
