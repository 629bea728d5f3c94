"""The HIL bridge: the simulation host's bus joined to the target computer's bus, and MAVLink routed
between the target's autopilot and the ground stations.

CAN: one thread per direction. Simulation -> target forwards only the frames the DBC says the
plant sends; target -> simulation only the frames the autopilot sends. A frame can therefore never
come back the way it went (no echo loop), and anything else on either bus (other nodes, garbage,
a frame of the wrong length for its id) stays where it is and is counted. Each direction keeps
counters (frames forwarded, filtered, rejected for their length, dropped on a failed send, bus
errors) and the latency from its arrival at the bridge to its departure (a ring of the last 2^17).

Frames are read in batches (everything already there) and sent in one call where the bus has
``send_many`` (the software bus), so order is kept and a burst costs one system call.

MAVLink: the vehicle side (the target autopilot's link, e.g. ``udpin:0.0.0.0:14551`` or a serial
radio) and one or more ground-station endpoints; every message from the vehicle goes to every
station, every message from a station to the vehicle, forwarded as received (signatures intact).
"""

from __future__ import annotations

import os
import threading
import time
from array import array

RING = 1 << 17


class Direction:
    """Counters and latency ring of one forwarding direction."""

    def __init__(self, name: str) -> None:
        self.name = name
        self.frames = 0
        self.filtered = 0
        self.rejected = 0
        self.dropped = 0
        self.errors = 0
        self.lat_ns = array("q", bytes(8 * RING))
        self.n_lat = 0

    def stats(self) -> dict:
        n = min(self.n_lat, RING)
        lat = sorted(self.lat_ns[:n])
        q = (lambda f: round(lat[int(f * (n - 1))] / 1000.0, 1)) if n else (lambda f: 0.0)
        return {"frames": self.frames, "filtered": self.filtered, "rejected": self.rejected, "dropped": self.dropped,
                "errors": self.errors, "latency_us": {"median": q(0.5), "p99": q(0.99), "max": q(1.0), "samples": n}}


class CanBridge:
    """Forward between ``sim`` and ``target`` (python-can buses) by the contract's senders."""

    def __init__(self, sim: object, target: object, contract: object, sim_node: str = "PLANT",
                 target_node: str = "AUTOPILOT") -> None:
        self.sim, self.target = sim, target
        lengths = {c.frame_id: c.length for c in contract.by_id.values()}
        self.to_target = Direction("sim_to_target")
        self.to_sim = Direction("target_to_sim")
        self._routes = ((sim, target, self.to_target, {i: lengths[i] for i in contract.ids_sent_by(sim_node)}),
                        (target, sim, self.to_sim, {i: lengths[i] for i in contract.ids_sent_by(target_node)}))
        self._stop = threading.Event()
        self._threads: list[threading.Thread] = []
        self.fatal: list[str] = []

    def start(self) -> None:
        for src, dst, d, allowed in self._routes:
            t = threading.Thread(target=self._forward, args=(src, dst, d, allowed), name=d.name, daemon=True)
            t.start()
            self._threads.append(t)

    def stop(self, timeout: float = 5.0) -> None:
        """Stop after forwarding what has already arrived."""
        self._stop.set()
        for t in self._threads:
            t.join(timeout)

    def _forward(self, src: object, dst: object, d: Direction, allowed: dict[int, int]) -> None:
        import can

        raw = getattr(src, "recv_raw", None)
        send_many = getattr(dst, "send_many", None)
        pool: list = []                          # messages of one batch (distinct objects, reused)
        perf = time.perf_counter_ns
        stop = self._stop
        lat = d.lat_ns
        while True:
            batch_t: list[int] = []
            out: list = []
            timeout = 0.05
            while len(out) < 256:
                try:
                    if raw is not None:
                        got = raw(timeout)
                        if got is None:
                            break
                        fid, data = got
                    else:
                        m = src.recv(timeout)
                        if m is None:
                            break
                        if m.is_error_frame:
                            d.errors += 1
                            continue
                        fid = -1 if (m.is_extended_id or m.is_remote_frame) else m.arbitration_id
                        data = bytes(m.data)
                except (can.CanError, OSError, ValueError) as exc:
                    d.errors += 1
                    if stop.is_set() or not _alive(src):
                        self.fatal.append(f"{d.name}: receive failed: {exc}")
                        return
                    continue
                timeout = 0.0
                n = allowed.get(fid)
                if n is None:
                    d.filtered += 1
                    continue
                if len(data) != n:
                    d.rejected += 1
                    continue
                k = len(out)
                if k < len(pool):
                    msg = pool[k]
                    msg.arbitration_id = fid
                else:
                    msg = can.Message(arbitration_id=fid, is_extended_id=False, data=bytearray(8), check=False)
                    pool.append(msg)
                msg.data = bytearray(data)
                msg.dlc = n
                out.append(msg)
                batch_t.append(perf())
            if out:
                try:
                    if send_many is not None:
                        send_many(out)
                    else:
                        for msg in out:
                            dst.send(msg)
                except (can.CanError, OSError) as exc:
                    d.dropped += len(out)
                    d.errors += 1
                    if not _alive(dst):
                        self.fatal.append(f"{d.name}: send failed: {exc}")
                        return
                    continue
                now = perf()
                for t0 in batch_t:
                    lat[d.n_lat & (RING - 1)] = now - t0
                    d.n_lat += 1
                d.frames += len(out)
            elif stop.is_set():
                return

    def stats(self) -> dict:
        return {"sim_to_target": self.to_target.stats(), "target_to_sim": self.to_sim.stats()}


def _alive(bus: object) -> bool:
    return not getattr(bus, "_is_shutdown", False)


class MavlinkRouter:
    """Route MAVLink between the vehicle's endpoint and the ground stations' endpoints."""

    def __init__(self, vehicle: str, stations: list[str]) -> None:
        os.environ.setdefault("MAVLINK20", "1")
        from pymavlink import mavutil

        self.vehicle = mavutil.mavlink_connection(vehicle, source_system=255, source_component=0, dialect="common")
        self.stations = [mavutil.mavlink_connection(s, source_system=255, source_component=0, dialect="common")
                         for s in stations]
        self.names = [vehicle, *stations]
        self.to_gcs = 0
        self.to_vehicle = 0
        self.bad = 0
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None

    def start(self) -> None:
        self._thread = threading.Thread(target=self._run, name="mavlink", daemon=True)
        self._thread.start()

    def stop(self) -> None:
        self._stop.set()
        if self._thread is not None:
            self._thread.join(5.0)
        for c in (self.vehicle, *self.stations):
            try:
                c.close()
            except OSError:
                pass

    def _pump(self, src: object, dsts: list) -> int:
        n = 0
        for _ in range(256):
            try:
                m = src.recv_msg()
            except Exception:          # noqa: BLE001 - a malformed stream must not stop the router
                self.bad += 1
                continue
            if m is None:
                break
            if m.get_type() == "BAD_DATA":
                self.bad += 1
                continue
            buf = m.get_msgbuf()
            for d in dsts:
                d.write(buf)
            n += 1
        return n

    def _run(self) -> None:
        import select

        conns = [self.vehicle, *self.stations]
        fds = [c.fd for c in conns if getattr(c, "fd", None) is not None]
        while not self._stop.is_set():
            if fds and len(fds) == len(conns):
                select.select(fds, [], [], 0.05)
            else:
                time.sleep(0.002)
            self.to_gcs += self._pump(self.vehicle, self.stations)
            for s in self.stations:
                self.to_vehicle += self._pump(s, [self.vehicle])

    def stats(self) -> dict:
        return {"endpoints": self.names, "to_stations": self.to_gcs, "to_vehicle": self.to_vehicle, "bad": self.bad}
