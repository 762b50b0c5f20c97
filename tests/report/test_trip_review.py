"""The lead's review of a rendered trip report: grades not broken mid-word, refused
hypotheses visible in the PDF, workbook and text, the missing modes' reasons with an
inconclusive verdict."""

from __future__ import annotations

from dataclasses import replace

from openpyxl import load_workbook
from pypdf import PdfReader

from damper_report.assessment.hypotheses import Check
from damper_report.report import excel, write_trip_reports
from damper_report.report.template import load_template
from damper_report.report.text import assessment_text

RATIO = Check("zeta1", "bounce", "ratio", expected=1.008, tolerance=0.035, unit="", measured=1.24)
"""A measured lead/trail amplitude ratio of 1.24 contradicts "all four dampers" (≈ 1)."""


def _refused(trip):
    a = trip.assessment
    hypotheses = tuple(replace(h, checks=(replace(RATIO, hypothesis=h.name),)) if h.name == "zeta1" else h
                       for h in a.hypotheses)
    return replace(trip, assessment=replace(a, hypotheses=hypotheses))


def _text(path) -> str:
    return "\n".join(page.extract_text() for page in PdfReader(path).pages)


def test_refused_hypothesis_is_marked_in_pdf_workbook_and_text(trip, tmp_path):
    result = _refused(trip)
    write_trip_reports(result, tmp_path, "r")
    text = " ".join(_text(tmp_path / "r.pdf").split())
    t = load_template().texts
    assert t.expectation in text
    assert "refused" in text
    assert "bounce φ2 amplitude ratio lead/trail = 1.24 outside the expected 1.008 ± 0.035" in text
    rows = {r[0]: r for r in load_workbook(tmp_path / "r.xlsx")["Hypotheses"].iter_rows(values_only=True)}
    names = [h.name for h in result.assessment.hypotheses]
    cells = rows[t.expectation][4::excel.BLOCK]       # the first column of each hypothesis
    assert cells[names.index("zeta1")].startswith("refused: bounce φ2 amplitude ratio lead/trail = 1.24")
    assert all(c == "—" for n, c in zip(names, cells) if n != "zeta1")
    lines = assessment_text(result.assessment).splitlines()
    row = next(line for line in lines if line.startswith(t.expectation))
    assert "refused: bounce φ2 amplitude ratio lead/trail = 1.24" in row


def test_no_expectations_no_expectation_row(trip, tmp_path):
    assert not any(h.checks for h in trip.assessment.hypotheses)
    assert load_template().texts.expectation not in assessment_text(trip.assessment)


def test_comfort_grades_are_not_broken_mid_word(trip, tmp_path):
    grades = ("uncomfortable", "extremely uncomfortable", "very uncomfortable", "not acceptable")
    checks = tuple(replace(c, grade=grades[i % len(grades)]) for i, c in enumerate(trip.comfort.checks))
    result = replace(trip, comfort=replace(trip.comfort, checks=checks))
    for template in ("default", "es"):
        write_trip_reports(result, tmp_path, template, excel=False, template=template)
        t = load_template(template)
        text = " ".join(_text(tmp_path / f"{template}.pdf").split())
        for word in {w for grade in grades for w in t.say(grade).split() if len(w) > 5}:
            broken = [f"{word[:i]} {word[i:]}" for i in range(1, len(word))]
            assert not [b for b in broken if b in text], (template, word)


def test_inconclusive_shows_the_missing_modes_reasons(inconclusive_trip, tmp_path):
    write_trip_reports(inconclusive_trip, tmp_path, "i")
    first = " ".join(PdfReader(tmp_path / "i.pdf").pages[0].extract_text().split())
    missing = inconclusive_trip.identification.missing
    assert missing
    for m in missing:
        assert " ".join(m.reason.split()) in first
    summary = [r for r in load_workbook(tmp_path / "i.xlsx")["Summary"].iter_rows(values_only=True)]
    assert sum(1 for r in summary if r[0] == load_template().texts.section_missing) == len(missing)
