"""The bounded YAML loader: hostile files end in one line naming the file, never in a
traceback, a recursion error or unbounded memory."""

from __future__ import annotations

import os
import resource
import time

import pytest

from damper_report.errors import InputError, RuleError, excerpt
from damper_report.yamlfile import (
    MAX_BYTES, MAX_DEPTH, MAX_NODES, load_yaml, load_yaml_extending, validate,
)


def refused(tmp_path, text: str | bytes, name: str = "bad.yaml") -> str:
    path = tmp_path / name
    if isinstance(text, bytes):
        path.write_bytes(text)
    else:
        path.write_text(text, encoding="utf-8")
    with pytest.raises(RuleError) as caught:
        load_yaml(path)
    message = str(caught.value)
    assert "\n" not in message and message.startswith(str(path))
    return message


@pytest.mark.parametrize("text, line, char", [
    ("a: 1\n\x0cb: 2\n", 2, "U+000C"),
    ("a: 1\nb: x\x00y\n", 2, "U+0000"),
    ("a: \x07\n", 1, "U+0007"),
])
def test_control_characters_are_named_with_their_line(tmp_path, text, line, char):
    message = refused(tmp_path, text)
    assert f"bad.yaml:{line} character {char} is not allowed" in message


@pytest.mark.parametrize("text, cause", [
    ("a: !!timestamp 2026-13-45\n", "month must be in 1..12"),
    ("a: 2026-02-30\n", "day is out of range for month"),
    ("a: !!int zz\n", "invalid literal for int()"),
    ("a: 1" + "0" * 5000 + "\n", "an integer of more than 4300 digits"),
])
def test_tagged_values_that_cannot_be_built(tmp_path, text, cause):
    message = refused(tmp_path, text)
    assert "YAML value that cannot be read" in message and cause in message
    assert len(message) < 250


@pytest.mark.parametrize("text", ["[" * 3000 + "]" * 3000 + "\n",
                                  "".join("  " * i + f"k{i}:\n" for i in range(600))])
def test_deep_nesting_is_refused_before_building(tmp_path, text):
    assert f"nested more than {MAX_DEPTH} levels deep" in refused(tmp_path, text)


def test_alias_bomb_is_refused_quickly_in_little_memory(tmp_path):
    lines = ['a0: &a0 ["lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol"]']
    lines += [f"a{i}: &a{i} [{', '.join([f'*a{i - 1}'] * 9)}]" for i in range(1, 10)]
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    start = time.perf_counter()
    message = refused(tmp_path, "\n".join(lines) + "\n")
    assert f"more than {MAX_NODES} values once its aliases are expanded" in message
    assert time.perf_counter() - start < 2.0
    assert resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - before < 100_000  # kB


def test_an_alias_inside_itself_is_refused(tmp_path):
    assert "an alias refers to the value that contains it" in refused(tmp_path, "a: &x [1, *x]\n")


def test_small_aliases_still_work(tmp_path):
    path = tmp_path / "ok.yaml"
    path.write_text("x: &x {k: 1}\ny:\n  <<: *x\n  j: 2\nz: [*x, *x]\n", encoding="utf-8")
    data, lines = load_yaml(path)
    assert data == {"x": {"k": 1}, "y": {"k": 1, "j": 2}, "z": [{"k": 1}, {"k": 1}]}
    assert lines.where(("y", "j")) == (str(path), 4)


def test_oversized_file_is_refused_without_reading_it_all(tmp_path):
    message = refused(tmp_path, b"a: " + b"x" * (MAX_BYTES + 10) + b"\n")
    assert f"larger than {MAX_BYTES // 1000} kB" in message


def test_not_utf8_and_lone_surrogates(tmp_path):
    assert "not UTF-8 text (byte 4)" in refused(tmp_path, b"a: \xff\xfe\n")
    assert "lone UTF-16 surrogate" in refused(tmp_path, 'a: "\\ud800"\n')


def test_values_are_quoted_as_short_excerpts(tmp_path):
    from pydantic import BaseModel

    class Model(BaseModel):
        a: float

    path = tmp_path / "long.yaml"
    path.write_text("a: " + "y" * 100_000 + "\n", encoding="utf-8")
    data, lines = load_yaml(path)
    with pytest.raises(RuleError) as caught:
        validate(Model, data, path, lines)
    assert "expected a number, got 'yyy" in str(caught.value)
    assert len(str(caught.value)) < 150
    assert len(excerpt("z" * 10**6)) < 50 and len(excerpt([["x" * 1000] * 1000] * 1000)) < 200


def test_many_problems_are_one_line_the_first_and_how_many_more(tmp_path):
    from pydantic import BaseModel, ConfigDict

    class Model(BaseModel):
        model_config = ConfigDict(extra="forbid")
        a: float
        b: float

    path = tmp_path / "mail.yaml"
    path.write_text("Subject: hi\nFrom: me\nTo: you\n", encoding="utf-8")
    data, lines = load_yaml(path)
    with pytest.raises(RuleError) as caught:
        validate(Model, data, path, lines)
    assert str(caught.value) == f"{path}:1 a: missing (required) (and 4 more problems)"


def test_confined_extends_stays_in_the_allowed_folders(tmp_path):
    outside = tmp_path / "secret.yaml"
    outside.write_text("token: s3cr3t-value\n", encoding="utf-8")
    folder = tmp_path / "templates"
    folder.mkdir()
    (folder / "base.yaml").write_text("a: 1\n", encoding="utf-8")
    for ref in ("../secret.yaml", "../secret", str(outside), str(outside.with_suffix(""))):
        child = folder / "child.yaml"
        child.write_text(f"extends: {ref}\nb: 2\n", encoding="utf-8")
        with pytest.raises(InputError) as caught:
            load_yaml_extending(child, error_cls=InputError, confine=True)
        assert "is outside the folders a template may read" in str(caught.value)
        assert "s3cr3t" not in str(caught.value)
        assert load_yaml_extending(child)[0] == {"token": "s3cr3t-value", "b": 2}  # rules: free
    (folder / "child.yaml").write_text("extends: base.yaml\nb: 2\n", encoding="utf-8")
    assert load_yaml_extending(folder / "child.yaml", confine=True)[0] == {"a": 1, "b": 2}


def test_a_link_out_of_the_folder_is_outside(tmp_path):
    (tmp_path / "secret.yaml").write_text("x: 1\n", encoding="utf-8")
    folder = tmp_path / "t"
    folder.mkdir()
    (folder / "base.yaml").symlink_to(tmp_path / "secret.yaml")
    (folder / "child.yaml").write_text("extends: base.yaml\n", encoding="utf-8")
    with pytest.raises(InputError, match="outside the folders"):
        load_yaml_extending(folder / "child.yaml", error_cls=InputError, confine=True)


def test_a_long_chain_of_extends_is_refused(tmp_path):
    for i in range(30):
        (tmp_path / f"f{i}.yaml").write_text(f"extends: f{i + 1}.yaml\nk{i}: 1\n", encoding="utf-8")
    (tmp_path / "f30.yaml").write_text("end: 1\n", encoding="utf-8")
    with pytest.raises(RuleError, match="more than 16 files in the chain of extends"):
        load_yaml_extending(tmp_path / "f0.yaml")


def test_a_fifo_is_refused_not_read_for_ever(tmp_path):
    fifo = tmp_path / "rules.yaml"
    os.mkfifo(fifo)
    with pytest.raises(RuleError, match="rules.yaml: not a regular file; expected a YAML file"):
        load_yaml(fifo)
