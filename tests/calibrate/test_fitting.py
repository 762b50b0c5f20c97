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
