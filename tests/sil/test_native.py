"""The native build (configs/native.py, scripts/build_native.py) flies exactly as the Python sources,
and is used only while it matches them.

The comparison flies two scenarios in one process each way (``sil.sweep.run_variant``: the plant,
the contract's codec through the in-process link and the autopilot's task table): the thesis'
Section 6.3.1 with its coupled VBS over the incline, and the USBL lawnmower with the vehicle's
noisy sensors (the noise draws, the navigation filter, the fixes). Every metric is compared to the
last bit (JSON carries a float's repr, which gives it back exactly), and the native child shows it
ran the compiled modules. ``make test`` runs the tests on the Python sources (AUV_PURE_PYTHON=1);
this test clears that for its native child.
"""

import hashlib
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

import configs.native as nat

ROOT = Path(__file__).resolve().parents[2]

CHILD = r"""
import json, sys
from pathlib import Path

import configs, configs.native as nat
import autopilot.core, configs.wire.contract, plant_sim.plant
from sil.sweep import run_variant
path, duration = sys.argv[1], float(sys.argv[2])
raw = configs.read_yaml(path)
raw["duration_s"] = duration
sc = configs.validate("scenario", raw, path, Path(path).parent)
out = run_variant(sc)
files = [m.__file__ for m in (plant_sim.plant, autopilot.core, configs.wire.contract)]
print(json.dumps({"native": nat.active(), "why": nat.why_not(), "files": files, "metrics": out["metrics"]}))
"""


def _fly(scenario: str, duration_s: float, pure: bool) -> dict:
    env = {k: v for k, v in os.environ.items() if k != nat.ENV_PURE}
    if pure:
        env[nat.ENV_PURE] = "1"
    r = subprocess.run([sys.executable, "-c", CHILD, str(configs_path(scenario)), str(duration_s)], env=env,
                       cwd=ROOT, capture_output=True, text=True, timeout=900)
    assert r.returncode == 0, r.stderr[-3000:]
    return json.loads(r.stdout.strip().splitlines()[-1])


def configs_path(name: str) -> Path:
    return ROOT / "configs" / "scenarios" / name


def _compiler() -> bool:
    return any(shutil.which(c) for c in ("cc", "gcc", "clang"))


@pytest.mark.slow
@pytest.mark.skipif(not _compiler(), reason="no C compiler: make native cannot build here, the sources run")
@pytest.mark.parametrize("scenario,duration_s", [("s6.3.1_vbs.yaml", 300.0), ("nav_usbl_lawnmower.yaml", 300.0)])
def test_the_native_build_flies_as_the_sources_to_the_last_bit(scenario, duration_s):
    from sil.metrics import flight_metrics

    native = _fly(scenario, duration_s, pure=False)
    assert native["native"], f"the native build is not in use: {native['why']} (make native builds it)"
    assert all(not f.endswith(".py") for f in native["files"]), native["files"]
    pure = _fly(scenario, duration_s, pure=True)
    assert not pure["native"] and all(f.endswith(".py") for f in pure["files"]), pure["files"]
    # the wall clock's figures (the tasks' times, budgets overrun, real-time factor) differ by design:
    # the native build is faster; everything the vehicle did must not
    a, b = flight_metrics(native["metrics"]), flight_metrics(pure["metrics"])
    assert len(a) > 40 and a.keys() == b.keys()
    differ = {k: (a[k], b[k]) for k in a if a[k] != b[k]}
    assert not differ, differ


def _manifest(tmp_path: Path, change: str | None = None) -> None:
    mods = {rel: nat.digest(rel) for rel in nat.MODULES}
    if change:
        mods[change] = hashlib.sha256(b"an older source").hexdigest()
    (tmp_path / nat.MANIFEST).write_text(json.dumps({"python": sys.version, "modules": mods}))


def test_a_build_is_used_only_while_every_source_matches_it(tmp_path, monkeypatch):
    monkeypatch.delenv(nat.ENV_PURE, raising=False)
    monkeypatch.setattr(nat, "NATIVE_DIR", tmp_path)
    assert nat._check() == (False, f"no native build in {tmp_path} (make native builds one)")
    _manifest(tmp_path)
    assert nat._check() == (True, "")
    _manifest(tmp_path, change="plant_sim/plant.py")
    assert nat._check() == (False, "plant_sim/plant.py changed since the native build (make native rebuilds it)")
    _manifest(tmp_path)
    monkeypatch.setenv(nat.ENV_PURE, "1")
    assert nat._check() == (False, f"{nat.ENV_PURE} is set")


def test_a_build_for_another_python_or_module_set_is_not_used(tmp_path, monkeypatch):
    monkeypatch.delenv(nat.ENV_PURE, raising=False)
    monkeypatch.setattr(nat, "NATIVE_DIR", tmp_path)
    mods = {rel: nat.digest(rel) for rel in nat.MODULES}
    (tmp_path / nat.MANIFEST).write_text(json.dumps({"python": "3.10.0 (main)", "modules": mods}))
    ok, why = nat._check()
    assert not ok and "built for Python 3.10.0" in why
    del mods["plant_sim/plant.py"]
    (tmp_path / nat.MANIFEST).write_text(json.dumps({"python": sys.version, "modules": mods}))
    ok, why = nat._check()
    assert not ok and "another set of modules" in why
    (tmp_path / nat.MANIFEST).write_text("{not json")
    ok, why = nat._check()
    assert not ok and "unreadable" in why


def test_enable_puts_the_compiled_folder_first_only_when_the_build_is_valid(tmp_path, monkeypatch):
    (tmp_path / "plant_sim").mkdir()
    monkeypatch.setattr(nat, "NATIVE_DIR", tmp_path)
    monkeypatch.setattr(nat, "_state", {"ok": False, "why": "test"})
    path = ["/src/plant_sim"]
    nat.enable("plant_sim", path)
    assert path == ["/src/plant_sim"]
    monkeypatch.setattr(nat, "_state", {"ok": True, "why": ""})
    monkeypatch.setattr(sys, "path", list(sys.path))
    nat.enable("plant_sim", path)
    assert path == [str(tmp_path / "plant_sim"), "/src/plant_sim"]
    assert str(tmp_path) not in sys.path          # its package folders would shadow the real packages


SPAWNED = r"""
import multiprocessing as mp, sys

def where():
    import configs
    return configs.__file__

if __name__ == "__main__":
    import configs.native as nat, plant_sim.plant
    ctx = mp.get_context("spawn")              # as a Dask worker starts: the parent's sys.path, nothing imported
    with ctx.Pool(1) as pool:
        print(nat.active(), plant_sim.plant.__file__, pool.apply(where))
"""


@pytest.mark.slow
def test_a_child_of_a_native_process_imports_the_real_packages(tmp_path):
    """The build's root once went on sys.path: a Dask worker of sil regress run outside the
    project's folder inherited it, and its first ``import configs`` found the build's ``configs/``
    (no __init__.py: a namespace package) ahead of the editable install; every run failed."""
    script = tmp_path / "spawned.py"
    script.write_text(SPAWNED)
    env = {k: v for k, v in os.environ.items() if k != nat.ENV_PURE}
    r = subprocess.run([sys.executable, str(script)], env=env, cwd=tmp_path, capture_output=True, text=True,
                       timeout=300)
    assert r.returncode == 0, r.stderr[-3000:]
    active, plant, configs_file = r.stdout.split()
    if active != "True":
        pytest.skip(f"no valid native build here ({nat.why_not() or 'see make native'})")
    assert not plant.endswith(".py")
    assert configs_file == str(ROOT / "configs" / "__init__.py")
