"""The software bus killed under both nodes: each said so with a CanOperationError traceback and
`sil run` blamed the plant. Now a lost bus is the plant failsafe in the autopilot, with the bus
named, a clear line from each node, and `sil run` names the bus as what died."""

import json
import os
import signal
import subprocess
import sys

import yaml

from sil.procs import ProcessGroup
from tests.procs import commands, mentioning
from tests.sil.test_kill import progressing


def test_both_nodes_say_the_bus_was_lost(tmp_path):
    with ProcessGroup(tmp_path / "logs") as g:
        bus_child, ports = g.start_bus()
        bus = f"auvbus:{ports['unix']}"
        status = tmp_path / "ap.json"
        ap = g.start("ap", [sys.executable, "-m", "autopilot", "run", "--bus", bus, "--mode", "depth", "--depth",
                            "30", "--gcs", "none", "--timeout", "2", "--status-json", str(status)])
        prog = tmp_path / "prog"
        plant = g.start("plant", [sys.executable, "-m", "plant_sim", "node", "--bus", bus, "--duration", "3000",
                                  "--progress", str(prog), "--timeout", "2"])
        progressing(prog, 10.0)
        bus_child.proc.send_signal(signal.SIGKILL)
        assert ap.wait(30) == 3 and plant.wait(30) == 3
        for c in (ap, plant):
            out = c.tail()
            assert "Traceback" not in out and "the bus was lost" in out, out
        st = json.loads(status.read_text())
        assert st["failsafes"][0]["name"] == "plant" and "the bus was lost" in st["failsafes"][0]["reason"]
        assert st["bus_lost"] and st["mode"] == "surface"


def test_sil_run_names_the_bus_when_it_dies(tmp_path):
    sc = {"name": "long", "description": "bus killed mid-run", "duration_s": 3000.0,
          "plant": {"plant": {"initial": {"position_ned": [0.0, 0.0, 20.0], "body_velocity": [1.5, 0.0, 0.0],
                                          "thrust": 70.0}}},
          "command": {"mode": "depth", "depth": 20.0}, "events": [], "checks": []}
    path = tmp_path / "long.yaml"
    path.write_text(yaml.safe_dump(sc))
    out = tmp_path / "o"
    p = subprocess.Popen([sys.executable, "-m", "sil", "run", str(path), "--out", str(out)], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
    progressing(out / ".long.progress")
    pid = next((q for q, args in commands().items()
                if args[1:4] == ["-m", "sil", "bus"] and any(str(out) in a for a in args)), None)
    assert pid is not None
    os.kill(pid, signal.SIGKILL)
    _, err = p.communicate(timeout=60)
    assert p.returncode == 1
    assert "the software bus (bus) exited with status -9: both nodes lost their bus" in err, err
    assert not mentioning(str(path)), "processes of the run left behind"
