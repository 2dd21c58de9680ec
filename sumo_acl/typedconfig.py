"""Typed, validated TOML configuration: frozen dataclasses loaded from nested tables.

Every setting of a run lives in a frozen dataclass. A field states its allowed range in its
metadata (see :func:`setting`); :func:`load` walks a parsed TOML mapping into the dataclass
tree and rejects, with the dotted key, the value and what is allowed, any unknown key, wrong
type or out-of-range value. :func:`dumps` writes such a tree back as TOML.
"""

from __future__ import annotations

import dataclasses
import math
import os
import sys
import types
import typing
from collections.abc import Mapping
from pathlib import Path
from typing import Any, Literal, TypeVar, Union, get_args, get_origin, get_type_hints

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - exercised on Python 3.10 only
    import tomli as tomllib

T = TypeVar("T")


class ConfigError(ValueError):
    """A configuration value that is missing, unknown, of the wrong type or out of range."""


def setting(
    default: Any = dataclasses.MISSING,
    *,
    ge: float | None = None,
    gt: float | None = None,
    le: float | None = None,
    lt: float | None = None,
) -> Any:
    """A dataclass field with bounds checked at load time (applied to each element of tuples)."""
    bounds = {k: v for k, v in (("ge", ge), ("gt", gt), ("le", le), ("lt", lt)) if v is not None}
    if isinstance(default, (list, dict)):
        raise TypeError("use a tuple default for a sequence setting")
    return dataclasses.field(default=default, metadata={"bounds": bounds})


def _type_name(tp: Any) -> str:
    origin = get_origin(tp)
    if origin is Literal:
        return "one of " + ", ".join(repr(a) for a in get_args(tp))
    if origin is tuple:
        args = get_args(tp)
        if len(args) == 2 and args[1] is Ellipsis:
            return f"a list of {_type_name(args[0])}"
        return f"a list of {len(args)} values ({', '.join(_type_name(a) for a in args)})"
    if dataclasses.is_dataclass(tp):
        return "a table"
    return {bool: "true or false", int: "an integer", float: "a number", str: "a string"}.get(
        tp, str(tp)
    )


def _check_bounds(key: str, value: float, bounds: Mapping[str, float]) -> None:
    if isinstance(value, float) and not math.isfinite(value):
        raise ConfigError(f"{key} = {value!r}: must be a finite number")
    for name, limit in bounds.items():
        ok = {
            "ge": value >= limit,
            "gt": value > limit,
            "le": value <= limit,
            "lt": value < limit,
        }[name]
        if not ok:
            sign = {"ge": ">=", "gt": ">", "le": "<=", "lt": "<"}[name]
            raise ConfigError(f"{key} = {value!r}: must be {sign} {limit}")


def _convert(key: str, tp: Any, value: Any, bounds: Mapping[str, float]) -> Any:
    origin = get_origin(tp)
    if origin in (Union, types.UnionType):
        options = [a for a in get_args(tp) if a is not type(None)]
        if value is None and len(options) < len(get_args(tp)):
            return None
        tp, origin = options[0], get_origin(options[0])
    if dataclasses.is_dataclass(tp):
        if not isinstance(value, Mapping):
            raise ConfigError(f"{key} = {value!r}: expected a table")
        return _build(typing.cast(type, tp), value, key)
    if origin is Literal:
        allowed = get_args(tp)
        if value not in allowed or isinstance(value, bool):
            raise ConfigError(
                f"{key} = {value!r}: not allowed; allowed: {', '.join(map(repr, allowed))}"
            )
        return value
    if origin is tuple:
        args = get_args(tp)
        if not isinstance(value, (list, tuple)):
            raise ConfigError(f"{key} = {value!r}: expected {_type_name(tp)}")
        if len(args) == 2 and args[1] is Ellipsis:
            elem_types = [args[0]] * len(value)
        else:
            if len(value) != len(args):
                raise ConfigError(f"{key} = {value!r}: expected {_type_name(tp)}")
            elem_types = list(args)
        return tuple(
            _convert(f"{key}[{i}]", et, v, bounds)
            for i, (et, v) in enumerate(zip(elem_types, value, strict=True))
        )
    if tp is bool:
        if not isinstance(value, bool):
            raise ConfigError(f"{key} = {value!r}: expected true or false")
        return value
    if tp is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise ConfigError(f"{key} = {value!r}: expected an integer")
        _check_bounds(key, value, bounds)
        return value
    if tp is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ConfigError(f"{key} = {value!r}: expected a number")
        _check_bounds(key, float(value), bounds)
        return float(value)
    if tp is str:
        if not isinstance(value, str):
            raise ConfigError(f"{key} = {value!r}: expected a string")
        return value
    raise TypeError(f"unsupported setting type {tp!r} for {key}")  # a bug in a schema, not input


def _build(cls: type[T], data: Mapping[str, Any], prefix: str) -> T:
    fields = {f.name: f for f in dataclasses.fields(cls)}  # type: ignore[arg-type]
    hints = get_type_hints(cls)
    for key in data:
        if key not in fields:
            where = f"{prefix}.{key}" if prefix else key
            raise ConfigError(f"{where}: unknown key; allowed here: {', '.join(sorted(fields))}")
    kwargs: dict[str, Any] = {}
    for name, f in fields.items():
        key = f"{prefix}.{name}" if prefix else name
        if name not in data:
            if f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING:
                raise ConfigError(f"{key}: missing; expected {_type_name(hints[name])}")
            continue
        kwargs[name] = _convert(key, hints[name], data[name], f.metadata.get("bounds", {}))
    try:
        return cls(**kwargs)
    except ConfigError as err:
        raise ConfigError(f"{prefix + ': ' if prefix else ''}{err}") from None


def load(cls: type[T], data: Mapping[str, Any]) -> T:
    """Build and validate the dataclass ``cls`` from a parsed TOML mapping."""
    return _build(cls, data, "")


def check(obj: T, what: str) -> T:
    """``obj`` (a dataclass tree built in code) held to the checks of a loaded file.

    Errors start with ``what`` (e.g. "scenario"), then name the field as a file's would.
    """
    try:
        return load(type(obj), dataclasses.asdict(obj))  # type: ignore[call-overload]
    except ConfigError as err:
        raise ConfigError(f"{what}: {err}") from None


def missing_keys(cls: type, data: Mapping[str, Any], prefix: str = "") -> list[str]:
    """The settings of ``cls`` that ``data`` leaves out: a whole table by its name."""
    out: list[str] = []
    hints = get_type_hints(cls)
    for f in dataclasses.fields(cls):
        key = f"{prefix}{f.name}"
        tp = hints[f.name]
        table = dataclasses.is_dataclass(tp)
        if f.name not in data:
            out.append(f"[{key}]" if table else key)
        elif table and isinstance(data[f.name], Mapping):
            out += missing_keys(tp, data[f.name], key + ".")
    return out


#: The largest TOML file read (scenarios, specs and sweep files are a few kB).
MAX_TOML_BYTES = 1 << 20


def read_toml(path: str | Path) -> dict[str, Any]:
    """A TOML file's tables; every way it cannot be read is one error naming the file."""
    path = Path(path)
    # A device or a pipe (/dev/zero, a FIFO) would be read without end, or wait for a writer.
    if path.exists() and not path.is_dir() and not path.is_file() and str(path) != os.devnull:
        raise ConfigError(f"{path}: not a regular file, so not a TOML file")
    if path.is_file() and path.stat().st_size > MAX_TOML_BYTES:
        raise ConfigError(f"{path}: {path.stat().st_size} bytes; a TOML file here is at most 1 MB")
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise FileNotFoundError(f"{path}: no such file") from None
    except IsADirectoryError:
        raise ConfigError(f"{path}: a folder, not a TOML file") from None
    except UnicodeDecodeError:
        raise ConfigError(f"{path}: not UTF-8 text, so not a TOML file") from None
    except OSError as err:
        raise ConfigError(f"{path}: cannot read ({err.strerror or type(err).__name__})") from None
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        raise ConfigError(f"{path}: not valid TOML: {err}") from None
    except RecursionError:
        raise ConfigError(f"{path}: not valid TOML: nested too deeply") from None


def load_file(cls: type[T], path: str | Path, complete: str | None = None) -> T:
    """Read a TOML file into ``cls``; errors name the file and the offending key.

    With ``complete`` (a complete file to start from, for the message), a file that leaves
    any setting out is an error naming what is missing (checked after the values, so that a
    wrong value is reported as such).
    """
    path = Path(path)
    data = read_toml(path)
    try:
        built = load(cls, data)
    except ConfigError as err:
        raise ConfigError(f"{path}: {err}") from None
    missing = missing_keys(cls, data) if complete else []
    if missing:
        more = f" and {len(missing) - 8} more" if len(missing) > 8 else ""
        raise ConfigError(
            f"{path}: missing {', '.join(missing[:8])}{more}; this file must name every "
            f"section and setting (start from a copy of {complete})"
        )
    return built


def _toml_value(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)):
        return repr(value)
    if isinstance(value, str):
        return '"' + value.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(value, tuple):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    raise TypeError(f"cannot write {value!r} as TOML")


def dumps(obj: Any) -> str:
    """Write a dataclass tree (scalars, tuples, nested tables, tuples of tables) as TOML."""
    lines: list[str] = []

    def emit(node: Any, prefix: str) -> None:
        scalars: list[str] = []
        subs: list[tuple[str, Any, bool]] = []
        for f in dataclasses.fields(node):
            value = getattr(node, f.name)
            if value is None:
                continue
            if dataclasses.is_dataclass(value):
                subs.append((f.name, value, False))
            elif isinstance(value, tuple) and value and dataclasses.is_dataclass(value[0]):
                subs.append((f.name, value, True))
            else:
                scalars.append(f"{f.name} = {_toml_value(value)}")
        lines.extend(scalars)
        for name, value, is_array in subs:
            full = f"{prefix}{name}"
            if is_array:
                for item in value:
                    lines.extend(["", f"[[{full}]]"])
                    emit(item, full + ".")
            else:
                lines.extend(["", f"[{full}]"])
                emit(value, full + ".")

    emit(obj, "")
    return "\n".join(lines).lstrip("\n") + "\n"
