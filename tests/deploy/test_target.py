"""Deployment: the target's wheel installs alone in a fresh virtual environment without the
simulator's packages, checks its config and flies against the simulated plant over the software
bus' socketcand listener (python-can's own interface: no project plugin on the target); the
systemd unit's command lines are ones the autopilot accepts."""

import configparser
import os
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

from sil.procs import ProcessGroup

ROOT = Path(__file__).resolve().parents[2]
SIM_ONLY = {"numpy", "scipy", "gsw", "matplotlib"}


@pytest.fixture(scope="module")
def target_venv(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("target")
    r = subprocess.run([sys.executable, str(ROOT / "scripts/build_target_wheel.py"), "--out", str(tmp / "dist")],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    wheel = r.stdout.strip().splitlines()[-1]
    venv = tmp / "venv"
    subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True, timeout=120)
    r = subprocess.run([str(venv / "bin/python"), "-m", "pip", "install", "-q", wheel], capture_output=True,
                       text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    return venv, tmp


@pytest.mark.slow
def test_installs_without_the_simulator(target_venv):
    venv, tmp = target_venv
    r = subprocess.run([str(venv / "bin/python"), "-m", "pip", "list", "--format", "freeze"], capture_output=True,
                       text=True, timeout=60)
    installed = {line.split("==")[0].lower() for line in r.stdout.splitlines()}
    assert installed.isdisjoint(SIM_ONLY), installed & SIM_ONLY
    assert {"auv-autopilot-target", "pymavlink", "python-can", "cantools"} <= installed
    # from a folder outside the repository: only the installed packages are importable
    r = subprocess.run([str(venv / "bin/python"), "-c",
                        "import sys, autopilot.core, autopilot.gcs.link, autopilot.rt, configs.wire\n"
                        "import importlib.util as u\n"
                        "assert u.find_spec('plant_sim') is None and u.find_spec('sil') is None\n"
                        "assert not {'numpy', 'scipy'} & set(sys.modules), sorted(sys.modules)\n"
                        "print(autopilot.core.__file__)"], capture_output=True, text=True, cwd=tmp, timeout=60)
    assert r.returncode == 0, r.stderr
    assert str(venv) in r.stdout
    # the console script the systemd unit runs, and python -m: the same command
    for cmd in ([str(venv / "bin/auv-autopilot")], [str(venv / "bin/python"), "-m", "autopilot"]):
        r = subprocess.run(cmd + ["check-config"], capture_output=True, text=True, cwd=tmp, timeout=60)
        assert r.returncode == 0 and "ok (9 tasks at 50 Hz)" in r.stdout, (cmd, r.stderr)
    assert not (venv / "bin/auv-plant").exists() and not (venv / "bin/auv-sil").exists()


@pytest.mark.slow
def test_target_autopilot_flies_the_simulated_plant(target_venv):
    venv, tmp = target_venv
    with ProcessGroup(tmp / "logs") as g:
        _, ports = g.start_bus()
        scd = f"socketcand:127.0.0.1:{ports['socketcand']}"
        status = tmp / "status.json"
        ap = g.start("target_ap", [str(venv / "bin/python"), "-m", "autopilot", "run", "--bus", scd, "--mode",
                                   "depth", "--depth", "12", "--speed", "1.5", "--gcs", "none", "--status-json",
                                   str(status), "--end-with-plant"])
        plant = g.start("plant", [sys.executable, "-m", "plant_sim", "node", "--bus", f"auvbus:{ports['unix']}",
                                  "--duration", "6"])
        assert plant.wait(120) == 0, plant.tail()
        assert ap.wait(30) == 0, ap.tail()
    import json

    st = json.loads(status.read_text())
    assert st["mode"] == "depth" and st["frames"] > 1000 and st["bad_frames"] == 0


def unit_commands():
    cp = configparser.ConfigParser(strict=False, interpolation=None)
    cp.optionxform = str
    cp.read(ROOT / "deploy/auv-autopilot.service")
    svc = cp["Service"]
    return [svc["ExecStartPre"], svc["ExecStart"]], svc


def test_systemd_unit_runs_commands_the_autopilot_accepts():
    from autopilot.cli import build_parser

    cmds, svc = unit_commands()
    for c in cmds:
        argv = shlex.split(c.replace("\\\n", " "))
        assert argv[0] == "/opt/auv/venv/bin/auv-autopilot", argv     # the target wheel's console script
        build_parser().parse_args(argv[1:])          # SystemExit(2) if the unit and the CLI disagree
    assert "CAP_SYS_NICE" in svc["AmbientCapabilities"] and svc["RestartPreventExitStatus"] == "2"
    assert os.path.exists(ROOT / "deploy/can0-up.service")


def test_console_scripts_are_the_modules_commands():
    """pyproject's [project.scripts]: each console script is its package's ``python -m``, with the
    same exit codes (2 for bad arguments)."""
    import tomllib

    scripts = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["scripts"]
    assert scripts == {"auv-autopilot": "autopilot.__main__:console", "auv-plant": "plant_sim.__main__:console",
                       "auv-sil": "sil.__main__:console", "auv-hil-bridge": "hil_bridge.__main__:console"}
    bindir = Path(sys.executable).parent
    for name in scripts:
        exe = bindir / name
        assert exe.exists(), f"{exe}: not installed (pip install -e . makes it)"
        r = subprocess.run([str(exe), "--help"], capture_output=True, text=True, timeout=60)
        assert r.returncode == 0 and "usage:" in r.stdout, (name, r.stderr)
        r = subprocess.run([str(exe), "--no-such-option"], capture_output=True, text=True, timeout=60)
        assert r.returncode == 2, (name, r.returncode, r.stderr)
