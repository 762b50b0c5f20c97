

def test_a_car_without_verdict_is_noted_with_its_reason_not_its_warnings():
    from types import SimpleNamespace

    from damper_report.report.fleet_words import rank_warnings
    from damper_report.report.template import load_template

    t = load_template()
    none = SimpleNamespace(epsilon=None, reason="no rule set was made for vehicle 'XYZ-9'",
                           warnings=("zeta1: ε from bounce.frequency = 1.56 Hz is 1.45, "
                                     "outside [0, 1]",))
    assert rank_warnings(none, t) == "no rule set was made for vehicle 'XYZ-9'"
    verdict = SimpleNamespace(epsilon=0.8, reason=None, warnings=("a", "a", "b"))
    assert rank_warnings(verdict, t) == "a; b"
