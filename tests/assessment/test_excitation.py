"""Geometric filter factors against hand-computed zeros and the domain note's numbers."""

import numpy as np
import pytest

from damper_report.assessment.excitation import filter_factor
from damper_report.errors import InputError

L, A = 8.25, 1.25  # ET420 end car: half bogie distance, half wheelbase (m)


def test_bogie_distance_term_at_the_modes_at_80_kmh():
    # a = 0 leaves only the bogie-distance term; railway-domain §2.2: bounce 0.96 (1.47 Hz) to
    # 0.88 (1.561 Hz), pitch 0.98 (2.10 Hz) to 0.86 (2.249 Hz)
    assert filter_factor("in_phase", 1.47, 80, L, 0.0) == pytest.approx(0.96, abs=0.005)
    assert filter_factor("in_phase", 1.561, 80, L, 0.0) == pytest.approx(0.88, abs=0.005)
    assert filter_factor("out_of_phase", 2.10, 80, L, 0.0) == pytest.approx(0.98, abs=0.005)
    assert filter_factor("out_of_phase", 2.249, 80, L, 0.0) == pytest.approx(0.86, abs=0.005)


def test_wheelbase_term_multiplies():
    v = 80 / 3.6
    wheelbase = abs(np.cos(np.pi * 1.5 * 2 * A / v))
    assert filter_factor("in_phase", 1.5, 80, L, A) == pytest.approx(
        filter_factor("in_phase", 1.5, 80, L, 0.0) * wheelbase, rel=1e-12
    )


def test_known_values_where_the_phase_is_simple():
    # f·2l/V = 1/3: cos = 0.5, sin = √3/2; with a = l/4 the wheelbase phase is π/12
    v_kmh, f = 3.6 * 3 * 2 * L * 1.0, 1.0
    wb = np.cos(np.pi / 12)
    assert filter_factor("in_phase", f, v_kmh, L, L / 4) == pytest.approx(0.5 * wb, rel=1e-12)
    assert filter_factor("out_of_phase", f, v_kmh, L, L / 4) == pytest.approx(
        np.sqrt(3) / 2 * wb, rel=1e-12
    )


@pytest.mark.parametrize(("shape", "f_hz"), [("in_phase", 0.673), ("in_phase", 2.020),
                                            ("out_of_phase", 1.347)])
def test_zeros_at_80_kmh(shape, f_hz):
    assert filter_factor(shape, f_hz, 80, L, A) < 0.005
    assert filter_factor(shape, f_hz + 0.15, 80, L, A) > 0.1


def test_critical_speeds():
    # bounce 1.47–1.56 Hz vanishes at 58–62 km/h, pitch 2.10–2.25 Hz at 62–67 km/h
    assert filter_factor("in_phase", 1.47, 58.2, L, A) < 0.005
    assert filter_factor("in_phase", 1.56, 61.8, L, A) < 0.005
    assert filter_factor("out_of_phase", 2.10, 62.4, L, A) < 0.005
    assert filter_factor("out_of_phase", 2.25, 66.8, L, A) < 0.005
    # 60 km/h, nominal bounce 1.56 Hz: bogie-distance term 0.14 (domain note)
    assert filter_factor("in_phase", 1.56, 60, L, 0.0) == pytest.approx(0.14, abs=0.005)
    assert filter_factor("in_phase", 1.5, 60, L, A) < 0.3


def test_bad_speed_and_shape_are_input_errors():
    with pytest.raises(InputError, match="speed"):
        filter_factor("in_phase", 1.5, 0.0, L, A)
    with pytest.raises(InputError, match="in_phase"):
        filter_factor("bounce", 1.5, 80, L, A)
