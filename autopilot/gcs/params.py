"""The autopilot's MAVLink parameters: the table of ``configs/params.yaml`` over the autopilot config.

Every gain and limit of ``configs/autopilot.yaml`` has a name of at most 16 characters; its type,
unit and bounds come from the config's schema, so the ground link refuses exactly what a config
file would. A text choice travels as an INT32 (its index in the schema's choices), a bool as 0/1;
integers are sent C-cast into the float field (MAV_PROTOCOL_CAPABILITY_PARAM_ENCODE_C_CAST), as
ArduPilot does.

The parameter file (``autopilot run --params FILE``) holds ``NAME: value`` lines; it is loaded
over the config at start and rewritten atomically (temporary file, fsync, rename) after each set.
"""

from __future__ import annotations

import copy
import difflib
import math
import os
from pathlib import Path

import configs
from autopilot.fileio import write_atomically
from configs import ConfigError
from configs.schema import load_schema, read_yaml

MAX_NAME = 16
FLOAT, INT, BOOL, ENUM = "float", "int", "bool", "enum"
# MAV_PARAM_TYPE values (common.xml) without importing pymavlink here
MAV_PARAM_TYPE_INT32 = 6
MAV_PARAM_TYPE_REAL32 = 9


class Param:
    __slots__ = ("name", "path", "index", "kind", "lo", "hi", "choices", "unit", "doc", "number")

    def __init__(self, name: str, path: tuple[str, ...], index: int | None, kind: str, lo: float, hi: float,
                 choices: tuple[str, ...], unit: str, doc: str, number: int) -> None:
        self.name, self.path, self.index, self.kind = name, path, index, kind
        self.lo, self.hi, self.choices, self.unit, self.doc, self.number = lo, hi, choices, unit, doc, number

    @property
    def key(self) -> str:
        k = ".".join(self.path)
        return f"{k}[{self.index}]" if self.index is not None else k

    @property
    def mav_type(self) -> int:
        return MAV_PARAM_TYPE_REAL32 if self.kind == FLOAT else MAV_PARAM_TYPE_INT32

    def range_text(self) -> str:
        if self.kind == ENUM:
            return ", ".join(f"{i}={c}" for i, c in enumerate(self.choices))
        if self.kind == BOOL:
            return "0, 1"
        lo = int(self.lo) if self.kind == INT else self.lo
        hi = int(self.hi) if self.kind == INT else self.hi
        return f"[{lo:g}, {hi:g}]"


def _split_key(source: str, key: str) -> tuple[tuple[str, ...], int | None]:
    index = None
    if key.endswith("]") and "[" in key:
        key, _, idx = key[:-1].partition("[")
        try:
            index = int(idx)
        except ValueError:
            raise ConfigError(source, key, f"bad index {idx!r}") from None
    return tuple(key.split(".")), index


class ParamTable:
    """Names, types and bounds of the parameters; reads and writes them in a config dict."""

    def __init__(self, table_path: str | os.PathLike | None = None) -> None:
        p = Path(table_path) if table_path is not None else configs.path("params.yaml")
        src = str(p)
        data = read_yaml(p)
        if not isinstance(data, dict) or "parameters" not in data:
            raise ConfigError(src, "", "needs a 'parameters' mapping")
        schema = load_schema("autopilot")
        self.params: list[Param] = []
        self.by_name: dict[str, Param] = {}
        self.not_parameters: dict[str, str] = dict(data.get("not_parameters") or {})
        for name, key in data["parameters"].items():
            if not isinstance(name, str) or not name or len(name) > MAX_NAME or not name.isascii():
                raise ConfigError(src, f"parameters.{name}", f"a name is 1 to {MAX_NAME} ASCII characters")
            if name in self.by_name:
                raise ConfigError(src, f"parameters.{name}", "duplicate name")
            path, index = _split_key(src, str(key))
            spec = schema
            for k in path:
                if not isinstance(spec, dict) or k not in spec:
                    raise ConfigError(src, f"parameters.{name}", f"{key!r} is not a key of the autopilot config")
                spec = spec[k]
            t = spec.get("type") if isinstance(spec, dict) else None
            choices: tuple[str, ...] = ()
            lo, hi = -math.inf, math.inf
            if t == "float" or (t == "floats" and index is not None):
                kind = FLOAT
                lo, hi = float(spec.get("min", -math.inf)), float(spec.get("max", math.inf))
            elif t == "int" or (t == "ints" and index is not None):
                kind = INT
                lo, hi = float(spec.get("min", -2**31)), float(spec.get("max", 2**31 - 1))
            elif t == "bool":
                kind, lo, hi = BOOL, 0.0, 1.0
            elif t == "str" and "choices" in spec:
                kind = ENUM
                choices = tuple(str(c) for c in spec["choices"])
                lo, hi = 0.0, float(len(choices) - 1)
            else:
                raise ConfigError(src, f"parameters.{name}", f"{key!r} ({t}) cannot be a parameter: it must be a "
                                                             "float, int, bool, text choice or one element of a list")
            prm = Param(name, path, index, kind, lo, hi, choices, str(spec.get("unit", "")), str(spec.get("doc", "")),
                        len(self.params))
            self.params.append(prm)
            self.by_name[name] = prm

    def __len__(self) -> int:
        return len(self.params)

    def lookup(self, name: str) -> Param | None:
        return self.by_name.get(name)

    def suggest(self, name: str) -> str:
        close = difflib.get_close_matches(name, list(self.by_name), n=1)
        return f" (did you mean {close[0]}?)" if close else ""

    # ------------------------------------------------------------------ values
    @staticmethod
    def _node(cfg: dict, prm: Param) -> tuple[dict, str]:
        d = cfg
        for k in prm.path[:-1]:
            d = d[k]
        return d, prm.path[-1]

    def get(self, cfg: dict, prm: Param) -> float:
        """The wire value (a float) of ``prm`` in ``cfg``."""
        d, k = self._node(cfg, prm)
        v = d[k]
        if prm.index is not None:
            v = v[prm.index]
        if prm.kind == ENUM:
            return float(prm.choices.index(v))
        if prm.kind == BOOL:
            return 1.0 if v else 0.0
        return float(v)

    def check(self, prm: Param, value: float) -> str | None:
        """None if ``value`` (wire) is allowed for ``prm``, else why not, with what is allowed."""
        if not math.isfinite(value):
            return f"{prm.name}: {value} is not a finite number"
        if prm.kind in (INT, BOOL, ENUM) and value != round(value):
            return f"{prm.name}: {value:g} is not a whole number; allowed {prm.range_text()}"
        if value < prm.lo or value > prm.hi:
            unit = f" {prm.unit}" if prm.unit and prm.unit != "-" and prm.kind == FLOAT else ""
            return f"{prm.name}: {value:g} outside {prm.range_text()}{unit}"
        return None

    def with_value(self, cfg: dict, prm: Param, value: float) -> dict:
        """A copy of ``cfg`` with ``prm`` set to the wire ``value`` (checked by the caller) and the whole
        config validated again (cross-key rules such as thrust.min < thrust.max raise ConfigError)."""
        new = copy.deepcopy(cfg)
        d, k = self._node(new, prm)
        if prm.kind == FLOAT:
            v: object = float(f"{value:.7g}")      # float32 on the wire: keep the digits that were meant
        elif prm.kind == INT:
            v = int(round(value))
        elif prm.kind == BOOL:
            v = bool(round(value))
        else:
            v = prm.choices[int(round(value))]
        if prm.index is not None:
            lst = list(d[k])
            lst[prm.index] = v
            d[k] = lst
        else:
            d[k] = v
        return configs.validate("autopilot", new, f"parameter {prm.name}")

    # ------------------------------------------------------------------ the parameter file
    def values(self, cfg: dict) -> dict[str, float | int]:
        out: dict[str, float | int] = {}
        for prm in self.params:
            v = self.get(cfg, prm)
            out[prm.name] = v if prm.kind == FLOAT else int(v)
        return out

    def save(self, path: str | os.PathLike, cfg: dict) -> None:
        """Write every parameter to ``path`` atomically: a crash leaves the old file or the new one."""
        p = Path(path)
        lines = ["# autopilot parameters (configs/params.yaml names); written by the ground link", ""]
        for name, v in self.values(cfg).items():
            lines.append(f"{name}: {v!r}")
        text = "\n".join(lines) + "\n"
        write_atomically(p, text)

    def load_file(self, path: str | os.PathLike, cfg: dict) -> dict:
        """``cfg`` with the values of the parameter file applied, each checked (ConfigError names the
        file and the parameter)."""
        src = str(path)
        data = read_yaml(path)
        if data is None:
            return cfg
        if not isinstance(data, dict):
            raise ConfigError(src, "", "a parameter file is a mapping NAME: value")
        for name, value in data.items():
            prm = self.lookup(str(name))
            if prm is None:
                raise ConfigError(src, str(name), f"unknown parameter{self.suggest(str(name))}; the names are in "
                                                  "configs/params.yaml")
            if isinstance(value, bool) or not isinstance(value, int | float):
                raise ConfigError(src, str(name), f"{value!r} is not a number; allowed {prm.range_text()}")
            why = self.check(prm, float(value))
            if why is not None:
                raise ConfigError(src, str(name), why)
            try:
                cfg = self.with_value(cfg, prm, float(value))
            except ConfigError as exc:
                raise ConfigError(src, str(name), exc.problem) from None
        return cfg

    def markdown(self, cfg: dict) -> str:
        """The documented table: name, config key, type, range, default, unit, meaning."""
        rows = ["| name | config key | type | allowed | default | unit | meaning |", "|---|---|---|---|---|---|---|"]
        for prm in self.params:
            v = self.get(cfg, prm)
            default = prm.choices[int(v)] if prm.kind == ENUM else (f"{v:g}" if prm.kind == FLOAT else str(int(v)))
            t = {FLOAT: "REAL32", INT: "INT32", BOOL: "INT32 (0/1)", ENUM: "INT32 (choice)"}[prm.kind]
            unit = prm.unit if prm.unit and prm.unit != "-" else ""
            doc = prm.doc.replace("|", "/")
            rows.append(f"| `{prm.name}` | `{prm.key}` | {t} | {prm.range_text()} | {default} | {unit} | {doc} |")
        rows += ["", "Keys of `configs/autopilot.yaml` that are not parameters:", ""]
        for k, why in self.not_parameters.items():
            rows.append(f"- `{k}`: {why}")
        return "\n".join(rows) + "\n"
