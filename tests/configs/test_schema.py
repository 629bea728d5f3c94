"""Config loading: every bad value gets one message naming file, key path, value and what is allowed."""

import subprocess
import sys
from pathlib import Path

import pytest
import yaml

import configs
from configs import ConfigError

KINDS = ["vehicle", "vbs", "environment", "sensors", "plant"]


@pytest.mark.parametrize("kind", KINDS)
def test_shipped_configs_are_valid(kind):
    data = configs.load(kind, configs.path(f"{kind}.yaml"))
    assert isinstance(data, dict) and data


def _write(tmp_path: Path, kind: str, mutate) -> Path:
    data = yaml.safe_load(configs.path(f"{kind}.yaml").read_text())
    mutate(data)
    p = tmp_path / f"{kind}.yaml"
    # keep relative file references (section table) valid
    if kind == "vehicle":
        data["planes"]["section_table"] = str(configs.path(data["planes"]["section_table"]))
    p.write_text(yaml.safe_dump(data))
    return p


def test_missing_key_names_file_and_path(tmp_path):
    p = _write(tmp_path, "vehicle", lambda d: d["hull"].pop("radius"))
    with pytest.raises(ConfigError) as e:
        configs.load("vehicle", p)
    msg = str(e.value)
    assert str(p) in msg and "hull.radius" in msg and "missing" in msg and "[0.02, 5.0] m" in msg


def test_unknown_key_is_an_error_with_suggestion(tmp_path):
    def typo(d):
        d["hull"]["raduis"] = d["hull"].pop("radius")

    p = _write(tmp_path, "vehicle", typo)
    with pytest.raises(ConfigError) as e:
        configs.load("vehicle", p)
    assert "hull.raduis" in str(e.value) and "did you mean 'radius'" in str(e.value)


def test_out_of_range_value(tmp_path):
    p = _write(tmp_path, "vbs", lambda d: d["pump"].__setitem__("eta_v0", 1.5))
    with pytest.raises(ConfigError) as e:
        configs.load("vbs", p)
    assert "pump.eta_v0" in str(e.value) and "1.5" in str(e.value) and "[0.0, 1.0]" in str(e.value)


def test_wrong_type(tmp_path):
    p = _write(tmp_path, "vehicle", lambda d: d.__setitem__("mass", "heavy"))
    with pytest.raises(ConfigError) as e:
        configs.load("vehicle", p)
    assert "mass" in str(e.value) and "'heavy'" in str(e.value) and "number" in str(e.value)


def test_bool_is_not_a_number(tmp_path):
    p = _write(tmp_path, "vehicle", lambda d: d.__setitem__("mass", True))
    with pytest.raises(ConfigError, match="mass"):
        configs.load("vehicle", p)


def test_nonfinite_rejected(tmp_path):
    p = _write(tmp_path, "vehicle", lambda d: d.__setitem__("mass", float("nan")))
    with pytest.raises(ConfigError, match="finite"):
        configs.load("vehicle", p)


def test_list_item_error_has_index(tmp_path):
    p = _write(tmp_path, "vbs", lambda d: d["tanks"][1].__setitem__("water_l", -3.0))
    with pytest.raises(ConfigError) as e:
        configs.load("vbs", p)
    assert "tanks[1].water_l" in str(e.value)


def test_union_variant_checked(tmp_path):
    p = _write(tmp_path, "environment",
               lambda d: d["seabed"]["components"].append({"type": "wavy", "amplitude": 1.0}))
    with pytest.raises(ConfigError) as e:
        configs.load("environment", p)
    assert "seabed.components[1].type" in str(e.value) and "sinusoid" in str(e.value)


def test_table_must_increase(tmp_path):
    def swap(d):
        prof = d["density"]["profile"]
        prof[1], prof[2] = prof[2], prof[1]

    p = _write(tmp_path, "environment", swap)
    with pytest.raises(ConfigError, match=r"profile\[2\]\.depth"):
        configs.load("environment", p)


def test_duplicate_key_rejected(tmp_path):
    p = tmp_path / "sensors.yaml"
    text = configs.path("sensors.yaml").read_text() + "seed: 2\n"
    p.write_text(text)
    with pytest.raises(ConfigError, match="duplicate key 'seed'"):
        configs.load("sensors", p)


def test_scientific_notation_without_sign_is_a_number(tmp_path):
    p = _write(tmp_path, "environment", lambda d: None)
    text = p.read_text()
    import re

    text = re.sub(r"hull_compressibility: .*", "hull_compressibility: 6.7e-6", text)
    p.write_text(text)
    assert configs.load("environment", p)["hull_compressibility"] == pytest.approx(6.7e-6)


def test_override_typo_names_override_source():
    from plant_sim.plant import load_plant_config

    with pytest.raises(ConfigError) as e:
        load_plant_config(overrides={"vehicle": {"hul": {"radius": 0.4}}}, overrides_source="scn.yaml")
    assert e.value.source == "scn.yaml" and "hul" in e.value.key


def test_missing_file_reference(tmp_path):
    p = _write(tmp_path, "vehicle", lambda d: None)
    text = p.read_text().replace(str(configs.path("sections/naca0021_re700k.csv")), "nope.csv")
    p.write_text(text)
    with pytest.raises(ConfigError, match="planes.section_table.*file not found"):
        configs.load("vehicle", p)


def test_cli_exits_2_on_bad_config(tmp_path):
    plant = yaml.safe_load(configs.path("plant.yaml").read_text())
    for k in ("vehicle", "vbs", "environment", "sensors"):
        plant[k] = str(configs.path(plant[k]))
    plant["dt_us"] = 5
    p = tmp_path / "plant.yaml"
    p.write_text(yaml.safe_dump(plant))
    r = subprocess.run([sys.executable, "-m", "plant_sim", "validate", "--config", str(p)],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 2
    assert "dt_us" in r.stderr and str(p) in r.stderr


def test_cli_exits_2_on_bad_argument():
    r = subprocess.run([sys.executable, "-m", "plant_sim", "validate", "--frobnicate"],
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 2 and "unrecognized arguments" in r.stderr


def test_libyaml_and_the_pure_parser_read_every_config_alike():
    """read_yaml parses with libyaml's parser where PyYAML has it (a node's start-up); every file
    of configs/ must give the same objects as with the pure Python parser, our resolvers included."""
    import yaml

    import configs
    from configs import schema

    if not hasattr(yaml, "CSafeLoader"):
        pytest.skip("PyYAML built without libyaml: read_yaml uses the pure parser anyway")
    assert issubclass(schema._UniqueKeyLoader, yaml.CSafeLoader)

    class Pure(yaml.SafeLoader):
        pass

    Pure.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, schema._construct_mapping)
    Pure.yaml_implicit_resolvers = schema._UniqueKeyLoader.yaml_implicit_resolvers
    files = sorted(configs.CONFIG_DIR.rglob("*.yaml"))
    assert len(files) > 50
    for f in files:
        text = f.read_text(encoding="utf-8")
        assert schema.read_yaml(f) == yaml.load(text, Loader=Pure), f  # noqa: S506 - SafeLoader subclass
