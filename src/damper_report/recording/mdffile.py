"""An ASAM MDF4 recording (``.mf4``, through asammdf, the extra ``damper-report[mdf]``): every
channel but the masters as a column, metadata from the header's common properties
(``<e name="vehicle">MAN-A</e>``), its start time as the trip's date and time when they give
none."""

from __future__ import annotations

import functools
import html
import re
from pathlib import Path

from .daq import Channel, channel_table, damaged, missing_extra
from .tables import Table

_PROPERTY = re.compile(r'<e\s+name="([^"]{1,200})"[^>]*>([^<]{0,10000})</e>')
MAX_COMMENT = 1 << 20
"""Longest header comment read for metadata (characters)."""


def read_mdf(path: Path) -> Table:
    """The channels and metadata of an MDF4 file, and a reader of its columns."""
    try:
        from asammdf import MDF
    except ImportError:
        raise missing_extra(path) from None
    where = str(path)
    with damaged(where, "MDF4"):
        mdf = MDF(str(path))
        channels = []
        for g, group in enumerate(mdf.groups):
            master = mdf.masters_db.get(g)
            length = int(group.channel_group.cycles_nr)
            for i, ch in enumerate(group.channels):
                if i != master:
                    channels.append(_channel(mdf, g, i, ch.name, ch.unit or None, length))
        meta = _meta(mdf)
    return channel_table(where, channels, meta)


def _channel(mdf, group: int, index: int, name: str, unit: str | None, length: int) -> Channel:
    @functools.lru_cache(maxsize=1)          # samples and time stamps of a chunk come together
    def get(a: int, b: int):
        return mdf.get(group=group, index=index, record_offset=a, record_count=b - a)

    return Channel(name, unit, length, group, lambda a, b: get(a, b).samples,
                   lambda a, b: get(a, b).timestamps)


def _meta(mdf) -> tuple[tuple[str, object, str], ...]:
    comment = str(mdf.header.comment or "")[:MAX_COMMENT]
    found = [(html.unescape(k).strip(), html.unescape(v).strip(), "header common property")
             for k, v in _PROPERTY.findall(comment)]
    keys = {k.casefold() for k, _, _ in found}
    if not keys & {"datetime", "date"} and getattr(mdf.header, "start_time", None) is not None:
        found.append(("datetime", mdf.header.start_time.replace(tzinfo=None).isoformat(
            timespec="seconds"), "header start time"))
    return tuple(found)
