"""Choosing the regression form: known laws are recovered, non-monotone fits are refused."""

import numpy as np
import pytest

from damper_report.assessment.regression import Exponential, Linear, Polynomial
from damper_report.calibrate import best_fit
from damper_report.calibrate.fitting import monotone_domain

EPS = np.round(np.arange(1, 11) / 10, 1)
ALL = ("linear", "exponential", "power", "polynomial")


def test_linear_law_is_recovered_and_preferred_over_a_polynomial():
    x = (EPS + 13.95) / 9.577            # ε = 9.577·Ω − 13.950 exactly
    fit, r = best_fit(x, EPS, ALL)
    assert isinstance(fit.curve, Linear)  # the quadratic term earns nothing: adjusted R² prefers linear
    assert fit.curve.a == pytest.approx(9.577, rel=1e-6) and fit.curve.b == pytest.approx(-13.95, rel=1e-6)
    assert r == pytest.approx(1.0)


def test_exponential_law_is_recovered():
    x = np.log(EPS / 0.084) / 0.733      # ε = 0.084·e^(0.733·ξ)
    fit, r = best_fit(x, EPS, ALL)
    assert isinstance(fit.curve, Exponential)
    assert (fit.curve.a, fit.curve.b) == pytest.approx((0.084, 0.733), rel=1e-6)


def test_non_monotone_data_get_no_polynomial_and_a_low_r():
    x = 4.0 - 6.0 * (EPS - 0.6) ** 2     # damping peaking at ε = 0.6, as the Maxwell model does
    fit, r = best_fit(x, EPS, ALL)
    assert not isinstance(fit.curve, Polynomial)
    assert r < 0.96


def test_monotone_domain_is_the_branch_of_the_data():
    rising = Polynomial((1.0, -2.0, 1.0))   # vertex at x = 1
    assert monotone_domain(rising, 1.5, 2.0) == (1.0, 2.5)
    assert monotone_domain(rising, 0.2, 0.6) == (0.0, 1.0)
    assert monotone_domain(rising, 0.5, 1.5) is None


TIGHT = 999.9991 + 0.0001 * np.arange(10)   # 1000 Hz rising by 0.1 mHz a state


@pytest.mark.parametrize("form", ["exponential", "power"])
def test_a_form_that_overflows_on_the_values_is_no_candidate(form):
    """ε = a·e^(b·x) through x 0.9 mHz apart at 1000 Hz needs e^(−2.6e6): a = 0, R NaN."""
    assert best_fit(TIGHT, EPS, (form,)) is None
    fit, r = best_fit(TIGHT, EPS, (form, "linear"))
    assert isinstance(fit.curve, Linear) and r == pytest.approx(1.0)


def _table(tmp_path, values_of_run):
    """A two-run table (a run 0 and a run 1 per state) of bounce frequency and damping for
    every hypothesis."""
    lines = ["epsilon,run," + ",".join(f"zeta{h}.bounce.{q}" for h in (1, 2, 3)
                                      for q in ("frequency_hz", "damping_pct"))]
    for e in EPS:
        for run in (0, 1):
            lines.append(f"{e},{run}," + ",".join([repr(float(values_of_run(e, run)))] * 6))
    path = tmp_path / "t.csv"
    path.write_text("\n".join(lines) + "\n")
    return path


@pytest.mark.parametrize("form", ["exponential", "power", "polynomial"])
def test_runs_the_fitted_form_overflows_on_leave_it_out(tmp_path, form):
    """Runs 10 and 90 at every state about means that rise by 0.23: the form fits the means,
    but its ε at a single run (e^(10·90)) overflowed into rms_epsilon = inf (exit 3)."""
    from typer.testing import CliRunner

    from damper_report.cli import app
    from damper_report.errors import InconclusiveError

    table = _table(tmp_path, lambda e, run: 10.0 + 80.0 * run + 0.1 * np.log(e))
    out = tmp_path / "r.yaml"
    result = CliRunner().invoke(app, ["calibrate", "--table", str(table), "-o", str(out),
                                      "--form", f"frequency={form}", "--form", f"damping={form}"])
    assert isinstance(result.exception, InconclusiveError), result.output   # exit 1, one line
    assert "\n" not in str(result.exception) and not out.exists()
    if form != "polynomial":    # a polynomial has no monotone branch here: not a candidate
        assert (f"cannot be fitted: not finite on these values (9.769741 to 90)"
                in result.stdout)
        assert str(result.exception).endswith(
            f"(no form could be fitted to bounce frequency ({form}), bounce damping ({form}): not "
            "finite on their values); add damper states or runs, or give another --form")


def test_a_parameter_no_form_can_fit_is_left_out_with_a_warning(tmp_path):
    from typer.testing import CliRunner

    from damper_report.assessment.ruleset import load_rules
    from damper_report.cli import app

    path = tmp_path / "tight.csv"
    path.write_text("epsilon," + ",".join(f"zeta{h}.bounce.frequency_hz,zeta{h}.bounce.damping_pct"
                                         for h in (1, 2, 3)) + "\n"
                    + "".join(f"{e},{','.join([f'{f:.4f},{f / 10:.5f}'] * 3)}\n"
                              for e, f in zip(EPS, TIGHT)))
    out = tmp_path / "r.yaml"
    result = CliRunner().invoke(app, ["calibrate", "--table", str(path), "-o", str(out), "--form",
                                      "frequency=linear", "--form", "damping=exponential"])
    assert result.exit_code == 0, result.output
    rules = load_rules(out)
    assert [(m.parameter, m.form) for m in rules.hypotheses["zeta1"].models] == [("frequency", "linear")]
    record = next(r for r in rules.provenance.fits if r.parameter == "damping")
    assert record.form is None and record.r is None and record.rms_epsilon is None
    assert record.note.startswith("exponential cannot be fitted: not finite on these values "
                                  "(99.99991 to 100)")
    assert ("warning: zeta1 bounce damping: exponential cannot be fitted to its values (99.99991 "
            "to 100; the fit overflows), so it is left out as a model; give another --form"
            in result.stderr)


@pytest.mark.filterwarnings("error::numpy.exceptions.RankWarning", "error::RuntimeWarning")
def test_values_over_hundreds_of_orders_of_magnitude_fit_or_are_left_out(tmp_path):
    """Values from 1e-300 to 500 (log-power-like): a power or exponential ε(x) overflowed
    (scatter inf, exit 3); nor does a poorly conditioned fit print a warning."""
    from typer.testing import CliRunner

    from damper_report.cli import app
    from damper_report.errors import InconclusiveError

    rng = np.random.default_rng(2)
    table = _table(tmp_path, lambda e, run: float(10.0 ** rng.uniform(-300, 2.7)))
    for form in ("exponential", "power", "polynomial", "linear"):
        result = CliRunner().invoke(app, ["calibrate", "--table", str(table), "-o",
                                          str(tmp_path / f"{form}.yaml"), "--form",
                                          f"frequency={form}", "--form", f"damping={form}"])
        assert result.exception is None or isinstance(result.exception, InconclusiveError), \
            (form, result.output)


def test_residuals_whose_square_underflows_add_no_nan_to_the_scatter():
    from damper_report.calibrate.scatter import extra_scatter

    scatter = extra_scatter(np.array([1e-300, -1e-300, 0.01, -0.02]),
                            np.array([np.nan, np.nan, 0.01, 0.01]), 1)
    assert scatter is not None and np.isfinite(scatter)
