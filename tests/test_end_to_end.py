"""The loop closed: trips simulated at known damper states with seeds the calibration did not
use, analysed with the shipped sample-vehicle.yaml (calibrated on seeds 1-3)."""

import pytest

from damper_report.analysis import analyse
from damper_report.assessment.hypotheses import assess, observed_from_identification
from damper_report.assessment.ruleset import load_rules
from damper_report.calibrate import hypothesis_states
from damper_report.simulate.trip import simulate_trip
from damper_report.simulate.vehiclefile import load_vehicle

MIRROR = {"zeta2": "zeta3", "zeta3": "zeta2"}


@pytest.fixture(scope="module")
def rules():
    return load_rules("sample-vehicle")


def _trip(rules, hypothesis, eps, seed):
    recording = simulate_trip(load_vehicle(), hypothesis_states(rules, hypothesis, eps),
                              minutes=10, seed=seed)
    return analyse(recording, rules)


@pytest.mark.parametrize("eps, seed", [(0.3, 201), (0.7, 202)])
def test_all_four_dampers_worn(rules, eps, seed):
    a = _trip(rules, "zeta1", eps, seed).assessment
    assert a.selected == "zeta1"
    assert a.epsilon == pytest.approx(eps, abs=0.1)
    # the calibration's ratio expectations (≈ 1 under all four) hold on an all-four trip
    checks = a.hypothesis("zeta1").checks
    assert {(c.mode, c.parameter) for c in checks} == {("bounce", "ratio"), ("pitch", "ratio")}
    assert all(c.status == "held" for c in checks)


@pytest.mark.parametrize("truth, eps, seed", [("zeta2", 0.3, 203), ("zeta3", 0.3, 204)])
def test_leading_and_trailing_told_apart_by_the_amplitude_ratio(rules, truth, eps, seed):
    result = _trip(rules, truth, eps, seed)
    ident = result.identification
    observed = observed_from_identification(ident, ident.settings.shape_channels)
    by_name = {h.name: h for h in result.assessment.hypotheses}
    freq = {h: [e.epsilon for e in by_name[h].estimates if e.parameter == "frequency"]
            for h in MIRROR}
    # frequency alone ties: the mirror-symmetric car has the same eigenvalues either way
    assert freq["zeta2"] == pytest.approx(freq["zeta3"], abs=0.05)
    # the leading/trailing amplitude ratio breaks the tie
    assert by_name[truth].std < by_name[MIRROR[truth]].std
    only_pair = rules.model_copy(update={"hypotheses": {h: rules.hypotheses[h] for h in MIRROR}})
    chosen = assess(observed, only_pair)
    assert chosen.selected == truth
    assert chosen.epsilon == pytest.approx(eps, abs=0.1)


CLEAR_PAIRS = [(h, eps, seed) for h in MIRROR for eps in (0.2, 0.4, 0.6) for seed in (211, 212)]


@pytest.fixture(scope="module")
def clear_pair_trips(rules):
    """Two-damper trips at ε ≤ 0.6 (ratio ≥ 1.09 or ≤ 0.94, far from the ≈ 1 of all four)."""
    return [(h, eps, _trip(rules, h, eps, seed).assessment) for h, eps, seed in CLEAR_PAIRS]


def test_two_worn_dampers_are_not_taken_for_four(clear_pair_trips):
    # Without the expectations ζ1 won 14 of 16 ζ2 and 11 of 16 ζ3 trips (benchmarks/README.md):
    # its two frequency estimates agree at a wrong ε. The ratio expectation refuses it.
    hits = [(h, eps, a) for h, eps, a in clear_pair_trips if a.selected == h]
    assert len(hits) >= len(clear_pair_trips) - 1, [(h, eps, a.selected) for h, eps, a in clear_pair_trips]
    refused = [a for h, eps, a in clear_pair_trips if a.hypothesis("zeta1").refused]
    assert len(refused) >= len(clear_pair_trips) - 1
    assert any(w.startswith("zeta1 refused: bounce.ratio") for w in refused[0].warnings)
    errors = [abs(a.epsilon - eps) for h, eps, a in hits]
    assert max(errors) <= 0.15 and sum(errors) / len(errors) <= 0.06
