"""The loop closed: trips simulated at known damper states with seeds the calibration did not
use, analysed with the shipped sample-vehicle.yaml (calibrated on its own seeds): the truth
lies inside ε ± 2σ, the right hypothesis is the most probable, and the leading and trailing
pairs are told apart by the amplitude ratio. The full held-out benchmark, on vehicles no rule
set was made for, is ``benchmarks/bench_verdict.py``."""

import pytest

from damper_report.analysis import analyse
from damper_report.assessment.ruleset import load_rules
from damper_report.calibrate import hypothesis_states
from damper_report.simulate.trip import simulate_trip
from damper_report.simulate.vehiclefile import load_vehicle

MIRROR = {"zeta2": "zeta3", "zeta3": "zeta2"}
CASES = [("zeta1", 0.35, 301), ("zeta1", 0.7, 302), ("zeta2", 0.4, 303), ("zeta2", 0.6, 304),
         ("zeta3", 0.45, 305), ("zeta3", 0.65, 306), ("zeta1", 1.0, 307), ("zeta2", 0.3, 308)]


@pytest.fixture(scope="module")
def rules():
    return load_rules("sample-vehicle")


@pytest.fixture(scope="module")
def verdicts(rules):
    """(hypothesis, ε, assessment) of 10-minute trips at 85 km/h, where both modes are well
    excited."""
    vehicle = load_vehicle()
    out = []
    for hypothesis, eps, seed in CASES:
        recording = simulate_trip(vehicle, hypothesis_states(rules, hypothesis, eps),
                                  minutes=10, seed=seed, speed_kmh=85.0)
        out.append((hypothesis, eps, analyse(recording, rules).assessment))
    return out


def test_the_calibrated_rules_use_the_likelihood_method(rules):
    assert rules.decision.method == "likelihood"
    assert all(m.scatter is not None for h in rules.hypotheses.values() for m in h.models)


def test_the_truth_lies_inside_eps_plus_minus_two_sigma(verdicts):
    conclusive = [(h, eps, a) for h, eps, a in verdicts if a.state != "inconclusive"]
    # near ε = 1 the frequencies hardly move with ε and the hypotheses converge: one trip may
    # be too uncertain to decide, and says so (a month pools its trips)
    assert len(conclusive) >= len(verdicts) - 2
    assert all("wider than decision.max_width" in a.inconclusive_reason
               for _, _, a in verdicts if a.state == "inconclusive")
    inside = [abs(a.epsilon - eps) <= a.k * a.sigma for _, eps, a in conclusive]
    assert sum(inside) >= len(conclusive) - 1, [(h, eps, a.epsilon, a.sigma)
                                                for h, eps, a in conclusive]
    assert all(0.01 < a.sigma < 0.1 for _, _, a in conclusive)   # honest, not useless


def test_worn_pairs_are_named_and_a_healthy_car_names_none(verdicts, rules):
    for hypothesis, eps, a in verdicts:
        if a.state == "inconclusive":
            continue
        if eps == 1.0:
            assert a.state == "not_worn" and a.dampers == ()
            assert [x.action for x in a.actions if x.severity == "ok"] == ["keep_in_service"]
        else:
            assert a.state == "worn"
            assert set(rules.hypotheses[hypothesis].dampers) <= set(a.dampers)


def test_leading_and_trailing_told_apart_by_the_amplitude_ratio(verdicts):
    for hypothesis, eps, a in verdicts:
        if hypothesis in MIRROR and a.state == "worn":
            truth, mirror = a.hypothesis(hypothesis), a.hypothesis(MIRROR[hypothesis])
            # frequency alone cannot: the mirror-symmetric car has the same eigenvalues
            assert truth.probability > 0.9 > mirror.probability
            assert a.selected == hypothesis


def test_all_four_worn_keeps_its_ratio_expectations(verdicts):
    for hypothesis, _, a in verdicts:
        if hypothesis == "zeta1" and a.state == "worn":
            checks = a.hypothesis("zeta1").checks
            assert {(c.mode, c.parameter) for c in checks} >= {("bounce", "ratio"),
                                                                ("pitch", "ratio")}
            assert all(c.status == "fitted" and c.chi2 < 9 for c in checks)
