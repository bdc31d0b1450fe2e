"""Strict loading of frozen dataclasses from YAML/dict data.

Unknown keys, wrong types and non-finite numbers are rejected with an
:class:`~hand_drake.errors.InputError` whose message names the full field path
(``scenario.object.mass_kg``) and what is allowed. Missing keys take the dataclass
defaults, so a scenario file only says what differs from the defaults.
"""

from __future__ import annotations

import dataclasses
import math
import typing
from pathlib import Path

from hand_drake.errors import InputError


def load_yaml_file(path) -> dict:
    """Reads a YAML mapping from ``path`` (InputError on a missing or malformed file)."""
    import yaml

    path = Path(path)
    if not path.is_file():
        raise InputError(f"scenario file {str(path)!r} does not exist")
    try:
        data = yaml.safe_load(path.read_text(encoding="utf-8"))
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        where = f" at line {mark.line + 1}" if mark is not None else ""
        raise InputError(f"scenario file {str(path)!r} is not valid YAML{where}") from None
    except UnicodeDecodeError:
        raise InputError(f"scenario file {str(path)!r} is not UTF-8 text") from None
    if data is None:
        data = {}
    if not isinstance(data, dict):
        raise InputError(f"scenario file {str(path)!r} must hold a mapping of fields, got {type(data).__name__}")
    return data


def from_data(cls, data, path: str):
    """Builds dataclass ``cls`` from ``data`` (a mapping), recursively and strictly."""
    return _convert(cls, data, path)


def to_data(obj):
    """The plain-data (YAML/JSON-ready) form of a dataclass tree."""
    if dataclasses.is_dataclass(obj):
        return {f.name: to_data(getattr(obj, f.name)) for f in dataclasses.fields(obj)}
    if isinstance(obj, (list, tuple)):
        return [to_data(x) for x in obj]
    if isinstance(obj, dict):
        return {k: to_data(v) for k, v in obj.items()}
    return obj


def _type_name(tp) -> str:
    origin = typing.get_origin(tp)
    if origin is typing.Union:
        args = typing.get_args(tp)
        names = " or ".join(_type_name(a) for a in args if a is not type(None))
        return names + (" or null" if type(None) in args else "")
    if tp is bool:
        return "true or false"
    if origin in (tuple, list):
        args = typing.get_args(tp)
        inner = _type_name(args[0]) if args else "value"
        return f"list of {inner}"
    if origin is typing.Literal:
        return "one of " + ", ".join(repr(a) for a in typing.get_args(tp))
    if dataclasses.is_dataclass(tp):
        return "mapping"
    return getattr(tp, "__name__", str(tp))


def _convert(tp, value, path):
    origin = typing.get_origin(tp)
    if dataclasses.is_dataclass(tp):
        if not isinstance(value, dict):
            raise InputError(f"{path} must be a mapping, got {value!r}")
        hints = typing.get_type_hints(tp)
        fields = {f.name: f for f in dataclasses.fields(tp) if f.init}
        unknown = sorted(set(value) - set(fields))
        if unknown:
            raise InputError(
                f"{path}.{unknown[0]} is not a known field; allowed: {', '.join(sorted(fields))}")
        kwargs = {name: _convert(hints[name], value[name], f"{path}.{name}") for name in fields if name in value}
        try:
            return tp(**kwargs)
        except InputError as e:
            message = str(e)
            raise InputError(message if message.startswith(path) else f"{path}: {message}") from None
    if origin is typing.Union:
        args = typing.get_args(tp)
        if value is None and type(None) in args:
            return None
        non_none = [a for a in args if a is not type(None)]
        if len(non_none) == 1 and typing.get_origin(non_none[0]) in (tuple, list) and isinstance(value, (list, tuple)):
            # An optional list given as a list: its own message says more (how many entries).
            try:
                return _convert(non_none[0], value, path)
            except InputError as e:
                raise InputError(f"{e} (or null)") from None
        if len(non_none) == 1 and dataclasses.is_dataclass(non_none[0]) and isinstance(value, dict):
            return _convert(non_none[0], value, path)  # an optional mapping given: its own message names the field
        errors = []
        for a in non_none:
            try:
                return _convert(a, value, path)
            except InputError as e:
                errors.append(str(e))
        raise InputError(f"{path} must be {_type_name(tp)}, got {value!r}")
    if origin is typing.Literal:
        allowed = typing.get_args(tp)
        if value not in allowed:
            raise InputError(f"{path} must be one of {', '.join(repr(a) for a in allowed)}; got {value!r}")
        return value
    if origin in (tuple, list):
        if not isinstance(value, (list, tuple)):
            raise InputError(f"{path} must be a list, got {value!r}")
        args = typing.get_args(tp)
        if origin is tuple and args and args[-1] is not Ellipsis:
            if len(value) != len(args):
                raise InputError(f"{path} must have {len(args)} entries, got {len(value)}")
            items = [_convert(a, v, f"{path}[{i}]") for i, (a, v) in enumerate(zip(args, value))]
        else:
            inner = args[0] if args else typing.Any
            items = [_convert(inner, v, f"{path}[{i}]") for i, v in enumerate(value)]
        return tuple(items) if origin is tuple else items
    if origin is dict:
        if not isinstance(value, dict):
            raise InputError(f"{path} must be a mapping, got {value!r}")
        key_t, val_t = typing.get_args(tp) or (typing.Any, typing.Any)
        return {_convert(key_t, k, f"{path}"): _convert(val_t, v, f"{path}.{k}") for k, v in value.items()}
    if tp is typing.Any:
        return value
    if tp is dict:
        if not isinstance(value, dict):
            raise InputError(f"{path} must be a mapping, got {value!r}")
        return dict(value)
    if tp is bool:
        if not isinstance(value, bool):
            raise InputError(f"{path} must be true or false, got {value!r}")
        return value
    if tp is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise InputError(f"{path} must be an integer, got {value!r}")
        return value
    if tp is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise InputError(f"{path} must be a number, got {value!r}{_float_text_hint(value)}")
        if not math.isfinite(value):
            raise InputError(f"{path} must be a finite number, got {value!r}")
        return float(value)
    if tp is str:
        if not isinstance(value, str):
            raise InputError(f"{path} must be a string, got {value!r}")
        return value
    raise TypeError(f"typed_yaml cannot convert to {tp!r} at {path}")


def _float_text_hint(value) -> str:
    """A hint for a number YAML read as text: YAML 1.1 (PyYAML) reads ``1e9`` as a string;
    it needs a dot and a signed exponent, ``1.0e+9``."""
    if not isinstance(value, str):
        return ""
    try:
        float(value)
    except ValueError:
        return ""
    return " (YAML reads this as text: write a float with a dot and a signed exponent, e.g. 1.0e+9)"
