"""``fleet --scheduler``: an address that is not tcp://HOST:PORT is refused in one line
before any connection (a real scheduler is in test_fleet_run)."""

from __future__ import annotations

import re

import pytest
from test_cli import one_line_error, run

from damper_report.errors import InputError
from damper_report.fleet.scheduler import scheduler_address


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
    assert one_line_error(proc).startswith("damper-report: --scheduler")
