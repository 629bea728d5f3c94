"""The plant as a node on the vehicle bus.

Lockstep (default): publish the sensor frames of step k, then ``PLANT_TIME(k)``; wait for the
autopilot's actuator frames closed by ``AP_SYNC(k)``; apply them; step. Results are then the
same on a fast or a slow machine. Real time: step on the wall clock, publish, and apply whatever
commands have arrived (the last ones are held if the autopilot goes quiet).

Frames with unknown ids, wrong lengths or non-finite contents are counted and ignored.
"""

from __future__ import annotations

import time
from collections.abc import Callable

from configs.wire import ARM_FRAMES, FAULT_BUS, BusPort, Contract, e2e_errors
from configs.wire.geo import Origin
from plant_sim.errors import AutopilotLost
from plant_sim.plant import Plant

__all__ = ["FAST", "SLOW", "AutopilotLost", "PlantNode"]

# Rates as on a vehicle: pressure, attitude, rates and DVL velocity every step (50 Hz); the
# altimeter with the validity flags, position, tanks, power and fin feedback every 5th (10 Hz).
FAST = ("NAV_DEPTH", "NAV_ATTITUDE", "NAV_RATES", "NAV_VELOCITY", "NAV_DVL")
SLOW = ("NAV_ALTITUDE", "NAV_BEAMS", "NAV_POSITION", "VBS_FORE_STATE", "VBS_AFT_STATE",
        "POWER_STATE", "PLANE_FB_1", "PLANE_FB_2")
TANK_STATE = ("VBS_FORE_STATE", "VBS_AFT_STATE")
TANK_CMD = ("VBS_FORE_CMD", "VBS_AFT_CMD")


E2E_FAULT_AFTER = 3     # the autopilot's protected frames failing their checks this often: that fault


class PlantNode:
    """Wire adapter of one :class:`Plant`: sensors out, commands in."""

    def __init__(self, plant: Plant, port: BusPort, contract: Contract | None = None, slow_every: int = 5,
                 sync_timeout_s: float = 5.0, start_timeout_s: float = 60.0) -> None:
        self.plant = plant
        self.port = port
        self.c = contract or Contract()
        self.slow_every = max(1, slow_every)
        self.sync_timeout_s = sync_timeout_s
        # the first AP_SYNC waits for the autopilot's start-up too (an interpreter, its configs,
        # its native modules: over 5 s on a loaded 2-core machine), so it has its own allowance
        self.start_timeout_s = start_timeout_s
        # set by a signal handler (plant_sim node's SIGTERM and SIGINT): a wait for AP_SYNC gives up
        # within half a second instead of at its timeout (60 s at the start)
        self.stopping = False
        self.codec = {n: self.c[n] for n in self.c.frames}
        self.buf = {n: cod.new_buffer() for n, cod in self.codec.items()}
        self.val = {n: cod.new_values() for n, cod in self.codec.items()}
        # NAV_ALTITUDE's validity bits by their names in the DBC's value table
        bits = self.c.bits("NAV_ALTITUDE", "invalid")
        self._inv = tuple(bits[n] for n in ("DEPTH", "ALTITUDE", "ATTITUDE", "RATES", "VELOCITY", "POSITION",
                                            "FORE_TANK", "AFT_TANK"))
        self._ids = {n: cod.frame_id for n, cod in self.codec.items()}
        env = plant.cfg["environment"]
        self.origin = Origin(env["origin_lat_deg"], env["origin_lon_deg"])   # the fixes' latitude and longitude
        # the allow-list: exactly the frames the DBC says the autopilot sends
        self._rx = {i: self.c.by_id[i].name for i in self.c.ids_sent_by("AUTOPILOT")}
        # the plant's own ids: received, they were sent by another node (no bus gives a node its own
        # frames back); with a second AP_SYNC for a step and E2E errors, a bus integrity fault
        self._own = frozenset(self.c.ids_sent_by("PLANT"))
        self._e2e_rx = tuple(self.c.by_id[i] for i in self._rx if self.c.by_id[i].e2e)
        self.impostor: dict[int, int] = {}
        self.sync_duplicates = 0             # AP_SYNCs for a step already answered, that was not sent again
        self.nav_rx = 0                      # AP_NAV frames received (the autopilot's position estimate)
        self._resent_step = -1
        self._fwd_bufs = [self.c["NAV_FORWARD"].new_buffer() for _ in plant.sensors.fwd_depressions]
        self.heartbeat_counter = 0
        self.last_sync_step = -1
        self.ap_mode = 0
        self.ap_flags = 0
        self.rx_unknown = 0
        self.rx_bad = 0
        self.rx_frames = 0
        self.faults = 0
        self.resends = 0
        self.refused: dict[int, int] = {}      # frame id -> count, of ids not on the allow-list (first 64 ids)
        self.ap_failsafe = 0
        self._dw_armed = 0                   # the release board: arm frames in sequence so far
        self._dw_last_counter = -1
        self.drop_refused = 0                # fire frames refused (not armed in sequence, no failsafe)
        self.drop_fired = 0
        n_fins = len(plant.fins)
        if n_fins != 6:
            raise ValueError(f"the DBC carries six fins; this plant has {n_fins}")

    # ------------------------------------------------------------------ out
    def _put(self, name: str) -> None:
        self.codec[name].encode_into(self.val[name], self.buf[name])
        self.port.send(self._ids[name], self.buf[name])

    def publish(self) -> None:
        """Send the sensor frames of the present step, closed by PLANT_TIME."""
        p = self.plant
        f = p.frame
        v = self.val
        d = v["NAV_DEPTH"]
        d[0], d[1] = f.pressure, f.depth
        a = v["NAV_ALTITUDE"]
        b = self._inv
        inv = (0 if f.depth_valid else b[0]) | (0 if f.altitude_valid else b[1]) | (0 if f.attitude_valid else b[2]) \
            | (0 if f.rates_valid else b[3]) | (0 if f.velocity_valid else b[4]) | (0 if f.position_valid else b[5])
        for i, ok in enumerate(f.tank_valid[:2]):
            if not ok:
                inv |= b[6 + i]
        a[0], a[1], a[2] = (f.altitude if f.altitude_valid else -1.0), inv, p.leak
        x = v["NAV_ATTITUDE"]
        x[0], x[1], x[2] = f.roll, f.pitch, f.yaw
        x = v["NAV_RATES"]
        x[0], x[1], x[2] = f.p, f.q, f.r
        x = v["NAV_VELOCITY"]
        x[0], x[1], x[2] = f.u, f.v, f.w
        x = v["NAV_DVL"]
        x[0], x[1], x[2], x[3] = f.u_water, f.v_water, f.w_water, f.dvl_lock
        for name in FAST:
            self._put(name)
        if f.fix_new:
            # the fix's description first, then the fix (latitude and longitude about the origin)
            x = v["NAV_FIX_INFO"]
            x[0], x[1], x[2], x[3] = f.fix_source, min(f.fix_age_us * 1e-6, 65.5), min(f.fix_sigma, 655.0), f.fix_seq
            self._put("NAV_FIX_INFO")
            x = v["NAV_FIX"]
            x[0], x[1] = self.origin.to_latlon(f.fix_north, f.fix_east)
            self._put("NAV_FIX")
        k = p.step_index
        if k % self.slow_every == 0:
            x = v["NAV_POSITION"]
            x[0], x[1] = f.north, f.east
            x = v["NAV_BEAMS"]
            beams = f.beams
            for i in range(4):
                x[i] = beams[i] if beams[i] < 327.0 else -1.0
            x = v["NAV_FORWARD"]
            cod, fid = self.codec["NAV_FORWARD"], self._ids["NAV_FORWARD"]
            for i, dep in enumerate(p.sensors.fwd_depressions):     # one frame per beam of the fan,
                r = f.forward[i]                                    # each from its own buffer: the
                x[0], x[1], x[2] = i, (r if r < 327.0 else -1.0), dep  # batch holds them until flush
                cod.encode_into(x, self._fwd_bufs[i])
                self.port.send(fid, self._fwd_bufs[i])
            for i, name in enumerate(TANK_STATE):
                if i < len(p.tanks):
                    x = v[name]
                    x[0], x[1], x[2], x[3] = f.tank_p_air[i], f.tank_p_charge[i], f.tank_water[i], f.tank_flow[i]
            ang = p.plane_angle
            x = v["PLANE_FB_1"]
            x[0], x[1], x[2], x[3] = ang[0], ang[1], ang[2], ang[3]
            x = v["PLANE_FB_2"]
            x[0], x[1], x[2] = ang[4], ang[5], p.thrust
            x = v["POWER_STATE"]
            used = f.energy_used
            x[0], x[1] = used, f.power
            x[2] = max(0.0, 100.0 * (1.0 - used / p.battery_capacity))
            for name in SLOW:
                self._put(name)
        if k % max(1, round(1e6 / p.dt_us)) == 0:
            self._heartbeat(1)
        t = v["PLANT_TIME"]
        t[0], t[1] = k & 0xFFFF, p.t_us & 0xFFFFFFFF
        self._put("PLANT_TIME")
        self.port.flush()

    def _heartbeat(self, state: int) -> None:
        p = self.plant
        faults = self.faults
        for i, t in enumerate(p.tanks[:2]):
            if t.pump_stalled:
                faults |= 2 << i
            if t.mdot_relief:
                faults |= 8
        hb = self.val["PLANT_HEARTBEAT"]
        hb[0], hb[1], hb[2] = state, faults, self.heartbeat_counter & 0xFF
        self.heartbeat_counter += 1
        self._put("PLANT_HEARTBEAT")

    # ------------------------------------------------------------------ in
    def handle(self, frame_id: int, data: bytes | bytearray) -> int | None:
        """Apply one received frame; returns the step of an AP_SYNC, else None."""
        name = self._rx.get(frame_id)
        if name is None:
            if frame_id in self._own:
                self.impostor[frame_id] = self.impostor.get(frame_id, 0) + 1
                self.faults |= FAULT_BUS
                return None
            self.rx_unknown += 1
            r = self.refused
            if frame_id in r or len(r) < 64:
                r[frame_id] = r.get(frame_id, 0) + 1
            return None
        vals = self.val[name]
        cod = self.codec[name]
        if not cod.decode_into(data, vals):
            self.rx_bad += 1
            if cod.e2e and e2e_errors(self._e2e_rx) >= E2E_FAULT_AFTER:
                self.faults |= FAULT_BUS
            return None
        self.rx_frames += 1
        cmd = self.plant.commands
        if name == "ACT_PLANES_1":
            cmd.planes[0], cmd.planes[1], cmd.planes[2] = vals[0], vals[1], vals[2]
        elif name == "ACT_THRUST":
            cmd.thrust = vals[0]
        elif name == "ACT_PLANES_2":
            cmd.planes[3], cmd.planes[4], cmd.planes[5] = vals[0], vals[1], vals[2]
        elif name in TANK_CMD:
            i = TANK_CMD.index(name)
            if i < len(cmd.vbs):
                tc = cmd.vbs[i]
                tc.pump_level = min(max(vals[0], 0.0), 1.0)
                d = int(vals[1])
                tc.pump_dir = 1 if d > 0 else (-1 if d < 0 else 0)
                tc.ff_open = min(max(vals[2], 0.0), 1.0)
                bits = int(vals[3])
                tc.vent, tc.charge, tc.regen = bool(bits & 1), bool(bits & 2), bool(bits & 4)
        elif name == "AP_SYNC":
            step = int(vals[0])
            if step == self.last_sync_step and step != self._resent_step:
                # a second answer to a step already answered, and not because it was sent again:
                # another node answering PLANT_TIME (it takes the vehicle if it answers first)
                self.sync_duplicates += 1
                self.faults |= FAULT_BUS
                return None
            self.ap_mode, self.ap_flags = int(vals[1]), int(vals[2])
            return step
        elif name == "AP_EMERGENCY":
            self.ap_failsafe = int(vals[1])
            self._release_board(int(vals[0]), int(vals[2]))
        elif name == "AP_NAV":
            self.nav_rx += 1
        return None

    def nav_estimate(self) -> tuple[float, ...] | None:
        """The autopilot's last navigation solution (AP_NAV, AP_NAV_STATUS, AP_NAV_COV): north, east,
        sigma_h, the 1-sigma north and east and their correlation; None before the first (the records'
        truth beside it gives the navigation error)."""
        if not self.nav_rx:
            return None
        a, b, c = self.val["AP_NAV"], self.val["AP_NAV_STATUS"], self.val["AP_NAV_COV"]
        return a[0], a[1], b[0], c[0], c[1], c[2]

    def _release_board(self, code: int, counter: int) -> None:
        """The drop weight's release board: it lets go on 2 (fire) only after ARM_FRAMES frames of
        1 (arm) in sequence (each counter +1 on the last), with a failsafe latched. Anything else
        (0, a gap in the counters, fire before the arming) starts the arming again; a refused fire
        is counted. One forged frame released the weight, irreversibly, before."""
        in_seq = self._dw_last_counter >= 0 and ((counter - self._dw_last_counter) & 0xFF) == 1
        self._dw_last_counter = counter
        if code == 1:
            self._dw_armed = self._dw_armed + 1 if in_seq or self._dw_armed == 0 else 1
            return
        if code == 2:
            if in_seq and self._dw_armed >= ARM_FRAMES and self.ap_failsafe:
                if self.plant.release_drop_weight():
                    self.drop_fired += 1
                return                        # the arming stands while fire frames come in sequence
            if self.plant.drop_weight_released_us < 0:
                self.drop_refused += 1
        self._dw_armed = 0

    def wait_sync(self, step: int, resend_s: float = 0.5) -> bool:
        """Apply frames until AP_SYNC(step) arrives (True); raise AutopilotLost after the timeout;
        False once ``stopping`` is set while it waits.

        If nothing has arrived for ``resend_s`` the batch is sent again (an autopilot that joined
        late, or a lost frame); the autopilot answers a step it has flown again without flying it
        twice. Only silence on the bus counts: a plant that was itself paused reads what waited
        for it before it re-sends anything.
        """
        now = time.monotonic()
        limit = self.start_timeout_s if self.last_sync_step < 0 else self.sync_timeout_s
        deadline = now + limit
        resend = now + resend_s
        want = step & 0xFFFF                 # the wire's step is 16 bits (its sequence)
        recv = self.port.recv
        # the first read waits at once (what has arrived already is returned at once all the same):
        # a look without a wait right after publishing would find nothing (a system call a step).
        # Without a wait allowed, the look is the read
        look = limit <= 0.0
        while True:
            got = recv(0.0) if look else None
            look = True
            if got is None:
                if self.stopping:
                    return False
                now = time.monotonic()
                left = deadline - now
                if left <= 0.0:
                    lost = self.port.lost
                    if lost:
                        raise AutopilotLost(f"the bus was lost ({lost}): no AP_SYNC for step {step}")
                    raise AutopilotLost(f"no AP_SYNC for step {step} within {limit:.1f} s"
                                        + (" (the autopilot never answered)" if self.last_sync_step < 0 else ""))
                if now >= resend:
                    self.resend()
                    resend = now + resend_s
                got = recv(max(0.0, min(left, resend - now, 0.5)))
                if got is None:
                    continue
            resend = time.monotonic() + resend_s
            s = self.handle(*got)
            if s is not None and s == want:
                self.last_sync_step = want
                return True

    def resend(self) -> None:
        """Publish the present step again (lockstep, after silence): its AP_SYNC may then come twice,
        which is not a second node answering."""
        self.resends += 1
        self._resent_step = self.plant.step_index & 0xFFFF
        self.publish()

    def poll(self) -> None:
        """Apply every frame already waiting (real time)."""
        while True:
            got = self.port.recv(0.0)
            if got is None:
                return
            self.handle(*got)

    # ------------------------------------------------------------------ loops
    def step_lockstep(self) -> bool:
        """One lockstep exchange: publish step k, wait for AP_SYNC(k), step to k+1. False (and no
        step) when ``stopping`` was set while it waited."""
        self.publish()
        if not self.wait_sync(self.plant.step_index):
            return False
        self.plant.step()
        return True

    def run_lockstep(self, steps: int, on_step: Callable[[PlantNode], object] | None = None) -> None:
        for _ in range(steps):
            if not self.step_lockstep():
                break
            if on_step is not None:
                on_step(self)
        self.publish()

    def run_realtime(self, steps: int, on_step: Callable[[PlantNode], object] | None = None,
                     clock: Callable[[], int] = time.monotonic_ns, stop: Callable[[], bool] | None = None) -> dict:
        """Step on the wall clock (until ``stop()`` says so); returns lateness statistics of the
        step starts (us)."""
        dt_ns = self.plant.dt_us * 1000
        t0 = clock()
        late = []
        for k in range(steps):
            if stop is not None and stop():
                break
            target = t0 + k * dt_ns
            now = clock()
            if target > now:
                time.sleep((target - now) / 1e9)
            late.append((clock() - target) / 1000.0)
            self.poll()
            self.publish()
            self.plant.step()
            if on_step is not None:
                on_step(self)
        late.sort()
        return {"steps": len(late), "late_us_median": late[len(late) // 2] if late else 0.0,
                "late_us_p99": late[int(0.99 * (len(late) - 1))] if late else 0.0}

    def stop(self) -> None:
        """Tell the bus the plant has stopped (heartbeat state 3)."""
        self._heartbeat(3)
        self.port.flush()
