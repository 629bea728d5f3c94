"""The autopilot's side of the wire contract: decode sensor frames, encode actuator frames.

Everything is compiled at start-up (configs.wire); per frame the work is one struct unpack or
pack into preallocated buffers and value lists. Unknown ids, wrong lengths and non-finite
values are counted and ignored; the last good value is kept.
"""

from __future__ import annotations

import math
from array import array
from collections.abc import Callable

from autopilot.clock import LockstepClock
from autopilot.state import N_TANKS, Actuators, Sensors
from configs.wire import BusPort, Contract, FrameCodec

# the autopilot's transmit frames: (codec, its preallocated buffer, its value list) each
TX = ("ACT_THRUST", "ACT_PLANES_1", "ACT_PLANES_2", "VBS_FORE_CMD", "VBS_AFT_CMD", "AP_SYNC", "AP_HEARTBEAT",
      "AP_EMERGENCY", "AP_NAV", "AP_NAV_STATUS", "AP_NAV_COV")


class BusIO:
    """Frames in: each received id goes to the handler named for its frame (``RX``), which copies
    the decoded values into ``Sensors``. Frames out: ``send_*`` fill a transmit frame's values."""

    # received frame -> the method that takes it: handler(values, now_us) -> True when it closes the batch
    RX = {"PLANT_TIME": "_on_plant_time", "NAV_DEPTH": "_on_depth", "NAV_ALTITUDE": "_on_altitude",
          "NAV_ATTITUDE": "_on_attitude", "NAV_RATES": "_on_rates", "NAV_VELOCITY": "_on_velocity",
          "VBS_FORE_STATE": "_on_fore_tank", "VBS_AFT_STATE": "_on_aft_tank",
          "POWER_STATE": "_on_power", "PLANE_FB_1": "_on_planes_1", "PLANE_FB_2": "_on_planes_2",
          "PLANT_HEARTBEAT": "_on_plant_heartbeat", "NAV_BEAMS": "_on_beams", "NAV_FORWARD": "_on_forward",
          "NAV_DVL": "_on_dvl", "NAV_FIX_INFO": "_on_fix_info", "NAV_FIX": "_on_fix"}

    def __init__(self, contract: Contract, port: BusPort, sensors: Sensors, clock: LockstepClock | None) -> None:
        self.c = contract
        self.port = port
        self.s = sensors
        self.clock = clock
        # id -> (bound handler, codec, its value list): built once, nothing allocated per frame
        self._dispatch: dict[int, tuple[Callable[[list[float], int], bool], FrameCodec, list[float]]] = {}
        for name, method in self.RX.items():
            cod = contract[name]
            self._dispatch[cod.frame_id] = (getattr(self, method), cod, cod.new_values())
        self._tx = {name: (contract[name], contract[name].new_buffer(), contract[name].new_values(), k)
                    for k, name in enumerate(TX)}
        # what was sent, for the flight log: a count per transmit frame (one array store a frame); at
        # each flush the log reads the frames whose count moved from their buffers, which the port
        # holds unchanged until its flush (configs/wire/ports.py), so the tasks copy nothing
        self.tx_count = array("q", bytes(8 * len(TX)))
        self.tx_frames = tuple((self._tx[name][0].frame_id, self._tx[name][1]) for name in TX)
        # NAV_ALTITUDE's validity bits, by their names in the DBC's value table
        bits = contract.bits("NAV_ALTITUDE", "invalid")
        self._inv_depth, self._inv_alt = bits["DEPTH"], bits["ALTITUDE"]
        self._inv_att, self._inv_vel = bits["ATTITUDE"], bits["VELOCITY"]
        # the autopilot's own ids: neither SocketCAN (without CAN_RAW_RECV_OWN_MSGS) nor the software
        # bus gives a node its own frames back, so one of these received was sent by another node
        self._own = frozenset(contract.ids_sent_by("AUTOPILOT"))
        # the simulation's truth (the DBC's HarnessOnly frames: the true position): no vehicle has
        # it; refused like any id off the allow-list, but counted apart, as expected traffic
        self._truth = contract.harness_only()
        self.truth_frames = 0
        self.impostor: dict[int, int] = {}  # own id -> frames of it received from another node
        self.e2e_rx = tuple(cod for _, cod, _ in self._dispatch.values() if cod.e2e)
        self.encode_errors = 0
        self.refused: dict[int, int] = {}   # ids not on the allow-list (the plant's frames in the DBC): count
        self.rx_nonfinite = 0
        # the flight log's taps (autopilot/flightlog.py): (now_us, id, data) received; after each
        # flush, the frames it put out (tx_count, tx_frames)
        self.on_rx: Callable[[int, int, bytes | bytearray], None] | None = None
        self.on_flush: Callable[[], None] | None = None
        self.sync_step = -1
        self.now_us = 0
        self.depth_gate = 1.0            # configure() sets them from failsafe.depth_gate_*
        self.depth_gate_rate = 1.0
        self.alt_gate = 2.0
        self.alt_gate_rate = 3.0

    def configure(self, cfg: dict) -> None:
        f = cfg["failsafe"]
        self.depth_gate = f["depth_gate_m"]
        self.depth_gate_rate = f["depth_gate_rate_mps"]
        self.alt_gate = f["altitude_gate_m"]
        self.alt_gate_rate = f["altitude_gate_rate_mps"]

    def handle(self, frame_id: int, data: bytes | bytearray, now_us: int) -> bool:
        """Apply one frame; returns True when it was PLANT_TIME (the batch is complete)."""
        s = self.s
        if self.on_rx is not None:                   # the flight log: every frame, refused ones too
            self.on_rx(now_us, frame_id, data)
        entry = self._dispatch.get(frame_id)
        if entry is None:
            if frame_id in self._truth:
                self.truth_frames += 1
                return False
            if frame_id in self._own:
                s.impostor_frames += 1
                self.impostor[frame_id] = self.impostor.get(frame_id, 0) + 1
                return False
            s.unknown_frames += 1
            r = self.refused
            if frame_id in r or len(r) < 64:
                r[frame_id] = r.get(frame_id, 0) + 1
            return False
        handler, cod, v = entry
        if not cod.decode_into(data, v):
            s.bad_frames += 1
            return False
        s.frames += 1
        s.t_rx = now_us
        return handler(v, now_us)

    # -- the received frames' handlers ------------------------------------------------------------

    def _on_plant_time(self, v: list[float], now_us: int) -> bool:
        s = self.s
        s.step = int(v[0])
        s.time_us = int(v[1])
        if self.clock is not None:
            self.now_us = self.clock.set_wire(s.time_us)
        return True

    def _on_depth(self, v: list[float], now_us: int) -> bool:
        s = self.s
        d = v[1]
        if s.t_depth >= 0:
            # plausibility: a depth the vehicle cannot have reached since the last one taken, at
            # the DVL's vertical speed, is rejected (spoofed frames saying 0 m drove the vehicle
            # from 10 to 26.6 m); rejected long enough, the sensor failsafe latches (no fresh depth)
            dt = (now_us - s.t_depth) * 1e-6
            if dt < 0.0:
                dt = 0.0
            pred = s.depth + s.z_rate * dt
            if abs(d - pred) > self.depth_gate + self.depth_gate_rate * dt:
                s.depth_rejected += 1
                return False
        s.pressure, s.depth = v[0], d
        s.t_depth = now_us
        return False

    def _on_altitude(self, v: list[float], now_us: int) -> bool:
        s = self.s
        r = v[0]
        if r >= 0.0 and s.altitude_range >= 0.0 and s.t_altitude >= 0:
            # plausibility, one-sided: a range much longer than the last (the seabed falling away
            # faster than any slope at this speed, beyond the vehicle's own climb) is what a
            # spoofed "far" would say, and flying on it takes the vehicle down onto the seabed;
            # rejected, counted, and only its leak bits kept (bad news is never dropped). A
            # shorter range is always taken: the seabed closer (a cliff ahead) is real enough
            dt = (now_us - s.t_altitude) * 1e-6
            if dt < 0.0:
                dt = 0.0
            climb = -s.z_rate if s.z_rate < 0.0 else 0.0
            if r - s.altitude_range > self.alt_gate + (self.alt_gate_rate + climb) * dt:
                s.altitude_rejected += 1
                s.leak |= int(v[2])
                return False
        inv = int(v[1])
        s.altitude_range, s.invalid, s.leak = r, inv, int(v[2])
        s.depth_ok = not inv & self._inv_depth
        s.altitude_ok = not inv & self._inv_alt
        s.attitude_ok = not inv & self._inv_att
        s.velocity_ok = not inv & self._inv_vel
        s.t_altitude = now_us
        return False

    def _on_attitude(self, v: list[float], now_us: int) -> bool:
        s = self.s
        s.roll, s.pitch, s.yaw = v[0], v[1], v[2]
        s.t_attitude = now_us
        return False

    def _on_rates(self, v: list[float], now_us: int) -> bool:
        s = self.s
        s.p, s.q, s.r = v[0], v[1], v[2]
        return False

    def _on_velocity(self, v: list[float], now_us: int) -> bool:
        s = self.s
        s.u, s.v, s.w = v[0], v[1], v[2]
        return False

    def _tank(self, i: int, v: list[float], now_us: int) -> bool:
        s = self.s
        s.tank_p_air[i], s.tank_p_charge[i], s.tank_water[i], s.tank_flow[i] = v[0], v[1], v[2], v[3]
        s.t_tanks = now_us
        return False

    def _on_fore_tank(self, v: list[float], now_us: int) -> bool:
        return self._tank(0, v, now_us)

    def _on_aft_tank(self, v: list[float], now_us: int) -> bool:
        return self._tank(1, v, now_us)

    def _on_power(self, v: list[float], now_us: int) -> bool:
        s = self.s
        s.energy_used, s.power, s.battery = v[0], v[1], v[2]
        return False

    def _on_planes_1(self, v: list[float], now_us: int) -> bool:
        f = self.s.fin
        f[0], f[1], f[2], f[3] = v[0], v[1], v[2], v[3]
        return False

    def _on_planes_2(self, v: list[float], now_us: int) -> bool:
        s = self.s
        s.fin[4], s.fin[5], s.thrust = v[0], v[1], v[2]
        return False

    def _on_plant_heartbeat(self, v: list[float], now_us: int) -> bool:
        s = self.s
        s.plant_state, s.plant_faults = int(v[0]), int(v[1])
        s.t_plant = now_us
        if s.plant_state == 3:
            s.plant_said_stopped = True        # kept until the failsafe task has seen it
        return False

    def _on_beams(self, v: list[float], now_us: int) -> bool:
        s = self.s
        b = s.beams
        b[0], b[1], b[2], b[3] = v[0], v[1], v[2], v[3]
        s.t_beams = now_us
        return False

    def _on_forward(self, v: list[float], now_us: int) -> bool:
        s = self.s
        i = int(v[0])
        if i < len(s.t_forward):
            s.forward_range[i], s.forward_depression[i] = v[1], v[2]
            s.t_forward[i] = now_us
        return False

    def _on_dvl(self, v: list[float], now_us: int) -> bool:
        s = self.s
        s.u_water, s.v_water, s.w_water, s.dvl_lock = v[0], v[1], v[2], int(v[3])
        s.t_dvl = now_us
        return False

    def _on_fix_info(self, v: list[float], now_us: int) -> bool:
        s = self.s
        s.fix_source, s.fix_age_us, s.fix_sigma, s.fix_info_seq = int(v[0]), int(v[1] * 1e6), v[2], int(v[3])
        return False

    def _on_fix(self, v: list[float], now_us: int) -> bool:
        s = self.s
        s.fix_lat, s.fix_lon = v[0], v[1]
        s.t_fix = now_us
        s.fixes += 1
        return False

    # -- the transmitted frames ---------------------------------------------------------------------

    def _put(self, name: str) -> None:
        cod, buf, vals, k = self._tx[name]
        if not cod.encode_into(vals, buf):
            self.encode_errors += 1
        self.port.send(cod.frame_id, buf)
        self.tx_count[k] += 1

    def send_actuators(self, a: Actuators, with_vbs: bool) -> None:
        v = self._tx["ACT_THRUST"][2]
        v[0] = a.thrust
        self._put("ACT_THRUST")
        v = self._tx["ACT_PLANES_1"][2]
        f = a.fin
        v[0], v[1], v[2] = f[0], f[1], f[2]
        self._put("ACT_PLANES_1")
        v = self._tx["ACT_PLANES_2"][2]
        v[0], v[1], v[2] = f[3], f[4], f[5]
        self._put("ACT_PLANES_2")
        if with_vbs:
            for i, name in enumerate(("VBS_FORE_CMD", "VBS_AFT_CMD")[:N_TANKS]):
                v = self._tx[name][2]
                v[0], v[1], v[2], v[3] = a.pump_level[i], a.pump_dir[i], a.ff_open[i], a.valves[i]
                self._put(name)

    def send_nav(self, north: float, east: float, sigma: float, cur_n: float, cur_e: float, mode: int,
                 sig_n: float, sig_e: float, rho: float, sig_c: float) -> None:
        v = self._tx["AP_NAV"][2]
        v[0], v[1] = north, east
        self._put("AP_NAV")
        v = self._tx["AP_NAV_STATUS"][2]
        v[0], v[1], v[2], v[3] = sigma, cur_n, cur_e, mode
        self._put("AP_NAV_STATUS")
        v = self._tx["AP_NAV_COV"][2]
        v[0], v[1], v[2], v[3] = sig_n, sig_e, rho, sig_c
        self._put("AP_NAV_COV")

    def send_emergency(self, drop_weight: int, failsafe: int) -> None:
        v = self._tx["AP_EMERGENCY"][2]
        v[0], v[1] = drop_weight, failsafe & 0xFFFFFFFF
        self._put("AP_EMERGENCY")

    def send_sync(self, step: int, mode: int, flags: int, load_pct: float) -> None:
        v = self._tx["AP_SYNC"][2]
        v[0], v[1], v[2], v[3] = step & 0xFFFFFFFF, mode, flags, load_pct if math.isfinite(load_pct) else 0.0
        self._put("AP_SYNC")

    def send_heartbeat(self, mode: int, state: int, failsafe: int, faults: int, load_pct: float, counter: int) -> None:
        v = self._tx["AP_HEARTBEAT"][2]
        v[0], v[1], v[2], v[3], v[4], v[5] = mode, state, failsafe, faults, load_pct, counter & 0xFF
        self._put("AP_HEARTBEAT")

    def flush(self) -> None:
        self.port.flush()
        if self.on_flush is not None:
            self.on_flush()

    def sent_since(self, seen: array, emit: Callable[[int, bytearray], None]) -> None:
        """``emit(id, data)`` for each frame sent since ``seen`` (a copy of ``tx_count``, brought up to
        date), in the transmit table's order, from its buffer: call it after a flush, before the next
        send (the port holds a frame's buffer unchanged until its flush)."""
        count, frames = self.tx_count, self.tx_frames
        for k in range(len(frames)):
            d = count[k] - seen[k]
            if d:
                seen[k] = count[k]
                fid, buf = frames[k]
                for _ in range(d):          # sent twice before one flush (the autopilot does not): each
                    emit(fid, buf)
