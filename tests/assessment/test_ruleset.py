"""Rule files: the packaged defaults, settings conversion, extends, and error messages that name
file, line and key path."""

from pathlib import Path

import pytest
import yaml

from damper_report.assessment.ruleset import (
    check_rules,
    effective_yaml,
    load_rules,
    packaged_rules_dir,
)
from damper_report.errors import InputError, RuleError
from damper_report.yamlfile import load_yaml, load_yaml_extending

RULES = packaged_rules_dir()


@pytest.fixture(scope="module")
def default():
    return load_rules()


def _write(folder: Path, name: str, text: str) -> Path:
    path = folder / name
    path.write_text(text, encoding="utf-8")
    return path


def test_default_rules(default):
    assert default.name == "default" and default.source == str(RULES / "default.yaml")
    assert list(default.hypotheses) == ["zeta1", "zeta2", "zeta3"]
    assert default.hypotheses["zeta2"].dampers == (1, 2)
    assert default.hypotheses["zeta3"].description == "the two trailing dampers δ3, δ4"
    m = default.hypotheses["zeta3"].models[2]
    assert (m.mode, m.parameter, m.form, m.a, m.b) == ("pitch", "frequency", "linear", 25.4316, -54.825)
    assert default.decision.k == 2 and round(default.decision.confidence * 100, 2) == 95.45
    assert (default.excitation.bogie_half_distance_m, default.excitation.refuse_below) == (8.25, 0.3)
    assert default.comfort.cc_scale[0].upper == 0.20
    assert [a.action for a in default.actions][:5] == [
        "repeat_measurement", "calibrate_rules", "keep_in_service", "plan_inspection",
        "replace_dampers"]


def test_oma_settings_convert_units_and_names(default):
    s = default.oma_settings(["carbody_lead", "bogie_lead", "axlebox_lead", "carbody_trail"])
    assert (s.freq_tol, s.damping_tol, s.mac_min, s.max_damping_ratio) == (0.01, 0.05, 0.98, 0.20)
    assert [(t.name, t.low_hz, t.high_hz, t.shape) for t in s.targets] == [
        ("bounce", 1.3, 1.8, "in_phase"), ("pitch", 1.9, 2.5, "out_of_phase")]
    assert s.shape_channels == (0, 3) and s.references is None
    assert (s.band_hz, s.irf_method, s.order_min, s.order_max) == ((0.5, 3.0), "next", 4, 40)
    assert default.oma_settings(["carbody_lead", "bogie_lead"]).shape_channels is None


def test_references_by_name(tmp_path):
    rules = load_rules(_write(tmp_path, "r.yaml", "extends: default.yaml\n"
                              "identification: {irf: {references: [bogie_lead]}}\n"))
    assert rules.oma_settings(["carbody_lead", "bogie_lead"]).references == (1,)
    assert rules.identification.irf.length_s == 4  # merged, not replaced
    with pytest.raises(InputError, match="channel 'bogie_lead' is not in the recording"):
        rules.oma_settings(["carbody_lead"])


@pytest.mark.parametrize("parent", ["sample-vehicle", "sample-vehicle.yaml"])
def test_extends_names_a_packaged_rule_set_as_rules_does(tmp_path, parent):
    rules = load_rules(_write(tmp_path, "r.yaml", f"extends: {parent}\nname: child\n"))
    assert rules.name == "child"
    assert rules.vehicles == load_rules("sample-vehicle").vehicles


def test_extends_without_yaml_takes_the_file_beside_first(tmp_path):
    _write(tmp_path, "sample-vehicle.yaml", "extends: default\nname: beside\n")
    assert load_rules(_write(tmp_path, "r.yaml", "extends: sample-vehicle\n")).name == "beside"


def test_load_settings(default):
    s = default.load_settings()
    assert [(c.name, c.column, c.role, c.required) for c in s.channels] == [
        ("carbody_lead", "carbody_lead", "carbody", True),
        ("carbody_trail", "carbody_trail", "carbody", False),
        ("bogie_lead", "bogie_lead", "bogie", True),
        ("axlebox_lead", "axlebox_lead", "axlebox", True),
        ("speed", "speed", "speed", False),
        ("distance", "distance", "distance", False)]
    assert (s.time_column, s.max_gap_s, s.min_duration_s, s.band_hz) == ("time", 0.1, 120, (0.5, 3.0))


def test_example_tuned_changes_exactly_what_it_says(default):
    tuned = load_rules(RULES / "example-tuned.yaml")
    a = default.model_dump(by_alias=True)
    b = tuned.model_dump(by_alias=True)
    assert {k for k in a if a[k] != b[k]} == {"name", "description", "hypotheses", "decision",
                                              "thresholds"}
    assert {k for k in a["decision"] if a["decision"][k] != b["decision"][k]} == {"k"}
    assert (tuned.thresholds.inspect, tuned.thresholds.replace) == (0.85, 0.6)
    assert round(tuned.decision.confidence, 4) == 0.9973
    za, zb = a["hypotheses"]["zeta1"]["models"], b["hypotheses"]["zeta1"]["models"]
    assert [i for i in range(4) if za[i] != zb[i]] == [0]
    assert (zb[0]["a"], zb[0]["b"]) == (9.80, -14.30)
    assert a["hypotheses"]["zeta2"] == b["hypotheses"]["zeta2"]
    assert tuned.sha256 != default.sha256


def test_sha256_and_effective_yaml_round_trip(default, tmp_path):
    assert default.sha256 == load_rules().sha256 and len(default.sha256) == 64
    tuned = load_rules(RULES / "example-tuned.yaml")
    text = effective_yaml(tuned)
    assert "extends" not in yaml.safe_load(text)
    again = load_rules(_write(tmp_path, "shown.yaml", text))
    assert again.sha256 == tuned.sha256


def test_lines_of_keys_and_list_items(tmp_path):
    path = _write(tmp_path, "a.yaml", "a:\n  b: 1\n  c:\n    - x\n    - {d: 2}\n")
    data, lines = load_yaml(path)
    assert data == {"a": {"b": 1, "c": ["x", {"d": 2}]}}
    assert lines.where(("a", "b"))[1] == 2 and lines.where(("a", "c", 1, "d"))[1] == 5
    assert lines.where(("a", "zzz")) == lines.where(("a",)) == (str(path), 1)


def test_merge_dicts_recursively_lists_replace(tmp_path):
    _write(tmp_path, "base.yaml", "a: {x: 1, y: [1, 2]}\nb: 2\n")
    child = _write(tmp_path, "child.yaml", "extends: base.yaml\na:\n  y: [3]\n  z: 4\n")
    data, lines = load_yaml_extending(child)
    assert data == {"a": {"x": 1, "y": [3], "z": 4}, "b": 2}
    assert lines.where(("a", "x")) == (str(tmp_path / "base.yaml"), 1)
    assert lines.where(("a", "y", 0)) == (str(child), 3)


def _problems(tmp_path, text, name="bad.yaml"):
    return check_rules(_write(tmp_path, name, text))


def test_bad_number_names_file_line_and_key(tmp_path):
    text = RULES.joinpath("default.yaml").read_text(encoding="utf-8").replace("b: 1.056}", "b: l.056}")
    (problem,) = _problems(tmp_path, text)
    line = next(i for i, s in enumerate(text.splitlines(), 1) if "l.056" in s)
    assert problem == f"{tmp_path / 'bad.yaml'}:{line} hypotheses.zeta2.models[1].b: expected a number, got 'l.056'"


def test_check_lists_every_problem_and_the_error_is_the_first_on_one_line(tmp_path):
    path = _write(tmp_path, "bad.yaml", "extends: default.yaml\ndecision:\n  kk: 3\n  tie: last\n"
                  "actions:\n  - when: epsilom < 0.5\n    action: x\n    severity: ok\n    message: hi\n")
    problems = check_rules(path)
    assert problems == [
        f"{path}:3 decision.kk: unknown key 'kk'; did you mean 'k'?",
        f"{path}:4 decision.tie: expected 'first' or 'inconclusive', got 'last'",
        f"{path}:6 actions[0].when: unknown name 'epsilom' in 'epsilom < 0.5'; known: "
        + problems[2].split("; known: ")[1],
    ]
    with pytest.raises(RuleError) as info:
        load_rules(path)
    assert str(info.value) == (f"{path}:3 decision.kk: unknown key 'kk'; did you mean 'k'? (and "
                               "2 more problems; `damper-report rules check` lists them all)")


def test_bad_when_syntax_names_the_line_of_when(tmp_path):
    (problem,) = _problems(tmp_path, "extends: default.yaml\nactions:\n  - action: x\n    severity: ok\n"
                           "    message: hi\n    when: epsilon <\n")
    assert problem.startswith(f"{tmp_path / 'bad.yaml'}:6 actions[0].when: syntax error in 'epsilon <'")


def test_unknown_mode_and_channel(tmp_path):
    problems = _problems(tmp_path, "extends: default.yaml\nidentification:\n  shape_channels: "
                         "[carbody_lead, carbody_tail]\nactions:\n  - {when: roll.frequency > 1, "
                         "action: x, severity: ok, message: hi}\n")
    assert problems == [
        f"{tmp_path / 'bad.yaml'}:3 identification.shape_channels[1]: unknown channel 'carbody_tail'; "
        "expected one of carbody_lead, carbody_trail, bogie_lead, axlebox_lead",
        f"{tmp_path / 'bad.yaml'}:5 actions[0].when: unknown mode 'roll' in 'roll.frequency > 1'; "
        "expected one of bounce, pitch",
    ]


def test_model_needs_its_coefficients(tmp_path):
    (problem,) = _problems(tmp_path, "extends: default.yaml\nhypotheses:\n  zeta1:\n    models:\n"
                           "      - {mode: bounce, parameter: frequency, form: polynomial, a: 1}\n")
    assert problem == (f"{tmp_path / 'bad.yaml'}:5 hypotheses.zeta1.models[0]: a polynomial model "
                       "needs 'coefficients' (at least two, rising powers)")


def test_problem_in_a_parent_names_the_parent(tmp_path):
    _write(tmp_path, "parent.yaml", RULES.joinpath("default.yaml").read_text(encoding="utf-8")
           .replace("min_stable_poles: 4", "min_stable_poles: four"))
    (problem,) = _problems(tmp_path, "extends: parent.yaml\nname: child\n", "child.yaml")
    assert problem.startswith(f"{tmp_path / 'parent.yaml'}:")
    assert problem.endswith("identification.min_stable_poles: expected a whole number, got 'four'")


@pytest.mark.parametrize(
    "files, message",
    [
        ({"bad.yaml": "name: x\nextends: nothere.yaml\n"}, "bad.yaml:2 extends: cannot find 'nothere.yaml'"),
        ({"bad.yaml": "extends: b.yaml\n", "b.yaml": "extends: bad.yaml\n"},
         "b.yaml:1 extends: cycle of extends (bad.yaml → b.yaml → bad.yaml)"),
        ({"bad.yaml": "extends: 3\n"}, "bad.yaml:1 extends: expected a file name, got 3"),
        ({"bad.yaml": "name: [x\n"}, "bad.yaml:2 YAML syntax error"),
        ({"bad.yaml": "name: a\nname: b\n"}, "bad.yaml:2 name: duplicate key (first on line 1)"),
    ],
)
def test_broken_files(tmp_path, files, message):
    for name, text in files.items():
        _write(tmp_path, name, text)
    (problem,) = check_rules(tmp_path / "bad.yaml")
    assert message in problem and str(tmp_path) in problem
    with pytest.raises(RuleError, match="extends|YAML|duplicate"):
        load_rules(tmp_path / "bad.yaml")


def test_missing_file(tmp_path):
    with pytest.raises(RuleError, match="nope.yaml: file not found"):
        load_rules(tmp_path / "nope.yaml")


def test_missing_section_and_schema_version(tmp_path):
    problems = _problems(tmp_path, "schema: 2\nname: x\nchannels: {}\nhypotheses: {}\n")
    assert problems[0].endswith("schema: expected 1, got 2")
    assert any("identification: missing (required)" in p for p in problems)
    assert problems[-1].endswith(":4 hypotheses: expected at least 1 entries, got 0")


def test_unknown_keys_suggest_the_closest(tmp_path):
    problems = _problems(tmp_path, "extends: default.yaml\nhypotheseis: 1\ncomfort:\n  windw_s: 3\n"
                         "channels:\n  carbody_lead: {colum: x, role: carbody}\n")
    assert [p.split(" ", 1)[1] for p in problems] == [
        "hypotheseis: unknown key 'hypotheseis'; did you mean 'hypotheses'?",
        "comfort.windw_s: unknown key 'windw_s'; did you mean 'window_s'?",
        "channels.carbody_lead.colum: unknown key 'colum'; did you mean 'column'?",
    ]
    assert [p.split(" ", 1)[0] for p in problems] == [f"{tmp_path / 'bad.yaml'}:{n}" for n in (2, 4, 6)]


def test_validate_with_another_error_class(tmp_path):
    from pydantic import BaseModel, ConfigDict

    from damper_report.yamlfile import validate

    class Car(BaseModel):
        model_config = ConfigDict(extra="forbid")
        mass_kg: float

    path = _write(tmp_path, "car.yaml", "# vehicle\nmass_kg: heavy\n")
    data, lines = load_yaml(path, InputError)
    with pytest.raises(InputError, match=r"car.yaml:2 mass_kg: expected a number, got 'heavy'$"):
        validate(Car, data, path, lines, InputError)
    assert validate(Car, {"mass_kg": 3}, path, lines).mass_kg == 3.0


def test_thresholds_drive_the_actions(tmp_path):
    rules = load_rules(_write(tmp_path, "t.yaml", "extends: default.yaml\n"
                              "thresholds: {inspect: 0.75}\n"))
    from damper_report.assessment.hypotheses import ModalValues, assess

    # Table 4 modes give ε = 0.71 ± 0.09 (0.62–0.80): below 0.75 is "plan an inspection";
    # the car stays in service only when its whole interval clears the inspection threshold
    paper = {"bounce": ModalValues(1.53, 0.029), "pitch": ModalValues(2.18, 0.022)}
    assert [a.action for a in assess(paper, rules).actions] == ["plan_inspection"]
    relaxed = load_rules(_write(tmp_path, "u.yaml", "extends: default.yaml\n"
                                "thresholds: {inspect: 0.70}\n"))
    assert [a.action for a in assess(paper, relaxed).actions] == ["plan_inspection"]
    clear = load_rules(_write(tmp_path, "w.yaml", "extends: default.yaml\n"
                              "thresholds: {inspect: 0.62, replace: 0.5}\n"))
    a = assess(paper, clear)
    assert a.state == "not_worn" and [x.action for x in a.actions] == ["keep_in_service"]


def test_thresholds_must_be_ordered(tmp_path):
    path = _write(tmp_path, "v.yaml", "extends: default.yaml\nthresholds: {replace: 0.9}\n")
    with pytest.raises(RuleError, match=r"v.yaml:2 thresholds: replace \(0.9\) must be below"):
        load_rules(path)


def test_rules_by_name_and_an_unknown_name():
    assert load_rules("example-tuned").name == "example-tuned"
    with pytest.raises(RuleError, match=r"rule file 'nope' not found.*packaged: default, "
                                        r"example-tuned, sample-vehicle"):
        load_rules("nope")


def test_a_misspelt_response_channel_is_an_error(tmp_path):
    found = _problems(tmp_path, "extends: default.yaml\nidentification:\n  irf:\n"
                      "    responses: [carbody_laed, carbody_trail]\n")
    assert any(":4 identification.irf.responses[0]: unknown channel 'carbody_laed'" in p
               for p in found), found


def test_shape_channels_must_be_responses(tmp_path):
    found = _problems(tmp_path, "extends: default.yaml\nidentification:\n"
                      "  irf: {responses: [carbody_lead, bogie_lead]}\n")
    assert any("identification.shape_channels: ['carbody_lead', 'carbody_trail'] must be among"
               in p for p in found), found


def test_channel_order_does_not_change_the_shape_ratio(tmp_path):
    # responses listed trailing-first, bogie among them: the ratio is still lead / trail
    from damper_report.analysis import identify_recording
    from damper_report.assessment.hypotheses import observed_from_identification
    from damper_report.simulate.trip import simulate_trip, states_for
    from damper_report.simulate.vehiclefile import load_vehicle

    rec = simulate_trip(load_vehicle(None), states_for("zeta2", 0.2), minutes=5, seed=4)
    ratios = []
    for responses in ("[carbody_lead, carbody_trail]", "[bogie_lead, carbody_trail, carbody_lead]"):
        path = tmp_path / "r.yaml"
        path.write_text(f"extends: default.yaml\nidentification:\n  irf: {{responses: {responses}}}\n")
        ident = identify_recording(rec, load_rules(path))
        observed = observed_from_identification(ident, ident.settings.shape_channels)
        ratios.append(observed["bounce"].ratio)
    assert ratios[0] > 1.1 and ratios[1] == pytest.approx(ratios[0], rel=0.05)


@pytest.mark.parametrize("comfort, message", [
    ("{window_s: 0}", "window_s (0.0) must be > 0"),
    ("{cc_scale: [{upper: 0.2, label: a}, {upper: 0.1, label: b}, {upper: null, label: c}]}",
     "cc_scale: grades must rise"),
    ("{nmv_scale: [{upper: 1.5, label: a}]}", "nmv_scale: grades must rise"),
])
def test_comfort_settings_analyse_would_refuse_are_caught_on_load(tmp_path, comfort, message):
    found = _problems(tmp_path, f"extends: default.yaml\ncomfort: {comfort}\n")
    assert any(":2 comfort:" in p and message in p for p in found), found


def test_a_rule_file_asks_for_every_derived_setting(tmp_path):
    rules = load_rules(_write(tmp_path, "r.yaml", (
        "extends: default.yaml\nidentification:\n  band_hz: [0.5, 12]\n"
        "  irf: {length_s: null, cycles: 6, estimate_cycles: 0}\n  orders: {max: null}\n"
        "  sub_band_ratio: 3\n  join_columns: false\n  partner_search: true\n")))
    s = rules.oma_settings(["carbody_lead", "carbody_trail"])
    assert (s.irf_length_s, s.irf_cycles, s.estimate_cycles, s.order_max) == (None, 6, 0, None)
    assert (s.sub_band_ratio, s.sub_bands, s.join_columns, s.partner_search) == (3, None, False, True)
    default = load_rules().oma_settings(["carbody_lead", "carbody_trail"])
    assert (default.irf_length_s, default.order_max, default.join_columns) == (4.0, 40, None)


def test_sub_bands_of_a_rule_file(tmp_path):
    rules = load_rules(_write(tmp_path, "r.yaml", (
        "extends: default.yaml\nidentification:\n  band_hz: [0.5, 4]\n  sub_bands:\n"
        "    - {band_hz: [0.5, 1.6], core_hz: [0.5, 1.2]}\n"
        "    - {band_hz: [0.9, 4], core_hz: [1.2, 4], irf_length_s: 3, order_max: 30}\n")))
    first, second = rules.oma_settings(["carbody_lead"]).sub_bands
    assert (first.band_hz, first.core_hz, first.irf_length_s) == ((0.5, 1.6), (0.5, 1.2), None)
    assert (second.irf_length_s, second.order_max, second.estimate_length_s) == (3, 30, None)


@pytest.mark.parametrize("sub, message", [
    ("{band_hz: [0.5, 1.6], core_hz: [0.4, 1.2]}", "core_hz [0.4, 1.2] must lie inside band_hz"),
    ("{band_hz: [0.5, 3.6], core_hz: [0.5, 3.0]}",
     "sub_bands[0].band_hz: [0.5, 3.6] Hz must lie inside identification.band_hz [0.5, 3.0]"),
    ("{band_hz: [0.5, 3.0], core_hz: [0.5, 3.0], order_max: 3}",
     "sub_bands[0].order_max: 3 is below identification.orders.min 4"),
    ("{band_hz: [0.5, 3.0], core_hz: [0.5, 2.0]}",
     "sub_bands: the cores [[0.5, 2.0]] Hz must tile identification.band_hz [0.5, 3.0]"),
])
def test_a_sub_band_outside_its_place_names_its_key(tmp_path, sub, message):
    (problem,) = _problems(tmp_path, "extends: default.yaml\nidentification:\n  sub_bands:\n"
                           f"    - {sub}\n")
    assert "identification" in problem and message in problem


def test_sub_bands_may_not_be_an_empty_list(tmp_path):
    (problem,) = _problems(tmp_path, "extends: default.yaml\nidentification:\n  sub_bands: []\n")
    assert "identification.sub_bands: expected at least 1" in problem


MODEL = "extends: default.yaml\nhypotheses:\n  zeta1:\n    models:\n      - {{mode: bounce, " \
        "parameter: frequency, {model}}}\n"


@pytest.mark.parametrize("model, key, message", [
    ("form: linear, a: .nan, b: 1", "models[0].a", "expected a finite number, got nan"),
    ("form: linear, a: 1, b: -.inf", "models[0].b", "expected a finite number, got -inf"),
    ("form: polynomial, coefficients: [1, .inf]", "models[0].coefficients[1]",
     "expected a finite number, got inf"),
    ("form: linear, a: 1, b: 2, scatter: .inf", "models[0].scatter",
     "expected a finite number, got inf"),
    (f"form: polynomial, coefficients: [{', '.join(['1'] * 50_000)}]", "models[0].coefficients",
     "expected at most 20 entries, got 50000"),
])
def test_models_need_finite_coefficients_and_at_most_20(tmp_path, model, key, message):
    (problem,) = _problems(tmp_path, MODEL.format(model=model))
    assert problem == f"{tmp_path / 'bad.yaml'}:5 hypotheses.zeta1.{key}: {message}"


@pytest.mark.parametrize("text, key", [
    ("decision: {k: .inf}\n", "decision.k"),
    ("thresholds: {inspect: .nan}\n", "thresholds.inspect"),
    ("recording: {max_gap_s: .inf}\n", "recording.max_gap_s"),
    ("comfort: {window_s: .nan}\n", "comfort.window_s"),
])
def test_every_number_of_a_rule_file_is_finite(tmp_path, text, key):
    (problem,) = _problems(tmp_path, "extends: default.yaml\n" + text)
    assert f" {key}: expected a finite number, got " in problem


@pytest.mark.parametrize("text, key, message", [
    ('name: !!binary "AAAA"\n', "name", r"expected text, got b'\x00\x00\x00'"),
    ('description: "a\\x01b"\n', "description", "control characters"),
    ('vehicle: "MAN\\rA"\n', "vehicle", "U+000D"),
    ('vehicles: ["ok", !!binary "AAAA"]\n', "vehicles[1]", "expected text, got b"),
    ('hypotheses: {zeta1: {description: "x\\x1b[31m"}}\n', "hypotheses.zeta1.description",
     "U+001B"),
    ('channels: {carbody_lead: {column: "a\\x00"}}\n', "channels.carbody_lead.column", "U+0000"),
    ('actions: [{when: "hypothesis == \'z\\x07\'", action: x, severity: ok, message: hi}]\n',
     "actions[0].when", "U+0007"),
    ('actions: [{when: inconclusive, action: x, severity: ok, message: "hi\\x0c"}]\n',
     "actions[0].message", "U+000C"),
    ("comfort: {cc_scale: [{upper: null, label: !!binary AAAA}]}\n", "comfort.cc_scale[0].label",
     "expected text"),
])
def test_text_is_text_without_control_characters(tmp_path, text, key, message):
    (problem,) = _problems(tmp_path, "extends: default.yaml\n" + text)
    assert f"bad.yaml:2 {key}: " in problem and message in problem, problem


def test_tab_and_newline_are_text(tmp_path):
    rules = load_rules(_write(tmp_path, "r.yaml", 'extends: default.yaml\n'
                              'description: "one\\ttwo\\nthree"\n'))
    assert rules.description == "one\ttwo\nthree"


@pytest.mark.parametrize("text, message", [
    ("channels: {carbody_trail: {column: carbody_lead, role: carbody}}\n",
     "channels.carbody_trail.column: column 'carbody_lead' is read by channel carbody_lead "
     "already; expected a distinct column for each channel"),
    ("channels: {bogie_lead: {column: 'Carbody_Lead [g]', role: bogie}}\n",
     "channels.bogie_lead.column: column 'Carbody_Lead [g]' is read by channel carbody_lead"),
    ("channels: {speed: {column: time, role: speed}}\n",
     "channels.speed.column: column 'time' is read by recording.time_column already"),
])
def test_two_channels_may_not_read_one_column(tmp_path, text, message):
    (problem,) = _problems(tmp_path, "extends: default.yaml\n" + text)
    assert problem.startswith(f"{tmp_path / 'bad.yaml'}:2 {message}"), problem
