"""A full disk under --out crashed the plant mid-run (ENOSPC in its CAN log) and the autopilot
(its status JSON), and sil run printed an empty 'last output'. Writing a log or a status never
takes a node down: it is reported and counted, and control carries on. /dev/full stands in for
the full disk (every write to it fails with ENOSPC)."""

import json
import os
import sys

import pytest

from sil.procs import ProcessGroup


@pytest.mark.slow
def test_a_full_disk_is_reported_and_the_run_completes(tmp_path):
    full = {}
    for name in ("plant.asc", "rec.csv", "prog", "ap.json"):
        full[name] = tmp_path / name
        os.symlink("/dev/full", full[name])
    with ProcessGroup(tmp_path / "logs") as g:
        _, ports = g.start_bus()
        bus = f"auvbus:{ports['unix']}"
        ap = g.start("ap", [sys.executable, "-m", "autopilot", "run", "--bus", bus, "--mode", "depth", "--depth",
                            "20", "--gcs", "none", "--status-json", str(full["ap.json"]), "--end-with-plant"])
        plant = g.start("plant", [sys.executable, "-m", "plant_sim", "node", "--bus", bus, "--duration", "60",
                                  "--log", str(full["plant.asc"]), "--record", str(full["rec.csv"]),
                                  "--progress", str(full["prog"])])
        assert plant.wait(120) == 0, plant.tail()         # the whole 60 s, not a crash mid-run
        assert ap.wait(30) == 0, ap.tail()
        summary = json.loads(plant.stdout_text().strip().splitlines()[-1])
        assert summary["steps"] == 3000 and summary["write_errors"] >= 1
        assert "not written" in plant.tail() and "No space left on device" in plant.tail()
        assert "Traceback" not in plant.tail() + ap.tail()
        assert "status not written" in ap.tail() and "No space left on device" in ap.tail()
