"""Vehicle files: the packaged default, the sample, extends, and line-numbered errors."""

from pathlib import Path

import pytest

from damper_report.errors import InputError
from damper_report.simulate.vehicle import eigen_modes, find_mode
from damper_report.simulate.vehiclefile import load_vehicle, packaged_vehicle, packaged_vehicles

SAMPLE = Path(__file__).parents[2] / "samples" / "vehicle.yaml"


def test_default_is_the_paper_car_and_the_sample():
    vehicle = load_vehicle(None)
    assert vehicle == load_vehicle(SAMPLE)
    assert vehicle.carbody.mass_kg == 24486.36          # paper Table A3
    assert vehicle.bogie.mass_kg == 6102.44
    assert vehicle.wheelset.mass_kg * 4 == pytest.approx(7083.52)
    assert vehicle.carbody.bending is None and vehicle.wheelset.contact is None
    assert (packaged_vehicles() / "paper_man.yaml").is_file()


def write(tmp_path, text):
    path = tmp_path / "car.yaml"
    path.write_text(text, encoding="utf-8")
    return path


def test_extends_overrides_only_what_it_gives(tmp_path):
    path = write(tmp_path, "extends: paper_man.yaml\nname: weak dampers\nsecondary:\n"
                           "  damper_damping_n_s_per_m: 5000.0\n")
    vehicle = load_vehicle(path)
    base = load_vehicle()
    assert vehicle.name == "weak dampers"
    assert vehicle.secondary.damper_damping_n_s_per_m == 5000.0
    assert vehicle.secondary.air_spring_stiffness_n_per_m == pytest.approx(532904.9)
    weak = find_mode(eigen_modes(vehicle, (1, 1, 1, 1)), "bounce").frequency_hz
    assert 1.47 < weak < find_mode(eigen_modes(base, (1, 1, 1, 1)), "bounce").frequency_hz


def test_options_from_the_file(tmp_path):
    path = write(tmp_path, "extends: paper_man.yaml\ncarbody:\n  bending: {frequency_hz: 10.0, "
                           "damping_ratio: 0.02}\nwheelset:\n  contact: {stiffness_n_per_m: 2.0e8,"
                           " damping_n_s_per_m: 2.0e5}\n")
    vehicle = load_vehicle(path)
    assert vehicle.carbody.bending.frequency_hz == 10.0
    assert vehicle.wheelset.contact.stiffness_n_per_m == 2.0e8
    assert vehicle.carbody.mass_kg == 24486.36


@pytest.mark.parametrize("text, expected", [
    ("extends: paper_man.yaml\nprimary:\n  stiffness_n_per_m: 13 kN/mm\n",
     r"car\.yaml:3 primary\.stiffness_n_per_m: expected a number, got '13 kN/mm'"),
    ("extends: paper_man.yaml\ncarbody:\n  mass_kg: 24486.36\n  pitch_inertia_kg_m2: -1\n",
     r"car\.yaml:4 carbody\.pitch_inertia_kg_m2: expected a pitch inertia from 1 to 1e\+08 kg·m², "
     r"got -1$"),
    ("extends: paper_man.yaml\nprimary:\n  stiffness_n_per_m: 1.0e300\n",
     r"car\.yaml:3 primary\.stiffness_n_per_m: expected a stiffness from 100 to 1e\+10 N/m, "
     r"got 1e\+300$"),
    ("extends: paper_man.yaml\nwheelset:\n  mass_kg: 1.0e-3\n",
     r"car\.yaml:3 wheelset\.mass_kg: expected a mass from 10 to 1e\+06 kg, got 0\.001$"),
    ("extends: paper_man.yaml\nsecondary:\n  air_spring_damping_n_s_per_m: -1\n",
     r"car\.yaml:3 secondary\.air_spring_damping_n_s_per_m: expected a damping from 0 to 1e\+08"),
    ("extends: paper_man.yaml\nsecondary:\n  damper_damping_n_s_per_m: 0\n",
     r"car\.yaml:3 secondary\.damper_damping_n_s_per_m: expected a damper coefficient from 1 to"),
    ("extends: paper_man.yaml\nbogie:\n  half_wheelbase_m: 1000\n",
     r"car\.yaml:3 bogie\.half_wheelbase_m: expected a length from 0\.1 to 100 m, got 1000$"),
    ("extends: paper_man.yaml\ncarbody:\n  bending: {frequency_hz: 1.0e9, damping_ratio: 0.02}\n",
     r"car\.yaml:3 carbody\.bending\.frequency_hz: expected a frequency from 0\.1 to 1000 Hz"),
    ("extends: paper_man.yaml\nhalf_bogie_distance_m: 20\n",
     r"car\.yaml:2 half_bogie_distance_m: expected at most half the car body's length_m "
     r"\(11\.65 m\), got 20$"),
    ("extends: paper_man.yaml\nsecondary:\n  air_spring_stiffnes_n_per_m: 5.0e5\n",
     r"car\.yaml:3 secondary\.air_spring_stiffnes_n_per_m"),
    ("name: half a car\nhalf_bogie_distance_m: 8.25\n",
     r"car\.yaml:1 carbody: missing"),
    ("extends: paper_man.yaml\ncarbody: [1, 2]\n",
     r"car\.yaml:2 carbody: expected a mapping"),
    ("name: x\n  bad: indentation\n", r"car\.yaml:2 YAML syntax error"),
    ("extends: paper_man.yaml\nhalf_bogie_distance_m: .inf\n",
     r"car\.yaml:2 half_bogie_distance_m: expected a finite number, got inf"),
    ("extends: paper_man.yaml\ncarbody:\n  mass_kg: .nan\n",
     r"car\.yaml:3 carbody\.mass_kg: expected a finite number"),
    ('extends: paper_man.yaml\nname: "bell\\x07"\n',
     r"car\.yaml:2 name: expected text without control characters"),
    ('extends: paper_man.yaml\nname: !!binary "AAAA"\n', r"car\.yaml:2 name: expected text"),
])
def test_bad_file_gives_a_line_numbered_error(tmp_path, text, expected):
    with pytest.raises(InputError, match=expected):
        load_vehicle(write(tmp_path, text))


def test_missing_file(tmp_path):
    with pytest.raises(InputError, match="nothere.yaml: file not found"):
        load_vehicle(tmp_path / "nothere.yaml")


# railway-domain note §1.4-1.5: preset → (ε, f_b Hz, ζ_b %, f_p Hz, ζ_p %)
PRESETS = {
    "monotone": [(1.0, 1.5057, 3.450, 2.1791, 3.630), (0.5, 1.4812, 2.266, 2.1301, 2.931)],
    "paper_fit": [(1.0, 1.550, 3.21, 2.212, 2.33), (0.1, 1.4725, 1.26, 2.1064, 1.62)],
}


@pytest.mark.parametrize("name", PRESETS)
def test_packaged_presets_reproduce_the_note(name):
    vehicle = load_vehicle(packaged_vehicle(name))
    for eps, fb, zb, fp, zp in PRESETS[name]:
        modes = eigen_modes(vehicle, (eps,) * 4)
        bounce, pitch = find_mode(modes, "bounce"), find_mode(modes, "pitch")
        assert bounce.frequency_hz == pytest.approx(fb, rel=1e-3)
        assert pitch.frequency_hz == pytest.approx(fp, rel=1e-3)
        assert 100 * bounce.damping_ratio == pytest.approx(zb, abs=0.01)
        assert 100 * pitch.damping_ratio == pytest.approx(zp, abs=0.01)
    modes = eigen_modes(vehicle, (0, 0, 0, 0))
    assert find_mode(modes, "bounce").frequency_hz == pytest.approx(1.47, rel=1e-3)
    assert find_mode(modes, "pitch").frequency_hz == pytest.approx(2.10, rel=1e-3)


def test_unknown_preset_names_the_known_ones():
    with pytest.raises(InputError, match="monotone, paper_fit, paper_man"):
        packaged_vehicle("paper")
