"""A Parquet recording (``.parquet``, through pyarrow): columns named as in a CSV (unit
suffix, or a ``unit`` field property), metadata from the file's key-value metadata, read
row group by row group (each at most ``MAX_GROUP_BYTES`` uncompressed)."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np

from ..errors import InputError, printable
from .cells import Data, Filler, python_floats
from .tables import Table, check_text

MAX_GROUP_BYTES = 512_000_000
"""Largest uncompressed row group of the columns read (bytes)."""
_SKIP = (b"pandas", b"ARROW:schema")


def read_parquet(path: Path) -> Table:
    """The columns and metadata of a Parquet file, and a reader of its columns."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    where = str(path)
    try:
        file = pq.ParquetFile(str(path))
        schema = file.schema_arrow
    except (pa.ArrowException, OSError) as exc:
        raise InputError(f"{where}: not a valid Parquet file: {printable(str(exc), 120)}"
                         ) from None
    headers = tuple(check_text(_header(f), f"{where}: column name") for f in schema)
    meta = tuple((k.decode("utf-8", "replace"), v.decode("utf-8", "replace"), "file metadata")
                 for k, v in (schema.metadata or {}).items() if k not in _SKIP)

    def read(signal_columns: Sequence[int], time_column: int | None,
             interpolate: Sequence[int] = ()) -> Data:
        return _read(where, file, signal_columns, time_column)

    return Table(where, headers, meta, where, read)


def _header(field) -> str:
    unit = (field.metadata or {}).get(b"unit")
    return f"{field.name} [{unit.decode('utf-8', 'replace')}]" if unit else field.name


def _read(where: str, file, signal_columns: Sequence[int], time_column: int | None) -> Data:
    import pyarrow as pa

    wanted = [*signal_columns, *([] if time_column is None else [time_column])]
    meta = file.metadata
    for g in range(meta.num_row_groups):
        group = meta.row_group(g)
        size = sum(group.column(i).total_uncompressed_size for i in wanted)
        if size > MAX_GROUP_BYTES:
            raise InputError(f"{where}: row group {g} of the columns read is {size} bytes "
                             f"uncompressed; at most {MAX_GROUP_BYTES} are read at a time")
    fill = Filler(where, signal_columns, time_column, meta.num_rows)
    names = file.schema_arrow.names
    try:
        for g in range(meta.num_row_groups):
            batch = file.read_row_group(g, columns=[names[i] for i in wanted])
            for k, i in enumerate(wanted):
                values, bad = _floats(batch.column(k))
                fill.add(i, values, bad, lambda j, v=batch.column(k): str(v[j].as_py()))
            fill.advance(batch.num_rows)
    except (pa.ArrowException, OSError) as exc:   # a damaged page raises OSError too
        raise InputError(f"{where}: not a readable Parquet file (damaged?): "
                         f"{printable(str(exc), 120)}") from None
    return fill.data(lambda i: i + 1)


def _floats(column) -> tuple[np.ndarray, tuple[int, str] | None]:
    """A column as float64 (NaN where null); the first cell that is no number, judged as in a
    workbook (``python_floats``: a text is read as a number, a text spelling NaN is none)."""
    import pyarrow as pa
    import pyarrow.compute as pc

    try:
        values = pc.cast(column, pa.float64()).to_numpy(zero_copy_only=False)
    except (pa.ArrowInvalid, pa.ArrowNotImplementedError):
        return python_floats(column.to_pylist())
    if pa.types.is_string(column.type) or pa.types.is_large_string(column.type):
        if np.count_nonzero(np.isnan(values)) > column.null_count:   # "NaN" spelled out
            return python_floats(column.to_pylist())
    return values, None
