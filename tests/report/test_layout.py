"""Pages a depot would circulate: no heading at a page foot, no table tail alone on a page,
columns as wide as their longest word, "page X of Y", the appendix in the rule file's keys."""

from __future__ import annotations

import re
from dataclasses import replace

import pytest
from pypdf import PdfReader

from damper_report.report import write_trip_reports
from damper_report.report.layout import MIN_ROWS, fitted_widths
from damper_report.report.template import load_template

SECTIONS = ("section_diagram", "section_spectra", "section_modes", "section_hypotheses",
            "section_comfort", "section_channels", "section_settings", "warnings")


def _pages(path) -> list[list[str]]:
    return [[line for line in page.extract_text().splitlines() if line.strip()]
            for page in PdfReader(path).pages]


def test_a_narrow_column_is_widened_from_the_others_spare():
    widths = fitted_widths([50, 100, 100], [80, 20, 20], 250)
    assert widths[0] == pytest.approx(80) and sum(widths) == pytest.approx(250)
    assert widths[1] == pytest.approx(widths[2])
    assert fitted_widths(None, [10, 10], 100) == [50, 50]


@pytest.mark.parametrize("template", ["default", "es"])
@pytest.mark.parametrize("warnings", [0, 12])
def test_no_heading_at_a_page_foot_and_page_x_of_y(trip, tmp_path, template, warnings):
    a = trip.assessment
    result = replace(trip, assessment=replace(a, warnings=tuple(
        f"mode 'pitch' not identified ({i})" for i in range(warnings))))
    write_trip_reports(result, tmp_path, "r", excel=False, template=template)
    t = load_template(template)
    headings = {getattr(t.texts, name) for name in SECTIONS}
    pages = _pages(tmp_path / "r.pdf")
    for number, lines in enumerate(pages, start=1):
        footer = t.fill(t.texts.page, page=number, pages=len(pages))
        assert lines[-1].endswith(footer)
        body = [line for line in lines[:-1]]
        assert body and body[-1] not in headings, (number, body[-3:])
        assert not (len(body) <= MIN_ROWS + 1 and number > 1), body  # a page of leftovers


def test_appendix_in_the_rule_files_keys_and_units(trip, tmp_path):
    write_trip_reports(trip, tmp_path, "r", excel=False)
    text = "\n".join("\n".join(p) for p in _pages(tmp_path / "r.pdf"))
    appendix = text[text.index(load_template().texts.section_settings):]
    for shown in ("identification.band_hz 0.5–3 Hz", "identification.max_damping_pct 20 %",
                  "identification.irf.responses carbody_lead, carbody_trail",
                  "identification.irf.references every channel", "identification.decimate yes",
                  "identification.irf.estimate_length_s —"):   # no estimation fit: not "every"
        assert shown in " ".join(appendix.split()), shown
    assert not re.search(r"\((?:\d|'s')|True|False|None", appendix)  # no program values


def test_a_comfort_limit_exceeded_shows_the_figure_behind_it(trip, tmp_path):
    from damper_report.assessment.comfort import ComfortCheck

    above = ComfortCheck("MTVV", 0.447, "m/s²", "above limit", "info", "ISO 2631-1:1997 §6.3.1",
                         "MTVV/a_w ≤ 1.5", "largest 1-s running r.m.s.; MTVV/a_w = 2.32")
    within = replace(above, name="VDV", grade="within limit", severity="ok", note="not shown")
    comfort = replace(trip.comfort, checks=(above, within))
    write_trip_reports(replace(trip, comfort=comfort), tmp_path, "r", excel=False)
    text = " ".join(" ".join(p) for p in _pages(tmp_path / "r.pdf"))
    assert "• MTVV: largest 1-s running r.m.s.; MTVV/a_w = 2.32" in text
    assert "not shown" not in text


def test_a_trip_whose_rules_were_refused_has_no_hypothesis_table(trip, tmp_path):
    from damper_report.assessment.hypotheses import assess
    from damper_report.assessment.ruleset import load_rules

    refused = assess({}, load_rules(), refuse="no rule set was made for vehicle 'XYZ-9'")
    write_trip_reports(replace(trip, assessment=refused), tmp_path, "r")
    text = " ".join(" ".join(p) for p in _pages(tmp_path / "r.pdf"))
    assert "no rule set was made for vehicle 'XYZ-9'" in text
    assert load_template().texts.section_hypotheses not in text


def test_a_cell_taller_than_a_page_is_one_line_and_no_file(trip, tmp_path):
    """Texts within their limits can still make one table cell taller than a page."""
    from damper_report.errors import InputError

    long = " ".join(["word"] * 99)
    default = load_template("default")
    big = default.model_copy(update={"font_size": 16, "texts": default.texts.model_copy(
        update=dict.fromkeys(("title", "vehicle", "car", "datetime", "verdict"), long))})
    with pytest.raises(InputError, match="PDF report: a table cell is taller than a page"):
        write_trip_reports(trip, tmp_path, "r", excel=False, template=big)
    assert list(tmp_path.iterdir()) == []
