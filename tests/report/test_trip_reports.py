"""The trip PDF and workbook: they open, say what the TripResult says, agree with the JSON,
and are written atomically."""

from __future__ import annotations

import json
from collections import Counter

import pytest
from openpyxl import load_workbook
from pypdf import PdfReader

from damper_report.report import excel, write_trip_reports
from damper_report.analysis import trip_to_dict
from damper_report.report.template import load_template

SHEETS = ["Summary", "Modes", "Poles", "Hypotheses", "Comfort", "Channels", "Settings"]


def pct(fraction: float) -> float:
    """The workbook's % of a JSON damping fraction: 100 × it, to 12 significant digits."""
    return float(f"{100 * fraction:.12g}")


def excel_equal(got, expected) -> bool:
    """Equal as Excel keeps numbers: openpyxl writes 16 significant digits."""
    return list(got) == pytest.approx(list(expected), rel=1e-15, abs=0)


def _texts(path) -> list[str]:
    return [page.extract_text() for page in PdfReader(path).pages]


@pytest.fixture(scope="module")
def written(trip, tmp_path_factory):
    out = tmp_path_factory.mktemp("trip")
    paths = write_trip_reports(trip, out, "trip")
    (out / "trip.json").write_text(json.dumps(trip_to_dict(trip)), encoding="utf-8")
    return out, paths


def test_writes_pdf_and_workbook(written):
    out, paths = written
    assert paths == [out / "trip.pdf", out / "trip.xlsx"]
    assert sorted(p.name for p in out.iterdir()) == ["trip.json", "trip.pdf", "trip.xlsx"]


def test_pdf_first_page_shows_verdict_hypothesis_and_trip(written, trip):
    pages = _texts(written[0] / "trip.pdf")
    a = trip.assessment
    first = pages[0]
    assert f"ε = {a.epsilon:.2f} ε₁₀ ± {a.k * a.sigma:.2f} (95.45 %)" in first
    description = a.hypothesis(a.selected).description
    assert description in first
    for fact in ("MAN-07", "M1", "2024-03-05 08:12", "80 km/h", "AW0", "trip_0305.xlsx",
                 trip.rules_sha256[:12], trip.tool_version):
        assert fact in first
    assert all(x.message in first for x in a.actions)


def test_pdf_has_every_section_and_the_plots(written):
    path = written[0] / "trip.pdf"
    text = "\n".join(_texts(path))
    t = load_template().texts
    for heading in (t.section_diagram, t.section_spectra, t.section_modes, t.section_hypotheses,
                    t.section_comfort, t.section_channels, t.section_settings):
        assert heading in text
    assert not [img for page in PdfReader(path).pages for img in page.images]  # vector plots
    for label in (t.model_order, t.spectrum_axis, t.psd_axis, "carbody_lead", "s: stable"):
        assert label in text  # the plots' words are the PDF's own text, sharp at any zoom


def test_pdf_table4_has_each_estimate(written, trip):
    # each row of the table reads: parameter, value, then ε under ζ1 ζ2 ζ3 in that order
    lines = _texts(written[0] / "trip.pdf")[0].splitlines()
    hyps = trip.assessment.hypotheses
    row = {line.split(" ")[0]: line for line in lines}
    assert row["Mean"].endswith(" ".join(f"{h.mean:.2f}" for h in hyps))
    assert row["Standard"].endswith(" ".join(f"{h.std:.2f}" for h in hyps))
    for mode, parameter in dict.fromkeys((e.mode, e.parameter) for h in hyps for e in h.estimates):
        cells = [next((f"{e.epsilon:.2f}" for e in h.estimates
                       if (e.mode, e.parameter) == (mode, parameter)), "—") for h in hyps]
        assert any(line.endswith(" ".join(cells)) for line in lines), (mode, parameter, cells)


def test_workbook_sheets_frozen_headers_and_chart(written):
    wb = load_workbook(written[0] / "trip.xlsx")
    assert wb.sheetnames == SHEETS
    assert wb["Poles"].freeze_panes == "A2" and wb["Modes"].freeze_panes == "A2"
    assert wb["Poles"].auto_filter.ref.startswith("A1:D")
    assert [c.value for c in wb["Poles"][1]][:4] == ["Model order", "Frequency (Hz)",
                                                     "Damping ratio (%)", "Code"]


def test_poles_sheet_has_every_pole_equal_to_json(written):
    out, _ = written
    d = json.loads((out / "trip.json").read_text(encoding="utf-8"))
    ws = load_workbook(out / "trip.xlsx")["Poles"]
    rows = [r[:4] for r in ws.iter_rows(min_row=2, values_only=True)]
    expected = [(p["order"], p["frequency_hz"], pct(p["damping_ratio"]), p["code"])
                for p in d["identification"]["poles"]]
    assert len(rows) == len(expected) > 0
    assert Counter(rows) == Counter(expected)


def test_chart_has_one_series_per_code(trip, tmp_path):
    wb = excel.trip_workbook(trip, load_template())
    chart = wb["Poles"]._charts[0]
    codes = Counter(p.code for p in trip.identification.diagram.poles)
    assert len(chart.series) == len(codes)
    for series, code in zip(chart.series, [c for c in "svdfo" if c in codes]):
        cells = series.yVal.numRef.f.split("!")[1].split(":")
        first, last = int(cells[0].split("$")[-1]), int(cells[-1].split("$")[-1])
        assert last - first + 1 == codes[code]
        assert all(wb["Poles"].cell(row, 4).value == code for row in (first, last))


def test_workbook_values_equal_json(written):
    out, _ = written
    d = json.loads((out / "trip.json").read_text(encoding="utf-8"))
    wb = load_workbook(out / "trip.xlsx")
    modes = list(wb["Modes"].iter_rows(min_row=2, max_row=1 + len(d["identification"]["modes"]),
                                       values_only=True))
    for row, m in zip(modes, d["identification"]["modes"]):
        assert row[1:5] == (m["frequency_hz"], m["frequency_spread_hz"],
                            pct(m["damping_ratio"]), pct(m["damping_spread"]))
    hyps = d["assessment"]["hypotheses"]
    rows = {r[0]: r for r in wb["Hypotheses"].iter_rows(min_row=2, values_only=True)}
    # after mode, parameter, value and its σ: a block of columns per hypothesis, its first
    # holding the summary rows
    assert excel_equal(rows["Mean X̄ (ε₁₀)"][4::excel.BLOCK], [h["mean"] for h in hyps.values()])
    assert excel_equal(rows["Standard deviation σ (ε₁₀)"][4::excel.BLOCK],
                       [h["std"] for h in hyps.values()])
    channels = [r for r in wb["Channels"].iter_rows(min_row=2, values_only=True)]
    assert [r[4] for r in channels] == [c["rms"] for c in d["recording"]["channels"]]
    summary = {r[0]: r[1] for r in wb["Summary"].iter_rows(min_row=3, values_only=True)}
    assert excel_equal([summary["ε (ε₁₀)"], summary["σ (ε₁₀)"]],
                       [d["assessment"]["epsilon"], d["assessment"]["sigma"]])
    comfort = [r[1] for r in wb["Comfort"].iter_rows(min_row=2, values_only=True) if r[1] is not None]
    assert excel_equal(comfort, [c["value"] for c in d["comfort"]["checks"]])


def test_inconclusive_trip_gets_both_files_with_the_reason(inconclusive_trip, tmp_path):
    paths = write_trip_reports(inconclusive_trip, tmp_path, "bad")
    assert [p.name for p in paths] == ["bad.pdf", "bad.xlsx"]
    first = _texts(tmp_path / "bad.pdf")[0]
    assert load_template().texts.inconclusive in first
    reason = inconclusive_trip.inconclusive_reason
    assert reason.endswith("; modes: bounce not identified, pitch not identified")
    worded = reason.replace("bounce", "bounce φ2").replace("pitch", "pitch φ4")  # as the tables
    assert worded in " ".join(first.split())
    assert "ε₁₀ ±" not in first
    summary = {r[0]: r[1] for r in load_workbook(tmp_path / "bad.xlsx")["Summary"]
               .iter_rows(min_row=3, values_only=True)}
    assert summary["Reason"] == worded
    assert summary["ε (ε₁₀)"] is None


def test_spanish_template_gives_spanish_reports(trip, tmp_path):
    write_trip_reports(trip, tmp_path, "es", template="es")
    text = "\n".join(_texts(tmp_path / "es.pdf"))
    es, en = load_template("es").texts, load_template().texts
    for field in ("verdict", "section_diagram", "section_modes", "section_hypotheses",
                  "section_comfort", "section_settings", "hypothesis", "action"):
        assert getattr(es, field) in text or getattr(es, field).upper() in text
        assert getattr(en, field) not in text
    assert "los dos amortiguadores" in text or "los cuatro amortiguadores" in text
    # the comfort scales come from the rule file in English: their grades are translated too
    assert "muy confortable" in text and "very comfortable" not in text
    wb = load_workbook(tmp_path / "es.xlsx")
    assert wb.sheetnames == ["Resumen", "Modos", "Polos", "Hipótesis", "Confort", "Canales", "Parámetros"]


def test_no_half_file_after_a_failure(trip, tmp_path, monkeypatch):
    def broken(result, template):
        raise KeyboardInterrupt

    monkeypatch.setattr(excel, "trip_xlsx", broken)
    (tmp_path / "old.xlsx").write_bytes(b"previous")
    with pytest.raises(KeyboardInterrupt):
        write_trip_reports(trip, tmp_path, "old", pdf=False)
    assert [p.name for p in tmp_path.iterdir()] == ["old.xlsx"]
    assert (tmp_path / "old.xlsx").read_bytes() == b"previous"


def test_table4_groups_each_modes_rows_under_its_name(worn_trip_csv, tmp_path):
    # over the hypotheses of calibrated rules the rows come interleaved (ζ1: bounce Ω, pitch Ω;
    # ζ2 adds bounce r, pitch r): each mode must still head its own rows in the table
    from damper_report.analysis import analyse_file
    from damper_report.assessment.ruleset import load_rules

    rules = load_rules("sample-vehicle")
    rows = list(dict.fromkeys((m.mode, m.parameter) for h in rules.hypotheses.values()
                              for m in h.models))
    modes = [mode for mode, _ in rows]                     # the premise: interleaved
    assert any(modes[i] == modes[k] != modes[j] for i in range(len(modes))
               for j in range(i + 1, len(modes)) for k in range(j + 1, len(modes)))
    (path,) = write_trip_reports(analyse_file(worn_trip_csv, rules), tmp_path, "t", excel=False)
    first_page = _texts(path)[0]
    table = first_page[first_page.index("Modal shape"):first_page.index("Bounce φ2, pitch φ4:")]
    assert table.count("bounce φ2") == 1 and table.count("pitch φ4") == 1
    assert table.index("bounce φ2") < table.index("pitch φ4")


def test_hypotheses_sheet_holds_the_pdf_table_as_numbers(sample_trip, tmp_path):
    """Rows in the PDF's order; every measured value with its σ; an expectation's expected
    value, σ and χ² share as numbers in its own columns, not in the ε ones."""
    write_trip_reports(sample_trip, tmp_path, "s", pdf=False)
    ws = load_workbook(tmp_path / "s.xlsx")["Hypotheses"]
    t = load_template()
    a = sample_trip.assessment
    params = excel.parameter_rows(a)
    rows = list(ws.iter_rows(min_row=2, max_row=1 + len(params), values_only=True))
    assert [(r[0], r[1]) for r in rows] == [(t.mode_name(p.mode), excel.parameter_label(p.parameter, t))
                                            for p in params]
    assert all(isinstance(r[3], float) for r in rows)
    header = [c.value for c in ws[1]]
    checks = 0
    for row, p in zip(rows, params):
        for i, cell in enumerate(p.cells):
            block = row[4 + excel.BLOCK * i: 4 + excel.BLOCK * (i + 1)]
            if isinstance(cell, excel.Check):
                checks += 1
                assert block[:2] == (None, None)
                assert block[2:] == pytest.approx((cell.expected, cell.sigma, cell.chi2), rel=1e-5)
            else:
                assert block[0] == pytest.approx(cell.epsilon, rel=1e-5) and block[2:] == (None,) * 3
    assert checks >= 3
    assert "σ (ε₁₀)" in header[5] and t.texts.expected in header[6] and t.texts.chi2_share in header[8]


def test_first_page_is_readable_for_a_service_trip(service_trip, tmp_path):
    """A readable date-time; the speed of a trip with a speed channel is that of its used
    stretches; the mode names and the excitation factor explained; the diagram's background
    axis with its unit."""
    from damper_report.report import plots

    t = load_template()
    write_trip_reports(service_trip, tmp_path, "s")
    pages = [" ".join(p.split()) for p in _texts(tmp_path / "s.pdf")]
    used = [s for s in service_trip.stretches if s.used]
    speed = f"{min(s.min_speed_kmh for s in used):.0f}–{max(s.max_speed_kmh for s in used):.0f} km/h"
    assert f"Speed {speed} (the steady stretches used)" in pages[0]
    assert "2026-11-06 07:00" in pages[0] and "2026-11-06T07:00" not in " ".join(pages)
    assert t.texts.mode_names_note in pages[0]
    assert t.texts.modes_note in " ".join(pages)
    assert "(m/s²)²/Hz" in plots.stabilisation_figure(service_trip.identification, t).panels[0].right.label
    summary = {r[0]: r[1] for r in load_workbook(tmp_path / "s.xlsx")["Summary"].iter_rows(
        min_row=3, values_only=True)}
    assert summary["Speed"].startswith(speed)


@pytest.mark.parametrize("text, shown", [
    ("2026-11-05T08:30:00", "2026-11-05 08:30"), ("2026-11-05T08:30:15", "2026-11-05 08:30:15"),
    ("2026-11-05T08:30:00+01:00", "2026-11-05 08:30 UTC+0100"), ("5 Nov, morning", "5 Nov, morning"),
    (None, "—")])
def test_trip_time_is_readable(text, shown):
    from damper_report.report.words import trip_time

    assert trip_time(text) == shown


def test_appendix_gives_the_settings_that_derive_others_only_when_they_took_effect(trip):
    from dataclasses import replace

    from damper_report.oma.values import SubBand
    from damper_report.report.appendix import identification_settings

    keys = [s.key for s in identification_settings(trip, "rate")]
    assert "identification.irf.cycles" not in keys and "identification.sub_bands" not in keys
    assert {"identification.join_columns", "identification.partner_search"} <= set(keys)
    split = replace(trip.identification.settings, irf_length_s=None, sub_bands=(
        SubBand((0.5, 1.6), (0.5, 1.2), 4.19, 22, None), SubBand((0.9, 3.0), (1.2, 3.0), 4.2, 40, 3.72)))

    def rows(derived):
        ident = replace(trip.identification, settings=split, derived=derived)
        return {s.key: s.value for s in identification_settings(replace(trip, identification=ident),
                                                                 "rate")}
    every = rows(("estimate_length_s", "irf_length_s", "order_max", "sub_bands"))
    assert (every["identification.irf.cycles"], every["identification.irf.estimate_cycles"],
            every["identification.sub_band_ratio"], every["identification.irf.length_s"]) == (7.0, 3.5, 2.5, ())
    assert every["identification.sub_bands"] == ("0.5–1.6 (0.5–1.2) Hz: 4.19 / — s; ≤ 22",
                                                 "0.9–3 (1.2–3) Hz: 4.2 / 3.72 s; ≤ 40")
    given = rows(("irf_length_s",))            # sub-bands and estimation windows given
    assert "identification.irf.cycles" in given and "identification.sub_bands" in given
    assert not {"identification.irf.estimate_cycles", "identification.sub_band_ratio"} & set(given)
