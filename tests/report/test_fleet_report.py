"""The fleet PDF and workbook of a hand-made month with known truth: car A falls 0.1 of ε per
30 days through 0.9, 0.8, 0.7 (so its trend crosses 0.6 on day 90, 2026-04-05), car B is new
at 0.5 (replace), car C has no verdict, and one trip could not be read."""

from __future__ import annotations

import json
from dataclasses import replace
from datetime import date, timedelta

import pytest
from openpyxl import load_workbook
from pypdf import PdfReader

import damper_report.report.fleet as fleet_report
from damper_report.fleet import TripRow, fleet_month, fleet_to_dict
from damper_report.report.fleet import write_fleet_reports
from damper_report.report.template import load_template

START = date(2026, 1, 5)
MONTH = "2026-03"
BROKEN = "bad file: column 'carbody' missing (expected m/s² values)"
B_WORDS = "the two leading dampers δ1, δ2"


def _row(car: str, day: int, eps: float | None, *, status: str = "ok", hypothesis: str = "zeta1",
         action: str = "keep_in_service", severity: str = "ok") -> TripRow:
    when = START + timedelta(days=day)
    failed = status == "failed"
    trip_json = None if eps is None else json.dumps({"assessment": {"hypotheses": {
        "zeta1": {"description": "all four dampers"}, "zeta2": {"description": B_WORDS}}}})
    return TripRow(
        path=f"/fleet/{car}/{day}.csv", content_sha256="c", rules_sha256="r", vehicle="V",
        car=car, notes=None, datetime=None if failed else f"{when}T08:00:00",
        month=None if failed else f"{when:%Y-%m}", status=status,
        reason=BROKEN if failed else ("no stable pole" if eps is None else None), epsilon=eps,
        epsilon_low=None if eps is None else eps - 0.1, epsilon_high=None if eps is None else eps + 0.1,
        sigma=None if eps is None else 0.05, hypothesis=None if eps is None else hypothesis,
        action=None if failed else action, severity=None if failed else severity, trip_json=trip_json)


ROWS = (
    _row("A", 0, 0.9), _row("A", 30, 0.8), _row("A", 60, 0.7, action="plan_inspection", severity="warning"),
    _row("B", 61, 0.5, hypothesis="zeta2", action="replace_dampers", severity="alarm"),
    _row("C", 62, None, status="inconclusive", action="repeat_measurement", severity="info"),
    _row("X", 63, None, status="failed"),
)


@pytest.fixture(scope="module")
def month():
    m = fleet_month(ROWS, MONTH)
    assert [r.car for r in m.ranking] == ["B", "A", "C"]
    return m


@pytest.fixture(scope="module")
def written(month, tmp_path_factory):
    out = tmp_path_factory.mktemp("fleet")
    return out, write_fleet_reports(month, out, trips=ROWS)


def _text(path) -> str:
    return "\n".join(page.extract_text() for page in PdfReader(path).pages)


def test_writes_both_files_named_by_month(written):
    out, paths = written
    assert paths == [out / "fleet-2026-03.pdf", out / "fleet-2026-03.xlsx"]
    assert sorted(p.name for p in out.iterdir()) == ["fleet-2026-03.pdf", "fleet-2026-03.xlsx"]


def test_pdf_first_page_has_summary_and_ranking_worst_first(written):
    first = PdfReader(written[0] / "fleet-2026-03.pdf").pages[0].extract_text()
    f = load_template().fleet
    for text in (f.title, f.section_ranking, "Month 2026-03", "Alarm", "Replace dampers",
                 "Plan an inspection", f.trips, f.failed):
        assert text in first
    # B first (0.50, new), then A (0.70, 0.1 lower than in February), C without a verdict
    b, a, c = (first.index(f"V {car}\n") if f"V {car}\n" in first else first.index(f"V {car}")
               for car in "BAC")
    assert b < a < c
    assert "0.40 … 0.60" in first and "0.60 … 0.80" in first
    assert f"ζ2 — {B_WORDS}" in first
    assert "-0.10 since 2026-02" in first and "new" in first


def test_pdf_has_prognosis_failures_and_vector_plots(written):
    path = written[0] / "fleet-2026-03.pdf"
    text = _text(path)
    assert "crosses 0.6 about 2026-04-05" in text  # the straight line through A's trips
    assert "below 0.6 already: now" in text   # B's only month is below it: no future date
    assert BROKEN in text.replace("\n", " ")
    assert "/fleet/X/63.csv" in text
    assert not [img for page in PdfReader(path).pages for img in page.images]
    assert "inspect below 0.8" in text and "replace below 0.6" in text  # the charts' legends


def test_workbook_sheets_frozen_filtered_and_charted(written):
    wb = load_workbook(written[0] / "fleet-2026-03.xlsx")
    assert wb.sheetnames == ["Summary", "Ranking", "Trends", "Prognosis", "Failures", "Trips"]
    for name in wb.sheetnames[1:]:
        assert wb[name].freeze_panes == "A2"
        assert wb[name].auto_filter.ref is not None
    assert wb["Summary"].freeze_panes == "A3"
    assert len(wb["Ranking"]._charts) == 1
    assert wb["Ranking"]["E2"].number_format == "0.000"
    assert wb["Prognosis"]["I2"].number_format == "yyyy-mm-dd"


def test_workbook_values_equal_the_dict(written, month):
    d = fleet_to_dict(month)
    wb = load_workbook(written[0] / "fleet-2026-03.xlsx")
    ranking = list(wb["Ranking"].iter_rows(min_row=2, max_col=17, values_only=True))
    assert [(r[2], r[4], r[5], r[6], r[7], r[8], r[10], r[14], r[15]) for r in ranking] == [
        (x["car"], x["epsilon"], x["epsilon_low"], x["epsilon_high"], x["sigma"], x["hypothesis"],
         x["action"], x["delta_epsilon"], x["previous_month"]) for x in d["ranking"]]
    trends = list(wb["Trends"].iter_rows(min_row=2, values_only=True))
    assert trends == [(tr["vehicle"], tr["car"], p["month"], p["trips"], p["epsilon"], p["sigma"])
                      for tr in d["trends"] for p in tr["points"]]
    assert [r[2] for r in trends if r[1] == "A"] == ["2026-01", "2026-02", "2026-03"]
    prognosis = {r[1]: r for r in wb["Prognosis"].iter_rows(min_row=2, values_only=True)}
    a = d["trends"][1]["prognosis"]
    assert prognosis["A"][2:8] == (a["status"], a["threshold"], a["months"], a["trips"],
                                   a["slope_per_year"], a["slope_sigma_per_year"])
    assert prognosis["A"][8].date().isoformat() == a["date"] == "2026-04-05"
    assert prognosis["B"][2] == "crossed" and prognosis["B"][8] is None
    failures = list(wb["Failures"].iter_rows(min_row=2, values_only=True))
    assert failures == [(x["path"], x["month"], x["reason"]) for x in d["failures"]]
    summary = {r[0]: r[1] for r in wb["Summary"].iter_rows(min_row=3, values_only=True)}
    assert (summary["Cars"], summary["Trips analysed"], summary["Trips that could not be analysed"]) == (
        d["summary"]["cars"], d["summary"]["trips"], d["summary"]["failed"]) == (3, 3, 1)
    trips = list(wb["Trips"].iter_rows(min_row=2, values_only=True))
    assert [r[-1] for r in trips] == ["/fleet/A/60.csv", "/fleet/B/61.csv", "/fleet/C/62.csv",
                                      "/fleet/X/63.csv"]


def test_spanish_template_gives_spanish_headings(month, tmp_path):
    write_fleet_reports(month, tmp_path, trips=ROWS, template="es")
    text = _text(tmp_path / "fleet-2026-03.pdf")
    es, en = load_template("es").fleet, load_template().fleet
    for field in ("title", "section_summary", "section_ranking", "section_chart", "section_trends",
                  "section_failures", "settings"):
        assert getattr(es, field) in text.replace("\n", " ")
        assert getattr(en, field) not in text.replace("\n", " ")
    assert "Sustituir amortiguadores" in text and "historia insuficiente" in text
    wb = load_workbook(tmp_path / "fleet-2026-03.xlsx")
    assert wb.sheetnames == ["Resumen", "Clasificación", "Tendencias", "Pronóstico", "Fallos", "Viajes"]


def test_spanish_translates_every_fleet_text():
    en, es = load_template().fleet.model_dump(), load_template("es").fleet.model_dump()
    same = [k for k, v in en.items() if k not in {"rank", "epsilon", "interval", "sigma"} and es[k] == v]
    assert same == []


def test_no_half_file_after_a_failure(month, tmp_path, monkeypatch):
    def broken(*args):
        raise KeyboardInterrupt

    monkeypatch.setattr(fleet_report, "fleet_xlsx", broken)
    with pytest.raises(KeyboardInterrupt):
        write_fleet_reports(month, tmp_path, pdf=False)
    assert list(tmp_path.iterdir()) == []


def _uncertain(month):
    """``month`` with car A's worn dampers uncertain between ζ2 and ζ1 (a warning says so)
    and its action decided on an interval reaching below the inspect threshold."""
    a = month.ranking[1]
    assert a.car == "A"
    worry = "which dampers are worn is uncertain (zeta2 0.55, zeta1 0.45): δ1, δ2, δ3, δ4 named"
    a = replace(a, hypothesis="zeta2", plausible=("zeta2", "zeta1"), dampers=(1, 2, 3, 4),
                state="worn", warnings=(worry,), band="ok", severity="warning",
                action="plan_inspection")
    return replace(month, ranking=(month.ranking[0], a, *month.ranking[2:])), worry


def test_uncertain_dampers_and_warnings_are_shown(month, tmp_path):
    shown, worry = _uncertain(month)
    t = load_template()
    write_fleet_reports(shown, tmp_path, trips=ROWS)
    pdf = " ".join(" ".join(p.extract_text() for p in PdfReader(
        tmp_path / f"fleet-{MONTH}.pdf").pages).split())
    assert "uncertain — ζ2, ζ1: dampers δ1, δ2, δ3, δ4 named" in pdf
    assert "* V A: which dampers are worn is uncertain" in pdf
    ws = load_workbook(tmp_path / f"fleet-{MONTH}.xlsx")[t.fleet.sheets.ranking]
    header = [c.value for c in ws[1]]
    row = next(r for r in ws.iter_rows(min_row=2, values_only=True) if r[2] == "A")
    assert row[header.index(t.texts.warnings)] == t.say(worry)
    assert row[header.index(t.fleet.hypothesis)].startswith("uncertain — ζ2, ζ1")


def test_epsilon_is_coloured_like_the_action_not_the_band(month):
    from damper_report.report import fleet_excel, fleet_pdf
    from damper_report.report.layout import Styles, text_width

    shown, _ = _uncertain(month)
    t = load_template()
    table = next(f for f in fleet_pdf._ranking(shown, {}, t, Styles(t), text_width(t))
                 if hasattr(f, "_cellvalues"))
    assert t.colours.severity.warning in table._cellvalues[2][3].text
    ws = fleet_excel.fleet_workbook(shown, t)[t.fleet.sheets.ranking]
    assert ws.cell(3, 5).font.color.rgb.endswith(t.colours.severity.warning.lstrip("#").upper())


def test_not_worn_car_says_so(month):
    from damper_report.report.fleet_words import rank_hypothesis

    t = load_template()
    assert rank_hypothesis(replace(month.ranking[1], state="not_worn", hypothesis=None), {}, t) \
        == t.texts.no_worn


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


def test_the_text_summary_names_each_failed_trip(month):
    from damper_report.report.text import fleet_text

    assert f"  failed: /fleet/X/63.csv: {BROKEN}" in fleet_text(month).splitlines()
    failure = replace(month.failures[0], reason=f"/fleet/X/63.csv: {BROKEN}")
    named = replace(month, failures=(failure,))
    assert f"  failed: /fleet/X/63.csv: {BROKEN}" in fleet_text(named).splitlines()
