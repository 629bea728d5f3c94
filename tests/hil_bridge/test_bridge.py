"""The HIL bridge between two software buses: 100 000 frames each way, order kept, none lost, the
frames that are not the other side's filtered, latency printed; MAVLink routed to two stations;
a clean shutdown on SIGTERM."""

import json
import os
import signal
import struct
import subprocess
import sys
import threading
import time

import can
import pytest

from configs.wire import Contract, open_bus
from sil.procs import ProcessGroup

N = 100_000
STAMP = struct.Struct("<II")          # sequence number, monotonic time (us, low 32 bits)


def wait_line(child, text, timeout=20.0):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if text in child.stdout_text():
            return
        assert child.poll() is None, child.tail()
        time.sleep(0.05)
    raise AssertionError(f"{child.name} did not print {text!r}:\n{child.tail()}")


@pytest.fixture
def two_buses():
    with ProcessGroup() as g:
        _, a = g.start_bus(name="sim_bus")
        _, b = g.start_bus(name="target_bus")
        yield g, f"auvbus:{a['unix']}", f"auvbus:{b['unix']}"


WINDOW = 256     # frames in flight per direction: heavy load without measuring only queueing


def sender(bus, ids, n, errors, delivered, cond):
    """Send ``n`` stamped frames in batches of 64, never more than WINDOW ahead of what the far
    side has received (flow control on a condition, not a sleep)."""
    try:
        batch = []
        for k in range(n):
            batch.append(can.Message(arbitration_id=ids[k % len(ids)], is_extended_id=False,
                                     data=STAMP.pack(k, (time.monotonic_ns() // 1000) & 0xFFFFFFFF)))
            if len(batch) == 64:
                with cond:
                    cond.wait_for(lambda k=k: k - len(delivered) < WINDOW, timeout=30)
                bus.send_many(batch)
                batch = []
        if batch:
            bus.send_many(batch)
    except Exception as exc:  # noqa: BLE001
        errors.append(exc)


def receiver(bus, n, out, deadline, cond):
    while len(out) < n and time.monotonic() < deadline:
        got = bus.recv_raw(0.5)
        if got is None:
            continue
        fid, data = got
        if len(data) == 8:
            seq, t_us = STAMP.unpack(data)
            out.append((fid, seq, ((time.monotonic_ns() // 1000) - t_us) & 0xFFFFFFFF))
        else:
            out.append((fid, -1, 0))
        if len(out) % 64 == 0 or len(out) == n:
            with cond:
                cond.notify_all()


@pytest.mark.slow
def test_100k_frames_each_way_in_order_none_lost(two_buses, tmp_path):
    g, sim_spec, target_spec = two_buses
    c = Contract()
    plant_ids = sorted(i for i in c.ids_sent_by("PLANT") if c.by_id[i].length == 8)
    ap_ids = sorted(i for i in c.ids_sent_by("AUTOPILOT") if c.by_id[i].length == 8)
    stats = tmp_path / "bridge.json"
    br = g.start("bridge", [sys.executable, "-m", "hil_bridge", "--sim", sim_spec, "--target", target_spec,
                            "--stats-json", str(stats)])
    wait_line(br, "bridge: running")
    plant, ap = open_bus(sim_spec), open_bus(target_spec)       # stand-ins for the plant node and the autopilot
    try:
        # (open_bus returns after the broker's handshake: both are on the bus)
        # not forwarded: an id no node of the contract sends, and the autopilot's own id on the sim side
        plant.send(can.Message(arbitration_id=0x7F0, is_extended_id=False, data=bytes(8)))
        plant.send(can.Message(arbitration_id=ap_ids[0], is_extended_id=False, data=bytes(8)))
        plant.send(can.Message(arbitration_id=plant_ids[0], is_extended_id=False, data=bytes(3)))  # wrong length
        errors, at_target, at_sim = [], [], []
        deadline = time.monotonic() + 120
        to_target, to_sim = threading.Condition(), threading.Condition()
        threads = [threading.Thread(target=receiver, args=(ap, N, at_target, deadline, to_target)),
                   threading.Thread(target=receiver, args=(plant, N, at_sim, deadline, to_sim)),
                   threading.Thread(target=sender, args=(plant, plant_ids, N, errors, at_target, to_target)),
                   threading.Thread(target=sender, args=(ap, ap_ids, N, errors, at_sim, to_sim))]
        t0 = time.monotonic()
        for t in threads:
            t.start()
        for t in threads:
            t.join(150)
        wall = time.monotonic() - t0
        assert not errors
        assert ap.recv_raw(0.5) is None and plant.recv_raw(0.5) is None     # nothing more than sent
    finally:
        plant.shutdown()
        ap.shutdown()
    br.proc.send_signal(signal.SIGTERM)
    assert br.wait(20) == 0, br.tail()
    for got, ids in ((at_target, plant_ids), (at_sim, ap_ids)):
        assert len(got) == N, f"{N - len(got)} frames lost"
        assert [s for _, s, _ in got] == list(range(N)), "order not kept"
        assert [f for f, _, _ in got] == [ids[k % len(ids)] for k in range(N)]
    st = json.loads(stats.read_text())["can"]
    for d in ("sim_to_target", "target_to_sim"):
        assert st[d]["frames"] == N and st[d]["dropped"] == 0 and st[d]["errors"] == 0
    assert st["sim_to_target"]["filtered"] == 2 and st["sim_to_target"]["rejected"] == 1
    e2e = sorted(x for _, _, x in at_target + at_sim)
    p99 = e2e[int(0.99 * (len(e2e) - 1))]
    print(f"\n{N} frames each way in {wall:.1f} s; bridge latency p99 {st['sim_to_target']['latency_us']['p99']} / "
          f"{st['target_to_sim']['latency_us']['p99']} us; end to end (sender, bus, bridge, bus, receiver) "
          f"median {e2e[len(e2e) // 2]} us, p99 {p99} us")
    assert "frames" in br.stdout_text() and "latency median" in br.stdout_text()


def test_mavlink_routed_between_the_vehicle_and_two_stations(two_buses):
    os.environ.setdefault("MAVLINK20", "1")
    from pymavlink import mavutil

    g, sim_spec, target_spec = two_buses
    gcs1 = mavutil.mavlink_connection("udpin:127.0.0.1:0", source_system=255, dialect="common")
    gcs2 = mavutil.mavlink_connection("udpin:127.0.0.1:0", source_system=254, dialect="common")
    import socket

    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        vport = s.getsockname()[1]
    br = g.start("bridge", [sys.executable, "-m", "hil_bridge", "--sim", sim_spec, "--target", target_spec,
                            "--mavlink-vehicle", f"udpin:127.0.0.1:{vport}",
                            "--mavlink", f"udpout:127.0.0.1:{gcs1.port.getsockname()[1]}",
                            "--mavlink", f"udpout:127.0.0.1:{gcs2.port.getsockname()[1]}"])
    wait_line(br, "bridge: running")
    vehicle = mavutil.mavlink_connection(f"udpout:127.0.0.1:{vport}", source_system=1, source_component=1,
                                         dialect="common")
    try:
        hb1 = hb2 = None
        end = time.monotonic() + 10
        while (hb1 is None or hb2 is None) and time.monotonic() < end:   # the first may precede the route
            vehicle.mav.heartbeat_send(mavutil.mavlink.MAV_TYPE_SUBMARINE, 0, 0, 0, 0)
            hb1 = hb1 or gcs1.recv_match(type="HEARTBEAT", blocking=True, timeout=0.1)
            hb2 = hb2 or gcs2.recv_match(type="HEARTBEAT", blocking=True, timeout=0.1)
        assert hb1 is not None and hb2 is not None and hb1.type == mavutil.mavlink.MAV_TYPE_SUBMARINE
        gcs1.mav.command_long_send(1, 1, mavutil.mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 0, 1, 0, 0, 0, 0, 0, 0)
        gcs2.mav.param_request_list_send(1, 1)
        got = set()
        end = time.monotonic() + 5
        while len(got) < 2 and time.monotonic() < end:
            m = vehicle.recv_match(blocking=True, timeout=0.5)
            if m is not None:
                got.add((m.get_type(), m.get_srcSystem()))
        assert {("COMMAND_LONG", 255), ("PARAM_REQUEST_LIST", 254)} <= got
    finally:
        for c in (vehicle, gcs1, gcs2):
            c.close()
    br.proc.send_signal(signal.SIGTERM)
    assert br.wait(20) == 0
    out = br.stdout_text()
    assert "to the stations" in out


def test_bad_arguments_exit_2():
    r = subprocess.run([sys.executable, "-m", "hil_bridge", "--sim", "nonsense", "--target", "virtual:x"],
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 2 and "bus spec 'nonsense'" in r.stderr
    r = subprocess.run([sys.executable, "-m", "hil_bridge", "--sim", "virtual:a", "--target", "virtual:b",
                        "--mavlink", "udpout:127.0.0.1:14550"], capture_output=True, text=True, timeout=60)
    assert r.returncode == 2 and "--mavlink-vehicle" in r.stderr
