"""Regression forms: evaluate ∘ invert = identity, fits recover known coefficients."""

import numpy as np
import pytest

from damper_report.assessment.regression import Exponential, Linear, Polynomial, Power, fit

CURVES = [
    Linear(9.577, -13.950),
    Exponential(0.084, 0.733),
    Power(0.05, 2.4),
    Polynomial((-1.0, 0.5, 0.3), (0.5, 3.0)),
]


@pytest.mark.parametrize("curve", CURVES, ids=lambda c: type(c).__name__)
def test_invert_undoes_evaluate(curve):
    for x in np.linspace(0.6, 2.9, 9):
        assert curve.invert(curve.evaluate(x)) == pytest.approx(x, rel=1e-12)


def test_forms_evaluate_their_formulas():
    assert Linear(2.0, -1.0).evaluate(1.5) == 2.0
    assert Exponential(2.0, 0.5).evaluate(2.0) == pytest.approx(2.0 * np.e)
    assert Power(3.0, 2.0).evaluate(2.0) == 12.0
    assert Polynomial((1.0, 2.0, 3.0)).evaluate(2.0) == 1 + 4 + 12


@pytest.mark.parametrize("curve", CURVES[:3], ids=lambda c: type(c).__name__)
def test_fit_recovers_coefficients(curve):
    x = np.linspace(1.0, 3.0, 10)
    y = np.array([curve.evaluate(v) for v in x])
    got = fit(type(curve).__name__.lower(), x, y)
    assert type(got.curve) is type(curve)
    assert got.curve.a == pytest.approx(curve.a, rel=1e-9)
    assert got.curve.b == pytest.approx(curve.b, rel=1e-9, abs=1e-9)
    assert got.r2 == pytest.approx(1.0) and got.r == pytest.approx(1.0) and got.n == 10


def test_fit_polynomial_recovers_coefficients_and_domain():
    x = np.linspace(0.5, 3.0, 12)
    got = fit("polynomial", x, -1.0 + 0.5 * x + 0.3 * x**2, degree=2)
    assert got.curve.coefficients == pytest.approx((-1.0, 0.5, 0.3))
    assert got.curve.domain == (0.5, 3.0)


def test_linear_fit_r_is_the_correlation_coefficient():
    rng = np.random.default_rng(1)
    x = np.linspace(1.45, 1.57, 10)
    y = 9.6 * x - 14.0 + rng.normal(0, 0.03, x.size)
    got = fit("linear", x, y)
    assert got.r == pytest.approx(abs(np.corrcoef(x, y)[0, 1]))
    assert 0.9 < got.r < 1.0


def test_exponential_fit_is_log_linear():
    rng = np.random.default_rng(2)
    x = np.linspace(0.8, 3.5, 10)
    y = 0.08 * np.exp(0.7 * x) * np.exp(rng.normal(0, 0.05, x.size))
    got = fit("exponential", x, y)
    slope, intercept = np.polyfit(x, np.log(y), 1)
    assert (got.curve.a, got.curve.b) == pytest.approx((np.exp(intercept), slope))
    assert got.r2 == pytest.approx(np.corrcoef(x, np.log(y))[0, 1] ** 2)


def test_polynomial_invert_needs_a_single_root():
    parabola = Polynomial((0.0, 0.0, 1.0))
    with pytest.raises(ValueError, match="2 solutions"):
        parabola.invert(1.0)
    assert Polynomial((0.0, 0.0, 1.0), (0.0, 5.0)).invert(4.0) == pytest.approx(2.0)


@pytest.mark.parametrize(
    "form, x, y, match",
    [
        ("linear", [1, 2], [1, 2], "at least 3 points"),
        ("exponential", [1, 2, 3], [1, 0, 2], "ε > 0"),
        ("power", [0, 2, 3], [1, 1, 2], "x > 0"),
        ("cubic", [1, 2, 3], [1, 2, 3], "unknown form"),
    ],
)
def test_fit_refuses_bad_data(form, x, y, match):
    with pytest.raises(ValueError, match=match):
        fit(form, np.array(x, float), np.array(y, float))
