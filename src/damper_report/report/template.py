"""Report templates: the look and every fixed text of the reports, read from a YAML file.

A template is chosen by name (a file shipped in ``damper_report/templates/``) or by path.
A file may start with ``extends: default.yaml`` and give only what it changes. Every problem is
reported as one line naming the file, its line and the key (``InputError``).
"""

from __future__ import annotations

import re
import string
from functools import lru_cache
from pathlib import Path
from typing import Annotated, Literal

from pydantic import AfterValidator, BaseModel, ConfigDict

from .. import textformat
from ..errors import CONTROL_CHARACTERS, InputError
from ..yamlfile import inside, load_yaml_extending, validate

TEMPLATES_DIR = Path(__file__).resolve().parent.parent / "templates"
DEFAULT_TEMPLATE = "default"

_HEX = re.compile(r"^#[0-9a-fA-F]{6}$")


def _colour(value: str) -> str:
    if not _HEX.match(value):
        raise ValueError(f"expected a colour like '#1f3b5c', got {value!r}")
    return value


Colour = Annotated[str, AfterValidator(_colour)]

MAX_TEXT = 500
"""Longest text of a template (characters; a text with placeholders as it prints with a sample
value in each); the longest packaged one is 472."""


def _text(value: str) -> str:
    if len(value) > MAX_TEXT:
        raise ValueError(f"expected a text of at most {MAX_TEXT} characters, got {len(value)}")
    bad = CONTROL_CHARACTERS.search(value) or re.search("[\t\n]", value)
    if bad:
        raise ValueError(f"expected a text of one line without control characters, got "
                         f"{bad.group()!r} at character {bad.start() + 1}")
    return value


Text = Annotated[str, AfterValidator(_text)]
"""A text of a template: one line of at most ``MAX_TEXT`` characters, no control character
(the PDF, the workbook and the terminal all show it)."""

FONT_SIZES = (6.0, 16.0)
"""Smallest and largest body font size (pt): the packaged templates use 9, and their texts
still lay out at 18."""


def _font_size(value: float) -> float:
    if not FONT_SIZES[0] <= value <= FONT_SIZES[1]:  # False for nan
        raise ValueError(f"expected a size from {FONT_SIZES[0]:g} to {FONT_SIZES[1]:g} pt, got {value}")
    return value


class _Model(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class SeverityColours(_Model):
    """Colour of each action severity, and of an inconclusive verdict."""

    ok: Colour
    info: Colour
    warning: Colour
    alarm: Colour
    inconclusive: Colour


class CodeColours(_Model):
    """Marker colour of each pole stability code of the stabilisation diagram."""

    s: Colour
    v: Colour
    d: Colour
    f: Colour
    o: Colour


class Colours(_Model):
    primary: Colour
    """Titles and rules."""
    text: Colour
    muted: Colour
    header_fill: Colour
    """Background of table headers (PDF and workbook)."""
    highlight: Colour
    """Background of the selected hypothesis column."""
    band: Colour
    """Shading of the mode bands on the plots."""
    spectrum: Colour
    severity: SeverityColours
    codes: CodeColours


class CodeTexts(_Model):
    """Legend of the stability codes."""

    s: Text
    v: Text
    d: Text
    f: Text
    o: Text


class SeverityTexts(_Model):
    ok: Text
    info: Text
    warning: Text
    alarm: Text


def _sheet_name(value: str) -> str:
    if not 0 < len(value) <= 31 or set(value) & set("[]:*?/\\"):
        raise ValueError(f"expected a sheet name of 1-31 characters without []:*?/\\, got {value!r}")
    return value


SheetName = Annotated[Text, AfterValidator(_sheet_name)]
"""A workbook sheet name: at most 31 characters, no ``[]:*?/\\``."""


class SheetNames(_Model):
    """Sheet names of the trip workbook."""

    summary: SheetName
    modes: SheetName
    poles: SheetName
    hypotheses: SheetName
    comfort: SheetName
    channels: SheetName
    settings: SheetName


def placeholders(**samples: object):
    """A validator of a format text whose placeholders are some of the names ``samples`` (a
    sample value of each, of its type): no attribute or index access, no nested spec, a spec
    that formats the sample (see ``textformat``)."""

    def check(value: str) -> str:
        filled = len(textformat.render(textformat.check(value, samples), samples))
        if filled > MAX_TEXT:
            raise ValueError(f"expected a text of at most {MAX_TEXT} characters with its "
                             f"placeholders filled, got {filled}")
        return value

    return AfterValidator(check)


class StretchReasonTexts(_Model):
    """Why a part of a service recording was not used (``recording.stretches.REASONS``)."""

    stopped: Text
    slow: Text
    accelerating: Text
    braking: Text
    short: Text
    excitation: Annotated[Text, placeholders(modes="bounce, pitch")]
    """A stretch used for no mode; placeholder {modes}: the modes hardly excited at its
    speed."""


class StretchTexts(_Model):
    """The speed profile and the table of stretches of a recording with a speed channel."""

    section: Text
    text: Text
    time_axis: Text
    speed_axis: Text
    used_label: Text
    """Legend of the shading of the used stretches."""
    start: Text
    length: Text
    mean_speed: Text
    speed_range: Text
    min_speed: Text
    max_speed: Text
    why: Text
    """Head of the workbook's column of why a stretch was not used (or for which modes)."""
    status: Text
    used: Text
    refused: Text
    weak: Annotated[Text, placeholders(modes="bounce")]
    """A stretch used for some modes, not for {modes} (hardly excited at its speed)."""
    summary: Annotated[Text, placeholders(used=3, steady=5, used_s=120.0, total_s=600.0)]
    """Placeholders: {used} of {steady} steady stretches, {used_s} s used of the record's
    {total_s} s."""
    others: Annotated[Text, placeholders(counts="12 stopped, 9 braking")]
    """Under the PDF's table of the steady stretches; placeholder {counts}: how many of the
    other stretches were left out for each reason (all are in the workbook)."""
    sheet: SheetName
    reasons: StretchReasonTexts


class Texts(_Model):
    """Every fixed text of the trip reports."""

    title: Text
    subtitle: Text
    vehicle: Text
    car: Text
    datetime: Text
    speed: Text
    load: Text
    section: Text
    direction: Text
    source: Text
    duration: Text
    sample_rate: Text
    rules: Text
    tool_version: Text
    not_given: Text
    verdict: Text
    verdict_line: Annotated[Text, placeholders(eps=0.5, half_width=0.5, low=0.5, high=0.5,
                                              confidence=95.45, k=2.0, hypothesis="ζ1")]
    """Placeholders: {eps} {half_width} {low} {high} {confidence} {k} {hypothesis}."""
    degradation: Annotated[Text, placeholders(percent=29.0)]
    """Placeholder {percent}: degradation relative to the nominal damper, %."""
    hypothesis: Text
    action: Text
    comfort: Text
    comfort_none: Text
    inconclusive: Text
    reason: Text
    warnings: Text
    section_diagram: Text
    text_diagram: Text
    diagram_fit: Annotated[Text, placeholders(modes="bounce φ2", n=10, seconds=524.0, start=1.07)]
    """Under the diagram of a trip whose modes come from different stretches: the fit the
    diagram shows, its {modes}, {n} steady stretches of {seconds} s, IRF from {start} s."""
    other_fit: Annotated[Text, placeholders(modes="pitch φ4", n=6, seconds=305.0, start=1.0)]
    """A mode from another fit (its line is from that fit, its poles are not shown)."""
    section_spectra: Text
    text_spectra: Text
    section_modes: Text
    text_modes: Text
    section_hypotheses: Text
    text_hypotheses: Text
    section_comfort: Text
    section_channels: Text
    section_settings: Text
    text_settings: Text
    section_missing: Text
    model_order: Text
    frequency: Text
    spectrum_axis: Text
    psd_axis: Text
    band: Text
    mode: Text
    modal_shape: Text
    parameter: Text
    value: Text
    spread: Text
    damping: Text
    n_poles: Text
    orders: Text
    code: Text
    mean: Text
    std: Text
    selected: Text
    check: Text
    result: Text
    unit: Text
    grade: Text
    limit: Text
    standard: Text
    note: Text
    channel: Text
    role: Text
    rms: Text
    peak: Text
    std_channel: Text
    mean_channel: Text
    setting: Text
    confidence: Text
    word_yes: Text
    word_no: Text
    all_channels: Text
    """A channel list left to its default (every channel)."""
    identification_rate: Text
    """The sample rate the identification ran at, after decimation."""
    page: Annotated[Text, placeholders(page=1, pages=4)]
    """Page number in the footer: {page} {pages}."""
    key: Text
    excitation: Text
    modes_note: Text
    """Under the modes table: what the excitation factor means."""
    mode_names_note: Text
    """Under the hypothesis table: what the mode names (bounce φ2, pitch φ4) mean."""
    speed_used: Annotated[Text, placeholders(low=60.0, high=80.0)]
    """The speed of a trip with a speed channel: the range of its used stretches (km/h)."""
    param_frequency: Text
    param_damping: Text
    param_ratio: Text
    epsilon_head: Text
    """Head of the hypothesis columns: technical state ε (fraction of ε10)."""
    estimates: Text
    out_of_range: Text
    """Note under the hypothesis table when an estimate is flagged ``*``."""
    expectation: Text
    """Row head of the hypotheses' expectation checks."""
    check_line: Annotated[Text, placeholders(mode="bounce", parameter="Ω", measured=1.5,
                                            expected=1.5, tolerance=0.1, unit=" Hz")]
    """A failed expectation, e.g. ``{mode} {parameter} {measured:.3g}{unit} outside
    {expected:.3g} ± {tolerance:.2g}{unit}``."""
    check_refused: Text
    check_held: Text
    check_not_checked: Text
    no_worn: Text
    """The verdict when the whole interval lies above the inspection threshold."""
    dampers_named: Text
    """Label of the dampers named when the worn pair is uncertain."""
    text_hypotheses_likelihood: Text
    """Introduction of the hypothesis table under ``decision.method: likelihood``."""
    likelihood_epsilon: Text
    likelihood_sigma: Text
    chi2: Text
    probability: Text
    dof: Text
    expected: Text
    """Head of the workbook's columns of a hypothesis' expected values."""
    chi2_share: Text
    """Head of the workbook's columns of an expectation's share of the hypothesis' χ²."""
    parameter_unit: Text
    """The unit of a workbook column whose rows are in their parameter's unit."""
    codes: CodeTexts
    severity: SeverityTexts
    sheets: SheetNames
    stretches: StretchTexts


class FleetSheetNames(_Model):
    """Sheet names of the fleet workbook."""

    summary: SheetName
    ranking: SheetName
    trends: SheetName
    prognosis: SheetName
    failures: SheetName
    trips: SheetName


class BandTexts(_Model):
    """ε against the fleet thresholds."""

    replace: Text
    inspect: Text
    ok: Text
    unknown: Text


class StatusTexts(_Model):
    """Outcome of a trip of the fleet."""

    ok: Text
    inconclusive: Text
    failed: Text


class FleetTexts(_Model):
    """Every fixed text of the fleet reports."""

    title: Text
    subtitle: Text
    month: Text
    cars: Text
    trips: Text
    inconclusive: Text
    failed: Text
    section_summary: Text
    cars_by_state: Text
    cars_by_action: Text
    section_ranking: Text
    text_ranking: Text
    rank: Text
    car: Text
    latest_trip: Text
    epsilon: Text
    interval: Text
    sigma: Text
    hypothesis: Text
    action: Text
    severity: Text
    band: Text
    change: Text
    change_line: Annotated[Text, placeholders(delta=-0.1, month="2026-10")]
    """Placeholders: {delta} (ε this month minus the earlier month's), {month}."""
    new: Text
    previous_month: Text
    section_chart: Text
    text_chart: Text
    inspect_line: Annotated[Text, placeholders(threshold=0.8)]
    replace_line: Annotated[Text, placeholders(threshold=0.6)]
    section_trends: Text
    text_trends: Text
    date_axis: Text
    prognosis: Text
    crossing: Annotated[Text, placeholders(threshold=0.6, date="2027-03-01", low="2027-01-01",
                                          high="2027-06-01", k=2.0)]
    uncertain: Annotated[Text, placeholders(hypotheses="ζ1, ζ3", dampers="δ1, δ2")]
    """The hypothesis of a car whose worn dampers are uncertain: {hypotheses} (every
    plausible one, the most probable first), {dampers} (those named)."""
    not_enough_history: Annotated[Text, placeholders(months=1, needed=3)]
    no_falling_trend: Annotated[Text, placeholders(slope=-0.1, spread=0.05)]
    crossed: Annotated[Text, placeholders(threshold=0.6)]
    """The trend has crossed the replace threshold already (never a date in the past)."""
    no_date: Text
    """Shown for a crossing date beyond the calendar (year 9999)."""
    status: Text
    threshold: Text
    months: Text
    slope: Text
    slope_sigma: Text
    date: Text
    date_low: Text
    date_high: Text
    section_failures: Text
    no_failures: Text
    file: Text
    reason: Text
    notes: Text
    undated: Text
    settings: Text
    vehicle: Text
    bands: BandTexts
    statuses: StatusTexts
    actions: dict[Text, Text] = {}
    """Short names of the rule file's actions (``replace_dampers`` → ``Replace dampers``);
    an action not listed is shown by its name."""
    sheets: FleetSheetNames


class _NumberFormatter(string.Formatter):
    """``str.format`` that writes every float with the template's decimal separator."""

    def __init__(self, template: "Template") -> None:
        self.template = template

    def format_field(self, value, format_spec: str) -> str:
        if isinstance(value, float):
            return self.template.number(value, format_spec)
        return format(value, format_spec)


_NUMBER = re.compile(r"(?<![\w.])-?\d+\.\d+(?:e[+-]?\d+)?(?![\w])")
"""A decimal number inside a message."""


_CAPTURES = {"": ".+?", "w": r"[\w-]+", "n": r"-?\d+(?:\.\d+)?(?:e[+-]?\d+)?", "h": None, "m": None}
"""What a placeholder of a ``words`` pattern matches: any text; ``{name:w}`` one word;
``{name:n}`` a number; ``{name:h}`` a hypothesis and ``{name:m}`` a mode of the template's
``hypothesis_symbols`` and ``mode_names`` (the longest that fits)."""
MAX_NESTING = 8
"""Deepest a captured part of a message is translated in turn by another pattern (deeper
parts are shown as they are)."""


@lru_cache(maxsize=32)
def _patterns(words: tuple[tuple[str, str], ...], hypotheses: tuple[str, ...],
              modes: tuple[str, ...]) -> tuple[tuple[re.Pattern, str], ...]:
    """The ``words`` entries with placeholders as (regex, replacement), the longest literal
    first. Every capture but the last is atomic (any text: up to the first place the literal
    after it follows), so a match takes time about linear in the message's length."""
    names = {spec: "|".join(map(re.escape, sorted(found, key=len, reverse=True))) or "(?!)"
             for spec, found in (("h", hypotheses), ("m", modes))}
    found = []
    for key, value in words:
        parts = list(string.Formatter().parse(key))
        if not any(name for _, name, _, _ in parts):
            continue
        regex, last = "", max(i for i, (_, name, _, _) in enumerate(parts) if name)
        for i, (literal, name, spec, _) in enumerate(parts):
            regex += re.escape(literal)
            if name:
                capture = _CAPTURES[spec] or names[spec]
                if i < last:
                    after = f"(?={re.escape(parts[i + 1][0])})" if not spec else ""
                    capture = f"(?>{capture}{after})"
                regex += f"(?P<{name}>{capture})"
        literal = sum(len(x) for x, _, _, _ in parts)
        found.append((literal, re.compile(regex, re.S), value))
    return tuple((regex, value) for _, regex, value in sorted(found, key=lambda x: -x[0]))


def _pattern(key: str) -> str:
    """A ``words`` key whose placeholders are of ``_CAPTURES``, have different names and are
    each followed by literal text or the end."""
    try:
        parts = list(string.Formatter().parse(key))
    except ValueError as exc:
        raise ValueError(f"bad placeholder: {exc}") from None
    names = [n for _, n, _, _ in parts if n]
    if not {spec for _, n, spec, _ in parts if n} <= _CAPTURES.keys():
        raise ValueError("a placeholder is {name} (any text), {name:w} (a word), {name:n} (a "
                         "number), {name:h} (a hypothesis) or {name:m} (a mode)")
    if any(not n.isidentifier() for n in names) or len(set(names)) < len(names):
        raise ValueError("each placeholder must have a name of its own")
    if any(a[1] and b[1] and not b[0] for a, b in zip(parts, parts[1:])):
        raise ValueError("two placeholders must be separated by literal text")
    return key


Pattern = Annotated[Text, AfterValidator(_pattern)]
"""A key of ``words``: a phrase, or a pattern of a whole message (``_pattern``)."""


def _word_patterns(value: dict[str, str]) -> dict[str, str]:
    """Every placeholder of a translation is a plain ``{name}`` of its key's, used once."""
    for key, text in value.items():
        names = {n for _, n, _, _ in string.Formatter().parse(key) if n}
        try:
            used = [(n, spec, c) for _, n, spec, c in string.Formatter().parse(text) if n]
        except ValueError as exc:
            raise ValueError(f"{key[:60]!r}: {exc}") from None
        wrong = sorted({n for n, _, _ in used} - names)
        if wrong:
            raise ValueError(f"{key[:60]!r}: placeholders must be names of the key's own "
                             f"(found {', '.join(wrong)})")
        if any(spec or c for _, spec, c in used) or len({n for n, _, _ in used}) < len(used):
            raise ValueError(f"{key[:60]!r}: a translation takes each placeholder of its key "
                             f"at most once, as a plain {{name}}")
    return value


_NEGATIVE_ZERO = re.compile(r"^-(?=[0.]*(?:e[+-]?\d+)?%?$)")
"""A minus sign before a number that prints as zero (``-0.0000``)."""


class Template(_Model):
    """Look and wording of the reports."""

    organisation: Text
    logo: Path | None = None
    """Image shown top right of the first page; relative to the template's folder."""
    page_size: Literal["A4", "letter"]
    font_size: Annotated[float, AfterValidator(_font_size)]
    """Body text (pt), within ``FONT_SIZES``."""
    decimal_separator: Literal[".", ","] = "."
    """How numbers are written in the PDF and in the workbook's texts (the workbook's
    numbers stay numbers, shown in the reader's own locale)."""
    colours: Colours
    texts: Texts
    fleet: FleetTexts
    mode_names: dict[Text, Text] = {}
    """Words for mode names (``bounce`` → ``bounce φ2``); a name not listed is shown as is."""
    hypothesis_symbols: dict[Text, Text] = {}
    """Short column heads for hypotheses by rule-file name (``zeta1`` → ``ζ1``)."""
    hypotheses: dict[Text, Text] = {}
    """Words for hypotheses by rule-file name; else the rule file's description is shown."""
    actions: dict[Text, Annotated[Text, placeholders(dampers="δ1, δ2")]] = {}
    """Texts for actions by rule-file action name (``{dampers}`` allowed); else the rule's
    message is shown."""
    words: Annotated[dict[Pattern, Text], AfterValidator(_word_patterns)] = {}
    """Translations of texts that come from the rule file or the analysis (grades, checks,
    warnings, reasons). A key may hold ``{name}`` placeholders: it is then a pattern that
    matches a whole message, each placeholder any text (``{name:w}`` a word, ``{name:n}`` a
    number, ``{name:h}``/``{name:m}`` a hypothesis or mode name); the translation gets each
    captured
    text translated in turn (a mode or hypothesis name into the template's words, a
    message into its translation, numbers written with the template's decimal separator)."""

    def say(self, text: str) -> str:
        """``text`` from a rule file or the analysis in the template's language (unchanged
        when nothing in ``words`` matches it; its numbers always in the template's format)."""
        said = self._match(text)
        return self._numbers(text) if said is None else said

    def _match(self, text: str, depth: int = 0) -> str | None:
        """The translation of the whole ``text`` (an entry of ``words`` or a pattern), or None;
        ``depth``: how deep ``text`` is captured inside the message being translated."""
        if text in self.words:
            return self.words[text]
        if depth > MAX_NESTING:
            return None
        for regex, replacement in _patterns(tuple(self.words.items()), tuple(self.hypothesis_symbols),
                                            tuple(self.mode_names)):
            match = regex.fullmatch(text)
            if match:
                return replacement.format(**{k: self._term(v, depth + 1)
                                             for k, v in match.groupdict().items()})
        return None

    def _term(self, text: str, depth: int) -> str:
        """A captured part of a message in the template's words."""
        if text in self.mode_names:
            return self.mode_names[text]
        if text in self.hypothesis_symbols:
            return self.hypothesis_symbols[text]
        return self.say_within(text, depth)

    def _numbers(self, text: str) -> str:
        """``text`` with its decimal numbers in the template's format."""
        if self.decimal_separator == ".":
            return text
        return _NUMBER.sub(lambda m: m.group(0).replace(".", self.decimal_separator), text)

    def say_within(self, text: str, depth: int = 0) -> str:
        """``text`` with every listed phrase in it translated, longest first (a comfort scale
        such as "< 0.2 very comfortable; 0.2–0.3 comfortable; …"); ``depth`` as for
        ``_match``."""
        said = self._match(text, depth)
        if said is not None:
            return said
        phrases = sorted((w for w in self.words if "{" not in w), key=len, reverse=True)
        if not phrases:
            return self._numbers(text)
        pattern = re.compile("|".join(rf"(?<![\w]){re.escape(p)}(?![\w])" for p in phrases))
        return self._numbers(pattern.sub(lambda m: self.words[m.group(0)], text))

    def mode_name(self, name: str | None) -> str:
        return self.mode_names.get(name, name) if name is not None else "—"

    def hypothesis_symbol(self, name: str) -> str:
        return self.hypothesis_symbols.get(name, name)

    def number(self, value: float, spec: str = ".2f") -> str:
        """``value`` formatted by ``spec`` with the template's decimal separator; never
        ``-0.00``."""
        text = _NEGATIVE_ZERO.sub("", format(value, spec))
        return text.translate(str.maketrans(".,", ",.")) if self.decimal_separator == "," else text

    def fill(self, text: str, **values: object) -> str:
        """``text.format(**values)`` with every float written by ``number``."""
        return _NumberFormatter(self).format(text, **values)


def template_path(name_or_file: str | Path | None) -> Path:
    """The file of a template: ``None`` → the default, a shipped name (``es``) or a path."""
    if name_or_file is None:
        name_or_file = DEFAULT_TEMPLATE
    path = Path(name_or_file)
    if path.suffix.lower() in (".yaml", ".yml") or path.parent != Path("."):
        return path
    shipped = TEMPLATES_DIR / f"{path.name}.yaml"
    if not shipped.is_file():
        names = ", ".join(sorted(p.stem for p in TEMPLATES_DIR.glob("*.yaml")))
        raise InputError(f"template {name_or_file!r}: no such template (shipped: {names}; or give a .yaml file)")
    return shipped


MAX_LOGO_BYTES = 5_000_000
"""Largest logo file (bytes)."""
MAX_LOGO_PIXELS = 4096
"""Largest logo width or height (pixels)."""


def load_template(name_or_file: str | Path | None = None) -> Template:
    """Read and validate a template (see ``template_path``); raises ``InputError``.

    ``extends`` and ``logo`` may name files only inside the template's folder or among the
    shipped templates; a logo must be a PNG or JPEG image (its content is never quoted)."""
    path = template_path(name_or_file)
    data, lines = load_yaml_extending(path, search=(TEMPLATES_DIR,), error_cls=InputError,
                                      confine=True)
    template = validate(Template, data, path, lines, error_cls=InputError)
    if template.logo is None:
        return template
    logo_file, line = lines.where(("logo",))
    logo = template.logo if template.logo.is_absolute() else Path(logo_file).parent / template.logo
    _check_logo(logo, f"{logo_file}:{line} logo", (path.resolve().parent, TEMPLATES_DIR))
    return template.model_copy(update={"logo": logo})


def _check_logo(logo: Path, where: str, roots: tuple[Path, ...]) -> None:
    """InputError unless ``logo`` is a PNG or JPEG file of bounded size inside ``roots``."""
    from PIL import Image

    try:
        found = logo.is_file()
    except (OSError, ValueError):
        found = False
    if not found:
        raise InputError(f"{where}: image file not found: {logo}")
    if not inside(logo, roots):
        raise InputError(f"{where}: {logo} is outside the folders a template may read "
                         f"({', '.join(str(r) for r in roots)})")
    try:
        if logo.stat().st_size > MAX_LOGO_BYTES:
            raise InputError(f"{where}: {logo} is larger than {MAX_LOGO_BYTES // 1_000_000} MB")
        with Image.open(logo) as image:
            if image.format not in ("PNG", "JPEG"):
                raise ValueError(image.format)
            if max(image.size) > MAX_LOGO_PIXELS:
                raise InputError(f"{where}: {logo} is {image.size[0]} × {image.size[1]} pixels; "
                                 f"at most {MAX_LOGO_PIXELS} a side")
            image.verify()
    except InputError:
        raise
    except Exception:  # Pillow raises many kinds of errors on a file that is no image
        raise InputError(f"{where}: {logo} is not a readable PNG or JPEG image") from None
