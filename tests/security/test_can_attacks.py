"""Attacks over the CAN bus from a third node (a CAN bus has no sender authentication): each one
made visible and bounded. Every test here failed on the code before its fix."""

import json
import sys
import time

import can
import pytest

from configs.wire import Contract, open_bus
from tests.sil.test_kill import progressing

PLANT_HEARTBEAT = 0x700


def _rogue(bus_spec):
    return open_bus(bus_spec)


def _forge_after(rogue, name, values, tries=5):
    """Send ``name`` with ``values`` as the real sender would: a valid CRC and the counter after
    the last one seen on the bus (an attacker can read the bus), ``tries`` times."""
    cod = Contract()[name]
    for _ in range(tries):
        while True:
            m = rogue.recv(5.0)
            assert m is not None, f"no {name} on the bus"
            if m.arbitration_id == cod.frame_id:
                break
        cod.tx_counter = (m.data[-2] + 1) & 0xFF
        buf = cod.new_buffer()
        cod.encode_into(list(values) + [0, 0], buf)
        rogue.send(can.Message(arbitration_id=cod.frame_id, data=bytes(buf), is_extended_id=False))


def _say_plant_stopped(rogue):
    _forge_after(rogue, "PLANT_HEARTBEAT", [3, 0], tries=1 if _REALTIME[0] else 5)


_REALTIME = [True]


@pytest.mark.slow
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
    _REALTIME[0] = realtime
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
    # the plant failsafe for what the frame says, and the bus failsafe because the plant saw a
    # frame of its own id that it did not send (it reports that in its heartbeat)
    reasons = {f["name"]: f["reason"] for f in st["failsafes"]}
    assert "PLANT_HEARTBEAT state 3" in reasons.get("plant", ""), st["failsafes"]
    assert set(reasons) == {"plant", "bus"}, st["failsafes"]
    assert st["mode"] == "surface"
    assert not any("end of the run" in n for _, n in st["notes"])


ROGUE = r"""
import sys, can
from configs.wire import open_bus
from configs.wire import Contract
c = Contract()
bus = open_bus(sys.argv[1])
answers = 0
def frame(name, **v):
    cod = c[name]
    buf = cod.new_buffer()
    cod.encode_into([v.get(n, 0.0) for n in cod.names], buf)
    return can.Message(arbitration_id=cod.frame_id, data=bytes(buf), is_extended_id=False)
pt = c["PLANT_TIME"]
vals = pt.new_values()
while answers < int(sys.argv[2]):
    m = bus.recv(5.0)
    if m is None:
        break
    if m.arbitration_id != pt.frame_id or not pt.decode_into(m.data, vals):
        continue
    # a full dive: bow planes down, stern planes pitching the nose down, full thrust
    dive = {"fin0": -0.35, "fin1": 0.35, "fin2": 0.35, "fin3": -0.35, "fin4": 0.35, "fin5": -0.35}
    out = [frame(n, **dive) for n in ("ACT_PLANES_1", "ACT_PLANES_2") if n in c.frames]
    if "ACT_THRUST" in c.frames:
        out.append(frame("ACT_THRUST", thrust=300.0))
    out.append(frame("AP_SYNC", step=int(vals[0]), mode=1))
    bus.send_many(out) if hasattr(bus, "send_many") else [bus.send(x) for x in out]
    answers += 1
print(answers, flush=True)
bus.shutdown()
"""


@pytest.mark.slow
def test_a_node_answering_plant_time_does_not_take_the_vehicle(group):
    """A node answering each PLANT_TIME with its own AP_SYNC and actuator frames took the vehicle
    over: 10 m to 97 m at ~90 deg pitch, only the min-altitude failsafe reacted. Now the plant
    drops its actuator frames (their E2E counters are out of step with the autopilot's) and counts
    the second AP_SYNC of each step, the autopilot sees frames of its own ids from another node:
    the bus failsafe latches at once and the vehicle surfaces."""
    g, bus, tmp = group
    status = tmp / "ap.json"
    ap = g.start("ap", [sys.executable, "-m", "autopilot", "run", "--bus", bus, "--mode", "depth", "--depth", "10",
                        "--gcs", "none", "--status-json", str(status), "--steps", "3000", "--end-with-plant"])
    prog, rec = tmp / "prog", tmp / "rec.csv"
    plant = g.start("plant", [sys.executable, "-m", "plant_sim", "node", "--bus", bus, "--duration", "60",
                              "--progress", str(prog), "--record", str(rec)])
    progressing(prog, 5.0)
    rogue = g.start("rogue", [sys.executable, "-c", ROGUE, bus, "2000"])
    assert plant.wait(120) == 0, plant.tail()
    ap.wait(30)
    rogue.wait(30)
    import numpy as np

    from plant_sim.record import COLUMNS

    data = np.loadtxt(rec, delimiter=",", skiprows=1)
    t, depth = data[:, COLUMNS.index("t")], data[:, COLUMNS.index("depth")]
    pitch = np.degrees(data[:, COLUMNS.index("pitch")])
    st = json.loads(status.read_text())
    summary = json.loads(plant.stdout_text().strip().splitlines()[-1])
    after = t >= 5.0
    print(f"\nrogue answered {rogue.stdout_text().strip()} steps; depth {depth[after].min():.1f}-"
          f"{depth[after].max():.1f} m, pitch {pitch[after].min():.1f}..{pitch[after].max():.1f} deg; "
          f"autopilot failsafes {[(f['name'], f['t_s'] if 't_s' in f else None) for f in st['failsafes']]}; "
          f"impostor frames {st['impostor_frames']}; plant: second AP_SYNCs {summary['sync_duplicates']}, "
          f"E2E {summary['e2e_rx']}")
    assert st["failsafes"] and st["failsafes"][0]["name"] == "bus", st["failsafes"]
    assert st["impostor_frames"] > 0 and summary["sync_duplicates"] > 0
    assert sum(v["sequence"] for v in summary["e2e_rx"].values()) > 0
    assert depth[after].max() < 15.0            # it took the vehicle to 97 m before
    assert pitch[after].min() > -30.0
