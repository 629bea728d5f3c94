"""Attacks over the CAN bus from a third node (a CAN bus has no sender authentication): each one
made visible and bounded. Every test here failed on the code before its fix."""

import json
import sys
import time

import can
import pytest

from configs.bus import open_bus
from sil.procs import ProcessGroup
from tests.sil.test_kill import progressing

PLANT_HEARTBEAT = 0x700


@pytest.fixture
def group(tmp_path):
    with ProcessGroup(tmp_path / "logs") as g:
        _, ports = g.start_bus()
        yield g, f"auvbus:{ports['unix']}", tmp_path


def _rogue(bus_spec):
    return open_bus(bus_spec)


def _say_plant_stopped(rogue):
    rogue.send(can.Message(arbitration_id=PLANT_HEARTBEAT, data=bytes([3, 0, 0, 7]), is_extended_id=False))


@pytest.mark.parametrize("realtime", [True, False], ids=["realtime", "lockstep"])
def test_a_forged_plant_stopped_frame_is_a_lost_plant_not_an_exit(group, realtime):
    """One PLANT_HEARTBEAT with state 3 from any node made `autopilot run` exit 0, in real time and
    in lockstep, with no failsafe (systemd does not restart on 0, and the vehicle kept its last
    commands). Without --end-with-plant (the SIL harness' option), it is a lost plant: the plant
    failsafe latches (surface) and the autopilot flies on."""
    g, bus, tmp = group
    status = tmp / "ap.json"
    rt = ["--realtime", "--duration", "6"] if realtime else ["--steps", "1500"]
    ap = g.start("ap", [sys.executable, "-m", "autopilot", "run", "--bus", bus, "--mode", "depth", "--depth", "30",
                        "--gcs", "none", "--status-json", str(status), *rt])
    prog = tmp / "prog"
    plant = g.start("plant", [sys.executable, "-m", "plant_sim", "node", "--bus", bus, "--duration", "3000",
                              "--progress", str(prog), *(["--realtime"] if realtime else [])])
    progressing(prog, 2.0)
    rogue = _rogue(bus)
    try:
        _say_plant_stopped(rogue)
        t_sent = time.monotonic()
        assert ap.wait(60) == 0                 # its own end: the duration or the step count
    finally:
        rogue.shutdown()
    if realtime:
        assert time.monotonic() - t_sent > 1.0   # not at once on the forged frame
    plant.proc.terminate()
    plant.wait(20)
    st = json.loads(status.read_text())
    names = [f["name"] for f in st["failsafes"]]
    reasons = " ".join(f["reason"] for f in st["failsafes"])
    assert names == ["plant"] and "PLANT_HEARTBEAT state 3" in reasons, st["failsafes"]
    assert st["mode"] == "surface"
    assert not any("end of the run" in n for _, n in st["notes"])
