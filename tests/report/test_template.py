"""Templates: shipped ones validate completely, a user file may extend one, and every broken
file gives one line naming the file, line and key."""

from __future__ import annotations

import io
import time

import pytest
import yaml
from PIL import Image
from pypdf import PdfReader

from damper_report.errors import InputError
from damper_report.report import write_trip_reports
from damper_report.report.template import MAX_NESTING, TEMPLATES_DIR, Template, load_template


def _png() -> bytes:
    """A small PNG image (a logo)."""
    buffer = io.BytesIO()
    Image.new("RGB", (100, 50), "#1f3b5c").save(buffer, format="PNG")
    return buffer.getvalue()


def test_shipped_templates_are_complete_without_extends():
    for name in ("default", "es"):
        data = yaml.safe_load((TEMPLATES_DIR / f"{name}.yaml").read_text(encoding="utf-8"))
        assert "extends" not in data
        assert isinstance(load_template(name), Template)


def test_spanish_translates_every_text():
    en, es = load_template("default"), load_template("es")
    names = {"codes", "severity", "sheets", "verdict_line", "param_frequency", "param_damping",
             "word_no"}  # the same word in both languages
    same = [k for k, v in en.texts.model_dump().items() if k not in names and es.texts.model_dump()[k] == v]
    assert same == []
    assert es.texts.sheets.summary == "Resumen" and es.texts.verdict == "Veredicto"
    assert set(es.hypotheses) == {"zeta1", "zeta2", "zeta3"}


def test_extends_changes_only_what_it_gives(tmp_path):
    path = tmp_path / "mine.yaml"
    path.write_text('extends: default.yaml\norganisation: "Metro de Medellín"\npage_size: letter\n',
                    encoding="utf-8")
    t = load_template(path)
    assert (t.organisation, t.page_size) == ("Metro de Medellín", "letter")
    assert t.texts == load_template().texts


@pytest.mark.parametrize(
    ("body", "expected"),
    [
        ("organisation: x\ncolour: {}\n", "mine.yaml:4 colour: unknown key 'colour'; did you mean 'colours'?"),
        ("colours:\n  primary: blue\n", "mine.yaml:4 colours.primary: expected a colour like '#1f3b5c', got 'blue'"),
        ("page_size: A5\n", "mine.yaml:3 page_size: expected 'A4' or 'letter', got 'A5'"),
        ("texts:\n  verdict_line: 'ε = {epsilon}'\n", "mine.yaml:4 texts.verdict_line: unknown placeholder {epsilon}"),
        ("logo: missing.png\n", "mine.yaml:3 logo: image file not found"),
        ("texts: [\n", "mine.yaml:4 YAML syntax error"),
        ("texts:\n  degradation: '{percent.__class__.__mro__}'\n",
         "mine.yaml:4 texts.degradation: unknown placeholder {percent.__class__.__mro__}"),
        ("texts:\n  verdict_line: '{eps:{eps.__class__}}'\n",
         "mine.yaml:4 texts.verdict_line: bad placeholder {eps} in '{eps:{eps.__class__}}': no "
         "field inside a format spec"),
        ("texts:\n  verdict_line: '{hypothesis:.2f}'\n", "bad placeholder format {hypothesis:.2f}"),
        ("texts:\n  degradation: '{percent[0]}'\n", "unknown placeholder {percent[0]}"),
        ("actions:\n  replace_dampers: '{x}'\n",
         "mine.yaml:4 actions.replace_dampers: unknown placeholder {x} in '{x}'; expected some "
         "of {dampers}"),
        ("fleet:\n  not_enough_history: '{months:s}'\n", "bad placeholder format {months:s}"),
        ("logo: mine.yaml\n", "mine.yaml is not a readable PNG or JPEG image"),
        # found by fuzzing: each crashed or hung at render time
        ("words:\n  '{x} and {x}': y\n",
         "mine.yaml:4 words.{x} and {x}: each placeholder must have a name of its own"),
        ("organisation: '" + "x" * 200_000 + "'\n",
         "mine.yaml:3 organisation: expected a text of at most 500 characters, got 200000"),
        ("font_size: 100000\n", "mine.yaml:3 font_size: expected a size from 6 to 16 pt, got 100000.0"),
        ("font_size: .nan\n", "mine.yaml:3 font_size: expected a size from 6 to 16 pt, got nan"),
        ("font_size: 0\n", "mine.yaml:3 font_size: expected a size from 6 to 16 pt, got 0.0"),
        ("font_size: -9\n", "mine.yaml:3 font_size: expected a size from 6 to 16 pt, got -9.0"),
        ("texts:\n  verdict_line: '" + "{eps:>80}" * 20_000 + "'\n",
         "mine.yaml:4 texts.verdict_line: expected a text of at most 500 characters, got 180000"),
        ("texts:\n  verdict_line: '" + "{eps:>80}" * 7 + "'\n",
         "mine.yaml:4 texts.verdict_line: expected a text of at most 500 characters with its "
         "placeholders filled, got 560"),
        ('texts:\n  verdict_line: "{eps:\\x00>20}"\n',
         "mine.yaml:4 texts.verdict_line: expected a text of one line without control "
         "characters, got '\\x00' at character 6"),
        ('mode_names:\n  bounce: "\\x1b[31mbounce"\n', "mine.yaml:4 mode_names.bounce: expected a "
         "text of one line without control characters"),
        ("words:\n  '{a} {b}': '{b}{b}'\n", "mine.yaml:3 words: '{a} {b}': a translation takes "
         "each placeholder of its key at most once, as a plain {name}"),
        ("words:\n  'a {x}': '{x:>99999999}'\n", "as a plain {name}"),
    ],
)
def test_broken_template_gives_one_line(tmp_path, body, expected):
    path = tmp_path / "mine.yaml"
    path.write_text("extends: default.yaml\n# my template\n" + body, encoding="utf-8")
    with pytest.raises(InputError) as err:
        load_template(path)
    message = str(err.value)
    assert "\n" not in message
    assert message.startswith(str(tmp_path))
    assert expected in message


def test_incomplete_template_names_the_missing_key(tmp_path):
    path = tmp_path / "bare.yaml"
    path.write_text("organisation: x\npage_size: A4\n", encoding="utf-8")
    with pytest.raises(InputError, match=r"bare\.yaml:1 font_size: missing \(required\)"):
        load_template(path)


def test_unknown_template_name_lists_the_shipped_ones():
    with pytest.raises(InputError, match=r"template 'fr': no such template \(shipped: default, es"):
        load_template("fr")


def test_logo_is_found_beside_the_template(tmp_path, trip):
    (tmp_path / "logo.png").write_bytes(_png())
    path = tmp_path / "logo.yaml"
    path.write_text("extends: default.yaml\nlogo: logo.png\n", encoding="utf-8")
    assert load_template(path).logo == tmp_path / "logo.png"
    write_trip_reports(trip, tmp_path, "t", excel=False, template=path)
    assert len(PdfReader(tmp_path / "t.pdf").pages[0].images) == 1


def test_logo_must_be_an_image_inside_the_template_folder(tmp_path):
    secret = tmp_path / "secret.png"
    secret.write_bytes(_png())
    folder = tmp_path / "mine"
    folder.mkdir()
    (folder / "notes.png").write_text("password: hunter2\n", encoding="utf-8")
    for logo, expected in (("../secret.png", "is outside the folders a template may read"),
                           (str(secret), "is outside the folders a template may read"),
                           ("notes.png", "is not a readable PNG or JPEG image")):
        path = folder / "t.yaml"
        path.write_text(f"extends: default.yaml\nlogo: {logo}\n", encoding="utf-8")
        with pytest.raises(InputError) as err:
            load_template(path)
        assert expected in str(err.value) and "hunter2" not in str(err.value)


def test_extends_cannot_read_a_file_outside_the_template_folder(tmp_path):
    (tmp_path / "other.yaml").write_text("organisation: {nested: 'private words'}\n",
                                         encoding="utf-8")
    folder = tmp_path / "mine"
    folder.mkdir()
    path = folder / "t.yaml"
    path.write_text("extends: ../other.yaml\n", encoding="utf-8")
    with pytest.raises(InputError) as err:
        load_template(path)
    assert "extends: '../other.yaml' is outside the folders" in str(err.value)
    assert "private" not in str(err.value)


@pytest.mark.parametrize("key", ["{v0}{v1}{v2}{v3}{v4}{v5}!", "{a:w}{b}"])
def test_adjacent_placeholders_are_refused_at_once(tmp_path, key):
    """Adjacent captures backtrack exponentially: six made analyse hang (found by fuzzing)."""
    path = tmp_path / "mine.yaml"
    path.write_text(f"extends: default.yaml\nwords:\n  '{key}': boom\n", encoding="utf-8")
    start = time.perf_counter()
    with pytest.raises(InputError, match=r"mine\.yaml:3 words\..*: two placeholders must be "
                                         r"separated by literal text"):
        load_template(path)
    assert time.perf_counter() - start < 1.0


def test_a_pattern_matches_in_linear_time(tmp_path):
    """Placeholders separated by a literal that recurs throughout a long message: atomic
    captures do not backtrack (a plain regex takes about n⁴ steps here)."""
    path = tmp_path / "mine.yaml"
    path.write_text("extends: default.yaml\nwords:\n  '{a}, {b}, {c}, {d}!': x\n"
                    "  'a {x}': '{x}'\n", encoding="utf-8")
    t = load_template(path)
    start = time.perf_counter()
    assert t.say(", " * 5000) == ", " * 5000
    said = t.say("a " * 2000 + "b")  # each capture translated in turn, to a bounded depth
    assert said == "a " * (2000 - MAX_NESTING - 1) + "b"
    assert time.perf_counter() - start < 1.0


def test_spanish_patterns_still_translate():
    es = load_template("es")
    assert es.say("bounce.frequency, pitch.damping") == "rebote φ2 Ω, cabeceo φ4 ξ"
    assert es.say("zeta2 refused: bounce.frequency = 1.1 outside the expected 1.5 ± 0.1") == (
        "ζ2 rechazada: rebote φ2 Ω = 1,1 fuera de lo esperado 1,5 ± 0,1")
    assert es.say("every hypothesis with 3+ estimates is refused by its expectations (ζ1)") == (
        "toda hipótesis con 3 o más estimaciones queda rechazada por sus expectativas (ζ1)")
