"""Validation of the project's YAML configuration against declared schemas.

A schema is YAML too (``configs/schema/*.yaml``): every leaf declares its type, unit,
allowed range and a sentence of documentation, in the PX4 manner.  Leaves are mappings
that contain ``type``; every other mapping is a section whose keys are all required.

Leaf types::

    float | int | bool        scalars, with optional min / max (inclusive)
    str                       with optional ``choices``
    vec3                      three floats, optional min / max applied to each
    floats                    list of floats, optional ``length``, min / max for each
    ints                      list of integers, optional ``min_length``, min / max for each
    path                      file name, resolved relative to the YAML file it is in
    table                     list of rows, ``columns: [{name, unit, min, max}]``
    list                      list of mappings, each validated against ``items``
    union                     mapping chosen by its ``type`` key from ``variants``
    any                       a mapping of overrides, checked later against another schema

A config error names the file, the dotted key path, the value found and what is allowed.
Unknown keys are errors (a typo must never fall back to a default).
"""

from __future__ import annotations

import difflib
import math
import os
import re
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import yaml

SCHEMA_DIR = Path(__file__).resolve().parent / "schema"


class ConfigError(ValueError):
    """A configuration value is missing, unknown, mistyped or out of range."""

    def __init__(self, source: str, key: str, problem: str) -> None:
        self.source = source
        self.key = key
        self.problem = problem
        where = f"{source}: {key}" if key else source
        super().__init__(f"{where}: {problem}")

    def __reduce__(self) -> tuple:     # picklable across worker processes
        return (ConfigError, (self.source, self.key, self.problem))


# libyaml's parser where PyYAML was built with it: the same documents (every config here parses to
# the same objects either way), about 9x faster (0.09 s against 0.8 s for the 80 files of configs/,
# most of a node's start-up); its errors give the line and column without the pure parser's snippet
_SafeBase: type = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


class _UniqueKeyLoader(_SafeBase):
    """SafeLoader that refuses duplicate keys instead of silently keeping the last."""


def _construct_mapping(loader: _UniqueKeyLoader, node: yaml.MappingNode, deep: bool = False) -> dict:
    mapping: dict = {}
    for key_node, value_node in node.value:
        key = loader.construct_object(key_node, deep=deep)
        if key in mapping:
            raise yaml.constructor.ConstructorError(
                None, None, f"duplicate key {key!r}", key_node.start_mark
            )
        mapping[key] = loader.construct_object(value_node, deep=deep)
    return mapping


_UniqueKeyLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_mapping)

# PyYAML follows YAML 1.1, where ``1e-6`` and ``1.0e5`` are strings. Numbers written that way
# in a config are meant as numbers (YAML 1.2 agrees), so resolve them as floats.
_FLOAT_RE = re.compile(
    r"""^(?:[-+]?(?:[0-9][0-9_]*)(?:\.[0-9_]*)?(?:[eE][-+]?[0-9]+)?
    |[-+]?\.[0-9_]+(?:[eE][-+]?[0-9]+)?
    |[-+]?\.(?:inf|Inf|INF)
    |\.(?:nan|NaN|NAN))$""",
    re.X,
)
_UniqueKeyLoader.yaml_implicit_resolvers = {
    k: [(tag, rx) for tag, rx in v if tag != "tag:yaml.org,2002:float"]
    for k, v in yaml.SafeLoader.yaml_implicit_resolvers.items()
}
_UniqueKeyLoader.add_implicit_resolver("tag:yaml.org,2002:float", _FLOAT_RE, list("-+0123456789."))


def read_yaml(path: str | os.PathLike) -> Any:
    """Read one YAML file; syntax errors and duplicate keys become ConfigError."""
    p = Path(path)
    if p.exists() and not p.is_file():
        raise ConfigError(str(p), "", "not a regular file (a YAML text file is expected)")
    try:
        text = p.read_text(encoding="utf-8")
    except OSError as exc:
        raise ConfigError(str(p), "", f"cannot read file ({exc.strerror})") from None
    except UnicodeDecodeError as exc:
        raise ConfigError(str(p), "", f"not a UTF-8 text file (byte 0x{exc.object[exc.start]:02x} at offset "
                                      f"{exc.start}); a YAML text file is expected") from None
    try:
        return yaml.load(text, Loader=_UniqueKeyLoader)  # noqa: S506 - SafeLoader subclass
    except yaml.YAMLError as exc:
        raise ConfigError(str(p), "", f"invalid YAML: {exc}") from None


_schema_cache: dict[str, dict] = {}


def load_schema(kind: str) -> dict:
    """The schema named ``kind`` from configs/schema/KIND.yaml (cached)."""
    if kind not in _schema_cache:
        path = SCHEMA_DIR / f"{kind}.yaml"
        if not path.exists():
            raise KeyError(f"no schema named {kind!r} in {SCHEMA_DIR}")
        _schema_cache[kind] = read_yaml(path)
    return _schema_cache[kind]


def _is_leaf(node: Mapping) -> bool:
    return isinstance(node, Mapping) and "type" in node and not isinstance(node["type"], Mapping)


def _range_text(spec: Mapping) -> str:
    unit = spec.get("unit", "")
    lo, hi = spec.get("min"), spec.get("max")
    u = f" {unit}" if unit and unit != "-" else ""
    if lo is not None and hi is not None:
        return f"[{lo}, {hi}]{u}"
    if lo is not None:
        return f">= {lo}{u}"
    if hi is not None:
        return f"<= {hi}{u}"
    return f"any finite value{u}"


class _Ctx:
    __slots__ = ("source", "base_dir")

    def __init__(self, source: str, base_dir: Path) -> None:
        self.source = source
        self.base_dir = base_dir

    def fail(self, key: str, problem: str) -> ConfigError:
        return ConfigError(self.source, key, problem)


def _number(ctx: _Ctx, key: str, value: Any, spec: Mapping, integer: bool) -> float | int:
    kind = "an integer" if integer else "a number"
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ctx.fail(key, f"must be {kind} in {_range_text(spec)}; got {value!r}")
    if integer and not isinstance(value, int):
        if not float(value).is_integer():
            raise ctx.fail(key, f"must be {kind} in {_range_text(spec)}; got {value!r}")
        value = int(value)
    if not integer:
        value = float(value)
        if not math.isfinite(value):
            raise ctx.fail(key, f"must be finite, {_range_text(spec)}; got {value!r}")
    lo, hi = spec.get("min"), spec.get("max")
    if (lo is not None and value < lo) or (hi is not None and value > hi):
        raise ctx.fail(key, f"out of range: {value!r} not in {_range_text(spec)}")
    return value


def _leaf(ctx: _Ctx, key: str, value: Any, spec: Mapping) -> Any:
    t = spec["type"]
    if t == "any":            # a nested override mapping, validated later against its own schema
        if not isinstance(value, Mapping):
            raise ctx.fail(key, f"must be a mapping (overrides); got {value!r}")
        return dict(value)
    if t == "scalar":         # a number, a string or a boolean (the value a check compares with)
        if value is not None and not isinstance(value, (str, int, float, bool)):
            raise ctx.fail(key, f"must be a number, a string or true/false; got {value!r}")
        return value
    if t == "scalars":
        if not isinstance(value, list) or not all(isinstance(v, (str, int, float, bool)) for v in value):
            raise ctx.fail(key, f"must be a list of numbers, strings or true/false; got {value!r}")
        return list(value)
    if t == "float":
        if value is None and spec.get("nullable"):
            return None
        return _number(ctx, key, value, spec, integer=False)
    if t == "int":
        return _number(ctx, key, value, spec, integer=True)
    if t == "bool":
        if not isinstance(value, bool):
            raise ctx.fail(key, f"must be true or false; got {value!r}")
        return value
    if t == "str":
        if not isinstance(value, str):
            raise ctx.fail(key, f"must be a string; got {value!r}")
        choices = spec.get("choices")
        if choices is not None and value not in choices:
            raise ctx.fail(key, f"{value!r} is not one of {', '.join(map(str, choices))}")
        return value
    if t in ("vec3", "floats"):
        length = 3 if t == "vec3" else spec.get("length")
        if not isinstance(value, list) or (length is not None and len(value) != length):
            n = f"{length} " if length is not None else ""
            raise ctx.fail(key, f"must be a list of {n}numbers in {_range_text(spec)}; got {value!r}")
        if t == "floats" and spec.get("min_length") and len(value) < spec["min_length"]:
            raise ctx.fail(key, f"needs at least {spec['min_length']} numbers; got {len(value)}")
        return [_number(ctx, f"{key}[{i}]", v, spec, integer=False) for i, v in enumerate(value)]
    if t == "ints":
        if not isinstance(value, list) or len(value) < spec.get("min_length", 0):
            raise ctx.fail(key, f"must be a list of at least {spec.get('min_length', 0)} integers "
                                f"in {_range_text(spec)}; got {value!r}")
        return [_number(ctx, f"{key}[{i}]", v, spec, integer=True) for i, v in enumerate(value)]
    if t == "path":
        if not isinstance(value, str) or not value:
            raise ctx.fail(key, f"must be a file name; got {value!r}")
        p = Path(value)
        if not p.is_absolute():
            p = (ctx.base_dir / p).resolve()
        if not p.is_file():
            raise ctx.fail(key, f"file not found: {value!r} (looked for {p})")
        return str(p)
    if t == "table":
        return _table(ctx, key, value, spec)
    if t == "list":
        if not isinstance(value, list):
            raise ctx.fail(key, f"must be a list; got {value!r}")
        lo, hi = spec.get("min_length", 0), spec.get("max_length")
        if len(value) < lo or (hi is not None and len(value) > hi):
            raise ctx.fail(key, f"must have {lo}..{hi if hi is not None else 'any'} items; got {len(value)}")
        return [_node(ctx, f"{key}[{i}]", v, spec["items"]) for i, v in enumerate(value)]
    if t == "union":
        if not isinstance(value, Mapping) or "type" not in value:
            raise ctx.fail(key, f"must be a mapping with 'type' one of {', '.join(spec['variants'])}")
        variant = value["type"]
        if variant not in spec["variants"]:
            raise ctx.fail(f"{key}.type", f"{variant!r} is not one of {', '.join(spec['variants'])}")
        body = {k: v for k, v in value.items() if k != "type"}
        out = _node(ctx, key, body, spec["variants"][variant] or {})
        out["type"] = variant
        return out
    raise ValueError(f"schema error at {key}: unknown type {t!r}")


def _table(ctx: _Ctx, key: str, value: Any, spec: Mapping) -> list[list[float]]:
    cols = spec["columns"]
    if not isinstance(value, list) or len(value) < spec.get("min_rows", 1):
        raise ctx.fail(key, f"must be a list of at least {spec.get('min_rows', 1)} rows "
                            f"[{', '.join(c['name'] for c in cols)}]; got {value!r}")
    rows = []
    for i, row in enumerate(value):
        if not isinstance(row, list) or len(row) != len(cols):
            raise ctx.fail(f"{key}[{i}]", f"must be a row of {len(cols)} numbers "
                                          f"[{', '.join(c['name'] for c in cols)}]; got {row!r}")
        rows.append([_number(ctx, f"{key}[{i}].{c['name']}", v, c, integer=False) for v, c in zip(row, cols)])
    if spec.get("increasing"):
        first = [r[0] for r in rows]
        for i in range(1, len(first)):
            if first[i] <= first[i - 1]:
                raise ctx.fail(f"{key}[{i}].{cols[0]['name']}",
                               f"must increase strictly down the table; {first[i]} follows {first[i - 1]}")
    return rows


def _node(ctx: _Ctx, key: str, value: Any, spec: Any) -> Any:
    if _is_leaf(spec):
        return _leaf(ctx, key, value, spec)
    if not isinstance(value, Mapping):
        raise ctx.fail(key or "(top level)", f"must be a mapping with keys {', '.join(spec)}; got {value!r}")
    out: dict[str, Any] = {}
    for name in value:
        if name not in spec:
            close = difflib.get_close_matches(str(name), list(spec), n=1)
            hint = f" (did you mean {close[0]!r}?)" if close else ""
            raise ctx.fail(_join(key, str(name)), f"unknown key{hint}; allowed here: {', '.join(spec)}")
    for name, sub in spec.items():
        k = _join(key, name)
        if name not in value:
            if _is_leaf(sub) and "default" in sub:
                out[name] = sub["default"]
                continue
            raise ctx.fail(k, f"missing key ({_describe(sub)})")
        out[name] = _node(ctx, k, value[name], sub)
    return out


def _describe(spec: Any) -> str:
    if _is_leaf(spec):
        doc = spec.get("doc", "")
        t = spec["type"]
        rng = _range_text(spec) if t in ("float", "int", "vec3", "floats", "ints") else t
        return f"{rng}: {doc}" if doc else rng
    return "a section with keys " + ", ".join(spec)


def _join(a: str, b: str) -> str:
    return f"{a}.{b}" if a else b


def validate(kind: str, data: Any, source: str, base_dir: str | os.PathLike | None = None) -> dict:
    """Validate ``data`` against the schema ``kind``; returns a cleaned copy."""
    schema = load_schema(kind)
    ctx = _Ctx(source, Path(base_dir) if base_dir is not None else Path.cwd())
    out = _node(ctx, "", data, schema)
    if kind == "scenario" and out.get("sensors") == "perfect":
        # the thesis' sensors: every error zeroed, the scenario's own sensor overrides on top (here, not
        # in load(), so that a scenario validated from a dict, as sil sweep's variants are, gets them too)
        out["plant"] = deep_merge({"sensors": perfect_overrides("sensors")}, out["plant"])
    return out


def deep_merge(base: Mapping, override: Mapping) -> dict:
    """A copy of ``base`` with ``override`` merged in; mappings merge, anything else replaces."""
    out = dict(base)
    for k, v in override.items():
        if isinstance(v, Mapping) and isinstance(out.get(k), Mapping):
            out[k] = deep_merge(out[k], v)
        else:
            out[k] = v
    return out


def perfect_overrides(kind: str = "sensors") -> dict:
    """Overrides setting every key its schema marks ``error: true`` to 0: the thesis' perfect
    sensors (no noise, bias, latency, dropout, misalignment or scale error), whatever the defaults."""
    def walk(spec: Mapping) -> dict:
        out: dict = {}
        for k, v in spec.items():
            if not isinstance(v, Mapping):
                continue
            if _is_leaf(v):
                if v.get("error"):
                    out[k] = 0.0
            else:
                sub = walk(v)
                if sub:
                    out[k] = sub
        return out
    return walk(load_schema(kind))


def load(kind: str, path: str | os.PathLike, overrides: Mapping | None = None,
         overrides_source: str | None = None) -> dict:
    """Read, merge overrides into, and validate one config file of schema ``kind``.

    Unknown override keys are reported against ``overrides_source`` so that a scenario's
    typo names the scenario file, not the base file.
    """
    p = Path(path)
    data = read_yaml(p)
    if not isinstance(data, Mapping):
        raise ConfigError(str(p), "", "must be a YAML mapping at the top level")
    if overrides:
        src = overrides_source or "overrides"
        schema = load_schema(kind)
        _check_override_keys(src, "", overrides, schema)
        data = deep_merge(data, overrides)
        out = validate(kind, data, f"{p} (with overrides from {src})", p.parent)
    else:
        out = validate(kind, data, str(p), p.parent)
    return out


def _check_override_keys(source: str, key: str, over: Mapping, spec: Any) -> None:
    if _is_leaf(spec) or not isinstance(over, Mapping):
        return
    for name, v in over.items():
        if name not in spec:
            close = difflib.get_close_matches(str(name), list(spec), n=1)
            hint = f" (did you mean {close[0]!r}?)" if close else ""
            raise ConfigError(source, _join(key, str(name)),
                              f"unknown key{hint}; allowed here: {', '.join(spec)}")
        _check_override_keys(source, _join(key, name), v, spec[name])


def describe_schema(kind: str) -> list[tuple[str, str, str, str]]:
    """Rows (key, type, unit and range, doc) for documentation tables."""
    rows: list[tuple[str, str, str, str]] = []

    def walk(prefix: str, spec: Any) -> None:
        if _is_leaf(spec):
            t = spec["type"]
            rng = _range_text(spec) if t in ("float", "int", "vec3", "floats", "ints") else spec.get("unit", "")
            rows.append((prefix, t, rng, spec.get("doc", "")))
            return
        for k, v in spec.items():
            walk(_join(prefix, k), v)

    walk("", load_schema(kind))
    return rows
