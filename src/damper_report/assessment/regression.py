"""Regression model forms ε(x) — and ``forward``, x(ε) — : evaluate, invert and fit from data.

``x`` is a modal parameter in the rule file's units (frequency in Hz, damping in %, amplitude
ratio without unit); ε is the damper state as a fraction of the nominal ε10.

Fitting is least squares in the form's linear space, as a spreadsheet trendline does (and as the
seed paper's coefficients were obtained): linear and polynomial on (x, ε), exponential on
(x, ln ε), power on (ln x, ln ε). ``r`` and ``r2`` are the correlation coefficient √R² and R² of
that linearised fit, which is what the paper reports.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.polynomial import Polynomial as _NpPolynomial


@dataclass(frozen=True)
class Linear:
    """ε = a·x + b."""

    a: float
    b: float

    def evaluate(self, x: float) -> float:
        return self.a * x + self.b

    def invert(self, epsilon: float) -> float:
        return (epsilon - self.b) / self.a

    def predict(self, epsilon: np.ndarray) -> np.ndarray:
        """The parameter x at each ε (the inverse, vectorised)."""
        return (np.asarray(epsilon, dtype=float) - self.b) / self.a

    def slope(self, x: float) -> float:
        """dε/dx at ``x``."""
        return self.a

    def formula(self, x: str = "x") -> str:
        return f"ε = {self.a:g}·{x} {'+' if self.b >= 0 else '−'} {abs(self.b):g}"


@dataclass(frozen=True)
class Exponential:
    """ε = a·e^(b·x)."""

    a: float
    b: float

    def evaluate(self, x: float) -> float:
        return self.a * float(np.exp(self.b * x))

    def invert(self, epsilon: float) -> float:
        return float(np.log(epsilon / self.a)) / self.b

    def predict(self, epsilon: np.ndarray) -> np.ndarray:
        """The parameter x at each ε (NaN for ε ≤ 0, which the form never reaches)."""
        ratio = np.asarray(epsilon, dtype=float) / self.a
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(ratio > 0, np.log(np.where(ratio > 0, ratio, 1.0)) / self.b, np.nan)

    def slope(self, x: float) -> float:
        return self.a * self.b * float(np.exp(self.b * x))

    def formula(self, x: str = "x") -> str:
        return f"ε = {self.a:g}·e^({self.b:g}·{x})"


@dataclass(frozen=True)
class Power:
    """ε = a·x^b (x > 0)."""

    a: float
    b: float

    def evaluate(self, x: float) -> float:
        """ε at ``x``; inf on overflow and NaN for x < 0, as the other forms (Python's ``**``
        would raise or give a complex number)."""
        return self.a * float(np.power(float(x), self.b))

    def invert(self, epsilon: float) -> float:
        return float((epsilon / self.a) ** (1.0 / self.b))

    def predict(self, epsilon: np.ndarray) -> np.ndarray:
        """The parameter x at each ε (NaN for ε ≤ 0, which the form never reaches)."""
        ratio = np.asarray(epsilon, dtype=float) / self.a
        return np.where(ratio > 0, np.abs(ratio) ** (1.0 / self.b), np.nan)

    def slope(self, x: float) -> float:
        return self.a * self.b * float(np.power(float(x), self.b - 1.0))

    def formula(self, x: str = "x") -> str:
        return f"ε = {self.a:g}·{x}^{self.b:g}"


@dataclass(frozen=True)
class Polynomial:
    """ε = c0 + c1·x + c2·x² + … (``coefficients`` in rising powers). ``domain`` (x range, e.g.
    of the fitted data) picks the branch when inverting."""

    coefficients: tuple[float, ...]
    domain: tuple[float, float] | None = None

    GRID = 4001
    """Points of the domain on which ``predict`` interpolates the inverse."""

    def evaluate(self, x: float) -> float:
        return float(_NpPolynomial(self.coefficients)(x))

    def slope(self, x: float) -> float:
        return float(_NpPolynomial(self.coefficients).deriv()(x))

    def monotone(self) -> bool:
        """Whether ε(x) is monotone on ``domain`` (a zero slope at an end, e.g. a vertex taken
        as the domain's end, is allowed); False without a domain."""
        if self.domain is None:
            return False
        d = _NpPolynomial(self.coefficients).deriv()(np.linspace(*self.domain, self.GRID))
        d = d[np.abs(d) > 1e-6 * np.abs(d).max()] if np.any(d) else d
        return bool(d.size and (np.all(d > 0) or np.all(d < 0)))

    def predict(self, epsilon: np.ndarray) -> np.ndarray:
        """The parameter x at each ε inside ``domain`` (interpolated on a fine grid of it; the
        model must be monotone there); NaN where ε is outside the domain's image."""
        if self.domain is None:
            raise ValueError(f"{self.formula()} has no domain to invert on")
        x = np.linspace(*self.domain, self.GRID)
        eps = _NpPolynomial(self.coefficients)(x)
        if eps[-1] < eps[0]:
            x, eps = x[::-1], eps[::-1]
        return np.interp(np.asarray(epsilon, dtype=float), eps, x, left=np.nan, right=np.nan)

    def invert(self, epsilon: float) -> float:
        """The one real x with ε(x) = ``epsilon`` (inside ``domain`` when given); ValueError
        when there is none or more than one."""
        shifted = _NpPolynomial(self.coefficients) - epsilon
        roots = [float(r.real) for r in shifted.roots() if abs(r.imag) <= 1e-9 * max(1.0, abs(r))]
        if self.domain is not None:
            lo, hi = self.domain
            roots = [r for r in roots if lo <= r <= hi]
        if len(roots) != 1:
            raise ValueError(f"ε = {epsilon:g} has {len(roots)} solutions for {self.formula()}")
        return roots[0]

    def formula(self, x: str = "x") -> str:
        terms = [f"{c:g}" if p == 0 else f"{c:g}·{x}" + (f"^{p}" if p > 1 else "")
                 for p, c in enumerate(self.coefficients)]
        return "ε = " + " + ".join(terms)


@dataclass(frozen=True)
class Forward:
    """x = c0 + c1·ε + c2·ε² + … (``coefficients`` in rising powers of ε): the parameter as a
    function of the damper state, as calibration measures it (ε is the exactly known variable,
    so the fit has no regression dilution). Monotone on ``domain`` (the calibrated ε range);
    beyond it x(ε) continues along its tangent at the domain's end (a polynomial extrapolated
    could turn over), so it is monotone everywhere and ε(x) is its inverse."""

    coefficients: tuple[float, ...]
    domain: tuple[float, float]

    def _poly(self) -> _NpPolynomial:
        return _NpPolynomial(self.coefficients)

    def predict(self, epsilon: np.ndarray) -> np.ndarray:
        """The parameter x at each ε (NaN stays NaN)."""
        eps = np.asarray(epsilon, dtype=float)
        poly, lo, hi = self._poly(), *self.domain
        slope = poly.deriv()
        inside = poly(np.clip(eps, lo, hi))
        return np.where(eps < lo, poly(lo) + slope(lo) * (eps - lo),
                        np.where(eps > hi, poly(hi) + slope(hi) * (eps - hi), inside))

    def invert(self, epsilon: float) -> float:
        """x at ``epsilon``."""
        return float(self.predict(epsilon))

    def evaluate(self, x: float) -> float:
        """The ε with x(ε) = ``x`` (NaN for a value that is not finite)."""
        if not np.isfinite(x):
            return float("nan")
        poly, (lo, hi) = self._poly(), self.domain
        ends = poly(lo), poly(hi)
        if min(ends) <= x <= max(ends):
            roots = [float(r.real) for r in (poly - x).roots()
                     if abs(r.imag) <= 1e-9 * max(1.0, abs(r))]
            inside = [r for r in roots if lo - 1e-9 <= r <= hi + 1e-9]
            if inside:
                return min(inside, key=lambda r: abs(r - (lo + hi) / 2))
        end = lo if (x < min(ends)) == (ends[0] < ends[1]) else hi
        return float(end + (x - poly(end)) / poly.deriv()(end))

    def slope(self, x: float) -> float:
        """dε/dx at ``x``."""
        lo, hi = self.domain
        dx = float(self._poly().deriv()(np.clip(self.evaluate(x), lo, hi)))
        return 1.0 / dx if dx else float("inf")

    def monotone(self) -> bool:
        """Whether x(ε) is monotone on ``domain`` (and so everywhere)."""
        d = self._poly().deriv()(np.linspace(*self.domain, 401))
        return bool(np.all(d > 0) or np.all(d < 0))

    def formula(self, x: str = "x") -> str:
        terms = [f"{c:g}" if p == 0 else f"{c:g}·ε" + (f"^{p}" if p > 1 else "")
                 for p, c in enumerate(self.coefficients)]
        return f"{x} = " + " + ".join(terms)


Curve = Linear | Exponential | Power | Polynomial | Forward
FORMS = {"linear": Linear, "exponential": Exponential, "power": Power, "polynomial": Polynomial,
         "forward": Forward}


@dataclass(frozen=True)
class Fit:
    """A fitted curve, its correlation coefficient r = √R² and R² (linearised), and n points."""

    curve: Curve
    r: float
    r2: float
    n: int


def fit(form: str, x: np.ndarray, epsilon: np.ndarray, degree: int = 2) -> Fit:
    """Least-squares ``form`` (``linear``, ``exponential``, ``power``, ``polynomial`` of
    ``degree``) through the points (x, ε). ValueError on too few points or on values the form
    cannot take (ε ≤ 0 for exponential and power, x ≤ 0 for power)."""
    x = np.asarray(x, dtype=float)
    y = np.asarray(epsilon, dtype=float)
    if x.shape != y.shape or x.ndim != 1:
        raise ValueError("x and ε must be 1-D arrays of the same length")
    needed = degree + 1 if form == "polynomial" else 2
    if x.size < needed + 1:
        raise ValueError(f"a {form} fit needs at least {needed + 1} points, got {x.size}")
    if form in ("exponential", "power") and np.any(y <= 0):
        raise ValueError(f"a {form} fit needs ε > 0")
    if form == "power" and np.any(x <= 0):
        raise ValueError("a power fit needs x > 0")
    u = np.log(x) if form == "power" else x
    v = np.log(y) if form in ("exponential", "power") else y
    if form == "polynomial":
        poly = _NpPolynomial.fit(u, v, degree).convert()
        coefs = tuple(float(c) for c in poly.coef) + (0.0,) * (degree + 1 - poly.coef.size)
        curve: Curve = Polynomial(coefs, (float(x.min()), float(x.max())))
        predicted = poly(u)
    elif form in ("linear", "exponential", "power"):
        slope, intercept = np.polyfit(u, v, 1)
        predicted = slope * u + intercept
        curve = Linear(float(slope), float(intercept)) if form == "linear" else FORMS[form](
            float(np.exp(intercept)), float(slope))
    else:
        raise ValueError(f"unknown form {form!r}; expected one of {', '.join(FORMS)}")
    total = float(np.sum((v - v.mean()) ** 2))
    r2 = 1.0 - float(np.sum((v - predicted) ** 2)) / total if total > 0 else 1.0
    return Fit(curve, float(np.sqrt(max(r2, 0.0))), r2, int(x.size))
