"""The real ground station, MAVProxy, headless against the SIL (plant and autopilot processes over
the software bus, lockstep paced at 20x real time so that MAVProxy's own timing holds):
it detects a submarine, reads and sets a parameter, uploads a mission that the vehicle then flies,
and the vehicle reports MISSION_ITEM_REACHED for every item; the session's .tlog reads back with
pymavlink's mavlogdump.py."""

import json
import math
import os
import queue
import re
import shutil
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from autopilot.gcs.params import ParamTable

MAVPROXY = shutil.which("mavproxy.py", path=os.path.dirname(sys.executable)) or shutil.which("mavproxy.py")
MAVLOGDUMP = shutil.which("mavlogdump.py", path=os.path.dirname(sys.executable)) or shutil.which("mavlogdump.py")
pytestmark = pytest.mark.skipif(MAVPROXY is None, reason="MAVProxy is not installed (make test installs it)")
ROOT = Path(__file__).resolve().parents[2]
LAT0, LON0, R = 17.0, -162.0, 6371000.0     # configs/autopilot.yaml mavlink.origin_*


def free_udp_port():
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Console:
    """MAVProxy's console over pipes: send a line, wait for a pattern in its output."""

    def __init__(self, proc):
        self.proc = proc
        self.lines = []
        self.q = queue.Queue()
        threading.Thread(target=self._pump, daemon=True).start()

    def _pump(self):
        for line in self.proc.stdout:
            self.q.put(line)

    def send(self, line):
        self.proc.stdin.write(line + "\n")
        self.proc.stdin.flush()

    def expect(self, pattern, timeout=20.0):
        rx = re.compile(pattern)
        for line in self.lines:
            m = rx.search(line)
            if m:
                self.lines.remove(line)
                return m
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            try:
                line = self.q.get(timeout=0.2)
            except queue.Empty:
                continue
            m = rx.search(line)
            if m:
                return m
            self.lines.append(line)
        raise AssertionError(f"MAVProxy did not print /{pattern}/ within {timeout} s; it printed:\n"
                             + "".join(self.lines[-40:]))


def mission_file(path, norths, depth, speed):
    """QGC WPL 110: DO_CHANGE_SPEED, then waypoints due north of the origin at ``depth``
    (frame 6, GLOBAL_RELATIVE_ALT_INT: z = -depth)."""
    lines = ["QGC WPL 110", f"0\t0\t2\t178\t0\t{speed}\t-1\t0\t0\t0\t0\t1"]
    for i, n in enumerate(norths, start=1):
        lat = LAT0 + math.degrees(n / R)
        lines.append(f"{i}\t0\t6\t16\t0\t0\t0\t0\t{lat:.8f}\t{LON0:.8f}\t{-depth:.1f}\t1")
    path.write_text("\n".join(lines) + "\n")


def _logged(state, text):
    """Whether MAVProxy's session tlog (under ``state``) holds ``text`` yet."""
    return any(text in f.read_bytes() for f in state.rglob("session.tlog"))


@pytest.mark.slow
def test_mavproxy_session(tmp_path):
    port = free_udp_port()
    state = tmp_path / "mavproxy"
    state.mkdir()
    # the vehicle holds 10 m heading north at 2 m/s; the items lie ahead of it whenever the upload lands
    mission_file(tmp_path / "mission.txt", (300.0, 400.0, 500.0), 10.0, 2.0)
    params = tmp_path / "params.yaml"
    mp = subprocess.Popen([MAVPROXY, f"--master=udpin:127.0.0.1:{port}", "--source-system", "255",
                           "--state-basedir", str(state), "--logfile", "session.tlog",
                           # no FTP module: parameters over the parameter protocol (docs/ground-link.md)
                           "--default-modules", "log,signing,wp,param,arm,mode,cmdlong,misc"],
                          stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                          cwd=tmp_path)
    sil = None
    try:
        con = Console(mp)
        sil = subprocess.Popen([sys.executable, "-m", "sil", "run", str(ROOT / "configs/scenarios/gcs_mission.yaml"),
                                "--out", str(tmp_path / "out"), "--pace", "20", "--gcs", f"udpout:127.0.0.1:{port}",
                                "--params", str(params)],
                               stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, cwd=ROOT)
        con.expect(r"Detected vehicle 1:1", 60.0)
        con.send("set flushlogs True")                     # the tlog written through as it goes
        con.send("mode")                                   # the submarine (ArduSub) mode table
        m = con.expect(r"Available modes:\s+(.*)")
        assert {"ALT_HOLD", "AUTO", "SURFACE", "MANUAL"} <= {x.strip() for x in m.group(1).split(",")}
        con.send("param fetch")
        m = con.expect(r"Received (\d+) parameters")
        assert int(m.group(1)) == len(ParamTable())
        con.send("param show DEPTH_KP")
        con.expect(r"DEPTH_KP\s+4\.0\b")
        con.send("param set DEPTH_KP 4.5")
        # the set lands between two ticks; read it back from the vehicle until it shows
        for _ in range(20):
            con.send("param fetch DEPTH_KP")
            if float(con.expect(r"DEPTH_KP = (\S+)").group(1)) == 4.5:
                break
        else:
            raise AssertionError("the vehicle never reported DEPTH_KP = 4.5")
        con.send("param set DEPTH_KP 5000")              # out of range: refused, the vehicle says why
        con.expect(r"DEPTH_KP: 5000 outside \[0, 1000\]")
        con.send(f"wp load {tmp_path / 'mission.txt'}")
        con.expect(r"MISSION_ACK: TYPE_MISSION: ACCEPTED")
        con.send("wp list")
        con.expect(r"Saved 4 waypoints")
        con.send("mode AUTO")
        con.expect(r"DO_SET_MODE: ACCEPTED")
        out, _ = sil.communicate(timeout=120)
        assert sil.returncode == 0, out
        # the vehicle's last word: everything it sent came before it. MAVProxy writes its tlog from
        # a queue in another thread and drops what is still queued when it exits: under load the
        # log lagged seconds behind and lost its tail (once MISSION_ITEM_REACHED 3, reached at 243 s
        # of 420). So wait until the log itself holds the last word before telling it to exit.
        con.expect(r"autopilot stopped: end of the run", 30.0)
        deadline = time.monotonic() + 60.0
        while not _logged(state, b"autopilot stopped: end of the run"):
            assert time.monotonic() < deadline, "MAVProxy's tlog never caught up with what it received"
            time.sleep(0.1)
        con.send("exit")
        mp.stdin.close()                 # end of input also ends MAVProxy's console loop
        try:
            mp.wait(20)
        except subprocess.TimeoutExpired:
            mp.terminate()               # SIGTERM: MAVProxy's quit handler closes the tlog
            mp.wait(20)
    finally:
        for p in (sil, mp):
            if p is not None and p.poll() is None:
                p.terminate()            # sil run reaps its bus, plant and autopilot on SIGTERM
                try:
                    p.wait(20)
                except subprocess.TimeoutExpired:
                    p.kill()
                    p.wait(10)

    status = json.loads((tmp_path / "out" / "gcs_mission.autopilot.json").read_text())
    assert [i for _, i in status["items_reached"]] == [0, 1, 2], status["mode_log"]
    # MAVProxy retries a set the vehicle did not take: each retry is refused again
    assert status["link"]["param_sets"] == 1 and status["link"]["param_refused"] >= 1
    assert status["link"]["missions_accepted"] == 1
    assert [to for _, _, to, _ in status["mode_log"]][-2:] == ["mission", "depth"]   # flown, then holds depth
    # persisted atomically: the file the next start loads has the new value
    assert re.search(r"^DEPTH_KP: 4\.5$", params.read_text(), re.M)
    # the tlog reads back with mavlogdump.py: the vehicle as a submarine and every item reached
    tlog = next(state.rglob("session.tlog"))
    dump = subprocess.run([sys.executable, MAVLOGDUMP, "--types", "HEARTBEAT,MISSION_ITEM_REACHED", "--format",
                           "json", str(tlog)], capture_output=True, text=True, timeout=60)
    assert dump.returncode == 0, dump.stderr
    msgs = [json.loads(line) for line in dump.stdout.splitlines() if line.startswith("{")]
    vehicle_hb = [m for m in msgs if m["meta"]["type"] == "HEARTBEAT" and m["data"]["type"] == 12]
    assert vehicle_hb, "no HEARTBEAT with MAV_TYPE_SUBMARINE in the tlog"
    reached = [m["data"]["seq"] for m in msgs if m["meta"]["type"] == "MISSION_ITEM_REACHED"]
    assert reached == [1, 2, 3]              # the MAVLink sequence numbers of the three waypoints


@pytest.mark.slow
def test_mavproxy_lists_and_downloads_the_flight_log_while_the_vehicle_flies(tmp_path):
    """MAVProxy's log module: ``log list`` (LOG_ENTRY), ``log download`` (LOG_DATA, its own gap
    requests), as from ArduSub. The log is the one being written (sil run's NAME.autopilot.bin,
    log 1); what arrives is the file as the vehicle listed it, byte for byte, and the vehicle flies
    on: the download takes half of what the link's budget (a radio's 100 messages/s) leaves after
    the heartbeat and the replies, the streams the rest."""
    port = free_udp_port()
    state = tmp_path / "mavproxy"
    state.mkdir()
    mp = subprocess.Popen([MAVPROXY, f"--master=udpin:127.0.0.1:{port}", "--source-system", "255",
                           "--state-basedir", str(state), "--default-modules", "log,misc"],
                          stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                          cwd=tmp_path)
    sil = None
    out = tmp_path / "out"
    got = tmp_path / "fetched.bin"
    try:
        con = Console(mp)
        sil = subprocess.Popen([sys.executable, "-m", "sil", "run", str(ROOT / "configs/scenarios/gcs_mission.yaml"),
                                "--out", str(out), "--pace", "5", "--gcs", f"udpout:127.0.0.1:{port}"],
                               stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, cwd=ROOT)
        con.expect(r"Detected vehicle 1:1", 60.0)
        listed = 0
        for _ in range(60):                  # listed again until the writer thread has put the start out
            con.send("log list")
            listed = int(con.expect(r"Log 1\s+numLogs 1 lastLog 1 size (\d+)", 30.0).group(1))
            if listed > 10_000:
                break
            time.sleep(0.25)
        assert listed > 10_000
        con.send(f"log download 1 {got}")
        m = con.expect(r"Finished downloading \S+ \((\d+) bytes ([\d.]+) seconds, ([\d.]+) kbyte/sec (\d+) retries",
                       120.0)
        assert sil.poll() is None, "the run ended before the download: it was not fetched while flying"
        print(f"\nMAVProxy: log listed at {listed} bytes, downloaded {m.group(1)} bytes in {m.group(2)} s "
              f"({m.group(3)} kB/s, {m.group(4)} retries) while the vehicle flew")
        flown = out / "gcs_mission.autopilot.bin"  # flying on after the download: its log grows past it
        deadline = time.monotonic() + 60.0
        while flown.stat().st_size <= int(m.group(1)) + 50_000:
            assert time.monotonic() < deadline and sil.poll() is None, "the vehicle did not fly on"
            time.sleep(0.05)
        sil.terminate()                            # SIGTERM: sil run stops its nodes, the log is closed
        text, _ = sil.communicate(timeout=60)
        con.send("exit")
        mp.stdin.close()
        mp.wait(20)
    finally:
        for p in (sil, mp):
            if p is not None and p.poll() is None:
                p.terminate()
                try:
                    p.wait(20)
                except subprocess.TimeoutExpired:
                    p.kill()
                    p.wait(10)
    data = got.read_bytes()
    final = (out / "gcs_mission.autopilot.bin").read_bytes()
    assert len(data) >= listed and len(final) > len(data)        # the file as of the request; it grew on
    assert data == final[:len(data)]                             # byte for byte
    status = json.loads((out / "gcs_mission.autopilot.json").read_text())
    assert status["log"]["dropped"] == 0 and status["log"]["write_error"] is None
    ctl = {t["name"]: t for t in status["tasks"]}
    print(f"after {status['time_us'] / 1e6:.0f} s: log records {status['log']['records']}, dropped "
          f"{status['log']['dropped']}; p99 attitude {ctl['attitude']['p99_us']:.0f} us, output "
          f"{ctl['output']['p99_us']:.0f} us, telemetry {ctl['telemetry']['p99_us']:.0f} us")
    assert status["mode"] == "depth" and status["failsafes"] == []     # it flew on, undisturbed
