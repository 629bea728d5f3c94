"""`python -m sil sweep`: a grid and a seeded Monte Carlo write one table; the same seed gives the same table."""

import csv
import subprocess
import sys

import pytest

import configs


def sweep(args, tmp_path):
    return subprocess.run([sys.executable, "-m", "sil", "sweep", *args], capture_output=True, text=True,
                          timeout=300, cwd=tmp_path)


def rows(path):
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


@pytest.mark.slow
def test_grid(tmp_path):
    sc = str(configs.path("scenarios/fig3.4_speed.yaml"))
    r = sweep([sc, "--grid", "autopilot.thrust.kp=300,1000", "--grid", "duration_s=60,80",
               "--out", str(tmp_path / "g")], tmp_path)
    assert r.returncode == 0, r.stderr
    t = rows(tmp_path / "g" / "sweep.csv")
    assert [(x["autopilot.thrust.kp"], x["duration_s"]) for x in t] == [("300", "60"), ("300", "80"),
                                                                       ("1000", "60"), ("1000", "80")]
    # the metric of the same name beside the varied key, under its own column (Parquet needs unique names)
    assert [float(x["duration_s (measured)"]) for x in t] == [60.0, 80.0, 60.0, 80.0]
    pq = pytest.importorskip("pyarrow.parquet")
    assert pq.read_table(tmp_path / "g" / "sweep.parquet").column("duration_s (measured)").to_pylist() == \
        [60.0, 80.0, 60.0, 80.0]
    # the run with the stiffer speed loop differs from the softer one (the thrust leaves its limit later)
    assert t[0]["energy_thrust_kj"] != t[2]["energy_thrust_kj"]


@pytest.mark.slow
def test_monte_carlo_is_seeded(tmp_path):
    sc = str(configs.path("scenarios/fig3.8_depth.yaml"))
    a = sweep([sc, "--monte-carlo", "2", "--seed", "3", "--out", str(tmp_path / "a")], tmp_path)
    b = sweep([sc, "--monte-carlo", "2", "--seed", "3", "--out", str(tmp_path / "b")], tmp_path)
    assert a.returncode == 0 and b.returncode == 0, a.stderr + b.stderr
    ta, tb = rows(tmp_path / "a" / "sweep.csv"), rows(tmp_path / "b" / "sweep.csv")
    # wall-clock figures are not seeded, and neither is 'passed' where a check is a timing budget
    wall = ("overruns", "slips", "skips", "late_ticks", "plant_stalls", "rt_factor", "passed")
    same = [{k: v for k, v in x.items() if not k.startswith("task_") and k not in wall} for x in ta]
    assert same == [{k: v for k, v in x.items() if not k.startswith("task_") and k not in wall} for x in tb]
    assert len(ta) == 2
    assert ta[0]["mass_error_kg"] != ta[1]["mass_error_kg"]


def test_bad_grid_key_exits_2(tmp_path):
    sc = str(configs.path("scenarios/fig3.4_speed.yaml"))
    r = sweep([sc, "--grid", "autopilot.thrust.kpp=1", "--out", str(tmp_path / "x")], tmp_path)
    assert r.returncode == 2 and "kpp" in r.stderr


@pytest.mark.slow
def test_envelope_map_over_list_indices_and_text_values(tmp_path):
    """A grid over a seabed component's slope (a list index in the key), the speed and the VBS
    strategy ('off' stays text), drawn as the envelope map; the rows carry the seabed metrics."""
    sc = tmp_path / "short.yaml"
    base = configs.read_yaml(configs.path("scenarios/envelope/slope.yaml"))
    base["duration_s"] = 30.0
    base["plant"]["environment"]["seabed"]["components"][1]["start"] = 20.0
    import yaml
    sc.write_text(yaml.safe_dump(base))
    r = sweep([str(sc), "--grid", "plant.environment.seabed.components.1.slope_deg=0,20",
               "--grid", "autopilot.vbs.strategy=off,coupled", "--map", "slope_deg,strategy",
               "--out", str(tmp_path / "m")], tmp_path)
    assert r.returncode == 0, r.stderr
    t = rows(tmp_path / "m" / "sweep.csv")
    assert [x["autopilot.vbs.strategy"] for x in t] == ["off", "coupled", "off", "coupled"]
    assert all(float(x["seabed_clearance_min_m"]) > 0.0 and float(x["seabed_contact_s"]) == 0.0 for x in t)
    png = tmp_path / "m" / "envelope.png"
    assert png.stat().st_size > 10_000 and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_bad_map_and_list_index_exit_2(tmp_path):
    sc = str(configs.path("scenarios/envelope/slope.yaml"))
    r = sweep([sc, "--grid", "plant.environment.seabed.components.5.slope_deg=1", "--out", str(tmp_path / "x")],
              tmp_path)
    assert r.returncode == 2 and "list of 2" in r.stderr
    r = sweep([sc, "--grid", "command.speed=1,2", "--map", "speed,nothing", "--out", str(tmp_path / "y")], tmp_path)
    assert r.returncode == 2 and "nothing" in r.stderr


def test_a_variant_keeps_the_scenarios_perfect_sensors():
    """A sweep validates each variant from a dict (configs.validate, not configs.load); a scenario's
    'sensors: perfect' must reach its plant there too. It did not: sweeps of the thesis scenarios flew
    the vehicle's noisy sensors, and their metrics differed from sil run's of the same scenario."""
    from sil.sweep import set_path

    path = configs.path("scenarios/fig3.4_speed.yaml")
    raw = set_path(configs.read_yaml(path), "duration_s", 80.0)
    sc = configs.validate("scenario", raw, "s", path.parent)
    assert sc["plant"] == configs.load("scenario", path)["plant"]
    assert sc["plant"]["sensors"] == configs.deep_merge({"sensors": configs.perfect_overrides("sensors")},
                                                         sc["plant"])["sensors"]
    zero = configs.perfect_overrides("sensors")
    assert zero and sc["plant"]["sensors"]["dvl"] == configs.deep_merge(sc["plant"]["sensors"]["dvl"], zero["dvl"])


def test_a_draw_with_the_autopilot_loaded_once_is_the_same_draw():
    """sil sweep loads the scenario's autopilot configuration once for a campaign (it was loaded
    again for each of 1000 draws): the variants are the same, draw for draw."""
    import numpy as np

    from sil.sweep import _base_autopilot, _draw

    base = configs.load("scenario", configs.path("scenarios/s6.3.1_vbs.yaml"))
    once = _base_autopilot(base)
    r1, r2 = np.random.default_rng(7), np.random.default_rng(7)
    for _ in range(3):
        assert _draw(r1, base) == _draw(r2, base, once)
