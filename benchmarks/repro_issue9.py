"""Reproduction run of issue 9's cases, each tried as a user would on the shipped samples.

Every case runs the command line in a fresh process and must end in a result or one line with
exit code 2 (130 for Ctrl-C): no traceback, no partial output, peak memory under 1 GB; a fleet
with one bad trip added must finish with its PDF and workbook and list the trip. Prints one
markdown row per case (the table in benchmarks/README.md).

Run (Linux; the read-only and full-disk cases need root to mount a tmpfs, else they are
skipped): PYTHONPATH=src python benchmarks/repro_issue9.py
"""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import openpyxl

ROOT = Path(__file__).resolve().parent.parent
SAMPLES = ROOT / "samples"
SRC = str(ROOT / "src")
MONTH = "2026-11"
_WRAPPER = """
import atexit, sys
PEAK = sys.argv[1]
def peak():
    line = next(l for l in open('/proc/self/status') if l.startswith('VmHWM'))
    open(PEAK, 'w').write(line.split()[1])
atexit.register(peak)
from damper_report.cli import main
sys.argv = ['damper-report', *sys.argv[2:]]
main()
"""


class Run:
    """One command-line run: exit code, stderr lines, peak memory (MB; None if it died)."""

    def __init__(self, args, cwd: Path, interrupt_after: float | None = None) -> None:
        peak_file = cwd / ".peak"
        peak_file.unlink(missing_ok=True)
        env = {**os.environ, "PYTHONPATH": SRC}
        start = time.perf_counter()
        proc = subprocess.Popen([sys.executable, "-c", _WRAPPER, str(peak_file), *map(str, args)],
                                cwd=cwd, env=env, stdout=subprocess.PIPE,
                                stderr=subprocess.PIPE, text=True)
        self.interrupted = False
        if interrupt_after is not None:
            time.sleep(interrupt_after)
            self.interrupted = proc.poll() is None
            proc.send_signal(signal.SIGINT)
        self.stdout, stderr = proc.communicate(timeout=1800)
        self.seconds = time.perf_counter() - start
        self.code = proc.returncode
        self.lines = [line for line in stderr.splitlines()
                      if line.strip() and not line.startswith("wrote ")]
        self.traceback = "Traceback" in stderr
        self.peak_mb = int(peak_file.read_text()) / 1024 if peak_file.exists() else None

    def one_line(self) -> bool:
        return len(self.lines) == 1 and not self.traceback

    def ok_memory(self) -> bool:
        return self.peak_mb is not None and self.peak_mb < 1024


def fleet_copy(tmp: Path) -> Path:
    root = tmp / "fleet"
    shutil.copytree(SAMPLES / "fleet", root)
    return root


def edit_line(source: Path, target: Path, test, edit) -> None:
    lines = source.read_text(encoding="utf-8").splitlines()
    i = next(i for i, line in enumerate(lines) if test(line))
    lines[i] = edit(lines[i])
    target.write_text("\n".join(lines) + "\n", encoding="utf-8")


def data_line(line: str) -> bool:
    return line[:1].isdigit() and line.startswith("60.")


def sample_value(value: str):
    return lambda line: ",".join([line.split(",")[0], value, *line.split(",")[2:]])


def bad_trips(folder: Path) -> dict[str, callable]:
    """Name → a function writing that hostile trip into ``folder``."""
    good = SAMPLES / "fleet" / MONTH / "car1_2026-11-02.csv"

    def far_xlsx(path):
        book = openpyxl.Workbook()
        book.active.append(["time", "carbody_lead"])
        book.active["XFD1048576"] = 1.0
        book.save(path)

    def unreadable(path):
        shutil.copy(good, path)
        path.chmod(0)

    def utf16(path):
        path.write_bytes(good.read_text(encoding="utf-8").encode("utf-16"))

    def huge_cell(path):
        edit_line(good, path, data_line, sample_value("y" * 20_000_000))

    def sparse(path):
        with path.open("wb") as f:
            f.truncate(2 * 1024**3)

    return {
        "xlsx of 6 kB with cell XFD1048576": (folder / "far.xlsx", far_xlsx),
        "one sample 1e300": (folder / "e300.csv",
                             lambda p: edit_line(good, p, data_line, sample_value("1e300"))),
        "one sample 1e30": (folder / "e30.csv",
                            lambda p: edit_line(good, p, data_line, sample_value("1e30"))),
        "an Inf cell": (folder / "inf.csv",
                        lambda p: edit_line(good, p, data_line, sample_value("inf"))),
        "dangling symlink": (folder / "dangling.csv",
                             lambda p: p.symlink_to(folder / "nowhere.csv")),
        "looping symlink": (folder / "loop.csv", lambda p: p.symlink_to(p)),
        "no read permission": (folder / "locked.csv", unreadable),
        "BEL in the car metadata": (folder / "bell.csv", lambda p: edit_line(
            good, p, lambda l: l.startswith("# car:"), lambda l: l + "\x07")),
        "UTF-16 CSV": (folder / "utf16.csv", utf16),
        "a cell of 20 MB": (folder / "cell.csv", huge_cell),
        "2-GB sparse CSV": (folder / "sparse.csv", sparse),
    }


def fleet_cases(tmp: Path) -> list[tuple[str, bool, str]]:
    rows = []
    for name, (path, make) in bad_trips(tmp / "x").items():
        case = Path(tempfile.mkdtemp(dir=tmp))
        root = fleet_copy(case)
        target = root / MONTH / path.name
        make(target)
        if name == "no read permission" and os.geteuid() == 0:
            rows.append((f"fleet + {name}", True, "n/a: root reads any file (tested as a "
                         "failed hash in the test suite)"))
            continue
        out = case / "out"
        run = Run(["fleet", root, "--month", MONTH, "--workers", "2", "--rules",
                   "sample-vehicle", "--out", out, "--json"], case)
        payload = json.loads((out / f"fleet-{MONTH}.json").read_text()) \
            if (out / f"fleet-{MONTH}.json").exists() else {"failures": []}
        listed = [f["reason"] for f in payload["failures"] if f["path"].endswith(target.name)]
        good = (run.code == 2 and not run.traceback and run.ok_memory()
                and (out / f"fleet-{MONTH}.pdf").exists() and (out / f"fleet-{MONTH}.xlsx").exists()
                and len(listed) == 1)
        rows.append((f"fleet + {name}", good, f"exit {run.code}, listed: "
                     f"{listed[0][len(str(root)) + 1:] if listed else 'NOT LISTED'}; "
                     f"{run.peak_mb or 0:.0f} MB, {run.seconds:.0f} s"))
    return rows


def rules_file(tmp: Path, name: str, text: str) -> Path:
    path = tmp / name
    path.write_text(text, encoding="utf-8", errors="surrogatepass")
    return path


def alias_bomb(levels: int) -> str:
    lines = ['a0: &a0 ["lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol"]']
    lines += [f"a{i}: &a{i} [{', '.join([f'*a{i - 1}'] * 9)}]" for i in range(1, levels + 1)]
    return "extends: default.yaml\n" + "\n".join(lines) + "\n"


def condition_rules(when: str) -> str:
    return ("extends: default.yaml\nactions:\n  - when: '" + when + "'\n    action: x\n"
            "    severity: info\n    message: m\n")


def single_cases(tmp: Path) -> list[tuple[str, bool, str]]:
    trip = SAMPLES / "trip.csv"
    rows = []

    def check(name, args, expect_code=2, one=True, output: Path | None = None):
        run = Run(args, tmp)
        untouched = output is None or not output.exists() or not any(output.iterdir())
        good = (run.code == expect_code and not run.traceback and run.ok_memory() and untouched
                and (run.one_line() if one else run.lines))
        first = run.lines[0][:110] if run.lines else "(no message)"
        rows.append((name, good, f"exit {run.code}, {len(run.lines)} line(s): {first}; "
                     f"{run.peak_mb or 0:.0f} MB, {run.seconds:.1f} s"))

    for levels in (6, 9):
        path = rules_file(tmp, f"bomb{levels}.yaml", alias_bomb(levels))
        check(f"YAML alias bomb, {levels} levels (rules check)", ["rules", "check", path])
        check(f"YAML alias bomb, {levels} levels (analyse --rules)",
              ["analyse", trip, "--rules", path])
    for terms in (3000, 6000):
        path = rules_file(tmp, f"or{terms}.yaml",
                          condition_rules(" or ".join(["epsilon < 0.5"] * terms)))
        check(f"{terms}-term 'or' condition (rules check)", ["rules", "check", path])
    path = rules_file(tmp, "sum.yaml", condition_rules(" + ".join(["sigma"] * 500) + " > 1"))
    check("500-term sum condition (rules check)", ["rules", "check", path])
    check("500-term sum condition (analyse)", ["analyse", trip, "--rules", path])
    for name, text in (("form feed", "extends: default.yaml\n\x0cname: x\n"),
                       ("NUL", "extends: default.yaml\nname: x\x00\n"),
                       ("nesting 3000 deep", "x: " + "[" * 3000 + "]" * 3000 + "\n"),
                       ("bad !!timestamp", "extends: default.yaml\nname: !!timestamp 2026-13-45\n")):
        check(f"{name} in YAML", ["rules", "check", rules_file(tmp, "y.yaml", text)])
    for name, text in (("degradation '{percent.__class__.__mro__}'",
                        "texts:\n  degradation: '{percent.__class__.__mro__}'\n"),
                       ("verdict_line '{eps:{eps.__class__}}'",
                        "texts:\n  verdict_line: '{eps:{eps.__class__}}'\n"),
                       ("actions.replace_dampers '{x}'", "actions:\n  replace_dampers: '{x}'\n"),
                       ("a bad logo", "logo: t.yaml\n"), ("logo outside", "logo: /etc/hostname\n"),
                       ("extends /etc/passwd", None)):
        folder = Path(tempfile.mkdtemp(dir=tmp))
        body = "extends: /etc/passwd\n" if text is None else "extends: default.yaml\n" + text
        template = rules_file(folder, "t.yaml", body)
        check(f"template {name} (analyse --out)", ["analyse", trip, "--template", template,
                                                   "--out", folder / "out"],
              output=folder / "out")
        check(f"template {name} (fleet)", ["fleet", SAMPLES / "fleet", "--month", MONTH,
                                           "--template", template, "--out", folder / "f"],
              output=folder / "f")
    big = tmp / "e100.csv"
    edit_line(trip, big, data_line, sample_value("1e100"))
    check("a value of 1e100 (analyse)", ["analyse", big])
    inf = tmp / "inf.csv"
    edit_line(trip, inf, data_line, sample_value("inf"))
    check("an Inf cell (analyse)", ["analyse", inf])
    (tmp / "file").write_text("x")
    check("--out naming a file", ["analyse", trip, "--out", tmp / "file"])
    bad = tmp / "b.csv"
    bad.write_text("time,x\n1,2\n")
    other = tmp / "c.xlsx"
    shutil.copy(SAMPLES / "trip.xlsx", other)
    out = tmp / "batch"
    run = Run(["analyse", trip, bad, other, "--rules", "sample-vehicle", "--out", out], tmp)
    names = sorted(p.name for p in out.iterdir()) if out.exists() else []
    rows.append(("analyse good bad good", run.code == 2 and not run.traceback and len(names) == 6
                 and len(run.lines) == 1, f"exit {run.code}, written: {', '.join(names)}"))
    return rows


def mounted_cases(tmp: Path) -> list[tuple[str, bool, str]]:
    """Read-only and full file systems (tmpfs; needs root)."""
    rows = []
    for name, options, target in (("read-only --out", "ro", "out"), ("full disk", "size=200k", "out")):
        mount = tmp / name.replace(" ", "-")
        mount.mkdir()
        if subprocess.run(["mount", "-t", "tmpfs", "-o", options, "tmpfs", str(mount)],
                          capture_output=True).returncode:
            rows.append((name, True, "n/a: cannot mount a tmpfs here"))
            continue
        try:
            for command in (["analyse", SAMPLES / "trip.csv", "--rules", "sample-vehicle",
                             "--out", mount / target],
                            ["fleet", SAMPLES / "fleet", "--month", MONTH, "--rules",
                             "sample-vehicle", "--workers", "2", "--out", mount / target]):
                run = Run(command, tmp)
                leftovers = [p.name for p in (mount / target).glob("*.*")
                             if p.suffix in (".pdf", ".xlsx", ".json")] \
                    if (mount / target).exists() else []
                rows.append((f"{name} ({command[0]})", run.code == 2 and run.one_line()
                             and not leftovers, f"exit {run.code}: {run.lines[0] if run.lines else ''}"))
        finally:
            subprocess.run(["umount", str(mount)])
    return rows


def other_cases(tmp: Path) -> list[tuple[str, bool, str]]:
    rows = []
    root = fleet_copy(tmp)
    args = ["fleet", root, "--month", MONTH, "--rules", "sample-vehicle", "--workers", "2",
            "--out", root / "reports", "--json"]
    Run(args, tmp)
    second = Run(args, tmp)
    failures = json.loads(second.stdout)["failures"] if second.stdout else ["?"]
    rows.append(("--out inside the fleet folder, second run", failures == [],
                 f"exit {second.code}, failures {failures}"))
    command = ["analyse", SAMPLES / "trip.xlsx", "--rules", "sample-vehicle", "--out"]
    whole = Run([*command, tmp / "whole"], tmp).seconds
    for share in (0.2, 0.4, 0.6, 0.8, 0.9, 0.95, 0.99):
        out = tmp / f"int{share}"
        run = Run([*command, out], tmp, interrupt_after=share * whole)
        names = sorted(p.name for p in out.iterdir()) if out.exists() else []
        together = names in ([], ["trip.json", "trip.pdf", "trip.xlsx"])
        rows.append((f"Ctrl-C at {share:.0%} of the run (analyse --out)",
                     together and not run.traceback and (run.code != 0 or not run.interrupted),
                     f"exit {run.code}, files: {names or 'none'}"
                     + ("" if run.interrupted else " (finished before the interrupt)")))
    script = ("import sys, time, damper_report.fleet.run as r\n"
              "from damper_report.assessment.ruleset import load_rules\n"
              "r.analyse_file = lambda path, rules: time.sleep(300)\n"
              "r.run_fleet(sys.argv[1], load_rules('sample-vehicle'), sys.argv[2], workers=2)\n")
    parent = subprocess.Popen([sys.executable, "-c", script, str(SAMPLES / "fleet"),
                               str(tmp / "k.db")], env={**os.environ, "PYTHONPATH": SRC})
    time.sleep(5)
    children = Path(f"/proc/{parent.pid}/task/{parent.pid}/children").read_text().split()
    parent.kill()
    parent.wait()
    time.sleep(2)
    alive = [c for c in children if Path(f"/proc/{c}").exists()
             and Path(f"/proc/{c}/stat").read_text().rsplit(")", 1)[1].split()[0] not in "ZX"]
    rows.append(("kill -9 of the fleet process", bool(children) and not alive,
                 f"{len(children)} workers, {len(alive)} alive 2 s later"))
    return rows


def main() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        rows = []
        for part in (fleet_cases, single_cases, mounted_cases, other_cases):
            folder = tmp / part.__name__
            folder.mkdir()
            rows += part(folder)
            (folder / "x").mkdir(exist_ok=True)
        for path in tmp.rglob("locked.csv"):
            path.chmod(0o600)
    print("| case | passes | outcome |\n|---|---|---|")
    for name, good, detail in rows:
        print(f"| {name} | {'yes' if good else '**NO**'} | {detail.replace('|', '/')} |")
    print(f"\n{sum(g for _, g, _ in rows)} of {len(rows)} cases pass")


if __name__ == "__main__":
    main()
