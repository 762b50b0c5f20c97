"""YAML files whose every key is traced to its line, and pydantic validation whose errors name
``file:line key.path``.

``load_yaml`` has ``yaml.safe_load`` semantics; ``load_yaml_extending`` adds ``extends:`` (a
parent file merged under the child); ``problems`` runs a pydantic model over the data and lists
every problem, e.g. ``rules/x.yaml:42 hypotheses.zeta2.models[3].b: expected a number, got
'l.056'``; ``validate`` raises one error of one line: the first problem and how many more.
"""

from __future__ import annotations

import dataclasses
import difflib
import re
import stat
import sys
import types
import typing
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Any, TypeVar

import pydantic
import yaml

from .errors import CONTROL_CHARACTERS, DamperReportError, RuleError, excerpt, printable

KeyPath = tuple[str | int, ...]
M = TypeVar("M")


@dataclass(frozen=True)
class LineMap:
    """Where each key path of a YAML document is written: path → (file, 1-based line).

    A mapping key maps to the line of the key, a list item to the line where the item starts.
    The empty path is the top of the (child) file."""

    entries: Mapping[KeyPath, tuple[str, int]]

    def where(self, path: Sequence[str | int]) -> tuple[str, int]:
        """File and line of ``path``, or of its longest prefix that is in the file."""
        path = tuple(path)
        while path not in self.entries and path:
            path = path[:-1]
        return self.entries.get(path, ("?", 1))


def format_path(path: Iterable[str | int]) -> str:
    """``('a', 'b', 3, 'c')`` → ``a.b[3].c``; the empty path → ``(top level)``."""
    out = ""
    for part in path:
        text = printable(str(part))
        out += f"[{part}]" if isinstance(part, int) else (f".{text}" if out else text)
    return out or "(top level)"


MAX_BYTES = 1_000_000
"""Largest YAML file read (bytes); the packaged rule files are about 13 kB."""
MAX_DEPTH = 40
"""Deepest nesting of mappings and lists."""
MAX_NODES = 100_000
"""Most values a document may hold once every alias is expanded (a bounded "billion laughs")."""
MAX_EXTENDS = 16
"""Longest chain of ``extends``."""
_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
"""libyaml's parser where PyYAML has it (the same documents, several times faster)."""


def plain_text(value: str) -> str:
    """``value`` unless it holds a control character (ValueError)."""
    found = CONTROL_CHARACTERS.search(value)
    if found:
        raise ValueError(f"expected text without control characters (tab and newline allowed), "
                         f"got {excerpt(value)} with U+{ord(found.group()):04X}")
    return value


Text = Annotated[str, pydantic.Strict(), pydantic.AfterValidator(plain_text)]
"""A schema's text field: a string (not bytes, which ``!!binary`` gives) without control
characters."""


def load_yaml(path: str | Path, error_cls: type[DamperReportError] = RuleError) -> tuple[Any, LineMap]:
    """Read a YAML file as ``yaml.safe_load`` would, with the line of every key path.

    Bounded whatever the file claims: at most ``MAX_BYTES`` bytes, ``MAX_DEPTH`` levels and
    ``MAX_NODES`` values after alias expansion. Raises ``error_cls`` (one line) on a missing
    or unreadable file, a syntax error, a bad tagged value, a duplicate key or a limit."""
    name = str(path)
    text = _read_text(Path(path), name, error_cls)
    try:
        try:
            node, data = _parse(text, name, error_cls, _LOADER)
        except yaml.YAMLError:  # libyaml refused it: the Python parser says why, as it always did
            node, data = _parse(text, name, error_cls, yaml.SafeLoader)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line = mark.line + 1 if mark else 1
        raise error_cls(f"{name}:{line} YAML syntax error: "
                        f"{printable(str(exc.problem or exc.context))}") from None
    except yaml.YAMLError as exc:
        raise error_cls(f"{name}: YAML syntax error: {printable(str(exc))}") from None
    _check_strings(data, name, error_cls)
    entries: dict[KeyPath, tuple[str, int]] = {(): (name, 1)}
    if node is not None:
        _walk(node, (), name, entries, error_cls, yaml.SafeLoader(""))
    return data, LineMap(entries)


def _parse(text: str, name: str, error_cls: type, loader_cls: type) -> tuple[yaml.Node | None, Any]:
    """The document's node and values, the limits checked on the way (YAMLError on a
    syntax error)."""
    _check_events(text, name, error_cls, loader_cls)
    loader = loader_cls(text)
    try:
        node = loader.get_single_node()
        if node is not None:
            _check_expansion(node, name, error_cls)
        return node, _construct(loader, node, name, error_cls)
    finally:
        loader.dispose()


def _construct(loader: yaml.BaseLoader, node: yaml.Node | None, name: str, error_cls: type) -> Any:
    """The document's values; a tagged value that cannot be built (``!!timestamp 2026-13-45``,
    ``!!int zz``, an integer of 5000 digits) is a one-line error."""
    if node is None:
        return None
    try:
        return loader.construct_document(node)
    except (ValueError, TypeError, OverflowError) as exc:
        why = (f"an integer of more than {sys.get_int_max_str_digits()} digits"
               if "integer string conversion" in str(exc) else _one_line(exc))
        raise error_cls(f"{name}: YAML value that cannot be read: {why}") from None


def _one_line(exc: Exception) -> str:
    text = printable(str(exc))
    return text if len(text) <= 120 else text[:119] + "…"


def _read_text(path: Path, name: str, error_cls: type) -> str:
    """The file's text (UTF-8), refused beyond ``MAX_BYTES`` or with control characters."""
    try:
        if not stat.S_ISREG(path.stat().st_mode):   # a FIFO would block the read for ever
            raise error_cls(f"{name}: not a regular file; expected a YAML file")
        with path.open("rb") as handle:
            raw = handle.read(MAX_BYTES + 1)
    except FileNotFoundError:
        raise error_cls(f"{name}: file not found") from None
    except OSError as exc:
        raise error_cls(f"{name}: cannot read the file ({exc.strerror or exc})") from None
    if len(raw) > MAX_BYTES:
        raise error_cls(f"{name}: file larger than {MAX_BYTES // 1000} kB; expected a YAML file")
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise error_cls(f"{name}: not UTF-8 text (byte {exc.start + 1}); save the file as "
                        "UTF-8") from None
    bad = re.search(r"[^\t\n\r\x20-\x7e\x85\xa0-\ud7ff\ue000-\ufffd\U00010000-\U0010ffff]", text)
    if bad:
        line = text.count("\n", 0, bad.start()) + 1
        raise error_cls(f"{name}:{line} character U+{ord(bad.group()):04X} is not allowed in "
                        "YAML (a control character or a form feed)")
    return text


def _check_events(text: str, name: str, error_cls: type, loader_cls: type) -> None:
    """Nesting at most ``MAX_DEPTH`` deep, checked on the parser's event stream (which does
    not recurse) before any node is built."""
    depth = 0
    for event in yaml.parse(text, Loader=loader_cls):
        if isinstance(event, (yaml.MappingStartEvent, yaml.SequenceStartEvent)):
            depth += 1
            if depth > MAX_DEPTH:
                line = event.start_mark.line + 1
                raise error_cls(f"{name}:{line} nested more than {MAX_DEPTH} levels deep")
        elif isinstance(event, (yaml.MappingEndEvent, yaml.SequenceEndEvent)):
            depth -= 1


def _check_expansion(root: yaml.Node, name: str, error_cls: type) -> None:
    """At most ``MAX_NODES`` values once aliases are expanded, and no alias inside itself.

    Sizes are computed once per node (aliases share nodes), so this costs the size of the
    file, not of the expansion."""
    size: dict[int, int] = {}
    stack: list[tuple[yaml.Node, bool]] = [(root, False)]
    open_nodes: set[int] = set()
    while stack:
        node, children_done = stack.pop()
        key = id(node)
        if children_done:
            open_nodes.discard(key)
            size[key] = 1 + sum(size[id(c)] for c in _subnodes(node))
            if size[key] > MAX_NODES:
                raise error_cls(f"{name}:{node.start_mark.line + 1} more than {MAX_NODES} "
                                "values once its aliases are expanded")
            continue
        if key in size:
            continue
        if key in open_nodes:
            raise error_cls(f"{name}:{node.start_mark.line + 1} an alias refers to the value "
                            "that contains it")
        open_nodes.add(key)
        stack.append((node, True))
        stack.extend((c, False) for c in _subnodes(node) if id(c) not in size)


def _subnodes(node: yaml.Node) -> list[yaml.Node]:
    if isinstance(node, yaml.MappingNode):
        return [n for pair in node.value for n in pair]
    if isinstance(node, yaml.SequenceNode):
        return list(node.value)
    return []


def _check_strings(data: Any, name: str, error_cls: type) -> None:
    """No lone surrogate (``"\\ud800"``) in any text: it could not be written out again."""
    stack = [data]
    seen: set[int] = set()
    while stack:
        item = stack.pop()
        if id(item) in seen:
            continue
        seen.add(id(item))
        if isinstance(item, str):
            if re.search(r"[\ud800-\udfff]", item):
                raise error_cls(f"{name}: text {excerpt(item)} holds an invalid character (a "
                                "lone UTF-16 surrogate)")
        elif isinstance(item, dict):
            stack.extend(item.keys())
            stack.extend(item.values())
        elif isinstance(item, (list, tuple, set, frozenset)):
            stack.extend(item)


def _walk(node: yaml.Node, path: KeyPath, name: str, entries: dict, error_cls: type,
          keys: yaml.SafeLoader) -> None:
    """The line of every key path below ``node``; ``keys`` builds the key objects."""
    if isinstance(node, yaml.MappingNode):
        seen: dict[Any, int] = {}
        for key_node, value_node in node.value:
            key = keys.construct_object(key_node)
            line = key_node.start_mark.line + 1
            if key in seen and key != "<<":
                raise error_cls(
                    f"{name}:{line} {format_path(path + (key,))}: duplicate key "
                    f"(first on line {seen[key]})"
                )
            seen[key] = line
            entries[path + (key,)] = (name, line)
            _walk(value_node, path + (key,), name, entries, error_cls, keys)
    elif isinstance(node, yaml.SequenceNode):
        for i, item in enumerate(node.value):
            entries[path + (i,)] = (name, item.start_mark.line + 1)
            _walk(item, path + (i,), name, entries, error_cls, keys)


def load_yaml_extending(
    path: str | Path,
    search: Sequence[Path] = (),
    error_cls: type[DamperReportError] = RuleError,
    confine: bool = False,
) -> tuple[Any, LineMap]:
    """``load_yaml`` plus ``extends: parent.yaml``: the parent (found relative to the child's
    folder, then in each folder of ``search``; its ``.yaml`` may be left out, as in
    ``extends: sample-vehicle``) is loaded first and the child merged over it — mappings
    merge recursively, lists and scalars replace. Chains are followed (at most
    ``MAX_EXTENDS``); a cycle is an error. The ``extends`` key does not appear in the result.

    With ``confine`` a parent must lie inside the folder of ``path`` or of one of ``search``
    (after resolving links): a file cannot make the tool read files elsewhere."""
    path = Path(path)
    roots = (path.resolve().parent, *(Path(f).resolve() for f in search)) if confine else None
    return _load_chain(path, str(path), search, error_cls, (), roots)


def inside(path: Path, roots: Sequence[Path]) -> bool:
    """Whether ``path`` (links resolved) lies in one of the folders ``roots``."""
    real = path.resolve()
    return any(real.is_relative_to(root) for root in roots)


def _load_chain(
    path: Path, name: str, search: Sequence[Path], error_cls: type, chain: tuple[Path, ...],
    roots: Sequence[Path] | None,
) -> tuple[Any, LineMap]:
    data, lines = load_yaml(name, error_cls)
    if not isinstance(data, dict) or "extends" not in data:
        return data, lines
    parent_ref = data["extends"]
    where = f"{name}:{lines.where(('extends',))[1]} extends"
    if not isinstance(parent_ref, str) or not parent_ref:
        raise error_cls(f"{where}: expected a file name, got {excerpt(parent_ref)}")
    folders = (path.parent, *search)
    names = (parent_ref,) if parent_ref.endswith(".yaml") else (parent_ref, f"{parent_ref}.yaml")
    try:
        parent = next((f / n for f in folders for n in names if (f / n).is_file()), None)
    except (OSError, ValueError):  # a name with a NUL byte, or too long for the system
        parent = None
    if parent is None:
        looked = ", ".join(str(f) for f in folders)
        raise error_cls(f"{where}: cannot find {excerpt(parent_ref)} (looked in {looked})")
    if roots is not None and not inside(parent, roots):
        raise error_cls(f"{where}: {excerpt(parent_ref)} is outside the folders a template may "
                        f"read ({', '.join(str(r) for r in roots)})")
    chain = chain + (path.resolve(),)
    if parent.resolve() in chain:
        cycle = " → ".join(p.name for p in (*chain, parent.resolve()))
        raise error_cls(f"{where}: cycle of extends ({cycle})")
    if len(chain) >= MAX_EXTENDS:
        raise error_cls(f"{where}: more than {MAX_EXTENDS} files in the chain of extends")
    parent_name = str(parent)
    base, base_lines = _load_chain(parent, parent_name, search, error_cls, chain, roots)
    if not isinstance(base, dict):
        raise error_cls(f"{where}: {parent_name} is not a mapping of keys")
    child = {k: v for k, v in data.items() if k != "extends"}
    merged = merge(base, child)
    entries = {
        p: lines.entries.get(p) or base_lines.entries[p] for p in _paths(merged) if p != ("extends",)
    }
    entries[()] = (name, 1)
    return merged, LineMap(entries)


def merge(base: Any, over: Any) -> Any:
    """``over`` merged onto ``base``: dicts recursively, anything else replaced by ``over``."""
    if isinstance(base, dict) and isinstance(over, dict):
        out = dict(base)
        for key, value in over.items():
            out[key] = merge(base[key], value) if key in base else value
        return out
    return over


def _paths(data: Any, prefix: KeyPath = ()) -> Iterable[KeyPath]:
    yield prefix
    if isinstance(data, dict):
        for key, value in data.items():
            yield from _paths(value, prefix + (key,))
    elif isinstance(data, list):
        for i, value in enumerate(data):
            yield from _paths(value, prefix + (i,))


def problems(model_cls: type[M], data: Any, path: str | Path, lines: LineMap) -> tuple[M | None, list[str]]:
    """Validate ``data`` with the pydantic model ``model_cls``: the model, or ``None`` and every
    problem as ``file:line key.path: what was expected``, in file order."""
    try:
        return pydantic.TypeAdapter(model_cls).validate_python(data), []
    except pydantic.ValidationError as exc:
        errors = [(_data_path(data, err["loc"], err["type"]), err) for err in exc.errors()]
    # a list whose items failed is also "too short" after validation: report only the items
    errors = [(keys, err) for keys, err in errors if err["type"] != "too_short" or not any(
        len(other) > len(keys) and other[:len(keys)] == keys for other, _ in errors)]
    found = [_problem(model_cls, str(path), lines, keys, err) for keys, err in errors]
    found.sort(key=lambda item: (item[0], item[1]))
    return None, list(dict.fromkeys(text for _, _, text in found))


def validate(
    model_cls: type[M],
    data: Any,
    path: str | Path,
    lines: LineMap,
    error_cls: type[DamperReportError] = RuleError,
) -> M:
    """Validate ``data`` with ``model_cls``; raise one ``error_cls`` of one line: the first
    problem and how many more (``first_problem``)."""
    model, found = problems(model_cls, data, path, lines)
    if model is None:
        raise error_cls(first_problem(found))
    return model


def first_problem(found: Sequence[str], lister: str = "") -> str:
    """The first of the problems ``found`` (each one line), and how many more there are, on
    one line; ``lister`` names the command that lists them all."""
    if len(found) == 1:
        return found[0]
    tail = f"; {lister} lists them all" if lister else ""
    return f"{found[0]} (and {count_problems(len(found) - 1, 'more ')}{tail})"


def count_problems(n: int, what: str = "") -> str:
    """``1 problem``, ``3 problems`` (``what`` before the noun: ``3 more problems``)."""
    return f"{n} {what}problem{'' if n == 1 else 's'}"


def _problem(model_cls: type, name: str, lines: LineMap, keys: KeyPath, err: Mapping) -> tuple[str, int, str]:
    file, line = lines.where(keys) if lines.entries else (name, 1)
    return file, line, f"{file}:{line} {format_path(keys)}: {_describe(model_cls, keys, err)}"


def _data_path(data: Any, loc: Sequence[str | int], kind: str) -> KeyPath:
    """The part of a pydantic error location that names keys of the data (drops union tags)."""
    out: list[str | int] = []
    current = data
    for i, part in enumerate(loc):
        if isinstance(current, dict) and part in current:
            current = current[part]
        elif isinstance(current, list) and isinstance(part, int) and 0 <= part < len(current):
            current = current[part]
        elif i == len(loc) - 1 and kind in ("missing", "missing_argument"):
            pass
        else:
            continue
        out.append(part)
    return tuple(out)


_EXPECTED = {
    "float": "expected a number",
    "finite": "expected a finite number",
    "int": "expected a whole number",
    "bool": "expected true or false",
    "string": "expected text",
    "dict": "expected a mapping of keys",
    "list": "expected a list",
    "tuple": "expected a list",
    "dataclass": "expected a mapping of keys",
    "model": "expected a mapping of keys",
}


def _describe(model_cls: type, keys: KeyPath, err: Mapping) -> str:
    kind: str = err["type"]
    got = err.get("input")
    if kind in ("missing", "missing_argument"):
        return "missing (required)"
    if kind in ("extra_forbidden", "unexpected_keyword_argument"):
        key = str(keys[-1]) if keys else ""
        allowed = sorted(_allowed_keys(model_cls, keys[:-1]))
        hint = difflib.get_close_matches(key, allowed, n=1)
        tail = f"did you mean {hint[0]!r}?" if hint else f"expected one of {', '.join(allowed)}"
        return f"unknown key {key!r}; {tail}"
    if kind == "literal_error":
        return f"expected {err['ctx']['expected']}, got {excerpt(got)}"
    if kind == "too_short":
        return f"expected at least {err['ctx']['min_length']} entries, got {err['ctx']['actual_length']}"
    if kind == "too_long":
        return f"expected at most {err['ctx']['max_length']} entries, got {err['ctx']['actual_length']}"
    if kind in ("value_error", "assertion_error"):
        return _one_line(err["ctx"]["error"])
    base = kind.split("_")[0]
    if base in _EXPECTED:
        return f"{_EXPECTED[base]}, got {excerpt(got)}"
    return f"{err['msg'][0].lower()}{err['msg'][1:]}, got {excerpt(got)}"


def _allowed_keys(model_cls: type, keys: KeyPath) -> set[str]:
    """Field names of the model(s) that the data at ``keys`` is validated with."""
    candidates: list[Any] = [model_cls]
    for part in keys:
        candidates = [t for c in candidates for t in _children(c, part)]
    return {name for c in candidates for name in _fields(c)}


def _fields(tp: Any) -> dict[str, Any]:
    if isinstance(tp, type) and issubclass(tp, pydantic.BaseModel):
        return {f.alias or n: f.annotation for n, f in tp.model_fields.items()}
    if dataclasses.is_dataclass(tp):
        hints = typing.get_type_hints(tp)
        return {f.name: hints[f.name] for f in dataclasses.fields(tp)}
    return {}


def _children(tp: Any, part: str | int) -> list[Any]:
    origin = typing.get_origin(tp)
    if origin is typing.Annotated:
        return _children(typing.get_args(tp)[0], part)
    if origin in (typing.Union, types.UnionType):
        return [t for arg in typing.get_args(tp) for t in _children(arg, part)]
    if isinstance(part, str) and _fields(tp):
        field = _fields(tp).get(part)
        return [] if field is None else _flatten(field)
    args = typing.get_args(tp)
    if origin in (dict, Mapping) and len(args) == 2 and isinstance(part, str):
        return _flatten(args[1])
    if origin in (list, tuple, Sequence) and args and isinstance(part, int):
        return _flatten(args[0] if (origin is not tuple or args[-1] is Ellipsis) else args[min(part, len(args) - 1)])
    return []


def _flatten(tp: Any) -> list[Any]:
    origin = typing.get_origin(tp)
    if origin is typing.Annotated:
        return _flatten(typing.get_args(tp)[0])
    if origin in (typing.Union, types.UnionType):
        return [t for arg in typing.get_args(tp) for t in _flatten(arg)]
    return [tp]
