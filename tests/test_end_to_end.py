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
