"""A parameter that is the same in every run does not change with ε: it carries no
information about ε, so calibration leaves it out of the rules (said in the summary, the
provenance and on stderr) and refuses a table that has nothing else."""

import json
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from damper_report.assessment.ruleset import load_rules
from damper_report.calibrate import calibrate, read_table
from damper_report.calibrate.scatter import extra_scatter
from damper_report.cli import app
from damper_report.errors import InputError

SAMPLES = Path(__file__).parents[2] / "samples"
TABLE2 = SAMPLES / "paper_table2.csv"
RUNS = SAMPLES / "calibration" / "sample-vehicle.table.csv"
FORMS = [[], ["--form", "frequency=linear", "--form", "damping=exponential"],
         ["--form", "frequency=polynomial", "--form", "damping=polynomial", "--form",
          "ratio=polynomial"]]


def _with_column(path: Path, tmp_path: Path, suffix: str, value) -> Path:
    """``path`` with every column ending in ``suffix`` set to ``value(row)`` where a value
    is (empty cells stay empty)."""
    lines = [l for l in path.read_text(encoding="utf-8").splitlines() if not l.startswith("#")]
    header = lines[0].split(",")
    rows = [l.split(",") for l in lines[1:]]
    for j, name in enumerate(header):
        if name.endswith(suffix):
            for i, row in enumerate(rows):
                if row[j]:
                    row[j] = value(i)
    out = tmp_path / f"{path.stem}-changed.csv"
    out.write_text("\n".join(",".join(r) for r in [header, *rows]) + "\n", encoding="utf-8")
    return out


def _run(table: Path, out: Path, form: list[str]):
    return CliRunner().invoke(app, ["calibrate", "--table", str(table), "-o", str(out), *form])


@pytest.mark.parametrize("form", FORMS)
def test_a_column_the_same_in_every_row_is_left_out_and_said_so(tmp_path, form):
    """One run per state (Table 2) and several runs with σ (the sample table), where a σ
    left empty made the scatter solver divide 0 by 0: every pitch damping 3.0 %."""
    for source in (TABLE2, RUNS):
        table = _with_column(source, tmp_path, ".pitch.damping_pct", lambda i: "3.0")
        out = tmp_path / f"{source.stem}.yaml"
        result = _run(table, out, form)
        assert result.exit_code == 0, result.output
        rules = load_rules(out)
        for name, hypothesis in rules.hypotheses.items():
            terms = [*hypothesis.models, *hypothesis.expect]
            assert ("pitch", "damping") not in {(t.mode, t.parameter) for t in terms}
            assert (f"warning: {name} pitch damping is 3 in every run: a value that does not "
                    "change with ε carries no information about it, so it is left out of the "
                    "rules") in result.stderr
        record = next(r for r in rules.provenance.fits if (r.mode, r.parameter) == ("pitch", "damping"))
        assert record.form is None and record.used is False and record.expect is None
        assert record.note == "constant: 3 in every run, no information about ε; left out"
        assert "constant: 3 in every run, no information about ε; left out" in result.stdout


def test_a_parameter_constant_in_one_hypothesis_is_left_out_of_all(tmp_path):
    """zeta1's bounce ratio is 1 in every run: a forward model with slope 0 and R 0 was kept
    (the exact fit's p-value came out 0); the other hypotheses drop it too, as the
    likelihood compares hypotheses on the same parameters."""
    table = _with_column(RUNS, tmp_path, "zeta1.bounce.ratio", lambda i: "1.0")
    out = tmp_path / "r.yaml"
    result = CliRunner().invoke(app, ["calibrate", "--table", str(table), "-o", str(out), "--json"])
    assert result.exit_code == 0, result.output
    rules = load_rules(out)
    for hypothesis in rules.hypotheses.values():
        terms = [*hypothesis.models, *hypothesis.expect]
        assert ("bounce", "ratio") not in {(t.mode, t.parameter) for t in terms}
    fits = {(f["hypothesis"], f["mode"], f["parameter"]): f for f in json.loads(result.stdout)["fits"]}
    assert fits[("zeta1", "bounce", "ratio")]["note"].startswith("constant: 1 in every run")
    assert fits[("zeta2", "bounce", "ratio")]["note"] == (
        "left out: zeta1 gives the same bounce ratio in every run, no information about ε "
        "(hypotheses compare on the same parameters)")
    assert json.loads(result.stdout)["warnings"][0] == (
        "zeta1 bounce ratio is 1 in every run: a value that does not change with ε carries no "
        "information about it, so it is left out of the rules (and of zeta2, zeta3: hypotheses "
        "compare on the same parameters)")


@pytest.mark.parametrize("form", FORMS)
def test_a_table_of_constants_is_refused_in_one_line(tmp_path, form):
    table = tmp_path / "constant.csv"
    table.write_text("epsilon,run,zeta1.bounce.frequency_hz,zeta1.bounce.damping_pct,"
                     "zeta2.bounce.frequency_hz,zeta3.bounce.frequency_hz\n"
                     + "".join(f"{e},{r},500,50,1.5{e * 10:.0f},1.6{e * 10:.0f}\n"
                               for e in (0.1, 0.4, 0.9, 1.5) for r in (0, 1)))
    out = tmp_path / "out" / "r.yaml"
    result = _run(table, out, form)
    assert isinstance(result.exception, InputError), result.output   # exit 2
    assert str(result.exception) == (
        f"{table}: every parameter of hypothesis zeta1 is the same in every run (bounce "
        "frequency 500, bounce damping 50); a value that does not change with ε carries no "
        "information about it, so there is nothing to calibrate")
    assert not (tmp_path / "out").exists()


def test_constant_means_equal_to_the_rule_files_precision():
    from damper_report.calibrate.fitting import constant_value

    assert constant_value(np.array([3.0, 3.0, 3.0])) == 3.0
    assert constant_value(np.array([3.0, 3.0 + 1e-12, 3.0])) == pytest.approx(3.0)
    assert constant_value(np.array([1000.0, 999.9991])) is None    # 9e-7 apart: a change
    assert constant_value(np.array([3.0])) is None                 # one run says nothing


def test_runs_on_the_curve_with_unknown_sigma_add_no_scatter():
    residual = np.array([0.0, 0.0, 0.01, -0.01, 0.0])
    sigma = np.array([np.nan, 0.02, 0.02, 0.02, np.nan])
    scatter = extra_scatter(residual, sigma, 1)
    assert scatter is not None and np.isfinite(scatter)
    assert extra_scatter(np.zeros(4), np.array([np.nan, 0.1, np.nan, 0.1]), 1) == pytest.approx(
        np.sqrt(1 / 4 * np.mean([0, 0.01, 0, 0.01])))


def test_a_tiny_tolerance_keeps_the_value_to_its_digits():
    """A steady value known to a few millionths is written with the digits its tolerance
    needs: 4 decimals would move it by more than the tolerance."""
    from damper_report.calibrate.table import Row, make_table

    rng = np.random.default_rng(1)
    rows = [Row(h, float(e), run, {("bounce", "frequency"): 1.4 + 0.1 * e + 0.002 * rng.standard_normal(),
                                   ("bounce", "ratio"): 1.00004 + 1e-6 * rng.standard_normal()})
            for h in ("zeta1", "zeta2", "zeta3") for e in np.arange(1, 11) / 10 for run in range(3)]
    base = load_rules()
    result = calibrate(make_table(rows), base, "table")
    record = next(r for r in result.provenance.fits if r.parameter == "ratio")
    assert record.expect is not None and record.expect.tolerance < 1e-5
    assert abs(record.expect.value - 1.00004) < record.expect.tolerance / 5
