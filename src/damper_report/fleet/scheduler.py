"""The Dask scheduler of ``fleet --scheduler``: its address checked, then the client
connected."""

from __future__ import annotations

from typing import TYPE_CHECKING
from urllib.parse import urlsplit

from ..errors import InputError, excerpt

if TYPE_CHECKING:
    from distributed import Client

CONNECT_SECONDS = 10.0
"""Longest wait for the client to connect to the scheduler."""

EXPECTED = "expected tcp://HOST:PORT, e.g. tcp://10.0.0.5:8786"


def scheduler_address(text: str) -> str:
    """``text`` as ``tcp://HOST:PORT`` (``HOST:PORT`` is taken as tcp); InputError for an
    empty value, another scheme (tls:// needs certificates this tool does not take) or a
    missing host or port."""
    if not text.strip():
        raise InputError(f"--scheduler: got an empty value; {EXPECTED}")
    parts = urlsplit(text if "://" in text else f"tcp://{text}")
    if parts.scheme not in ("tcp", ""):
        raise InputError(f"--scheduler {excerpt(text)}: {parts.scheme}:// is not supported "
                         f"(only plain tcp://); {EXPECTED}")
    try:
        port = parts.port
    except ValueError:  # not a number, or out of range
        port = None
    if (parts.scheme != "tcp" or not parts.hostname or not port or parts.username is not None
            or parts.path or parts.query or parts.fragment or not text.isprintable()
            or any(c.isspace() for c in text)):
        raise InputError(f"--scheduler {excerpt(text)}: {EXPECTED}")
    return f"tcp://{parts.netloc}"


def connect(text: str) -> Client:
    """A Dask client of the scheduler at ``text`` (see ``scheduler_address``), or InputError
    (one line) when the address is wrong, Dask is missing or the scheduler cannot be
    reached."""
    address = scheduler_address(text)
    try:
        from dask.distributed import Client
    except ImportError:
        raise InputError('--scheduler needs Dask: pip install "damper-report[dask]"') from None
    try:
        return Client(address, timeout=CONNECT_SECONDS)
    except (OSError, TimeoutError, ValueError) as exc:
        raise InputError(f"--scheduler {address}: cannot reach the Dask scheduler ({exc})") \
            from None
