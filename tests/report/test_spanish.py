"""The Spanish reports are Spanish: no word of the English template left in the PDF text or
the workbook's cells (warnings, comfort texts, reasons and roles included), no word broken
across lines without a hyphen, decimal commas in the PDF, numbers kept as numbers in the
workbook."""

from __future__ import annotations

import re
from dataclasses import replace

import pytest
from openpyxl import load_workbook
from pypdf import PdfReader

from damper_report.analysis import analyse_file
from damper_report.assessment.ruleset import load_rules
from damper_report.report import write_trip_reports
from damper_report.report.template import load_template

_WORD = re.compile(r"(?<![\w.\-/'])[A-Za-z]{3,}(?![\w.\-/'])")
"""A word of letters alone: names joined by ``_ . - /`` (channels, rule keys, files) are data."""


def _strings(value):
    if isinstance(value, dict):
        for v in value.values():
            yield from _strings(v)
    elif isinstance(value, (list, tuple)):
        for v in value:
            yield from _strings(v)
    elif isinstance(value, str):
        yield value


def _words(name: str) -> set[str]:
    t = load_template(name).model_dump(exclude={"organisation", "logo", "colours"})
    return {w.lower() for text in _strings(t) for w in _WORD.findall(text)}


ENGLISH = _words("default") - _words("es")
"""Words of the English template that the Spanish one never uses."""


def _pdf_lines(path) -> list[str]:
    return [line for page in PdfReader(path).pages for line in page.extract_text().splitlines()]


def _cells(path) -> list[str]:
    wb = load_workbook(path)
    return [c.value for ws in wb for row in ws.iter_rows() for c in row if isinstance(c.value, str)]


def _english(lines, data: set[str]) -> dict[str, str]:
    found = {}
    for line in lines:
        for word in _WORD.findall(line):
            if word.lower() in ENGLISH and word not in data:
                found.setdefault(word, line)
    return found


def _data(result) -> set[str]:
    """Words that are the trip's own data (its vehicle, section, direction, source)."""
    m = result.meta
    return {w for v in (m.vehicle, m.car, m.section, m.direction, m.source, result.rules_name)
            if v for w in _WORD.findall(v)}


def _broken(lines) -> list[str]:
    """Words of the Spanish template split over two lines with no hyphen."""
    words = {w for w in _words("es") if len(w) >= 5}
    out = []
    for a, b in zip(lines, lines[1:]):
        tail, head = re.findall(r"[^\W\d_]+$", a), re.findall(r"^[^\W\d_]+", b)
        if tail and head and (tail[0] + head[0]).lower() in words and tail[0].lower() not in words:
            out.append(f"{a!r} / {b!r}")
    return out


@pytest.fixture(scope="module")
def warned(worn_trip_csv):
    """A trip of the sample vehicle with warnings of every kind the analysis writes."""
    result = analyse_file(worn_trip_csv, load_rules("sample-vehicle"))
    a = result.assessment
    warnings = (*a.warnings, "mode 'pitch' not identified",
                "zeta2: bounce.ratio not evaluated",
                "zeta1: expected bounce.ratio, pitch.ratio not checked (not measured)",
                "which dampers are worn is uncertain (zeta2 0.55, zeta3 0.45): δ1, δ2, δ3, δ4 named",
                "zeta3: ε from pitch.frequency = 2.219 Hz is 1.06, outside [0, 1]")
    return replace(result, assessment=replace(a, warnings=warnings), warnings=(
        *result.warnings, "bounce weakly excited at 60 km/h (geometric filter 0.41 < 0.5 at 1.52 Hz)",
        "column 'carbody_lead': 1 empty cell interpolated linearly (row 118)",
        "column 'speed [km/h]': 7 empty cells interpolated linearly (the first at row 2004)"))


@pytest.mark.parametrize("which", ["trip", "inconclusive_trip", "warned"])
def test_spanish_pdf_and_workbook_have_no_english_words(which, request, tmp_path):
    result = request.getfixturevalue(which)
    write_trip_reports(result, tmp_path, "es", template="es")
    data = _data(result)
    lines = _pdf_lines(tmp_path / "es.pdf")
    assert _english(lines, data) == {}
    assert _english(_cells(tmp_path / "es.xlsx"), data) == {}
    assert _broken(lines) == []


def test_english_warnings_use_the_tables_symbols(warned, tmp_path):
    write_trip_reports(warned, tmp_path, "en", excel=False)
    text = " ".join(" ".join(_pdf_lines(tmp_path / "en.pdf")).split())
    assert "pitch φ4 not identified" in text
    assert "ζ2: bounce φ2 amplitude ratio not evaluated" in text
    assert "which dampers are worn is uncertain (ζ2 0.55, ζ3 0.45)" in text
    assert "ζ3: ε from pitch φ4 Ω = 2.219 Hz is 1.06, outside [0, 1]" in text
    assert "zeta" not in text and "bounce.ratio" not in text


def test_spanish_numbers_have_decimal_commas_and_stay_numbers_in_the_workbook(trip, tmp_path):
    write_trip_reports(trip, tmp_path, "es", template="es")
    first = _pdf_lines(tmp_path / "es.pdf")
    a = trip.assessment
    assert f"ε = {a.epsilon:.2f} ε₁₀ ± {a.k * a.sigma:.2f}".replace(".", ",") in "\n".join(first)
    summary = {r[0]: r[1] for r in load_workbook(tmp_path / "es.xlsx")["Resumen"]
               .iter_rows(min_row=3, values_only=True)}
    assert summary["Velocidad (km/h)"] == trip.meta.speed_kmh
    assert summary["Duración del registro (s)"] == trip.duration_s
    assert summary["Fecha y hora"].isoformat() == trip.meta.datetime
    assert isinstance(summary["ε (ε₁₀)"], float)


def test_spanish_service_trip_reads_as_spanish(service_trip, tmp_path):
    service = service_trip
    write_trip_reports(service, tmp_path, "es", template="es")
    text = " ".join(" ".join(_pdf_lines(tmp_path / "es.pdf")).split())
    steady = next(s for s in service.stretches if s.used)
    low, high = f"{steady.min_speed_kmh:.1f}", f"{steady.max_speed_kmh:.1f}"
    assert f"{low}–{high}".replace(".", ",") in text and f"{low}–{high}" not in text
    assert f"{steady.start_s:.1f}".replace(".", ",") in text
    assert "con el coche parado" in text
    assert not re.search(r"φ\d, \w+ φ\d apenas excitado\b", text)
    assert "en fase" in text and "en contrafase" in text and "NExT" in text
    assert "in_phase" not in text and "out_of_phase" not in text
    assert "no confortable" not in text and "poco confortable" not in text
    assert load_template("es").say("uncomfortable") == "incómodo"
    ws = load_workbook(tmp_path / "es.xlsx")["Tramos"]
    header = [c.value for c in ws[1]]
    assert all(header) and not any(h.startswith(("min ", "max ")) for h in header)
    assert _english(_cells(tmp_path / "es.xlsx"), _data(service)) == {}


def test_english_stretches_sheet_names_every_column(service_trip, tmp_path):
    write_trip_reports(service_trip, tmp_path, "en", pdf=False)
    t = load_template().texts.stretches
    header = [c.value for c in load_workbook(tmp_path / "en.xlsx")[t.sheet][1]]
    assert header == [t.start, t.length, t.mean_speed, t.min_speed, t.max_speed, t.status, t.why]
