"""The software bus killed under both nodes: each said so with a CanOperationError traceback and
`sil run` blamed the plant. Now a lost bus is the plant failsafe in the autopilot, with the bus
named, a clear line from each node, and `sil run` names the bus as what died."""

import json
import signal
import sys

import pytest

from sil.procs import ProcessGroup
from tests.sil.test_kill import progressing


@pytest.mark.slow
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


# sil run naming the bus when it dies: tests/sil/test_kill.py::test_sil_run_reports_a_killed_process[bus]
