"""The Dask scheduler of ``fleet --scheduler``: its address checked, then the client connected
in bounded time.

Dask bounds the TCP connection but not the hello that follows (dask/distributed#7698 took the
handshake out of the connect timeout), so a port that accepts and never answers hung
``Client(timeout=10)`` for ever; and a server speaking another protocol answers bytes that
Dask reads as a frame length of exabytes (a ``MemoryError``). So a first connection says hello
and asks the peer what it is, within ``CONNECT_SECONDS``, before the client connects.
"""

from __future__ import annotations

import asyncio
from typing import TYPE_CHECKING
from urllib.parse import urlsplit

from ..errors import InputError, excerpt, printable

if TYPE_CHECKING:
    from distributed import Client

CONNECT_SECONDS = 10.0
"""Longest wait for the scheduler to answer what it is, then for the client to connect."""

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
    (one line) when the address is wrong, Dask is missing, nothing answers there within
    ``CONNECT_SECONDS``, or what answers is no Dask scheduler."""
    address = scheduler_address(text)
    try:
        from dask.distributed import Client
    except ImportError:
        raise InputError('--scheduler needs Dask: pip install "damper-report[dask]"') from None
    _check_scheduler(address)
    try:
        return Client(address, timeout=CONNECT_SECONDS)
    except (OSError, TimeoutError, ValueError) as exc:
        raise _unreachable(address, exc) from None


def _check_scheduler(address: str) -> None:
    """InputError unless a Dask scheduler at ``address`` says so within ``CONNECT_SECONDS``."""
    try:
        reply = asyncio.run(asyncio.wait_for(_identity(address), CONNECT_SECONDS))
    except (OSError, TimeoutError) as exc:
        raise _unreachable(address, exc) from None
    except Exception:  # another protocol's bytes read as Dask's frames: MemoryError, ValueError …
        raise InputError(f"--scheduler {address}: not a Dask scheduler (what answers there "
                         "does not speak Dask's protocol)") from None
    kind = reply.get("type") if isinstance(reply, dict) else None
    if kind != "Scheduler":
        raise InputError(f"--scheduler {address}: not a Dask scheduler (it answers as "
                         f"{excerpt(kind)}; give the scheduler's address, usually port 8786)")


async def _identity(address: str) -> object:
    """What the Dask server at ``address`` says it is (``{"type": "Scheduler", …}``)."""
    from distributed.comm import connect as open_comm

    comm = await open_comm(address, timeout=CONNECT_SECONDS)
    try:
        await comm.write({"op": "identity", "reply": True})
        return await comm.read()
    finally:
        comm.abort()


def _unreachable(address: str, exc: BaseException) -> InputError:
    why = printable(str(exc)) or (f"no answer within {CONNECT_SECONDS:g} s: nothing listens "
                                  "there, or what listens does not answer")
    return InputError(f"--scheduler {address}: cannot reach the Dask scheduler ({why})")
