"""Validation against EMA: the seed paper's Table 3."""

import pytest

from damper_report.assessment.ruleset import load_rules
from damper_report.assessment.validation import validate_against_ema
from damper_report.errors import InputError


def test_table_3():
    rows = validate_against_ema(load_rules(), {"bounce": 1.47, "pitch": 2.10})
    assert [r.mode for r in rows] == ["bounce", "pitch"]
    assert [round(r.oma_hz, 2) for r in rows] == [1.46, 2.09]
    # The paper prints 0.04 % for pitch; 18.326 / 8.761 = 2.0918 Hz against 2.10 Hz is 0.39 %.
    assert [round(r.error_pct, 2) for r in rows] == [0.91, 0.39]
    assert rows[0].oma_hz == pytest.approx(13.950 / 9.577)


def test_other_hypothesis_and_unknown_mode():
    rules = load_rules()
    (row,) = validate_against_ema(rules, {"bounce": 1.47}, hypothesis="zeta2")
    assert row.oma_hz == pytest.approx(19.567 / 13.161)
    with pytest.raises(InputError, match="no frequency model for mode 'roll'"):
        validate_against_ema(rules, {"roll": 0.80})
