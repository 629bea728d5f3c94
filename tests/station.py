"""Ground stations for the tests: a pymavlink station on loopback against an in-process vehicle
(``Session``), and one that listens while a command runs (the SIL streaming to it)."""

import os
import subprocess
import time

os.environ.setdefault("MAVLINK20", "1")
from pymavlink import mavutil

import configs  # noqa: E402
from autopilot.gcs.link import GroundLink  # noqa: E402
from sil.lockstep import InProcessLoop  # noqa: E402


def listen_while(argv_for_port, cwd, timeout=90.0):
    """Start ``argv_for_port(port)`` with a station listening on 127.0.0.1:port; collect what it
    hears until the command exits. Returns (exit status, its output, [(monotonic time, message)])."""
    gcs = mavutil.mavlink_connection("udpin:127.0.0.1:0", source_system=255, dialect="common")
    port = gcs.port.getsockname()[1]
    p = subprocess.Popen(argv_for_port(port), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, cwd=cwd)
    got = []
    try:
        end = time.monotonic() + timeout
        while p.poll() is None and time.monotonic() < end:
            m = gcs.recv_match(blocking=True, timeout=0.5)
            if m is not None:
                got.append((time.monotonic(), m))
        out = p.communicate(timeout=30)[0]
    finally:
        if p.poll() is None:
            p.kill()
            p.wait(10)
        gcs.close()
    return p.returncode, out, got


class Session:
    """An in-process closed loop with its ground link, and a pymavlink ground station on loopback."""

    def __init__(self, depth=20.0, speed=1.5, key=None, gcs_sysid=255, ap_overrides=None, param_file=None,
                 plant_overrides=None, signing_state=None, flight_log=None):
        self.gcs = mavutil.mavlink_connection("udpin:127.0.0.1:0", source_system=gcs_sysid, source_component=190,
                                              dialect="common")
        port = self.gcs.port.getsockname()[1]
        # perfect sensors: these tests are of the link, and compare what it shows with the state
        ov = {"plant": {"initial": {"position_ned": [0.0, 0.0, depth], "body_velocity": [speed, 0.0, 0.0],
                                    "thrust": 31.4 * speed * speed}},
              "sensors": configs.perfect_overrides("sensors")}
        if plant_overrides:
            ov = configs.deep_merge(ov, plant_overrides)
        # the loop runs many times faster than real time and the streams' rates are checked in
        # simulated time: no wall-clock bandwidth limit here (tests/gcs/test_link.py tests the limit)
        ap_ov = configs.deep_merge({"mavlink": {"max_msgs_per_s": 0.0}}, ap_overrides or {})
        self.loop = InProcessLoop(plant_overrides=ov, ap_overrides=ap_ov)
        self.ap = self.loop.ap
        self.flight_log = None
        if flight_log is not None:             # from the start, as autopilot run --log: replayable
            from autopilot.flightlog import FlightLog
            from autopilot.gcs.params import ParamTable

            self.flight_log = FlightLog(flight_log)
            self.ap.attach_log(self.flight_log)
            self.flight_log.start(self.ap, "test", "0" * 64, list(ParamTable().values(self.ap.cfg).items()))
        self.link = GroundLink(self.ap, f"udpout:127.0.0.1:{port}", param_file=param_file, signing_key=key,
                               signing_state=signing_state)
        self.ap.link = self.link
        self.loop.prime()
        self.ap.hold_depth(depth, 0.0, speed)
        self.inbox = []
        # the vehicle sends first (udpout); the station learns its address from the first datagram
        self.run(0.1)
        self.gcs.target_system, self.gcs.target_component = 1, 1

    def run(self, seconds):
        # in slices, draining the station's socket between them: a loopback UDP receive buffer
        # holds only ~250 datagrams
        self.loop.events.clear()
        left = seconds
        while left > 1e-9:
            step = min(left, 0.5)
            self.loop.run(step, record=False)
            self.collect()
            left -= step

    def collect(self):
        while True:
            m = self.gcs.recv_msg()
            if m is None:
                break
            self.inbox.append(m)

    def take(self, mtype, **match):
        """Messages of ``mtype`` received so far (removed from the inbox)."""
        got = [m for m in self.inbox if m.get_type() == mtype and all(getattr(m, k) == v for k, v in match.items())]
        for m in got:
            self.inbox.remove(m)
        return got

    def wait_for(self, mtype, seconds=2.0, **match):
        """Run the loop until a ``mtype`` message arrives (0.1 s at a time); returns it."""
        t = 0.0
        while t < seconds:
            got = self.take(mtype, **match)
            if got:
                return got[0]
            self.run(0.1)
            t += 0.1
        got = self.take(mtype, **match)
        assert got, f"no {mtype} {match or ''} within {seconds} s of simulated time"
        return got[0]

    def texts(self):
        """STATUSTEXTs received, chunked ones (MAVLink 2 id / chunk_seq) joined."""
        out, parts = [], {}
        for m in self.take("STATUSTEXT"):
            if m.id == 0:
                out.append(m.text)
            else:
                parts.setdefault(m.id, []).append((m.chunk_seq, m.text))
        for chunks in parts.values():
            out.append("".join(t for _, t in sorted(chunks)))
        return out

    def close(self):
        if self.flight_log is not None:
            self.flight_log.close()
        self.link.close()
        self.gcs.close()
        self.loop.close()
