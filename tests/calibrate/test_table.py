"""``calibrate --table``: the paper's Table 2 gives back the paper's ζ1 coefficients."""

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from damper_report.assessment.ruleset import load_rules
from damper_report.calibrate import calibrate, read_table
from damper_report.calibrate.summary import fit_warnings
from damper_report.calibrate.table import write_table
from damper_report.cli import app
from damper_report.errors import InputError

TABLE2 = Path(__file__).parents[2] / "samples" / "paper_table2.csv"
PAPER_FORMS = {"frequency": ("linear",), "damping": ("exponential",)}


def _models(rules, hypothesis):
    return {(m.mode, m.parameter): m for m in rules.hypotheses[hypothesis].models}


def test_table2_reproduces_the_printed_zeta1_models(tmp_path):
    out = tmp_path / "paper.yaml"
    result = CliRunner().invoke(app, ["calibrate", "--table", str(TABLE2), "--form",
                                      "frequency=linear", "--form", "damping=exponential",
                                      "-o", str(out)])
    assert result.exit_code == 0, result.output
    zeta1 = _models(load_rules(out), "zeta1")
    bounce_f, bounce_d = zeta1[("bounce", "frequency")], zeta1[("bounce", "damping")]
    # Printed: ε = 9.577·Ω − 13.950 and 0.084·e^(0.733·ξ). A least-squares refit of the
    # printed (rounded) table differs by < 1 % in the linear and < 6 % in the exponential.
    assert bounce_f.a == pytest.approx(9.577, rel=0.01)
    assert bounce_f.b == pytest.approx(-13.950, rel=0.01)
    assert bounce_d.a == pytest.approx(0.084, rel=0.06)
    assert bounce_d.b == pytest.approx(0.733, rel=0.06)
    # Table 4 of the paper: Ω = 1.53 Hz and ξ = 2.90 % both mean ε ≈ 0.70 under ζ1.
    assert bounce_f.curve.evaluate(1.53) == pytest.approx(0.70, abs=0.02)
    assert bounce_d.curve.evaluate(2.90) == pytest.approx(0.70, abs=0.03)
    assert zeta1[("pitch", "frequency")].a == pytest.approx(8.761, rel=0.02)
    for name in (out.with_suffix(".table.csv"), out.with_suffix(".report.pdf")):
        assert name.stat().st_size > 0


def test_outliers_are_left_out_and_said_so():
    base = load_rules()
    result = calibrate(read_table(TABLE2, tuple(base.hypotheses)), base, "table", (str(TABLE2),),
                       forms=PAPER_FORMS)
    fit = next(f for f in result.fits if (f.hypothesis, f.mode, f.parameter) == ("zeta2", "pitch", "damping"))
    assert not fit.used and "left out" in fit.note     # the 9.562 % at ε7 in Table 2
    record = next(r for r in result.provenance.fits if (r.hypothesis, r.mode, r.parameter) == ("zeta2", "pitch", "damping"))
    assert record.used is False and record.r < 0.96


def test_table_round_trip(tmp_path):
    table = read_table(TABLE2)
    write_table(table, tmp_path / "t.csv", tmp_path / "t.xlsx")
    for path in (tmp_path / "t.csv", tmp_path / "t.xlsx"):
        again = read_table(path)
        assert again.keys == table.keys
        x, eps, _ = again.series("zeta3", ("pitch", "damping"))
        assert x[6] == pytest.approx(2.308) and eps[6] == pytest.approx(0.7)


@pytest.mark.parametrize("text, message", [
    ("epsilon,zeta1.bounce.freq\n0.1,1.5\n", "column 'zeta1.bounce.freq': expected"),
    ("epsilon,zeta1.bounce.frequency_hz\n0.1,1.5\n0.2,abc\n", "column 'zeta1.bounce.frequency_hz', row 3: expected a number, got 'abc'"),
    ("eps,zeta1.bounce.frequency_hz\n0.1,1.5\n", "no column 'epsilon'"),
    ("epsilon,zeta9.bounce.frequency_hz\n0.1,1.5\n", "unknown hypothesis 'zeta9'"),
    ("epsilon,zeta1.bounce.frequency_hz\n0.1,1.5\n0.2,1e308\n",
     "column 'zeta1.bounce.frequency_hz', row 3: expected a value above 0 and at most 1000 Hz, "
     "got '1e308'"),
    ("epsilon,zeta1.bounce.damping_pct\n0.1,0\n", "row 2: expected a value above 0 and at most 100 %"),
    ("epsilon,zeta1.bounce.ratio\n0.1,inf\n", "row 2: expected a value above 0 and at most 1000, got 'inf'"),
    ("epsilon,zeta1.bounce.frequency_hz,zeta1.bounce.frequency_hz.sigma\n0.1,1.5,-0.1\n",
     "column 'zeta1.bounce.frequency_hz.sigma', row 2: expected a standard uncertainty from 0 to 1000 Hz"),
    ("epsilon,run,zeta1.bounce.frequency_hz\n0.1,1.5,1.5\n",
     "column 'run', row 2: expected a whole number from 0 to 1000000, got '1.5'"),
    ("epsilon,run,zeta1.bounce.frequency_hz\n0.1,,1.5\n", "column 'run', row 2: expected a whole"),
    ("epsilon,zeta1.bounce.frequency_hz\n1e999,1.5\n", "column 'epsilon', row 2: expected a"),
    ("epsilon,zeta1.bounce.frequency_hz\n0.1,1.5\n-0.2,1.6\n",
     "column 'epsilon', row 3: expected a damper state ε: 0 (removed) or from 0.001 to 2 (1 = "
     "nominal), got '-0.2'"),
    ("epsilon,zeta1.bounce.frequency_hz\n2.5,1.5\n", "column 'epsilon', row 2: expected a damper"),
    ("epsilon,zeta1.bounce.frequency_hz\n1e-300,1.5\n",
     "column 'epsilon', row 2: expected a damper state ε: 0 (removed) or from 0.001"),
    ("epsilon,zeta1.bounce.frequency_hz\n0.1,1.5\n0.2,1,2,3\n",
     "cannot read the table (Error tokenizing data. C error: Expected 2 fields in line 3, saw 4)"),
])
def test_bad_tables_name_file_column_and_row(tmp_path, text, message):
    path = tmp_path / "bad.csv"
    path.write_text(text)
    with pytest.raises(InputError, match="bad.csv") as info:
        read_table(path, ("zeta1", "zeta2", "zeta3"))
    assert message in str(info.value)


def test_a_bad_cell_is_named_by_the_files_line_as_recordings_are(tmp_path):
    """paper_table2.csv opens with four comment lines: its first data row is line 6 (it was
    called row 2, the reader having skipped the comments)."""
    lines = TABLE2.read_text(encoding="utf-8").splitlines()
    assert lines[4].startswith("epsilon,") and lines[5].startswith("0.1,")
    lines[5] = lines[5].replace("0.1,", "abc,", 1)
    path = tmp_path / "commented.csv"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    with pytest.raises(InputError) as info:
        read_table(path)
    assert str(info.value) == f"{path}: column 'epsilon', row 6: expected a number, got 'abc'"
    # blank lines and comments are counted, a quoted cell over two lines is one row
    path.write_text('# note\nepsilon,run,zeta1.bounce.frequency_hz\n\n0.1,0,1.5\n# x\n'
                    '"0.2",0,"1.6\n"\n   \n0.3,0,1e308\n', encoding="utf-8")
    with pytest.raises(InputError, match=r"column 'zeta1.bounce.frequency_hz', row 9: expected "
                                         r"a value above 0"):
        read_table(path)


def test_a_bad_cell_of_a_workbook_is_named_by_its_sheet_row(tmp_path):
    from openpyxl import Workbook

    book = Workbook()
    sheet = book.active
    sheet.append(["epsilon", "zeta1.bounce.frequency_hz"])
    sheet.append([0.1, 1.5])
    sheet.append([0.2, 1.6])
    sheet.append([0.3, "abc"])
    path = tmp_path / "t.xlsx"
    book.save(path)
    with pytest.raises(InputError) as info:
        read_table(path)
    assert str(info.value) == (f"{path}: column 'zeta1.bounce.frequency_hz', row 4: expected a "
                               "number, got 'abc'")
    sheet.insert_rows(3)                 # a blank row is a row of the sheet (and no ε)
    book.save(path)
    with pytest.raises(InputError, match="column 'epsilon', row 3: expected a damper state"):
        read_table(path)


def test_a_hypothesis_left_with_one_model_is_warned_about(tmp_path):
    base = load_rules()
    linear = calibrate(read_table(TABLE2, tuple(base.hypotheses)), base, "table", (str(TABLE2),),
                       forms={"frequency": ("linear",)})
    warnings = fit_warnings(linear.fits, tuple(base.hypotheses))
    single = {w.split()[0] for w in warnings if "keeps a single model" in w}
    kept = {h: sum(f.used for f in linear.fits if f.hypothesis == h) for h in base.hypotheses}
    assert single == {h for h, n in kept.items() if n == 1} and single  # ζ2, ζ3 in the paper's table
    result = CliRunner().invoke(app, ["calibrate", "--table", str(TABLE2), "--form",
                                      "frequency=linear", "-o", str(tmp_path / "l.yaml"), "--json"])
    assert json.loads(result.stdout)["warnings"] == warnings
    forward = calibrate(read_table(TABLE2, tuple(base.hypotheses)), base, "table", (str(TABLE2),))
    assert fit_warnings(forward.fits, tuple(base.hypotheses)) == []  # two models or more each


def test_table_workbook_holds_six_significant_digits(tmp_path):
    from openpyxl import load_workbook

    from damper_report.calibrate.table import Row, make_table

    noisy = make_table([Row("zeta1", 0.1, 0, {("bounce", "frequency"): 1.474980632184036},
                            {("bounce", "frequency"): 0.003484568576195888})])
    write_table(noisy, tmp_path / "t.csv", tmp_path / "t.xlsx")
    row = [c.value for c in load_workbook(tmp_path / "t.xlsx")["table2"][2]]
    assert row == [0.1, 0, 1.47498, 0.00348457]


def test_report_title_says_what_is_plotted_and_bands_stop_at_zero():
    from damper_report.calibrate.figure import band, report_title

    base = load_rules()
    table = read_table(TABLE2, tuple(base.hypotheses))
    forward = calibrate(table, base, "table", (str(TABLE2),)).fits
    paper = calibrate(table, base, "table", (str(TABLE2),), forms=PAPER_FORMS).fits
    assert "fitted models x(ε) —" in report_title("t", forward, "table")
    assert "ε(x)" in report_title("t", paper, "table") and "x(ε)" not in report_title("t", paper, "table")
    assert report_title("t", forward, "vehicle").endswith("from the virtual test of the vehicle model")
    assert band(2.874, 7.1) == (0.0, pytest.approx(9.974))
    assert band(1.0, 0.025) == (0.975, 1.025)


def test_a_calibration_without_rules_still_shows_its_fits_and_files(tmp_path):
    sample = Path(__file__).parents[2] / "samples" / "calibration" / "sample-vehicle.table.csv"
    lines = sample.read_text(encoding="utf-8").splitlines()
    small = tmp_path / "one-state.csv"
    small.write_text("\n".join(lines[:4]) + "\n", encoding="utf-8")     # ε = 0.1 only
    out = tmp_path / "r.yaml"
    result = CliRunner().invoke(app, ["calibrate", "--table", str(small), "-o", str(out)])
    assert result.exit_code == 1 and not out.exists()
    assert "identified at 1 damper states; at least 3 needed" in result.stdout
    assert f"wrote {tmp_path / 'r.report.pdf'}" in result.stderr


def test_a_table_beyond_the_row_limit_is_refused_without_reading_it_all(tmp_path, monkeypatch):
    from damper_report.calibrate import table as table_module

    monkeypatch.setattr(table_module, "MAX_ROWS", 5)
    path = tmp_path / "long.csv"
    rows = "".join(f"0.{i % 9 + 1},{i},1.5\n" for i in range(6))
    path.write_text("# a comment line is no row\nepsilon,run,zeta1.bounce.frequency_hz\n" + rows
                    + "1,2,3,4,5,6,a ragged row never parsed\n")
    with pytest.raises(InputError, match=r"long.csv: more than 5 rows; a modal table has at most 5"):
        read_table(path)
    path.write_text("epsilon,run,zeta1.bounce.frequency_hz\n" + rows[: rows.rindex("0.")])
    assert len(read_table(path).rows) == 5


def test_a_workbook_table_with_a_far_away_cell_is_refused_before_it_is_loaded(tmp_path):
    from openpyxl import Workbook

    book = Workbook()
    sheet = book.active
    sheet.append(["epsilon", "zeta1.bounce.frequency_hz"])
    sheet.append([0.1, 1.5])
    sheet["XFD1048576"] = 1.0
    path = tmp_path / "far.xlsx"
    book.save(path)
    with pytest.raises(InputError, match=r"far.xlsx: the sheet declares the range A1:XFD1048576"):
        read_table(path)


def test_fitted_rules_that_do_not_validate_are_never_written(tmp_path, monkeypatch):
    import damper_report.calibrate as calibrate_module
    from damper_report.errors import RuleError

    real = calibrate_module.rules_yaml
    monkeypatch.setattr(calibrate_module, "rules_yaml", lambda *args, **kwargs: real(
        *args, **kwargs).replace("epsilon_range: [0.0, 1.2]", "epsilon_range: [0.0, -0.3]"))
    base = load_rules()
    result = calibrate(read_table(TABLE2, tuple(base.hypotheses)), base, "table", (str(TABLE2),))
    out = tmp_path / "new" / "r.yaml"
    with pytest.raises(RuleError) as info:
        calibrate_module.write_calibration(result, base, out, "r", "car")
    message = str(info.value)
    assert "\n" not in message and ".part" not in message
    assert message.startswith(f"calibration: the fitted rules do not validate, so {out} was not "
                              f"written: {out}:")
    assert "decision.epsilon_range: expected [low, high] with 0 ≤ low < high" in message
    assert not (tmp_path / "new").exists()     # nor the table, the report or the folder


def test_a_mode_the_rules_do_not_have_is_refused():
    path = TABLE2
    with pytest.raises(InputError, match="column 'zeta1.bounce.frequency_hz': unknown mode 'bounce'; "
                                         "expected one of pitch"):
        read_table(path, ("zeta1", "zeta2", "zeta3"), ("pitch",))
