"""Every invalid field of a config or scenario gets a message naming it (hypothesis picks the
field and the way it is wrong: wrong type, out of range, not finite, missing, misspelt)."""

import copy
import math

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import configs
from configs import ConfigError
from configs.schema import load_schema, read_yaml

SETTINGS = settings(max_examples=120, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def leaves(spec, prefix=()):
    if isinstance(spec, dict) and "type" in spec and not isinstance(spec["type"], dict):
        yield prefix, spec
        return
    for k, v in spec.items():
        yield from leaves(v, prefix + (k,))


def numeric_leaves(kind):
    return [(p, s) for p, s in leaves(load_schema(kind))
            if s["type"] in ("float", "int") and ("max" in s or "min" in s)]


def get_parent(d, path):
    for k in path[:-1]:
        d = d[k]
    return d


CASES = [("autopilot", "autopilot.yaml"), ("vehicle", "vehicle.yaml"), ("vbs", "vbs.yaml"),
         ("sensors", "sensors.yaml")]


@pytest.mark.slow
@pytest.mark.parametrize("kind, fname", CASES)
@SETTINGS
@given(data=st.data())
def test_a_bad_value_is_named(kind, fname, data):
    base = read_yaml(configs.path(fname))
    cands = [(p, s) for p, s in numeric_leaves(kind) if _present(base, p)]
    path, spec = data.draw(st.sampled_from(cands))
    how = data.draw(st.sampled_from(["type", "range", "nan", "missing", "misspelt"]))
    bad = copy.deepcopy(base)
    parent = get_parent(bad, path)
    key = ".".join(path)
    if how == "type":
        parent[path[-1]] = "fast"
    elif how == "range":
        parent[path[-1]] = spec["max"] * 10 + 1 if "max" in spec else spec["min"] - abs(spec["min"]) - 1
    elif how == "nan":
        parent[path[-1]] = math.nan
    elif how == "missing":
        if "default" in spec:
            return                                   # a leaf with a default may be left out
        del parent[path[-1]]
    else:
        parent[path[-1] + "x"] = parent.pop(path[-1])
        if "default" in spec:
            key = ".".join(path[:-1] + (path[-1] + "x",))
    with pytest.raises(ConfigError) as ei:
        configs.validate(kind, bad, fname, configs.CONFIG_DIR)
    e = ei.value
    assert e.source == fname
    assert e.key in (key, ".".join(path[:-1] + (path[-1] + "x",))), (how, e.key, key)
    assert e.problem


def _present(d, path):
    for k in path:
        if not isinstance(d, dict) or k not in d:
            return False
        d = d[k]
    return True


@SETTINGS
@given(data=st.data())
def test_a_bad_scenario_event_is_named(data):
    sc = read_yaml(configs.path("scenarios/failsafe_leak.yaml"))
    bad = copy.deepcopy(sc)
    how = data.draw(st.sampled_from(["t", "type", "extra"]))
    if how == "t":
        bad["events"][0]["t"] = data.draw(st.sampled_from([-1.0, math.inf, "soon"]))
        want = "events[0].t"
    elif how == "type":
        bad["events"][0]["type"] = "meteor"
        want = "events[0]"
    else:
        bad["events"][0]["colour"] = "red"
        want = "events[0]"
    with pytest.raises(ConfigError) as ei:
        configs.validate("scenario", bad, "s.yaml", configs.CONFIG_DIR)
    assert ei.value.key.startswith(want), ei.value
