"""Report templates: the look and every fixed text of the reports, read from a YAML file.

A template is chosen by name (a file shipped in ``damper_report/templates/``) or by path.
A file may start with ``extends: default.yaml`` and give only what it changes. Every problem is
reported as one line naming the file, its line and the key (``InputError``).
"""

from __future__ import annotations

import re
import string
from pathlib import Path
from typing import Annotated, Literal

from pydantic import AfterValidator, BaseModel, ConfigDict, field_validator

from ..errors import InputError
from ..yamlfile import load_yaml_extending, validate

TEMPLATES_DIR = Path(__file__).resolve().parent.parent / "templates"
DEFAULT_TEMPLATE = "default"

_HEX = re.compile(r"^#[0-9a-fA-F]{6}$")


def _colour(value: str) -> str:
    if not _HEX.match(value):
        raise ValueError(f"expected a colour like '#1f3b5c', got {value!r}")
    return value


Colour = Annotated[str, AfterValidator(_colour)]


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

    s: str
    v: str
    d: str
    f: str
    o: str


class SeverityTexts(_Model):
    ok: str
    info: str
    warning: str
    alarm: str


class SheetNames(_Model):
    """Workbook sheet names (at most 31 characters, no ``[]:*?/\\``)."""

    summary: str
    modes: str
    poles: str
    hypotheses: str
    comfort: str
    channels: str
    settings: str

    @field_validator("*")
    @classmethod
    def _sheet_name(cls, value: str) -> str:
        if not 0 < len(value) <= 31 or set(value) & set("[]:*?/\\"):
            raise ValueError(f"expected a sheet name of 1-31 characters without []:*?/\\, got {value!r}")
        return value


_VERDICT_FIELDS = {"eps", "half_width", "low", "high", "confidence", "k", "hypothesis"}


def _verdict_format(value: str) -> str:
    names = {name for _, name, _, _ in string.Formatter().parse(value) if name is not None}
    unknown = names - _VERDICT_FIELDS
    if unknown:
        raise ValueError(
            f"unknown placeholder {{{sorted(unknown)[0]}}}; expected some of "
            + ", ".join("{" + n + "}" for n in sorted(_VERDICT_FIELDS))
        )
    return value


class Texts(_Model):
    """Every fixed text of the trip reports."""

    title: str
    subtitle: str
    vehicle: str
    car: str
    datetime: str
    speed: str
    load: str
    section: str
    direction: str
    source: str
    duration: str
    sample_rate: str
    rules: str
    tool_version: str
    not_given: str
    verdict: str
    verdict_line: Annotated[str, AfterValidator(_verdict_format)]
    """Placeholders: {eps} {half_width} {low} {high} {confidence} {k} {hypothesis}."""
    degradation: str
    """Placeholder {percent}: degradation relative to the nominal damper, %."""
    hypothesis: str
    action: str
    comfort: str
    comfort_none: str
    inconclusive: str
    reason: str
    warnings: str
    section_diagram: str
    text_diagram: str
    section_spectra: str
    text_spectra: str
    section_modes: str
    text_modes: str
    section_hypotheses: str
    text_hypotheses: str
    section_comfort: str
    section_channels: str
    section_settings: str
    text_settings: str
    section_missing: str
    model_order: str
    frequency: str
    spectrum_axis: str
    psd_axis: str
    band: str
    mode: str
    modal_shape: str
    parameter: str
    value: str
    spread: str
    damping: str
    n_poles: str
    orders: str
    code: str
    mean: str
    std: str
    selected: str
    check: str
    result: str
    unit: str
    grade: str
    limit: str
    standard: str
    note: str
    channel: str
    role: str
    rms: str
    peak: str
    std_channel: str
    mean_channel: str
    setting: str
    page: str
    key: str
    excitation: str
    param_frequency: str
    param_damping: str
    param_ratio: str
    epsilon_head: str
    """Head of the hypothesis columns: technical state ε (fraction of ε10)."""
    estimates: str
    codes: CodeTexts
    severity: SeverityTexts
    sheets: SheetNames


class Template(_Model):
    """Look and wording of the reports."""

    organisation: str
    logo: Path | None = None
    """Image shown top right of the first page; relative to the template's folder."""
    page_size: Literal["A4", "letter"]
    font_size: float
    colours: Colours
    texts: Texts
    mode_names: dict[str, str] = {}
    """Words for mode names (``bounce`` → ``bounce φ2``); a name not listed is shown as is."""
    hypothesis_symbols: dict[str, str] = {}
    """Short column heads for hypotheses by rule-file name (``zeta1`` → ``ζ1``)."""
    hypotheses: dict[str, str] = {}
    """Words for hypotheses by rule-file name; else the rule file's description is shown."""
    actions: dict[str, str] = {}
    """Texts for actions by rule-file action name (``{dampers}`` allowed); else the rule's
    message is shown."""
    words: dict[str, str] = {}
    """Translations of texts that come from the rule file (grades, actions, check names)."""

    def say(self, text: str) -> str:
        """``text`` from a rule file in the template's language (unchanged when not listed)."""
        return self.words.get(text, text)

    def mode_name(self, name: str | None) -> str:
        return self.mode_names.get(name, name) if name is not None else "—"

    def hypothesis_symbol(self, name: str) -> str:
        return self.hypothesis_symbols.get(name, name)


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


def load_template(name_or_file: str | Path | None = None) -> Template:
    """Read and validate a template (see ``template_path``); raises ``InputError``."""
    path = template_path(name_or_file)
    data, lines = load_yaml_extending(path, search=(TEMPLATES_DIR,), error_cls=InputError)
    template = validate(Template, data, path, lines, error_cls=InputError)
    if template.logo is None:
        return template
    logo_file, line = lines.where(("logo",))
    logo = template.logo if template.logo.is_absolute() else Path(logo_file).parent / template.logo
    if not logo.is_file():
        raise InputError(f"{logo_file}:{line} logo: image file not found: {logo}")
    return template.model_copy(update={"logo": logo})
