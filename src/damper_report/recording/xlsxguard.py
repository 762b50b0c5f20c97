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
_ATTR = re.compile(rb"""([\w:.-]+)\s*=\s*(?:"([^"]*)"|'([^']*)')""")
_DIMENSION = re.compile(rb"""<(?:\w+:)?dimension\s+ref\s*=\s*["']([A-Z]{1,3})(\d{1,9})"""
                        rb"""(?::([A-Z]{1,3})(\d{1,9}))?["']""", re.IGNORECASE)


def sheet_parts(book: zipfile.ZipFile, where: str) -> dict[str, str]:
    """Sheet name → zip part of its XML. Every other XML part is measured first
    (InputError beyond ``MAX_PART_BYTES``)."""
    for info in book.infolist():
        name = info.filename
        if name.endswith((".xml", ".rels")) and not name.startswith("xl/worksheets/"):
            size = _measure(book, name, MAX_PART_BYTES)
            if size > MAX_PART_BYTES:
                raise InputError(f"{where}: part {name!r} of the workbook decompresses to more "
                                 f"than {MAX_PART_BYTES // 1_000_000} MB")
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
    return [{k: v1 or v2 for k, v1, v2 in _ATTR.findall(m.group(1))}
            for m in re.finditer(rb"<(?:\w+:)?" + tag + rb"\b([^>]*)>", text)]


def _measure(book: zipfile.ZipFile, part: str, limit: int) -> int:
    """Decompressed bytes of ``part``, counted up to just past ``limit``."""
    size = 0
    with book.open(part) as stream:
        while size <= limit and (chunk := stream.read(_CHUNK)):
            size += len(chunk)
    return size


def check_sheet(book: zipfile.ZipFile, part: str, where: str) -> ErrorCells:
    """The error cells of the sheet in ``part``; InputError unless it declares and holds a
    rectangle of at most ``MAX_CELLS`` cells in at most ``SHEET_BYTES_PER_CELL`` bytes of XML
    per cell."""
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
                                 "(a very long text?)")
            scan.check(where)
            if size > SHEET_BYTES_PER_CELL * scan.cells + SHEET_SLACK_BYTES:
                raise InputError(f"{where}: more than {size // 1_000_000} MB of sheet XML for "
                                 f"{scan.cells} cells (a cell of very long text?)")
    scan.add(carry)
    scan.check(where)
    return ErrorCells(scan.errors)


class ErrorCells:
    """The error cells of a sheet (``#DIV/0!``, ``#N/A`` …), which the workbook reader gives
    as empty cells: by row and column (1-based), with their texts."""

    def __init__(self, found: list[tuple[np.ndarray, np.ndarray, np.ndarray]]) -> None:
        keys = [row * _KEY + col for row, col, _ in found]
        keys = np.concatenate(keys) if keys else np.zeros(0, np.int64)
        order = np.argsort(keys, kind="stable")
        self._keys = keys[order]
        self._texts = np.concatenate([t for _, _, t in found])[order] if found else None

    def text(self, row: int, col: int) -> str | None:
        """The text of the error cell at ``row``, ``col`` (1-based), None when there is none."""
        if not self._keys.size:
            return None
        i = int(np.searchsorted(self._keys, row * _KEY + col))
        if i == self._keys.size or self._keys[i] != row * _KEY + col:
            return None
        raw = self._texts[i].tobytes()
        return raw[:raw.find(b"<")].decode("utf-8", "replace") if b"<" in raw else \
            raw.rstrip(b"\0").decode("utf-8", "replace") + "…"


def _check_dimension(head: bytes, where: str) -> None:
    found = _DIMENSION.search(head)
    if found is None:
        return
    c1, r1, c2, r2 = (g and g.upper() for g in found.groups())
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

    A cell or row with an ``r`` reference is placed there; one without is placed one past the
    previous, so the rectangle is bounded by the largest reference plus the count of
    unreferenced cells and rows. An attribute is taken in any spelling the reader accepts:
    after any XML white space (or straight after the quote of a previous value), white space
    around ``=``, the value in ``"`` or ``'``, column letters in either case, a tag with a
    namespace prefix. Every such ``r`` counts for the largest reference (one in a text or a
    tag's second ``r`` too); a cell or row counts as referenced only when ``r`` is its first
    attribute, so nothing can make an unreferenced one look referenced."""

    def __init__(self) -> None:
        self.rows = self.cols = 0
        self.cells = self.row_tags = self.cell_refs = self.row_refs = 0
        self.errors: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = []
        self.unplaced_error = False

    def add(self, buf: bytes) -> None:
        if not buf:
            return
        raw = np.frombuffer(buf, np.uint8)
        space = (raw == 32) | (raw == 9) | (raw == 10) | (raw == 13)
        # the XML without white space, each character marked when white space preceded it
        a = np.concatenate((raw[~space], np.zeros(_PAD, np.uint8)))
        spaced = np.concatenate(([False], space[:-1]))[~space]
        spaced = np.concatenate((spaced, np.ones(_PAD, bool)))
        n = a.size - _PAD
        name = np.flatnonzero((a[:n] == ord("<")) | (a[:n] == ord(":"))) + 1
        for tag, is_cell in ((b"c", True), (b"row", False)):
            hit = np.ones(name.size, bool)
            for k, ch in enumerate(tag):
                hit &= a[name + k] == ch
            after = name[hit] + len(tag)
            after = after[spaced[after] | (a[after] == ord(">")) | (a[after] == ord("/"))]
            first_r = after[spaced[after] & _is_ref(a, after)]
            refs = first_r.size
            if is_cell:
                cell_first_r = first_r
                self.cells += after.size
                self.cell_refs += refs
            else:
                self.row_tags += after.size
                self.row_refs += refs
        r = np.flatnonzero(a[1:n] == ord("r")) + 1
        r = r[_is_ref(a, r) & (spaced[r] | _quote(a[r - 1]))]
        if r.size:
            row, col = _references(a, r + 3)
            self.rows = max(self.rows, int(row.max()))
            self.cols = max(self.cols, int(col.max()))
        self._errors(a, spaced, cell_first_r, n)

    def _errors(self, a: np.ndarray, spaced: np.ndarray, cells: np.ndarray, n: int) -> None:
        """The error cells (``t="e"``) among ``cells`` (where the ``r`` of a referenced cell
        tag starts): their rows, columns and texts; one in a tag without ``r`` is noted."""
        e = np.flatnonzero(a[1:n] == ord("t")) + 1
        e = e[(spaced[e] | _quote(a[e - 1])) & (a[e + 1] == ord("=")) & _quote(a[e + 2])
              & (a[e + 3] == ord("e")) & _quote(a[e + 4])]
        if not e.size:
            return
        opens = np.concatenate(([-1], np.flatnonzero(a[:n] == ord("<"))))
        closes = np.concatenate((np.flatnonzero(a[:n] == ord(">")), [n]))
        cells = np.concatenate(([-1], cells))
        last_open = opens[np.searchsorted(opens, e) - 1]
        close = closes[np.searchsorted(closes, e)]
        cell = cells[np.searchsorted(cells, e) - 1]
        in_tag = np.searchsorted(closes, e) == np.searchsorted(closes, last_open)
        in_cell = in_tag & (cell > last_open)
        self.unplaced_error |= bool((in_tag & ~in_cell).any())
        cell, close = cell[in_cell], close[in_cell]
        value = (a[close + 1] == ord("<")) & (a[close + 2] == ord("v")) & (a[close + 3] == ord(">"))
        cell, close = cell[value], close[value]
        row, col = _references(a, cell + 3)
        self.errors.append((row, col, a[(close + 4)[:, None] + np.arange(_ERROR_CHARS)]))

    def check(self, where: str) -> None:
        rows = self.rows + max(0, self.row_tags - self.row_refs)
        cols = self.cols + max(0, self.cells - self.cell_refs)
        if rows * cols > MAX_CELLS:
            raise InputError(f"{where}: the sheet's cells span {rows} rows × {cols} columns; at "
                             f"most {MAX_CELLS} cells can be read (a stray cell far away?)")
        if self.unplaced_error:
            raise InputError(f"{where}: an error cell (t=\"e\") without a cell reference (r); "
                             "expected a number or an empty cell")


def _is_ref(a: np.ndarray, at: np.ndarray) -> np.ndarray:
    """Whether an ``r=`` and a quote (white space removed) start at each index ``at``."""
    return (a[at] == ord("r")) & (a[at + 1] == ord("=")) & _quote(a[at + 2])


def _quote(ch: np.ndarray) -> np.ndarray:
    return (ch == ord('"')) | (ch == ord("'"))


def _references(a: np.ndarray, ref: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Row and column (1-based, 0 where absent) of the references whose values start at
    ``ref``; one with more letters or digits than are read here is too large to read."""
    col = np.zeros(ref.size, np.int64)
    going = np.ones(ref.size, bool)
    for k in range(_LETTERS + 1):
        ch = (a[ref] & 0xDF).astype(np.int64)   # a letter in upper case
        going &= (ch >= 65) & (ch <= 90)
        if not going.any():
            break
        col = np.where(going, col * 26 + ch - 64 if k < _LETTERS else MAX_CELLS + 1, col)
        ref = ref + going
    row = np.zeros(ref.size, np.int64)
    going = np.ones(ref.size, bool)
    for k in range(_DIGITS + 1):
        ch = a[ref + k].astype(np.int64)
        going &= (ch >= 48) & (ch <= 57)
        if not going.any():
            break
        row = np.where(going, row * 10 + ch - 48 if k < _DIGITS else MAX_CELLS + 1, row)
    return row, col


_KEY = 1 << 32
"""Row × ``_KEY`` + column: the key of a cell."""


_ERROR_CHARS = 16
"""Characters of an error cell's text kept (``#DIV/0!``, ``#N/A`` …)."""
_LETTERS, _DIGITS = 3, 10
"""Letters and digits of a reference read (XFD1048576 has 3 and 7)."""
_PAD = _LETTERS + _DIGITS + _ERROR_CHARS + 8


CORRUPT = (zipfile.BadZipFile, zlib.error, EOFError, KeyError, ValueError, NotImplementedError,
           OSError)
"""What ``zipfile`` raises on a damaged or unsupported archive (an offset before the start of
the file is an ``OSError``)."""
