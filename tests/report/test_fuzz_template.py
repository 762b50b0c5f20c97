"""Property: any template gives a Template or an InputError with one line per problem — never
another exception
(issue 9) — and a template that loads formats every text of a report without error. Inputs:
a template extending the default with hostile values put at its keys."""

from __future__ import annotations

import tempfile
from pathlib import Path

import pytest
import yaml
from hypothesis import given
from hypothesis import strategies as st

from damper_report.errors import InputError
from damper_report.report.template import TEMPLATES_DIR, Template, load_template
from damper_report.report.words import action_text, hypothesis_words, meta_rows, verdict_text

pytestmark = pytest.mark.filterwarnings("error")  # a warning would print on stderr


DEFAULT = yaml.safe_load((TEMPLATES_DIR / "default.yaml").read_text(encoding="utf-8"))


def _paths(data, prefix=()):
    for key, value in data.items():
        yield prefix + (key,)
        if isinstance(value, dict):
            yield from _paths(value, prefix + (key,))


PATHS = sorted(_paths(DEFAULT), key=str) + [("actions", "replace_dampers"), ("logo",),
                                            ("extends",), ("mode_names", "bounce")]
fields = st.sampled_from(["eps", "percent", "dampers", "threshold", "months", "delta", "x",
                          "eps.real", "eps.__class__", "eps[0]", "", "0", "hypothesis"])
specs = st.sampled_from(["", ":.2f", ":d", ":{eps}", ":>99999", ":.999f", ":s", "!r", ":%",
                         ":,", ":x", ":=^20", ":.2"]) | st.text(max_size=6).map(lambda t: ":" + t)
placeholders = st.tuples(fields, specs).map(lambda t: "{" + t[0] + t[1] + "}")
texts = st.lists(placeholders | st.text(max_size=10) | st.sampled_from(["{", "}", "{{", "}}"]),
                 max_size=5).map("".join)
values = st.one_of(texts, st.integers(), st.floats(), st.booleans(), st.none(),
                   st.lists(texts, max_size=2), st.dictionaries(st.text(max_size=5), texts,
                                                                max_size=2),
                   st.sampled_from(["default.yaml", "../default.yaml", "/etc/passwd",
                                    "es.yaml", "missing.png", "#1f3b5c", "A4", "letter"]))


def _put(data: dict, path: tuple, value) -> None:
    for key in path[:-1]:
        if not isinstance(data.get(key), dict):
            data[key] = {}
        data = data[key]
    data[path[-1]] = value


@given(edits=st.lists(st.tuples(st.sampled_from(PATHS), values), min_size=1, max_size=4))
def test_any_template_loads_or_is_one_line_and_a_loaded_one_formats(edits, trip):
    data = {"extends": "default.yaml"}
    for path, value in edits:
        _put(data, path, value)
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "mine.yaml"
        path.write_text(yaml.safe_dump(data, allow_unicode=True), encoding="utf-8")
        try:
            template = load_template(path)
        except InputError as exc:  # every problem on its own line, naming the file
            lines = str(exc).splitlines()
            assert lines and all(line.startswith(str(path)) and len(line) < 2000
                                 for line in lines), str(exc)
            return
    assert isinstance(template, Template)
    a = trip.assessment
    texts = [verdict_text(a, template), hypothesis_words(a, t=template),
             template.texts.degradation.format(percent=100.0 * (1.0 - a.epsilon)),
             *(action_text(x, a, template) for x in a.actions),
             *(v for row in meta_rows(trip, template) for v in row)]
    assert all(isinstance(text, str) for text in texts)
