"""One loader for every YAML file (task, task suite, grasps, train and eval configs).

A file is read with `read_yaml` and checked against a schema with `validate`: a dataclass
or pydantic model whose annotations carry the rules (the field types below). pydantic
does the checking; every failure becomes one `ConfigError` line naming the file and the
field path, e.g. `configs/tasks/x.yaml: planner.fold_step: must be > 0, got 0`.

Numbers, booleans and strings are strict: `bool("false")`, `int(1.5)` or a float given as
the string "0.5" would be silent wrong answers, so they are errors. Floats are finite.

The YAML itself is bounded before anything is built from it (`read_yaml`): a file of at
most `MAX_FILE_BYTES`, nesting at most `MAX_DEPTH` deep, at most `MAX_NODES` values counted
with every alias expanded (so a few lines of aliases cannot stand for a billion values), no
alias to a value that contains it, and no key twice in one mapping (the second would
silently win). Each refusal is one line naming the file and the line.
"""

from __future__ import annotations

import dataclasses
import types
import typing
from functools import cache
from pathlib import Path
from typing import Annotated, Any, TypeVar

import yaml
from pydantic import ConfigDict, Field, Strict, TypeAdapter, ValidationError
from yaml.nodes import MappingNode, Node, ScalarNode, SequenceNode

T = TypeVar("T")


class ConfigError(ValueError):
    """A config file (or flag) is wrong; the message names the file and the field."""


# Field types for schemas.
Int = Annotated[int, Strict()]
PositiveInt = Annotated[int, Strict(), Field(gt=0)]
NonNegativeInt = Annotated[int, Strict(), Field(ge=0)]
SEED_MAX = 2**32 - 1  # what numpy, torch and OMPL all accept
Seed = Annotated[int, Strict(), Field(ge=0, le=SEED_MAX)]
Float = Annotated[float, Strict(), Field(allow_inf_nan=False)]  # an int is a float too
PositiveFloat = Annotated[float, Strict(), Field(gt=0, allow_inf_nan=False)]
NonNegativeFloat = Annotated[float, Strict(), Field(ge=0, allow_inf_nan=False)]
Str = Annotated[str, Strict()]
Name = Annotated[str, Strict(), Field(min_length=1)]
Bool = Annotated[bool, Strict()]
Fraction = Annotated[float, Strict(), Field(ge=0, le=1, allow_inf_nan=False)]


# Sizes an input sets (tasks drawn, network widths, samples): bounded where a larger value
# could only be a typo that allocates GBs or runs without end; the error names the bound.
def positive_int(at_most: int) -> Any:
    return Annotated[int, Strict(), Field(gt=0, le=at_most)]


def non_negative_int(at_most: int) -> Any:
    return Annotated[int, Strict(), Field(ge=0, le=at_most)]


# Every schema forbids unknown keys; put this in a dataclass as `__pydantic_config__`.
FORBID = ConfigDict(extra="forbid")


MAX_FILE_BYTES = 16 * 2**20  # the largest shipped file is under 20 KB
MAX_DEPTH = 64  # nested mappings and lists; the shipped files nest at most 6 deep
MAX_NODES = 1_000_000  # values, aliases expanded; the shipped files hold under 10 000


class _Refused(yaml.YAMLError):
    """A YAML file beyond the loader's bounds (or with a key twice); `line` is 1-based."""

    def __init__(self, line: int, problem: str):
        super().__init__(problem)
        self.line, self.problem = line, problem


class _BoundedLoader(yaml.SafeLoader):
    """yaml.SafeLoader that refuses, while composing, nesting past MAX_DEPTH and more than
    MAX_NODES nodes in the text (the composer recurses: 500 levels would be a RecursionError)."""

    def __init__(self, stream):
        super().__init__(stream)
        self._depth = 0
        self._nodes = 0

    def compose_node(self, parent, index):
        self._depth += 1
        self._nodes += 1
        mark = self.peek_event().start_mark
        if self._depth > MAX_DEPTH:
            raise _Refused(mark.line + 1, f"nested more than {MAX_DEPTH} deep")
        if self._nodes > MAX_NODES:
            raise _Refused(mark.line + 1, f"more than {MAX_NODES} values")
        try:
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1


MERGE_TAG = "tag:yaml.org,2002:merge"


def _check_tree(root: Node, loader: yaml.SafeLoader) -> None:
    """Refuse a node graph that aliases make too deep or too large, or that contains itself,
    and a mapping that has a key twice. Iterative: an alias chain may be long."""
    size: dict[int, int] = {}  # id(node) -> nodes below it, itself included, aliases expanded
    depth: dict[int, int] = {}
    open_: set[int] = set()  # on the current path: an alias back to one is a cycle
    stack: list[tuple[Node, bool, tuple]] = [(root, False, ())]
    while stack:
        node, done, loc = stack.pop()
        key = id(node)
        children = _children(node, loc, loader)
        if done:
            open_.discard(key)
            size[key] = 1 + sum(size[id(c)] for c, _ in children)
            depth[key] = 1 + max((depth[id(c)] for c, _ in children), default=0)
            line = node.start_mark.line + 1
            if depth[key] > MAX_DEPTH:
                raise _Refused(line, f"nested more than {MAX_DEPTH} deep (with its aliases expanded)")
            if size[key] > MAX_NODES:
                raise _Refused(line, f"more than {MAX_NODES} values (with its aliases expanded)")
            continue
        if key in size:
            continue
        if key in open_:
            raise _Refused(node.start_mark.line + 1, "an alias to a value that contains it")
        if isinstance(node, MappingNode):
            _check_keys(node, loc, loader)
        open_.add(key)
        stack.append((node, True, loc))
        stack.extend((c, False, at) for c, at in children if id(c) not in size)


def _scalar_key(node: Node, loader: yaml.SafeLoader) -> Any:
    """A mapping key as Python sees it (`1` and `0x1`, `a` and "a" are one key)."""
    if not isinstance(node, ScalarNode):
        return None
    try:
        key = loader.construct_object(node)
        hash(key)
        return key
    except (yaml.YAMLError, TypeError, ValueError):
        return (node.tag, node.value)


def _children(node: Node, loc: tuple, loader: yaml.SafeLoader) -> list[tuple[Node, tuple]]:
    """The nodes directly inside `node`, each with where it sits (its field path)."""
    if isinstance(node, SequenceNode):
        return [(n, loc + (i,)) for i, n in enumerate(node.value)]
    if isinstance(node, MappingNode):
        out = []
        for k, v in node.value:
            name = _scalar_key(k, loader)
            out += [(k, loc), (v, loc + (str(name),) if name is not None and k.tag != MERGE_TAG else loc)]
        return out
    return []


def _check_keys(node: MappingNode, loc: tuple, loader: yaml.SafeLoader) -> None:
    """A key given twice in one mapping (merge keys `<<` may be overridden: that is their use)."""
    seen: dict[Any, int] = {}
    for key_node, _ in node.value:
        if key_node.tag == MERGE_TAG or (key := _scalar_key(key_node, loader)) is None:
            continue
        line = key_node.start_mark.line + 1
        if key in seen:
            raise _Refused(line, f"{field_path(loc + (str(key),))}: given twice (first at line {seen[key]}); "
                                 "the second would silently win")
        seen[key] = line


def read_yaml(path: str | Path) -> Any:
    """The YAML document in `path`; ConfigError (naming the file) when it cannot be read,
    is not YAML, or is beyond the bounds above."""
    path = Path(path)
    if path.is_dir():
        raise ConfigError(f"{path}: is a folder, not a file")
    if not path.is_file():
        raise ConfigError(f"file not found: {path}")
    try:
        if path.stat().st_size > MAX_FILE_BYTES:
            raise ConfigError(f"{path}: larger than {MAX_FILE_BYTES // 2**20} MB; not read")
        text = path.read_bytes().decode("utf-8")
    except UnicodeDecodeError:
        raise ConfigError(f"{path}: not a text file (is it binary?)") from None
    except OSError as exc:
        raise ConfigError(f"{path}: cannot read it ({exc.strerror})") from None
    return parse_yaml(text, str(path))


def parse_yaml(text: str, where: str) -> Any:
    """The YAML document in `text`, with read_yaml's bounds; ConfigError names `where` and the
    line (the problem as PyYAML says it, never the file's text around it)."""
    loader = _BoundedLoader(text)
    try:
        node = loader.get_single_node()
        if node is None:
            return None
        _check_tree(node, loader)
        return loader.construct_document(node)
    except _Refused as exc:
        raise ConfigError(f"{where}: line {exc.line}: {exc.problem}") from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where_in = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        problem = getattr(exc, "problem", None) or type(exc).__name__
        raise ConfigError(f"{where}: not valid YAML{where_in}: {problem}") from None
    finally:
        loader.dispose()


def load(path: str | Path, schema: type[T]) -> T:
    """Read a YAML file and validate it into `schema` (an empty file is all defaults)."""
    data = read_yaml(path)
    return validate(schema, {} if data is None else data, str(path))


def validate(schema: type[T], data: Any, where: str, loc: tuple = ()) -> T:
    """`data` checked and built into `schema`; a ConfigError names `where` and the field.

    `loc` is where `data` sits in its file (("tasks", 3) for a suite's fourth task).
    """
    try:
        return _adapter(schema).validate_python(data)
    except ValidationError as exc:
        errors = exc.errors(include_url=False)
        # One line: an unknown key first (a misspelt key also explains a missing one), else
        # the first error.
        first = next((e for e in errors if e["type"] in UNKNOWN_KEY), errors[0])
        raise ConfigError(describe(first, schema, where, loc)) from None


UNKNOWN_KEY = ("extra_forbidden", "unexpected_keyword_argument")


def field_path(loc: tuple) -> str:
    """("tasks", 3, "planner", "seed") -> "tasks[3].planner.seed"."""
    out = ""
    for part in loc:
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else str(part))
    return out


def describe(err: dict, schema: type, where: str, loc: tuple = ()) -> str:
    """One line for a pydantic error: `where: field.path: what is wrong, got X`."""
    kind, ctx, got = err["type"], err.get("ctx") or {}, err.get("input")
    path = field_path(tuple(loc) + tuple(err["loc"]))
    head = f"{where}: {path}: " if path else f"{where}: "
    if kind in UNKNOWN_KEY:
        known = _known_fields(schema, tuple(err["loc"])[:-1])
        return f"{head}unknown field" + (f"; known: {', '.join(known)}" if known else "")
    if kind == "missing":
        return f"{head}required"
    if kind == "value_error":  # raised by a schema's own check: its message says it all
        return head + str(ctx.get("error", err["msg"]))
    what = {
        "greater_than": f"must be > {_bound(ctx.get('gt'))}",
        "greater_than_equal": f"must be >= {_bound(ctx.get('ge'))}",
        "less_than": f"must be < {_bound(ctx.get('lt'))}",
        "less_than_equal": f"must be <= {_bound(ctx.get('le'))}",
        "finite_number": "must be a finite number",
        "int_type": "must be an integer",
        "float_type": "must be a number",
        "bool_type": "must be true or false",
        "string_type": "must be a string",
        "string_too_short": "must not be empty",
        "literal_error": f"must be one of {ctx.get('expected')}",
        "too_short": f"must have at least {ctx.get('min_length')} item(s)",
        "too_long": f"must have at most {ctx.get('max_length')} item(s)",
        "dict_type": "must be a mapping",
        "model_type": "must be a mapping",
        "model_attributes_type": "must be a mapping",
        "dataclass_type": "must be a mapping",
        "list_type": "must be a list",
        "tuple_type": "must be a list",
    }.get(kind, err["msg"])
    # The whole document is quoted by kind only: a text file given as a config (a key file,
    # /etc/passwd) is one long string, and an error message must not repeat it.
    return f"{head}{what}, got {_short(got) if path else _kind_of(got)}"


def _kind_of(value: Any) -> str:
    """What a YAML document is, without its contents: 'a string of 70 characters', 'a list'."""
    if isinstance(value, str):
        return f"a string of {len(value)} characters (is it a YAML file of `key: value` lines?)"
    if isinstance(value, list):
        return f"a list of {len(value)} item(s)"
    if isinstance(value, (bool, int, float)) or value is None:
        return repr(value)
    return type(value).__name__


def _bound(x: Any) -> str:
    return f"{x:g}" if isinstance(x, float) else str(x)


def _short(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


@cache
def _adapter(schema: type) -> TypeAdapter:
    return TypeAdapter(schema)


def _strip(tp: Any) -> Any:
    """The type inside Annotated[...] and Optional[...]."""
    while True:
        origin = typing.get_origin(tp)
        if origin is Annotated:
            tp = typing.get_args(tp)[0]
        elif origin in (typing.Union, types.UnionType):
            args = [a for a in typing.get_args(tp) if a is not type(None)]
            if len(args) != 1:
                return tp
            tp = args[0]
        else:
            return tp


def _fields_of(tp: Any) -> dict[str, Any]:
    if dataclasses.is_dataclass(tp):
        return typing.get_type_hints(tp, include_extras=True)
    if hasattr(tp, "model_fields"):
        return {k: f.annotation for k, f in tp.model_fields.items()}
    return {}


def _known_fields(schema: type, loc: tuple) -> list[str]:
    """The field names of the schema at `loc` (for an unknown-key error), if it is a record."""
    tp: Any = schema
    try:
        for part in loc:
            tp = _strip(tp)
            if isinstance(part, int) or part not in _fields_of(tp):
                args = typing.get_args(tp)
                tp = args[-1] if args else None  # a list's, tuple's or dict's element
                if isinstance(part, str) and not args:
                    return []
            else:
                tp = _fields_of(tp)[part]
        return sorted(_fields_of(_strip(tp)))
    except (NameError, TypeError):  # a best-effort hint: the error itself is already named
        return []
