"""A file that is no YAML of its kind — plain text, binary junk, a schema wrong everywhere —
given to every command that reads a rule, template or vehicle file: one line on stderr naming
the file, exit 2, nothing written (the commands run in this process, through ``cli.main``)."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from in_process import run_main

TRIP = Path(__file__).resolve().parent.parent / "samples" / "trip.csv"

WRONG_EVERYWHERE = yaml.safe_dump({
    "schema": "two", "name": {"a": 1}, "channels": [1, 2], "identification": "bounce",
    "hypotheses": {"zeta1": {"models": [{"mode": 3, "form": "cubic"}] * 20}},
    "carbody": {"mass_kg": "heavy"}, "texts": [1], "colours": "red",
    **{f"key_{i}": {"nested": [i, "x"]} for i in range(40)}})
HOSTILE = {
    "passwd": "root:x:0:0:root:/root:/bin/bash\ndaemon:x:1:1:daemon:/usr/sbin:/usr/sbin/nologin\n"
              "bin:x:2:2:bin:/bin:/usr/sbin/nologin\n",
    "headers": "Subject: hello\nFrom: someone\nTo: other\nDate: today\nX-Mailer: mutt\n",
    "prose": "This is not YAML.\nIt has: colons, - dashes\n  and: indentation\n\tand a tab\n",
    "binary": bytes(range(256)) * 4,
    "list": "- a\n- b\n- c\n",
    "wrong everywhere": WRONG_EVERYWHERE,
    "a wrong parent": "extends: parent.yaml\nname: child\n",
}
COMMANDS = {
    "rules check": lambda f, out: ["rules", "check", f],
    "rules show": lambda f, out: ["rules", "show", f],
    "rules validate --rules": lambda f, out: ["rules", "validate", "--rules", f, "--ema", "bounce=1.47"],
    "rules validate --vehicle": lambda f, out: ["rules", "validate", "--vehicle", f],
    "assess --rules": lambda f, out: ["assess", "--rules", f, "--mode", "bounce=1.5,3"],
    "identify --rules": lambda f, out: ["identify", TRIP, "--rules", f],
    "analyse --rules": lambda f, out: ["analyse", TRIP, "--rules", f, "--out", out],
    "analyse --rules-dir": lambda f, out: ["analyse", TRIP, "--rules-dir", f.parent, "--out", out],
    "analyse --template": lambda f, out: ["analyse", TRIP, "--template", f, "--out", out],
    "fleet --rules": lambda f, out: ["fleet", out.parent / "none", "--rules", f, "--out", out],
    "fleet --template": lambda f, out: ["fleet", out.parent / "none", "--template", f, "--out", out],
    "simulate --vehicle": lambda f, out: ["simulate", "--vehicle", f, "-o", out / "trip.csv"],
    "calibrate --vehicle": lambda f, out: ["calibrate", "--vehicle", f, "-o", out / "r.yaml"],
    "calibrate --rules": lambda f, out: ["calibrate", "--rules", f, "-o", out / "r.yaml"],
}


@pytest.mark.parametrize("kind", HOSTILE)
@pytest.mark.parametrize("command", COMMANDS)
def test_a_hostile_yaml_file_is_one_line_on_stderr(tmp_path, monkeypatch, capsys, kind, command):
    folder = tmp_path / "files"
    folder.mkdir()
    path = folder / "hostile.yaml"
    content = HOSTILE[kind]
    path.write_bytes(content if isinstance(content, bytes) else content.encode("utf-8"))
    (folder / "parent.yaml").write_text(HOSTILE["headers"], encoding="utf-8")
    out = tmp_path / "out"
    code, stdout, stderr = run_main(COMMANDS[command](path, out), monkeypatch, capsys)
    assert code == 2, stderr
    assert stderr.count("\n") == 1 and stderr.startswith("damper-report: "), stderr
    assert str(folder) in stderr and "Traceback" not in stderr
    assert not out.exists()
    if command == "rules check":    # the checker lists every problem, one a line, on stdout
        assert stdout and all(line.startswith(str(folder)) for line in stdout.splitlines())
