"""One loader for every YAML file (task, task suite, grasps, train and eval configs).

A file is read with `read_yaml` and checked against a schema with `validate`: a dataclass
or pydantic model whose annotations carry the rules (the field types below). pydantic
does the checking; every failure becomes one `ConfigError` line naming the file and the
field path, e.g. `configs/tasks/x.yaml: planner.fold_step: must be > 0, got 0`.

Numbers, booleans and strings are strict: `bool("false")`, `int(1.5)` or a float given as
the string "0.5" would be silent wrong answers, so they are errors. Floats are finite.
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
# Every schema forbids unknown keys; put this in a dataclass as `__pydantic_config__`.
FORBID = ConfigDict(extra="forbid")


def read_yaml(path: str | Path) -> Any:
    """The YAML document in `path`; ConfigError (naming the file) when it cannot be read."""
    path = Path(path)
    if path.is_dir():
        raise ConfigError(f"{path}: is a folder, not a file")
    if not path.is_file():
        raise ConfigError(f"file not found: {path}")
    try:
        text = path.read_bytes().decode("utf-8")
    except UnicodeDecodeError:
        raise ConfigError(f"{path}: not a text file (is it binary?)") from None
    except OSError as exc:
        raise ConfigError(f"{path}: cannot read it ({exc.strerror})") from None
    try:
        return yaml.safe_load(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        raise ConfigError(f"{path}: not valid YAML{where}: {problem}") from None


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
    return f"{head}{what}, got {_short(got)}"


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
