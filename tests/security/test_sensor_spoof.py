"""Sensor plausibility: ~740 spoofed NAV_DEPTH frames a second saying 0 m drove the vehicle from
10 m to 26.6 m with no note, and the max-depth check read the spoofed depth. A depth the vehicle
cannot have reached since the last sample taken (at the DVL's vertical speed) is now rejected
and counted; rejected for the sensor timeout, the sensor failsafe latches. The altimeter's range
is gated on one side: a seabed falling away faster than any slope is rejected."""

import json
import sys

import pytest
import yaml

import configs
from autopilot.core import Autopilot, load_config
from autopilot.failsafe import SENSOR
from configs.wire import Contract, LocalLink
from sil.procs import ProcessGroup
from tests.sil.test_kill import progressing

SPOOF = r"""
import sys, time, can
from configs.wire import open_bus
from configs.wire import Contract
c = Contract()["NAV_DEPTH"]
bus = open_bus(sys.argv[1])
buf = c.new_buffer()
c.encode_into([101325.0, 0.0], buf)                  # 0 m at the surface's pressure
m = can.Message(arbitration_id=c.frame_id, data=bytes(buf), is_extended_id=False)
n, t0, rate = 0, time.monotonic(), float(sys.argv[2])
while time.monotonic() - t0 < float(sys.argv[3]):
    bus.send(m)
    n += 1
    ahead = t0 + n / rate - time.monotonic()
    if ahead > 0:
        time.sleep(ahead)
print(n, flush=True)
bus.shutdown()
"""


def _frame(depth):
    c = Contract()["NAV_DEPTH"]
    buf = c.new_buffer()
    c.encode_into([101325.0 + 10050.0 * depth, depth], buf)
    return c.frame_id, bytes(buf)


def test_the_depth_gate_rejects_what_the_vehicle_cannot_do():
    ap = Autopilot(load_config(), LocalLink().a)
    s, io = ap.sensors, ap.io
    io.handle(*_frame(10.0), 0)
    assert s.depth == 10.0
    io.handle(*_frame(0.0), 20_000)                   # 10 m in 20 ms: rejected
    assert s.depth == 10.0 and s.depth_rejected == 1 and s.t_depth == 0
    io.handle(*_frame(10.02), 20_000)                 # the real sensor: taken
    assert s.depth == 10.02 and s.t_depth == 20_000
    s.z_rate = 1.0                                    # descending at 1 m/s: 1 m in a second is plausible
    io.handle(*_frame(11.0), 1_020_000)
    assert s.depth == 11.0 and s.depth_rejected == 1


def _alt(range_m, leak=0):
    c = Contract()["NAV_ALTITUDE"]
    buf = c.new_buffer()
    c.encode_into([range_m, 0, leak], buf)
    return c.frame_id, bytes(buf)


def test_the_altitude_gate_is_one_sided():
    """A spoofed 'far' makes the vehicle descend onto the seabed; a 'near' is always taken (a
    cliff ahead is real). A rejected frame's leak bits are still taken: bad news is never lost."""
    ap = Autopilot(load_config(), LocalLink().a)
    s, io = ap.sensors, ap.io
    io.handle(*_alt(10.0), 0)
    io.handle(*_alt(100.0), 100_000)                  # 90 m further in 0.1 s: rejected
    assert s.altitude_range == 10.0 and s.altitude_rejected == 1 and s.t_altitude == 0
    io.handle(*_alt(100.0, leak=1), 100_000)
    assert s.altitude_range == 10.0 and s.leak == 1
    io.handle(*_alt(2.0), 200_000)                    # much nearer: taken at once
    assert s.altitude_range == 2.0 and s.t_altitude == 200_000
    io.handle(*_alt(2.3), 300_000)                    # a slope falling away: taken
    assert abs(s.altitude_range - 2.3) < 1e-6 and s.altitude_rejected == 2


def test_persistently_implausible_depth_latches_the_sensor_failsafe():
    ap = Autopilot(load_config(), LocalLink().a)
    s = ap.sensors
    ap.io.handle(*_frame(10.0), 0)
    s.t_attitude = s.t_altitude = s.t_rx = 0
    for k in range(1, 60):                            # only implausible samples for 1.2 s
        now = k * 20_000
        ap.io.handle(*_frame(0.0), now)
        s.t_attitude = s.t_rx = now
        ap.failsafes.check(now)
    assert ap.failsafes.latched & SENSOR
    assert s.depth == 10.0 and s.depth_rejected == 59


@pytest.mark.slow
def test_spoofed_depth_frames_do_not_move_the_vehicle(tmp_path):
    cfg = yaml.safe_load(open(configs.path("autopilot.yaml"), encoding="utf-8"))
    # the plant also sees its own id from another node and reports a bus fault: the bus failsafe
    # would surface the vehicle; 'warn' here, so that what the depth gate does shows alone
    cfg["failsafe"]["bus_action"] = "warn"
    cfg_path = tmp_path / "autopilot.yaml"
    cfg_path.write_text(yaml.safe_dump(cfg))
    with ProcessGroup(tmp_path / "logs") as g:
        _, ports = g.start_bus()
        bus = f"auvbus:{ports['unix']}"
        status, rec, prog = tmp_path / "ap.json", tmp_path / "rec.csv", tmp_path / "prog"
        ap = g.start("ap", [sys.executable, "-m", "autopilot", "run", "--bus", bus, "--config", str(cfg_path),
                            "--realtime", "--duration", "14", "--mode", "depth", "--depth", "10", "--gcs", "none",
                            "--status-json", str(status)])
        plant = g.start("plant", [sys.executable, "-m", "plant_sim", "node", "--bus", bus, "--realtime",
                                  "--duration", "15", "--record", str(rec), "--progress", str(prog)])
        progressing(prog, 2.0)
        spoof = g.start("spoof", [sys.executable, "-c", SPOOF, bus, "740", "8"])
        assert spoof.wait(60) == 0, spoof.tail()
        sent = int(spoof.stdout_text().split()[-1])
        assert plant.wait(60) == 0 and ap.wait(60) == 0, plant.tail() + ap.tail()
    import numpy as np

    from plant_sim.record import COLUMNS

    data = np.loadtxt(rec, delimiter=",", skiprows=1)
    depth = data[:, COLUMNS.index("depth")]
    st = json.loads(status.read_text())
    print(f"\nspoofed {sent} NAV_DEPTH frames; rejected {st['depth_rejected']}; depth {depth.min():.2f}-"
          f"{depth.max():.2f} m; failsafes {[(f['name'], f['action']) for f in st['failsafes']]}")
    assert sent > 4000
    assert st["depth_rejected"] >= 0.95 * sent
    assert depth.max() < 11.0                         # it went to 26.6 m before
    assert [f["name"] for f in st["failsafes"]] == ["bus"]   # the real sensor kept the depth fresh: no sensor failsafe
