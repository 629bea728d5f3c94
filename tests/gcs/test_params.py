"""The parameter table: complete over the config, names and bounds, the file the next start loads."""

import os
import subprocess
import sys
from pathlib import Path

import pytest

from autopilot.core import load_config
from autopilot.gcs.params import MAX_NAME, ParamTable
from configs import ConfigError
from configs.schema import describe_schema

ROOT = Path(__file__).resolve().parents[2]


def test_every_config_number_is_a_parameter_or_says_why_not():
    table = ParamTable()
    keys = {p.key.split("[")[0] for p in table.params}
    leaves = {k for k, t, _, _ in describe_schema("autopilot")}
    covered = keys | set(table.not_parameters)
    assert leaves - covered == set(), "config keys with neither a parameter nor a reason"
    assert covered - leaves == set(), "parameters or exclusions naming no config key"
    assert all(1 <= len(p.name) <= MAX_NAME for p in table.params)
    assert len({p.name for p in table.params}) == len(table.params)


def test_documented_table_is_the_current_one():
    doc = (ROOT / "docs" / "parameters.md").read_text()
    table = ParamTable().markdown(load_config())
    assert table in doc, "docs/parameters.md is stale: python -m autopilot params --markdown"
    # the generated part is the whole tail of the page, once (a hand splice had left 7 copies of
    # its last section behind)
    assert doc.rstrip().endswith(table.rstrip()) and doc.count(table.splitlines()[0]) == 1


def test_the_docs_count_the_parameters_there_are():
    import re

    n = len(ParamTable().values(load_config()))
    for page in ("README.md", "docs/ground-link.md"):
        text = (ROOT / page).read_text()
        said = {int(x) for x in re.findall(r"(\d+) (?:MAVLink parameters|names of at most 16)", text)}
        assert said == {n}, f"{page} says {sorted(said)} parameters; there are {n}"


def test_bounds_come_from_the_schema():
    t = ParamTable()
    p = t.lookup("DEPTH_KP")
    assert (p.lo, p.hi, p.unit) == (0.0, 1000.0, "deg/m")
    assert t.check(p, 1000.0) is None and "outside [0, 1000]" in t.check(p, 1000.5)
    assert "not a finite number" in t.check(p, float("nan"))
    s = t.lookup("VBS_STRATEGY")
    assert s.choices[int(t.get(load_config(), s))] == "off"
    assert "not a whole number" in t.check(s, 1.5) and "outside" in t.check(s, len(s.choices))


def test_list_element_parameter():
    t = ParamTable()
    cfg = t.with_value(load_config(), t.lookup("VBS_REF_AFT_L"), 32.5)
    assert cfg["vbs"]["reference_water_l"] == [30.0, 32.5]


def test_parameter_file_round_trip_and_its_errors(tmp_path):
    t = ParamTable()
    cfg = t.with_value(load_config(), t.lookup("HDG_KD"), 2.5)
    f = tmp_path / "p.yaml"
    t.save(f, cfg)
    assert t.load_file(f, load_config())["heading"]["kd"] == 2.5
    bad = tmp_path / "bad.yaml"
    bad.write_text("DEPTH_KPP: 3\n")
    with pytest.raises(ConfigError, match=r"bad.yaml: DEPTH_KPP: unknown parameter \(did you mean DEPTH_KP\?\)"):
        t.load_file(bad, load_config())
    bad.write_text("DEPTH_KP: 3000\n")
    with pytest.raises(ConfigError, match=r"DEPTH_KP: DEPTH_KP: 3000 outside \[0, 1000\]"):
        t.load_file(bad, load_config())
    bad.write_text("DEPTH_KP: fast\n")
    with pytest.raises(ConfigError, match="is not a number"):
        t.load_file(bad, load_config())


def test_save_is_atomic(tmp_path, monkeypatch):
    t = ParamTable()
    f = tmp_path / "p.yaml"
    t.save(f, load_config())
    before = f.read_text()
    cfg = t.with_value(load_config(), t.lookup("DEPTH_KP"), 7.0)

    def boom(*a):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(os, "replace", boom)
    with pytest.raises(OSError):
        t.save(f, cfg)
    assert f.read_text() == before and sorted(p.name for p in tmp_path.iterdir()) == ["p.yaml"]


def test_autopilot_exits_2_on_a_bad_parameter_file(tmp_path):
    bad = tmp_path / "params.yaml"
    bad.write_text("THR_MAX: -4\n")
    r = subprocess.run([sys.executable, "-m", "autopilot", "run", "--bus", "virtual:ptest", "--gcs", "none",
                        "--params", str(bad), "--steps", "1"], capture_output=True, text=True, timeout=60)
    assert r.returncode == 2
    assert f"{bad}: THR_MAX" in r.stderr and "outside [1, 20000]" in r.stderr
