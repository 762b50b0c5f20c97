"""The likelihood method against answers computed by hand: linear models make the
maximum-likelihood ε the inverse-variance weighted mean of the single estimates, so ε̂, σ,
χ², the Birge ratio, p-values and probabilities can be checked exactly."""

import math

import pytest

from damper_report.assessment import likelihood
from damper_report.assessment.hypotheses import ModalValues, assess, assessment_to_dict
from damper_report.assessment.pooling import pool_observed
from damper_report.assessment.regression import Linear, Polynomial
from damper_report.assessment.ruleset import check_rules, load_rules
from damper_report.errors import RuleError

# x = (ε − b)/a: a = 10 and 5, so σ_ε = 10·σ_x and 5·σ_x
A, B = Linear(10.0, -14.0), Linear(5.0, -10.0)


def _x(curve, eps):
    return float(curve.predict(eps))


def test_two_linear_terms_give_the_weighted_mean_and_its_sigma():
    terms = [likelihood.Term("a", _x(A, 0.6), 0.005, curve=A),      # ε_A 0.6 ± 0.05
             likelihood.Term("b", _x(B, 0.7), 0.01, curve=B)]        # ε_B 0.7 ± 0.05
    fit = likelihood.fit(terms, -0.5, 2.0)
    assert fit.epsilon == pytest.approx(0.65, abs=1e-6)
    assert fit.fisher_sigma == pytest.approx(0.05 / math.sqrt(2), rel=1e-6)
    assert fit.chi2 == pytest.approx(2.0, rel=1e-6)                  # 2 × (0.05/0.05)²
    assert fit.dof == 1 and fit.birge == pytest.approx(math.sqrt(2), rel=1e-6)
    assert fit.sigma == pytest.approx(0.05, rel=1e-6)                # scaled by √2
    assert fit.p_value == pytest.approx(math.erfc(1.0), rel=1e-6)    # P(χ²₁ ≥ 2) = erfc(1)
    assert not fit.at_edge


def test_agreeing_terms_are_not_scaled_and_an_expectation_adds_chi2_without_moving_eps():
    terms = [likelihood.Term("a", _x(A, 0.62), 0.005, curve=A),
             likelihood.Term("b", _x(B, 0.64), 0.01, curve=B)]
    fit = likelihood.fit(terms, -0.5, 2.0)
    assert fit.chi2 == pytest.approx(0.08, rel=1e-5)                 # 2 × (0.01/0.05)²
    assert fit.sigma == pytest.approx(fit.fisher_sigma)              # Birge < 1: no scaling
    steady = likelihood.Term("ratio", 1.02, 0.01, expected=1.0)      # (0.02/0.01)² = 4
    both = likelihood.fit([*terms, steady], -0.5, 2.0)
    assert both.epsilon == pytest.approx(fit.epsilon, abs=1e-9)
    assert both.chi2 == pytest.approx(4.08, rel=1e-5) and both.dof == 2
    assert both.p_value == pytest.approx(math.exp(-4.08 / 2), rel=1e-5)   # χ²₂: e^(−χ²/2)
    assert both.score == pytest.approx(4.08 + sum(math.log(2 * math.pi * s ** 2)
                                                  for s in (0.005, 0.01, 0.01)), rel=1e-9)


def test_the_curved_model_is_inverted_not_linearised():
    """A quadratic model: the fit finds the ε whose prediction equals the measurement."""
    curve = Polynomial((1.0, -2.0, 1.0), (1.1, 2.0))                 # ε = (x − 1)², x in 1.1–2
    fit = likelihood.fit([likelihood.Term("q", 1.7, 0.01, curve=curve)], -0.5, 2.0)
    assert fit.epsilon == pytest.approx(0.49, abs=1e-4)
    assert fit.fisher_sigma == pytest.approx(0.01 * 2 * 0.7, rel=1e-3)   # |dε/dx| σ_x
    assert fit.dof == 0 and fit.birge is None and fit.p_value == 1.0


def test_a_value_no_model_reaches_has_no_fit_and_the_edge_is_flagged():
    curve = Polynomial((1.0, -2.0, 1.0), (1.1, 2.0))
    assert likelihood.fit([likelihood.Term("q", 2.5, 0.01, curve=curve)], 0.0, 1.5).at_edge
    exp = likelihood.fit([likelihood.Term("e", _x(A, 5.0), 0.001, curve=A)], 0.0, 1.5)
    assert exp.at_edge and exp.epsilon == pytest.approx(1.5)


RULES = """
extends: default.yaml
decision: {method: likelihood}
hypotheses:
  zeta1:
    description: all four
    dampers: [1, 2, 3, 4]
    models:
      - {mode: bounce, parameter: frequency, form: linear, a: 10.0, b: -14.0, scatter: 0.003}
      - {mode: pitch, parameter: frequency, form: linear, a: 5.0, b: -10.0, scatter: 0.006}
    expect:
      - {mode: bounce, parameter: ratio, value: 1.0, scatter: 0.01}
  zeta2:
    description: the leading two
    dampers: [1, 2]
    models:
      - {mode: bounce, parameter: frequency, form: linear, a: 20.0, b: -29.0, scatter: 0.003}
      - {mode: pitch, parameter: frequency, form: linear, a: 10.0, b: -21.0, scatter: 0.006}
      - {mode: bounce, parameter: ratio, form: linear, a: -2.5, b: 3.5, scatter: 0.01}
  zeta3:
    description: the trailing two
    dampers: [3, 4]
    models:
      - {mode: bounce, parameter: frequency, form: linear, a: 20.0, b: -29.0, scatter: 0.003}
      - {mode: pitch, parameter: frequency, form: linear, a: 10.0, b: -21.0, scatter: 0.006}
      - {mode: bounce, parameter: ratio, form: linear, a: 2.5, b: -1.5, scatter: 0.01}
"""


@pytest.fixture()
def rules(tmp_path):
    path = tmp_path / "likelihood.yaml"
    path.write_text(RULES, encoding="utf-8")
    return load_rules(path)


def _car(eps_bounce, eps_pitch, ratio, sigma=0.004):
    """A car whose bounce and pitch frequencies put ζ1 at the given ε (σ_x = 0.004 Hz, 3σ
    in quadrature with the scatter: σ = 0.005 Hz for bounce)."""
    return {"bounce": ModalValues((eps_bounce + 14.0) / 10.0, 0.03, ratio, sigma, 0.002, 0.01),
            "pitch": ModalValues((eps_pitch + 10.0) / 5.0, 0.03, 1.0, 1.125 * sigma, 0.002, 0.01)}


def test_all_four_worn_selects_zeta1_with_the_hand_computed_eps(rules):
    a = assess(_car(0.60, 0.62, 1.0), rules)
    z1 = a.hypothesis("zeta1")
    # σ_x = √(0.004² + 0.003²) = 0.005 Hz → σ_ε 0.05; pitch √(0.0045² + 0.006²) = 0.0075 → 0.0375
    w = (1 / 0.05 ** 2, 1 / 0.0375 ** 2)
    expected = (w[0] * 0.60 + w[1] * 0.62) / sum(w)
    assert z1.mean == pytest.approx(expected, abs=1e-5)
    assert z1.fit.fisher_sigma == pytest.approx(1 / math.sqrt(sum(w)), rel=1e-4)
    ratio_chi2 = 0.0                                   # ratio 1.0 exactly as expected
    assert z1.fit.chi2 == pytest.approx(sum(wi * (e - expected) ** 2
                                            for wi, e in zip(w, (0.60, 0.62))) + ratio_chi2,
                                        rel=1e-3)
    assert a.selected == "zeta1" and a.state == "worn" and a.dampers == (1, 2, 3, 4)
    assert a.method == "likelihood"
    assert a.sigma == pytest.approx(z1.std) and a.epsilon_high - a.epsilon == pytest.approx(2 * a.sigma)
    probabilities = [h.probability for h in a.hypotheses]
    assert sum(probabilities) == pytest.approx(1.0) and probabilities[0] > 0.99
    d = assessment_to_dict(a)
    assert d["hypotheses"]["zeta1"]["fit"]["dof"] == 2 and d["state"] == "worn"


def test_relative_probabilities_follow_the_scores(rules):
    a = assess(_car(0.60, 0.62, 1.0), rules)
    scores = {h.name: h.fit.score for h in a.hypotheses}
    total = sum(math.exp(-0.5 * (s - min(scores.values()))) for s in scores.values())
    for h in a.hypotheses:
        assert h.probability == pytest.approx(
            math.exp(-0.5 * (scores[h.name] - min(scores.values()))) / total)


def test_a_leading_pair_is_told_from_all_four_by_the_ratio(rules):
    # ζ2 at ε 0.6: bounce 1.48 Hz, pitch 2.16 Hz, ratio (0.6 − 3.5)/−2.5 = 1.16
    car = {"bounce": ModalValues(1.48, 0.03, 1.16, 0.004, 0.002, 0.01),
           "pitch": ModalValues(2.16, 0.03, 1.0, 0.0045, 0.002, 0.01)}
    a = assess(car, rules)
    assert a.selected == "zeta2" and a.dampers == (1, 2)
    assert a.epsilon == pytest.approx(0.6, abs=0.01)


def test_a_car_no_hypothesis_describes_is_inconclusive_and_says_run_calibrate(rules):
    a = assess(_car(0.60, 0.62, 1.6), rules)          # a ratio no hypothesis explains
    assert a.state == "inconclusive" and a.selected is None and a.epsilon is None
    assert "the rules do not describe this car" in a.inconclusive_reason
    assert "run calibrate" in a.inconclusive_reason
    # the fix is calibrating, not another trip: the rules say so by rules_mismatch
    assert a.rules_mismatch and [x.action for x in a.actions] == ["calibrate_rules"]


def test_a_healthy_car_names_no_pair_and_equal_printed_values_decide_alike(rules):
    a = assess(_car(0.97, 0.99, 1.0, sigma=0.001), rules)
    assert a.state == "not_worn" and a.dampers == ()
    assert [x.action for x in a.actions] == ["keep_in_service"]
    # ε just below the threshold as printed: 0.597 prints 0.60 and is decided as 0.60
    b = assess(_car(0.597, 0.597, 1.0, sigma=0.001), rules)
    assert f"{b.epsilon:.2f}" == "0.60" and b.epsilon < 0.6
    assert "replace_dampers" not in [x.action for x in b.actions]
    assert "plan_inspection" in [x.action for x in b.actions]


def test_a_wide_interval_is_no_verdict(rules):
    a = assess(_car(0.60, 0.62, 1.0, sigma=0.03), rules)   # σ_x 0.03 Hz → σ_ε ≈ 0.2
    assert a.state == "inconclusive" and "wider than decision.max_width" in a.inconclusive_reason


def test_likelihood_rules_need_scatter_and_common_parameters(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text(RULES.replace(", scatter: 0.006}", "}", 1)
                    .replace("      - {mode: bounce, parameter: ratio, form: linear, a: 2.5, b: -1.5, "
                             "scatter: 0.01}\n", ""), encoding="utf-8")
    first, second = check_rules(path)
    assert "hypotheses.zeta1.models[1]: decision.method likelihood needs its 'scatter'" in first
    assert "hypotheses.zeta3: decision.method likelihood compares hypotheses on the same " \
           "parameters" in second
    with pytest.raises(RuleError) as err:
        load_rules(path)
    assert str(err.value) == f"{first} (and 1 more problem; `damper-report rules check` lists them all)"


def test_pooling_trips_is_the_weighted_mean_and_flags_disagreement():
    trips = [{"bounce": ModalValues(1.50, 0.03, 1.0, 0.004, 0.002, 0.01)},
             {"bounce": ModalValues(1.51, 0.03, 1.0, 0.002, 0.002, 0.01)}]
    pooled = pool_observed(trips)
    w = (1 / 0.004 ** 2, 1 / 0.002 ** 2)
    mean = (w[0] * 1.50 + w[1] * 1.51) / sum(w)
    chi2 = sum(wi * (x - mean) ** 2 for wi, x in zip(w, (1.50, 1.51)))      # = 5.0
    b = pooled.values["bounce"]
    assert b.frequency_hz == pytest.approx(mean)
    assert b.frequency_sigma_hz == pytest.approx(math.sqrt(chi2) / math.sqrt(sum(w)))  # Birge
    assert b.damping_sigma == pytest.approx(0.002 / math.sqrt(2))         # agree: no scaling
    assert pooled.trips == {"bounce": 2} and pooled.warnings == ()
    far = pool_observed([*trips, {"bounce": ModalValues(1.60, 0.03, 1.0, 0.002, 0.002, 0.01)}])
    assert any("disagree on bounce frequency" in w for w in far.warnings)


def test_a_car_without_dampers_is_judged_at_the_physical_bound(rules):
    a = assess(_car(0.0, 0.0, 1.0, sigma=0.002), rules)      # ε = 0: the lower end is physical
    assert a.state == "worn" and a.epsilon == pytest.approx(0.0, abs=0.01)
    assert a.epsilon_low == 0.0 and [x.action for x in a.actions] == ["replace_dampers"]
    above = assess(_car(1.52, 1.52, 1.0, sigma=0.02), rules)  # beyond the range: no ε ± 2σ
    assert above.state == "inconclusive" and above.epsilon is None
    assert "at the upper end of the range these rules hold for" in above.inconclusive_reason
    assert "the dampers look at least that strong" in above.inconclusive_reason
    assert "run calibrate" in above.inconclusive_reason
    # strong dampers are no proof the rules are wrong: not a rules mismatch, measure again
    assert not above.rules_mismatch
    assert [x.action for x in above.actions] == ["repeat_measurement"]


def test_a_misfit_at_the_upper_end_is_no_proof_against_the_rules(rules):
    """χ² rejects the best hypothesis either way; only where its ε stands at the upper end
    of the rules' range (dampers stronger than any calibrated) is that not called a rules
    mismatch: measure again rather than recalibrate."""
    top = assess(_car(1.52, 1.52, 1.6, sigma=0.002), rules)       # ratio no one explains
    assert "the rules do not describe this car" in top.inconclusive_reason
    assert not top.rules_mismatch and [x.action for x in top.actions] == ["repeat_measurement"]
    inside = assess(_car(1.6, 1.2, 1.0, sigma=0.002), rules)       # bounce and pitch disagree
    assert "the rules do not describe this car" in inside.inconclusive_reason
    assert inside.rules_mismatch and [x.action for x in inside.actions] == ["calibrate_rules"]


def test_an_uncertain_choice_averages_eps_and_widens_sigma(rules):
    from damper_report.assessment.hypotheses import HypothesisResult, _averaged

    def hyp(name, eps, sigma, p):
        return HypothesisResult(name, "", (1,), (), eps, sigma, 1, (), (), None, p)

    assert rules.decision.min_probability == 0.9
    a, b = hyp("a", 0.6, 0.04, 0.7), hyp("b", 0.8, 0.05, 0.3)
    mean = 0.7 * 0.6 + 0.3 * 0.8                                   # 0.66
    variance = 0.7 * (0.04 ** 2 + (0.6 - mean) ** 2) + 0.3 * (0.05 ** 2 + (0.8 - mean) ** 2)
    eps, sigma, note = _averaged(a, [a, b], rules)
    assert (eps, sigma) == pytest.approx((mean, variance ** 0.5))
    assert note == ["ε and σ averaged over the plausible hypotheses (a 0.70, b 0.30)"]
    # a clear choice keeps its own ε and σ: a 5 % hypothesis pinned at the end of the range
    # with a σ that says nothing must not widen the interval (it did: ε = 0.59 ± 2.13)
    sure, edge = hyp("a", 0.55, 0.06, 0.95), hyp("b", 1.2, 4.68, 0.05)
    assert _averaged(sure, [sure, edge], rules) == (0.55, 0.06, [])
    # below the plausibility floor (1 − 0.9) a hypothesis does not enter the average
    c = hyp("c", 1.2, 4.68, 0.05)
    eps, sigma, _ = _averaged(hyp("a", 0.6, 0.04, 0.65), [hyp("a", 0.6, 0.04, 0.65),
                                                          hyp("b", 0.8, 0.05, 0.3), c], rules)
    mean = (0.65 * 0.6 + 0.3 * 0.8) / 0.95
    assert eps == pytest.approx(mean) and sigma < 0.2


def test_paule_mandel_scatter_by_hand():
    import numpy as np

    from damper_report.calibrate.scatter import extra_scatter

    residual = np.array([0.03, -0.02, 0.04, -0.05, 0.01, 0.02])
    sigma = np.full(6, 0.01)
    # equal σ: Σ r²/(σ² + s²) = n − p gives s² = Σ r²/(n − p) − σ²; plus the curve's error
    s2 = np.sum(residual ** 2) / 4 - 0.01 ** 2
    curve = 2 / 6 * (0.01 ** 2 + s2)
    assert extra_scatter(residual, sigma, 2) == pytest.approx(np.sqrt(s2 + curve), rel=1e-6)
    # residuals the σ alone explain: no scatter beyond them, only the curve's error
    small = residual / 10
    assert extra_scatter(small, sigma, 2) == pytest.approx(np.sqrt(2 / 6 * 0.01 ** 2))


def test_a_probability_is_printed_rounded_down():
    from damper_report.assessment.hypotheses import shown_probability

    assert shown_probability(0.897933) == 0.89     # below min_probability 0.9: never "0.90"
    assert shown_probability(0.9) == 0.9 and shown_probability(0.29) == 0.29
    assert shown_probability(1.0) == 1.0 and shown_probability(0.004) == 0.0


def test_a_parameter_not_measured_is_not_said_to_lack_its_sigma():
    rules = load_rules("sample-vehicle")
    observed = {"bounce": ModalValues(1.52, 0.037, None), "pitch": ModalValues(2.22, 0.036, None)}
    a = assess(observed, rules)
    assert a.state == "inconclusive"
    assert "bounce.frequency" in a.inconclusive_reason and "measured without the standard " \
        "uncertainty" in a.inconclusive_reason
    assert "ratio" not in a.inconclusive_reason.partition(" measured without")[0]


def test_an_averaged_interval_too_wide_does_not_say_under_one_hypothesis():
    rules = load_rules("sample-vehicle")
    a = assess({"bounce": ModalValues(1.52, 0.037, None, 0.005, 0.004),
                "pitch": ModalValues(2.22, 0.035, None, 0.01, 0.005)}, rules)
    assert a.state == "inconclusive"
    assert "(averaged over the plausible hypotheses): the interval is wider" in \
        a.inconclusive_reason
    assert any(w.startswith("ε and σ averaged over the plausible hypotheses") for w in a.warnings)
