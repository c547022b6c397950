"""Validate plain YAML data into frozen, typed dataclasses, with errors that name the key.

Every config in symrl (train, eval, and each plugin's `params`) is a frozen dataclass whose type
hints are the schema.  Numeric bounds live in field metadata: {"min": a, "max": b} (inclusive),
{"gt": a, "lt": b} (exclusive); {"why": text} says why the upper bound is there.  Every integer is at most
MAX_INT and every float finite.  Errors read `FILE: dotted.key: what was expected`.
"""

from __future__ import annotations

import dataclasses
import math
import re
import types
import typing
from typing import Any, Literal

from symrl.errors import SpecError
from symrl.naming import closest

MAX_INT = 2 ** 31 - 1        # counts, sizes and seeds: what the numeric libraries index with
_FLOAT = re.compile(r"[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?")


def build(cls: type, data: Any, key: str, source: str, overridden: frozenset[str] = frozenset()) -> Any:
    """Turn `data` (a mapping from YAML) into an instance of dataclass `cls`.

    key: the dotted path of `data` in the spec (for messages); source: the file name;
    overridden: dotted keys that came from the command line (messages say so).
    """
    return _Builder(source, overridden).dataclass(cls, data, key)


def to_plain(value: Any) -> Any:
    """The inverse of `build`: dataclasses → dicts, tuples → lists (for YAML/JSON output)."""
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return {f.name: to_plain(getattr(value, f.name)) for f in dataclasses.fields(value)}
    if isinstance(value, (tuple, list)):
        return [to_plain(v) for v in value]
    return value


class _Builder:
    def __init__(self, source: str, overridden: frozenset[str]):
        self.source = source
        self.overridden = overridden

    def fail(self, key: str, message: str) -> SpecError:
        origin = " (from --set)" if key in self.overridden else ""
        return SpecError(f"{self.source}: {key}: {message}{origin}")

    def dataclass(self, cls: type, data: Any, key: str) -> Any:
        if data is None:
            data = {}
        if not isinstance(data, dict):
            raise self.fail(key, f"expected a mapping, got {_show(data)}")
        fields = {f.name: f for f in dataclasses.fields(cls) if f.init}
        hints = typing.get_type_hints(cls)
        for name in data:
            if name not in fields:
                raise self.fail(_join(key, str(name)), f"unknown key{closest(str(name), fields)} "
                                f"(expected one of {', '.join(fields)})")
        values = {}
        for name, f in fields.items():
            if name in data:
                values[name] = self.value(hints[name], data[name], _join(key, name), f.metadata)
        try:
            return cls(**values)
        except SpecError as exc:
            message = str(exc)
            if message.startswith("params."):  # plugins name keys relative to their params
                message = f"{key.rsplit('.params', 1)[0]}.{message}" if ".params" in key else message
            raise SpecError(f"{self.source}: {message}") from None
        except TypeError as exc:
            raise self.fail(key, str(exc)) from None

    def value(self, hint: Any, value: Any, key: str, meta: Any = None) -> Any:
        origin, args = typing.get_origin(hint), typing.get_args(hint)
        if hint is Any:
            return value
        if origin in (typing.Union, types.UnionType):
            if value is None and type(None) in args:
                return None
            options = [a for a in args if a is not type(None)]
            errors = []
            for option in options:
                try:
                    return self.value(option, value, key, meta)
                except SpecError as exc:
                    errors.append(exc)
            raise errors[0] if len(errors) == 1 else self.fail(
                key, f"expected {' or '.join(_name(o) for o in options)}, got {_show(value)}")
        if origin is Literal:
            if value not in args:
                hint_text = closest(str(value), [str(a) for a in args])
                raise self.fail(key, f"unknown value {_show(value)}{hint_text} "
                                f"(expected one of {', '.join(map(str, args))})")
            return value
        if dataclasses.is_dataclass(hint):
            return self.dataclass(hint, value, key)
        if origin is tuple:
            if not isinstance(value, (list, tuple)):
                raise self.fail(key, f"expected a list, got {_show(value)}")
            if len(args) == 2 and args[1] is Ellipsis:
                return tuple(self.value(args[0], v, f"{key}[{i}]") for i, v in enumerate(value))
            if len(value) != len(args):
                raise self.fail(key, f"expected a list of {len(args)} items, got {len(value)}")
            return tuple(self.value(a, v, f"{key}[{i}]") for i, (a, v) in enumerate(zip(args, value)))
        if origin is dict:
            if not isinstance(value, dict):
                raise self.fail(key, f"expected a mapping, got {_show(value)}")
            return {str(k): self.value(args[1], v, _join(key, str(k))) for k, v in value.items()}
        return self.scalar(hint, value, key, meta or {})

    def scalar(self, hint: type, value: Any, key: str, meta: Any) -> Any:
        if hint is bool:
            if not isinstance(value, bool):
                raise self.fail(key, f"expected true or false, got {_show(value)}")
            return value
        if hint is int:
            if isinstance(value, bool) or not isinstance(value, int):
                raise self.fail(key, f"expected an integer, got {_show(value)}")
        elif hint is float:
            if isinstance(value, str) and _FLOAT.fullmatch(value.strip()):
                value = float(value)  # YAML 1.1 reads 1e-3 (no dot) as a string
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise self.fail(key, f"expected a number, got {_show(value)}")
            value = float(value)
            if not math.isfinite(value):
                raise self.fail(key, f"expected a finite number, got {value}")
        elif hint is str:
            if not isinstance(value, str):
                raise self.fail(key, f"expected a string, got {_show(value)}")
            return value
        else:
            raise self.fail(key, f"unsupported config type {hint!r}")
        bounds = [("min", lambda v, b: v >= b, "≥"), ("max", lambda v, b: v <= b, "≤"),
                  ("gt", lambda v, b: v > b, ">"), ("lt", lambda v, b: v < b, "<")]
        for name, ok, sign in bounds:
            if name in meta and not ok(value, meta[name]):
                why = f" ({meta['why']})" if "why" in meta and name in ("max", "lt") else ""
                raise self.fail(key, f"expected a value {sign} {meta[name]:,}, got {value:,}{why}")
        if hint is int and abs(value) > MAX_INT:
            raise self.fail(key, f"expected an integer of at most {MAX_INT} in size, got {value}")
        return value


def _join(prefix: str, name: str) -> str:
    return f"{prefix}.{name}" if prefix else name


def _name(hint: Any) -> str:
    return getattr(hint, "__name__", str(hint))


def _show(value: Any) -> str:
    return "nothing" if value is None else f"{type(value).__name__} {value!r}"
