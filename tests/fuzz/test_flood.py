"""A flood at ten times the plant's frame rate (unknown ids, the plant's ids at the wrong length,
the autopilot's own ids), in real time: the control tasks do not overrun, every flood frame is
counted and refused, and the vehicle flies on. The autopilot runs with its real-time options
(SCHED_FIFO, a CPU of its own, the collector frozen), as on a target."""

import json
import sys
import time

from autopilot.failsafe import CONTROL_TASKS
from sil.procs import ProcessGroup

FLOOD = r"""
import sys, time, can
from configs.bus import open_bus
from configs.dbc import Contract
c = Contract()
bus = open_bus(sys.argv[1])
rate, seconds = float(sys.argv[2]), float(sys.argv[3])
plant_ids = sorted(c.ids_sent_by("PLANT"))
own = sorted(c.ids_sent_by("AUTOPILOT"))
frames = []
for k in range(64):
    frames.append(can.Message(arbitration_id=0x200 + k, data=bytes([k] * 8), is_extended_id=False))      # unknown
    fid = plant_ids[k % len(plant_ids)]
    frames.append(can.Message(arbitration_id=fid, data=bytes(c.by_id[fid].length + 1 if c.by_id[fid].length < 8
                                                            else 3), is_extended_id=False))            # wrong length
    frames.append(can.Message(arbitration_id=own[k % len(own)], data=bytes(8)[:c.by_id[own[k % len(own)]].length],
                              is_extended_id=False))                                                 # not the plant's
n, t0, batch = 0, time.monotonic(), 32
while time.monotonic() - t0 < seconds:
    bus.send_many([frames[(n + i) % len(frames)] for i in range(batch)])
    n += batch
    ahead = t0 + n / rate - time.monotonic()
    if ahead > 0:
        time.sleep(ahead)
print(n, flush=True)
bus.shutdown()
"""


def test_flood_at_ten_times_the_frame_rate(tmp_path):
    with ProcessGroup(tmp_path / "logs") as g:
        _, ports = g.start_bus()
        bus = f"auvbus:{ports['unix']}"
        status = tmp_path / "ap.json"
        ap = g.start("ap", [sys.executable, "-m", "autopilot", "run", "--bus", bus, "--realtime", "--duration", "12",
                            "--mode", "depth", "--depth", "20", "--speed", "1.5", "--gcs", "none", "--sched-fifo",
                            "50", "--cpus", "1", "--gc-freeze", "--status-json", str(status)])
        prog = tmp_path / "prog"
        plant = g.start("plant", [sys.executable, "-m", "plant_sim", "node", "--bus", bus, "--realtime",
                                  "--duration", "14", "--progress", str(prog)])
        # both under way (a second of the plant's real time): start-up is not what is measured
        while not (prog.exists() and prog.read_text().strip() and float(prog.read_text().split()[0]) >= 1.0):
            assert plant.poll() is None and ap.poll() is None, plant.tail() + ap.tail()
            time.sleep(0.05)
        # the plant sends 6.4 frames a step at 50 Hz: ~320 frames/s; ten times that
        flood = g.start("flood", [sys.executable, "-c", FLOOD, bus, "3200", "10"])
        assert flood.wait(60) == 0, flood.tail()
        sent = int(flood.stdout_text().split()[-1])
        assert plant.wait(60) == 0, plant.tail()
        assert ap.wait(60) == 0, ap.tail()
    st = json.loads(status.read_text())
    control = [t for t in st["tasks"] if t["name"] in CONTROL_TASKS]
    print(f"\nflood: {sent} frames in 10 s; autopilot: {st['unknown_frames']} unknown, {st['bad_frames']} bad, "
          f"control overruns {sum(t['overruns'] for t in control)}, lateness p99 {st['lateness']['p99_us']} us; "
          f"real-time options {st['realtime_options']}")
    assert sent >= 30000
    assert st["unknown_frames"] + st["bad_frames"] == sent          # every flood frame counted, none taken
    assert sum(st["refused_ids"].values()) <= st["unknown_frames"]
    assert sum(t["overruns"] for t in control) == 0
    assert st["failsafes"] == [] and st["mode"] == "depth", st["failsafes"]   # stops before the plant does
