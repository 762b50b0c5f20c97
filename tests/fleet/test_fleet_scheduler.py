"""``fleet --scheduler``: an address that is not tcp://HOST:PORT is refused in one line
before any connection; a port that accepts and never answers, or a server that is not a Dask
scheduler, in bounded time (fake servers on the loopback; a real scheduler is in
test_fleet_run); and a refused scheduler leaves no results store behind."""

from __future__ import annotations

import contextlib
import re
import socket
import threading
import time

import pytest
from test_cli_environment import one_line, run

import damper_report.fleet.scheduler as scheduler
from damper_report.errors import InputError
from damper_report.fleet.scheduler import connect, scheduler_address


@pytest.mark.parametrize("address, message", [
    ("", "--scheduler: got an empty value; expected tcp://HOST:PORT"),
    ("  ", "--scheduler: got an empty value; expected tcp://HOST:PORT"),
    ("tls://10.0.0.5:8786", "--scheduler 'tls://10.0.0.5:8786': tls:// is not supported (only "
                            "plain tcp://); expected tcp://HOST:PORT, e.g. tcp://10.0.0.5:8786"),
    ("ucx://10.0.0.5:8786", "ucx:// is not supported"),
    ("10.0.0.5", "--scheduler '10.0.0.5': expected tcp://HOST:PORT"),
    ("tcp://:8786", "expected tcp://HOST:PORT"),
    ("tcp://host:99999", "expected tcp://HOST:PORT"),
    ("tcp://host:port", "expected tcp://HOST:PORT"),
    ("tcp://host:8786/status", "expected tcp://HOST:PORT"),
    ("tcp://me@host:8786", "expected tcp://HOST:PORT"),
    ("tcp://host\n:8786", r"--scheduler 'tcp://host\n:8786': expected tcp://HOST:PORT"),
])
def test_an_address_that_is_not_tcp_host_port_is_refused(address, message):
    with pytest.raises(InputError, match=re.escape(message)):
        scheduler_address(address)


@pytest.mark.parametrize("address, url", [
    ("tcp://10.0.0.5:8786", "tcp://10.0.0.5:8786"), ("10.0.0.5:8786", "tcp://10.0.0.5:8786"),
    ("TCP://sched.example:8786", "tcp://sched.example:8786"), ("tcp://[::1]:8786", "tcp://[::1]:8786"),
])
def test_tcp_addresses_are_taken(address, url):
    assert scheduler_address(address) == url


@pytest.mark.parametrize("address", ["", "tls://127.0.0.1:8786"])
def test_the_command_refuses_a_bad_address_in_one_line(tmp_path, address):
    proc = run("fleet", tmp_path, "--out", tmp_path / "out", "--scheduler", address)
    assert proc.returncode == 2
    assert one_line(proc).startswith("damper-report: --scheduler")
    assert not (tmp_path / "out").exists()


@contextlib.contextmanager
def listening(answer: bytes | None):
    """A loopback port that accepts connections and, with ``answer``, sends it to each;
    without, never answers. Yields its tcp:// address."""
    server = socket.create_server(("127.0.0.1", 0))
    stop = threading.Event()

    def serve():
        while not stop.is_set():
            with contextlib.suppress(OSError), server.accept()[0] as peer:
                peer.sendall(answer)

    if answer is not None:
        server.settimeout(0.1)
        threading.Thread(target=serve, daemon=True).start()
    try:
        yield f"tcp://127.0.0.1:{server.getsockname()[1]}"
    finally:
        stop.set()
        server.close()


@pytest.fixture()
def short_wait(monkeypatch):
    pytest.importorskip("dask.distributed")
    monkeypatch.setattr(scheduler, "CONNECT_SECONDS", 0.5)


def test_a_port_that_never_answers_is_refused_in_bounded_time(short_wait):
    with listening(None) as address:
        start = time.monotonic()
        with pytest.raises(InputError, match=re.escape(
                f"--scheduler {address}: cannot reach the Dask scheduler (no answer within "
                "0.5 s: nothing listens there, or what listens does not answer)")):
            connect(address)
    assert time.monotonic() - start < 5


def test_a_server_of_another_protocol_is_no_dask_scheduler_not_out_of_memory(short_wait):
    """Dask reads "HTTP/1.0" as a frame of 3.5 EB: a MemoryError, once taken for the run's."""
    with listening(b"HTTP/1.0 400 Bad request\r\n\r\n<html>bad</html>\n") as address:
        with pytest.raises(InputError, match=re.escape(
                f"--scheduler {address}: not a Dask scheduler (what answers there does not "
                "speak Dask's protocol)")):
            connect(address)


def test_a_dask_worker_is_no_scheduler():
    distributed = pytest.importorskip("dask.distributed")
    with distributed.LocalCluster(n_workers=1, processes=False, protocol="tcp",
                                  dashboard_address=None) as cluster:
        worker = next(iter(cluster.workers.values())).address
        with pytest.raises(InputError, match=r"not a Dask scheduler \(it answers as 'Worker'"):
            connect(worker)


def test_the_command_is_one_line_when_the_scheduler_never_answers(tmp_path):
    pytest.importorskip("dask.distributed")
    with listening(None) as address:
        proc = run("fleet", tmp_path, "--out", tmp_path / "out", "--scheduler", address,
                   patch="import damper_report.fleet.scheduler as s\ns.CONNECT_SECONDS = 0.5")
    assert proc.returncode == 2
    assert one_line(proc) == (f"damper-report: --scheduler {address}: cannot reach the Dask "
                              "scheduler (no answer within 0.5 s: nothing listens there, or "
                              "what listens does not answer)")
    assert not (tmp_path / "out").exists()       # no results store left behind
