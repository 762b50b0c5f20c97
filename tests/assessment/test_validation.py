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


def test_a_mode_without_a_model_is_left_out_only_when_asked(tmp_path):
    path = tmp_path / "r.yaml"
    path.write_text("extends: default.yaml\nhypotheses:\n  zeta1:\n    description: all four\n"
                    "    dampers: [1, 2, 3, 4]\n    models:\n"
                    "      - {mode: bounce, parameter: frequency, form: linear, a: 9.577, b: -13.95}\n"
                    "      - {mode: bounce, parameter: damping, form: exponential, a: 0.084, b: 0.733}\n")
    rules = load_rules(path)
    ema = {"bounce": 1.47, "pitch": 2.10}
    with pytest.raises(InputError, match="no frequency model for mode 'pitch'"):
        validate_against_ema(rules, ema)
    rows = validate_against_ema(rules, ema, only_modelled=True)
    assert [r.mode for r in rows] == ["bounce"] and round(rows[0].oma_hz, 2) == 1.46
