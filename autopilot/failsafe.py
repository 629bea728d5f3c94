"""Failsafes: scheduled checks that latch once, record why, and ask for a safe mode (ArduSub's manner).

Each check runs in the ``failsafe`` task on integer microseconds (``now - since >= timeout``, wrap
free in 64-bit Python ints). When its condition has held for its time, the failsafe latches: its bit
is set in ``ap.failsafe`` (on the bus in AP_HEARTBEAT and AP_EMERGENCY, on MAVLink as
MAV_STATE_CRITICAL and a STATUSTEXT), the event is recorded with its reason, and its action runs once:

* ``surface``: the emergency surface: bow planes full up and pitch up, thrust as configured
  (``surface.speed``), both VBS emptied by the best path the pressures allow (the water side of
  Table 5.1 chooses free flow where the tank's air is 275 kPa above the sea, else the pump; the air
  side charges from the charge tank to keep free emptying possible), and, where the vehicle carries a
  drop weight and ``failsafe.drop_weight.enabled``, its release when the ascent stalls (the last resort);
* ``hold_depth``: hold the present depth;
* ``planes_only`` (VBS faults): the VBS holds the water it has (valves shut, pumps off) and the
  planes fly on; the fault is reported. A vehicle holding its depth on the planes is not surfaced
  for a VBS it does not need; the depth-loss failsafe surfaces it if the planes cannot hold;
* ``vbs_neutral`` (the VBS runaway): the VBS's law stops and both tanks go to the neutral ballast
  (the last estimate from level, unsaturated flight; the reference if there was none), then hold
  there; the planes fly on. Holding the water a runaway left (planes_only) keeps the vehicle going
  the way the runaway drove it;
* ``surface_fix`` (the navigation's uncertainty): surface (not an emergency: the VBS keeps its
  water), wait at the surface for fixes (GPS) to bring the uncertainty below ``fix_sigma_m``,
  then resume the mission at the item it left (``resume``) or end it there; no good fix within
  ``fix_timeout_s`` ends it there too. A good fix un-latches the failsafe (recovered: its event
  stays in the record), so a mission can surface for a fix as often as it needs;
* ``warn``: record and tell the ground station only.

A latched failsafe stays latched (and its action is not repeated) until the vehicle is disarmed,
but for the navigation failsafe's recovery above.
"""

from __future__ import annotations

import math
import time
from collections import deque
from typing import TYPE_CHECKING

from autopilot import modes as M
from autopilot.guidance import ALTITUDE
from configs.wire import FAULT_BUS, e2e_errors

if TYPE_CHECKING:
    from autopilot.interfaces import FailsafeHost

# bit numbers: AP_EMERGENCY.failsafe carries the latched set (32 bits), AP_HEARTBEAT.failsafe the first
PLANT, SENSOR, ALTIMETER, GCS, MAX_DEPTH, MIN_ALTITUDE, LEAK, LOW_ENERGY, VBS_NO_FLOW, VBS_PRESSURE, \
    VBS_CHARGE, OVERRUN, DEPTH_LOSS, VBS_PUMP, BUS, NAV, VBS_RUNAWAY = (1 << i for i in range(17))
NAMES = {PLANT: "plant", SENSOR: "sensor", ALTIMETER: "altimeter", GCS: "gcs", MAX_DEPTH: "max_depth",
         MIN_ALTITUDE: "min_altitude", LEAK: "leak", LOW_ENERGY: "low_energy", VBS_NO_FLOW: "vbs_no_flow",
         VBS_PRESSURE: "vbs_pressure", VBS_CHARGE: "vbs_charge", OVERRUN: "overrun", DEPTH_LOSS: "depth_loss",
         VBS_PUMP: "vbs_pump", BUS: "bus", NAV: "nav", VBS_RUNAWAY: "vbs_runaway"}
ACTIONS = ("warn", "hold_depth", "surface", "planes_only", "surface_fix", "vbs_neutral")

# the tasks that fly the vehicle: their overruns count towards the overrun failsafe (the failsafe
# task itself is not among them: it is what would act on them)
CONTROL_TASKS = ("nav", "mode", "attitude", "thrust", "vbs", "output")
# NAV_ALTITUDE validity bits (plant_sim/node.py)


OVERRUN_MARKS = 1024           # overrun times kept (the window's count is of these)


def first_failsafe(latched: int) -> int:
    """AP_HEARTBEAT's failsafe field: the lowest latched bit's number + 1 (0 none)."""
    return (latched & -latched).bit_length()


class Failsafes:
    def __init__(self, ap: FailsafeHost, cfg: dict) -> None:
        self.ap = ap
        self.latched = 0
        self.events: deque = deque(maxlen=64)    # (time_us, name, reason, action, wall_ns)
        self._since: dict[int, int] = {}          # bit -> time its condition began (us)
        self.drop_weight = False
        self.stalls = 0                             # lockstep plant silences that ended (see clear)
        self._surf_best = 0.0
        self._surf_best_us = 0
        self._overrun_marks: deque[int] = deque(maxlen=OVERRUN_MARKS)
        self._overruns_seen = 0
        self.alt_rate = 0.0                         # filtered d(altitude)/dt, m/s (negative: closing)
        self._alt_prev = -1.0
        self._alt_prev_us = -1
        self.pump_bad_us = [0, 0]                   # per tank: time a commanded pump moved no water
        self._pump_prev_us = -1
        self.fixing = False                         # surface_fix under way (navigation failsafe)
        self._fix_t0 = -1                           # when it reached the surface (us), -1 not yet
        self.nav_recoveries = 0                     # navigation failsafes ended by a good fix
        self.configure(cfg)

    def configure(self, cfg: dict) -> None:
        f = cfg["failsafe"]
        us = 1_000_000
        self.plant_us = int(f["plant_timeout_s"] * us)
        self.sensor_us = int(f["sensor_timeout_s"] * us)
        self.alt_us = int(f["altimeter_timeout_s"] * us)
        self.gcs_ns = int(f["gcs_timeout_s"] * 1e9)
        self.max_depth = f["max_depth_m"]
        self.min_alt = f["min_altitude_m"]
        self.min_alt_lead_us = int(f["min_altitude_lead_s"] * us)
        self.pitch_lag_s = cfg["terrain"]["pitch_lag_s"]
        self.pitch_rate = cfg["terrain"]["pitch_rate_deg_s"] * math.pi / 180.0
        self.alt_rate_tau_us = int(f["altitude_rate_tau_s"] * us)
        self.low_energy = f["low_energy_pct"]
        self.no_flow_us = int(f["vbs_no_flow_s"] * us)
        self.min_flow = f["vbs_min_flow_l_min"] / 60_000.0
        self.p_min = f["tank_pressure_min_kpa"] * 1e3
        self.p_max = f["tank_pressure_max_kpa"] * 1e3
        self.charge_min = f["charge_min_kpa"] * 1e3
        self.charge_us = int(f["charge_exhausted_s"] * us)
        self.pump_degraded_us = int(f["vbs_pump_degraded_s"] * us)
        dl = f["depth_loss"]
        self.loss_err = dl["error_m"]
        self.loss_us = int(dl["time_s"] * us)
        self.loss_rising = dl["rising"]
        ru = f["vbs_runaway"]
        self.run_kg = ru["kg"]
        self.run_err = ru["error_m"]
        self.run_us = int(ru["time_s"] * us)
        self.fin_limit = cfg["fins"]["limit_deg"] * 3.141592653589793 / 180.0
        self.overrun_n = f["overruns"]
        self.overrun_window_us = int(f["overrun_window_s"] * us)
        self.debounce_us = int(f["debounce_s"] * us)
        self.actions = {PLANT: f["plant_action"], SENSOR: f["sensor_action"], ALTIMETER: f["altimeter_action"],
                        GCS: f["gcs_action"], MAX_DEPTH: "surface", MIN_ALTITUDE: "surface",
                        LEAK: f["leak_action"], LOW_ENERGY: f["low_energy_action"], VBS_NO_FLOW: f["vbs_action"],
                        VBS_PRESSURE: f["vbs_action"], VBS_CHARGE: f["vbs_action"], OVERRUN: f["overrun_action"],
                        DEPTH_LOSS: dl["action"], VBS_PUMP: f["vbs_action"], BUS: f["bus_action"],
                        NAV: f["nav"]["action"], VBS_RUNAWAY: ru["action"]}
        nv = f["nav"]
        self.nav_sigma = nv["sigma_max_m"]
        self.nav_resume = nv["resume"]
        self.fix_sigma = nv["fix_sigma_m"]
        self.fix_timeout_us = int(nv["fix_timeout_s"] * us)
        self.bus_e2e = f["bus_e2e_errors"]
        dw = f["drop_weight"]
        self.dw_enabled = dw["enabled"]
        self.dw_us = int(dw["no_ascent_s"] * us)
        self.dw_ascent = dw["min_ascent_m"]
        self.air_needs_charge = cfg["vbs"]["air_mode"] in ("assist", "regen")

    # ------------------------------------------------------------------ helpers
    def _held(self, bit: int, cond: bool, now: int, need_us: int) -> bool:
        """True once ``cond`` has held for ``need_us`` and ``bit`` is not latched yet (the caller
        then triggers it; the reason's text is only built then: nothing is made per tick)."""
        if not cond:
            if bit in self._since:
                del self._since[bit]
            return False
        if self.latched & bit:
            return False
        t0 = self._since.setdefault(bit, now)
        return now - t0 >= need_us

    def trigger(self, bit: int, reason: str, now_us: int | None = None, act: bool = True) -> bool:
        """Latch ``bit`` and act; False if it was latched already. ``act=False`` latches and
        records only (lockstep's plant silence, see ``act`` and ``clear``)."""
        if self.latched & bit:
            return False
        ap = self.ap
        now = ap.now_us if now_us is None else now_us
        self.latched |= bit
        ap.failsafe = self.latched
        action = self.actions[bit]
        self.events.append((now, NAMES[bit], reason, action, time.monotonic_ns()))
        ap.note(f"FAILSAFE {NAMES[bit]}: {reason} -> {action}")
        if act:
            self.act(bit)
        return True

    def clear(self, bit: int, reason: str) -> None:
        """Un-latch a failsafe whose action was not taken (the lockstep plant came back: simulated
        time had not moved, so nothing happened to the vehicle meanwhile)."""
        if self.latched & bit:
            self.latched &= ~bit
            self.ap.failsafe = self.latched
            name = NAMES[bit]
            for e in reversed(self.events):           # a stall, not an event of the run: the note stays
                if e[1] == name:
                    self.events.remove(e)
                    break
            self.stalls += 1
            self.ap.note(f"failsafe {name} cleared: {reason}")

    def act(self, bit: int) -> None:
        """Take the action of ``bit``."""
        ap = self.ap
        action = self.actions[bit]
        if action == "surface":
            self.emergency_surface(f"failsafe {NAMES[bit]}")
        elif action == "hold_depth" and ap.mode.number not in (M.SURFACE, M.IDLE):
            ap.hold_depth(max(ap.sensors.depth, ap.cfg["limits"]["min_depth_m"]), reason=f"failsafe {NAMES[bit]}")
        elif action == "surface_fix":
            self.fixing = True
            self._fix_t0 = -1
            if ap.mode is not ap.surface_mode:
                ap.set_mode(M.SURFACE, f"failsafe {NAMES[bit]}: surfacing for a fix")
        elif action == "vbs_neutral":
            if not ap.vbs.neutral:
                ap.vbs.neutral = True
                ap.note(f"VBS to its neutral ballast, {ap.vbs.trim_est:+.1f} kg a tank (failsafe {NAMES[bit]}):"
                        " the planes fly on")
        elif action == "planes_only":
            if not ap.vbs.hold:
                ap.vbs.hold = True
                ap.note(f"VBS holds its water (failsafe {NAMES[bit]}): the planes fly on")

    def recover(self, bit: int, reason: str) -> None:
        """Un-latch ``bit`` because its cause is gone (the navigation failsafe after a good fix); its
        event stays in the record."""
        if self.latched & bit:
            self.latched &= ~bit
            self.ap.failsafe = self.latched
            self.ap.note(f"failsafe {NAMES[bit]} recovered: {reason}")

    def emergency_surface(self, reason: str) -> None:
        ap = self.ap
        ap.vbs.blow = True
        ap.surface_mode.emergency = True
        if ap.mode is not ap.surface_mode:
            if not ap.set_mode(M.SURFACE, reason):
                # the harder fallback: surface mode refused (it never is today) - planes and VBS anyway
                ap.note("surface mode refused: planes up, VBS blowing, drop weight")
                self.drop_weight = self.dw_enabled
        self._surf_best = ap.sensors.depth
        self._surf_best_us = ap.now_us

    def reset(self) -> None:
        """Disarming clears the latches (the vehicle is recovered or the operator takes over)."""
        self.latched = 0
        self.ap.failsafe = 0
        self._since.clear()
        self.ap.vbs.blow = False
        self.ap.vbs.hold = False
        self.ap.vbs.neutral = False
        self.ap.surface_mode.emergency = False
        self.pump_bad_us[0] = self.pump_bad_us[1] = 0
        self.fixing = False

    # ------------------------------------------------------------------ the task
    def check(self, now: int) -> None:
        ap = self.ap
        s = ap.sensors
        lost = s.t_rx < 0 or now - s.t_rx >= self.plant_us
        ap.faults = (ap.faults | 1) if lost else (ap.faults & ~1)
        if s.t_rx >= 0 or now >= self.plant_us:
            if self._held(PLANT, lost, now, 0):
                gone = ap.port.lost
                self.trigger(PLANT, f"the bus was lost ({gone})" if gone else
                             f"no frame from the plant for {self.plant_us / 1e6:g} s", now)
        if not self.latched & BUS:
            # the bus's integrity (configs/wire/e2e.py): a CAN bus has no sender authentication, so
            # another node sending the autopilot's ids, the plant seeing the same of its own or a
            # second AP_SYNC for a step, or protected frames failing their checks, is what shows
            # a rogue node (or a broken one) on it
            if s.impostor_frames:
                self.trigger(BUS, "frames of the autopilot's own ids from another node", now)
            elif s.plant_faults & FAULT_BUS:
                self.trigger(BUS, "the plant reports a bus integrity fault", now)
            elif e2e_errors(ap.io.e2e_rx) >= self.bus_e2e:
                self.trigger(BUS, "protected frames failed their CRC or counter checks", now)
        if s.plant_said_stopped and not ap.end_with_plant and not self.latched & PLANT:
            # a node said the plant stopped (PLANT_HEARTBEAT state 3): its sensors are a lost
            # source, whoever sent it; only the SIL harness may make that the end of a run
            self.trigger(PLANT, "the plant node said it stopped (PLANT_HEARTBEAT state 3)", now)
        if not lost:
            stale = (s.t_depth < 0 or now - s.t_depth >= self.sensor_us or
                     s.t_attitude < 0 or now - s.t_attitude >= self.sensor_us)
            bad = not (s.depth_ok and s.attitude_ok and s.velocity_ok) if s.t_altitude >= 0 else False
            if self._held(SENSOR, stale or bad, now, self.sensor_us if bad and not stale else 0):
                self.trigger(SENSOR, "depth, attitude or velocity sensor silent or invalid", now)
            wp = ap.waypoints.active
            if wp is None and ap.mode.number == M.MISSION and ap.waypoints.items:
                wp = ap.waypoints.items[-1]                 # loitering round the last item
            uses_alt = ap.mode.number == M.ALTITUDE_HOLD or (
                ap.mode.number == M.MISSION and wp is not None and wp.kind == ALTITUDE)
            # the DVL's beams stand in for a lost altimeter where terrain guidance uses them
            alt_ok = s.altitude_valid or (uses_alt and ap.mode.on_dvl)
            if self._held(ALTIMETER, uses_alt and not alt_ok, now, self.alt_us):
                self.trigger(ALTIMETER, f"altimeter invalid for {self.alt_us / 1e6:g} s while keeping altitude", now)
            if self._held(MAX_DEPTH, s.depth > self.max_depth, now, self.debounce_us):
                self.trigger(MAX_DEPTH, f"depth {s.depth:.1f} m beyond {self.max_depth:g} m", now)
            # keeping altitude, or a depth the terrain guard holds off the seabed: the mode climbs
            # first, the failsafe is the last line at the bare threshold
            keeping = uses_alt or ap.mode.guarding
            # surfacing already, the pitch loop has nothing more to give: the configured lead only
            # (with the climb's, a heavy vehicle sinking at 0.55 m/s tripped again from 21 m)
            climbing = ap.mode.number != M.SURFACE
            if self._held(MIN_ALTITUDE, self._too_close(look_ahead=not keeping, climb_lead=climbing), now,
                          self.debounce_us):
                if s.altitude < self.min_alt:
                    why = f"altitude {s.altitude:.1f} m below {self.min_alt:g} m"
                else:
                    why = (f"altitude {s.altitude:.1f} m closing at {-self.alt_rate:.2f} m/s: below "
                           f"{self.min_alt:g} m within {self.min_alt_lead_us / 1e6:g} s")
                self.trigger(MIN_ALTITUDE, why, now)
            if self._held(LEAK, s.leak != 0, now, 0):
                self.trigger(LEAK, "leak sensor wet", now)
            if self._held(LOW_ENERGY, 0.0 <= s.battery < self.low_energy, now, self.debounce_us):
                self.trigger(LOW_ENERGY, f"battery {s.battery:.1f} % below {self.low_energy:g} %", now)
            self._vbs(now)
            self._runaway(now)
            self._depth_loss(now)
        self._nav(now)
        link = ap.link
        if link is not None and link.gcs_last_ns > 0:
            silent = link.wall_ns() - link.gcs_last_ns >= self.gcs_ns   # the clock that stamped the heartbeat
            if self._held(GCS, silent, now, 0):
                self.trigger(GCS, f"no ground-station heartbeat for {self.gcs_ns / 1e9:g} s", now)
        self._overruns(now)
        self._escalate(now)

    def _too_close(self, look_ahead: bool = True, climb_lead: bool = True) -> bool:
        """Below the minimum altitude now, or (``look_ahead``) within ``min_altitude_lead_s`` at the rate
        the seabed is closing (the vehicle's descent and the slope ahead together, from the altimeter
        itself): a vehicle whose planes slew at 1 deg/s needs seconds to stop a descent, so a bare
        threshold trips too late to keep it off the bottom. The caller looks ahead only when the
        autopilot is not keeping altitude: when it is, its floor (``altitude.floor_m``) climbs first and
        the failsafe is the last line at the bare threshold (a look-ahead would surface a vehicle the
        floor was already turning away from a cliff). The rate is a first-order filter over successive
        altimeter pings, kept in every mode; an invalid ping resets it."""
        s = self.ap.sensors
        if not s.altitude_valid:
            self._alt_prev_us = -1
            self.alt_rate = 0.0
            return False
        t = s.t_altitude
        if t != self._alt_prev_us:
            if self._alt_prev_us >= 0 and t > self._alt_prev_us:
                dt = t - self._alt_prev_us
                raw = (s.altitude - self._alt_prev) * 1e6 / dt
                self.alt_rate += (raw - self.alt_rate) * dt / (self.alt_rate_tau_us + dt)
            self._alt_prev = s.altitude
            self._alt_prev_us = t
        closing = self.alt_rate if look_ahead and self.alt_rate < 0.0 else 0.0
        lead = self.min_alt_lead_us * 1e-6
        if closing < 0.0 and climb_lead and lead > 0.0 and s.u > 0.3:     # (a lead of 0: the threshold only)
            # at least the time the vehicle takes to pitch to the climb that stops the closing (the
            # pitch loop's lag and rate, terrain.pitch_lag_s and pitch_rate_deg_s: 15 deg of rise at
            # 1.5 m/s needs 18.5 s; a mission ending there tripped with 12 s and still touched).
            # Below 0.3 m/s the planes have no climb to give: the configured lead
            x = -closing / s.u
            t_climb = self.pitch_lag_s + math.asin(x if x < 1.0 else 1.0) / self.pitch_rate
            if t_climb > lead:
                lead = t_climb
        return s.altitude + closing * lead < self.min_alt

    def _vbs(self, now: int) -> None:
        ap = self.ap
        s = ap.sensors
        if s.t_tanks < 0:
            return
        no_flow = p_bad = charge_out = False
        # a degraded pump: the time it was commanded (level >= 0.2) and moved no water adds up across
        # the intervals in which free flow did the work instead; only a pumping interval with flow
        # clears it. The continuous no-flow check below misses a pump that is used in short bursts
        dt = now - self._pump_prev_us if self._pump_prev_us >= 0 else 0
        self._pump_prev_us = now
        for i, tank in enumerate(ap.vbs.tanks):
            if tank.pump_dir != 0 and tank.pump_level >= 0.2:
                if abs(s.tank_flow[i]) < self.min_flow:
                    no_flow = True
                    self.pump_bad_us[i] += dt
                else:
                    self.pump_bad_us[i] = 0
            p = s.tank_p_air[i]
            if not self.p_min <= p <= self.p_max:
                p_bad = True
            if self.air_needs_charge and s.tank_p_charge[i] < self.charge_min:
                charge_out = True
        worst = self.pump_bad_us[0] if self.pump_bad_us[0] >= self.pump_bad_us[1] else self.pump_bad_us[1]
        if worst >= self.pump_degraded_us and not self.latched & VBS_PUMP:
            i = 0 if self.pump_bad_us[0] >= self.pump_bad_us[1] else 1
            self.trigger(VBS_PUMP, f"{('fore', 'aft')[i]} VBS pump degraded: commanded for {worst / 1e6:.0f} s"
                                   " and moved no water", now)
        if self._held(VBS_NO_FLOW, no_flow, now, self.no_flow_us):
            self.trigger(VBS_NO_FLOW, "a VBS pump runs and no water flows", now)
        if self._held(VBS_PRESSURE, p_bad, now, self.debounce_us):
            self.trigger(VBS_PRESSURE, f"VBS tank air pressure outside [{self.p_min / 1e3:g}, "
                                       f"{self.p_max / 1e3:g}] kPa", now)
        if self._held(VBS_CHARGE, charge_out, now, self.charge_us):
            self.trigger(VBS_CHARGE, f"charge air exhausted: below {self.charge_min / 1e3:g} kPa", now)

    def _runaway(self, now: int) -> None:
        """The VBS runaway (issue 36): the tanks beyond ``vbs_runaway.kg`` a tank from the neutral
        ballast (``vbs.trim_est``, 0 where none was estimated), the way that drives the vehicle from
        its depth set point, with the vehicle beyond ``vbs_runaway.error_m`` from it and moving
        away, for ``vbs_runaway.time_s``: light and rising too shallow (at 0.4 m/s the thesis'
        coupled law emptied both tanks and took the vehicle to the surface), heavy and sinking too
        deep. Whatever the cause, the law's or the hardware's (a pump or valve moving water against
        its command): the tanks are where no command should have left them."""
        ap = self.ap
        v = ap.vbs
        t = ap.targets
        if v.strategy == "off" or v.blow or v.neutral or not ap.armed \
                or ap.mode.number not in (M.DEPTH_HOLD, M.ALTITUDE_HOLD, M.MISSION) or ap.sensors.t_tanks < 0:
            self._held(VBS_RUNAWAY, False, now, 0)
            return
        s = ap.sensors
        m = 0.5 * (v.tanks[0].mass_of(s.tank_water[0]) + v.tanks[1].mass_of(s.tank_water[1])) - v.trim_est
        err = t.depth - s.depth                     # > 0: too shallow
        why = ""
        if m < -self.run_kg and err > self.run_err and s.z_rate < -0.02:
            why = f"{-m:.1f} kg a tank light and the vehicle {err:.1f} m too shallow, rising"
        elif m > self.run_kg and err < -self.run_err and s.z_rate > 0.02:
            why = f"{m:.1f} kg a tank heavy and the vehicle {-err:.1f} m too deep, sinking"
        if self._held(VBS_RUNAWAY, bool(why), now, self.run_us):
            self.trigger(VBS_RUNAWAY, f"{why} ({s.z_rate:+.2f} m/s down) for {self.run_us / 1e6:g} s", now)

    def _depth_loss(self, now: int) -> None:
        """Depth lost (issue 36): beyond ``depth_loss.error_m`` from the mode's depth set point with
        an actuator at its limit toward it, for ``depth_loss.time_s``, whatever the planes' sign:

        - too deep and not rising with the bow planes full up (a mass gain the planes cannot carry,
          a stuck plane), or too deep and *sinking* with the stern planes or the pitch at their
          limit nose up (a slow heavy vehicle: at 0.8 m/s all four stern fins at -20 deg, +12 deg
          of pitch, the bow planes at 0 and the vehicle sinking from 180 to 218 m);
        - with ``depth_loss.rising`` (off by default): too shallow and *rising* with the bow planes
          full down, or the stern planes or the pitch at their limit nose down (a light vehicle
          whose tanks are empty). Off because the thesis' own coupled run over the 15 deg incline
          (s6.3.2_vbs) rises 7-12 m over its crests with the planes full down for 15 s: on, it
          surfaced that run (docs/failsafes.md).

        A large depth change counts too (its set point is the mode's): its planes fly a pitch, not a
        depth. A vehicle moving toward its set point, however slowly, is not lost (a cliff's climb:
        the altitude floor and failsafe watch that)."""
        ap = self.ap
        t = ap.targets
        if not (t.planes_enabled and ap.armed) or ap.mode.number not in (M.DEPTH_HOLD, M.ALTITUDE_HOLD, M.MISSION):
            self._held(DEPTH_LOSS, False, now, 0)
            return
        s = ap.sensors
        err = t.depth - s.depth                     # > 0: too shallow, the planes push down (negative)
        ctl = ap.ctl
        lim = self.fin_limit * 0.98
        af, ap_ = ctl.alpha_f, ctl.alpha_pitch      # the pitch share: negative pitches up (stern down)
        u = s.u if s.u > 0.1 else 0.1
        pmax = 0.95 * ap.authority.max_pitch(u)
        why = ""
        if err < -self.loss_err:
            if af >= lim and s.z_rate > -0.02:
                why = "the bow planes full up and the vehicle not rising"
            elif s.z_rate > 0.02 and (ap_ <= -lim or s.pitch >= pmax):
                why = "the stern planes or the pitch at their limit nose up and the vehicle sinking"
        elif self.loss_rising and err > self.loss_err and s.z_rate < -0.02 and (af <= -lim or ap_ >= lim
                                                                                or s.pitch <= -pmax):
            why = "the planes or the pitch at their limit nose down and the vehicle rising"
        if self._held(DEPTH_LOSS, bool(why), now, self.loss_us):
            side = "deep" if err < 0.0 else "shallow"
            self.trigger(DEPTH_LOSS, f"{abs(err):.1f} m too {side}, {why} ({s.z_rate:+.2f} m/s down) for"
                                     f" {self.loss_us / 1e6:g} s", now)

    def _nav(self, now: int) -> None:
        """The navigation's horizontal uncertainty beyond ``nav.sigma_max_m`` in a mission (the modes
        that steer by the estimate); then, for surface_fix, the wait at the surface for the fix."""
        ap = self.ap
        nav = ap.nav
        if self.fixing:
            self._surface_fix(now)
            return
        cond = self.nav_sigma > 0.0 and ap.mode.number == M.MISSION and nav.sigma_h > self.nav_sigma
        if self._held(NAV, cond, now, self.debounce_us):
            self.trigger(NAV, f"navigation uncertainty {nav.sigma_h:.1f} m beyond {self.nav_sigma:g} m", now)

    def _surface_fix(self, now: int) -> None:
        ap = self.ap
        sm = ap.surface_mode
        if ap.mode is not sm:                    # the operator (or another failsafe) took over
            self.fixing = False
            return
        if not sm.surfaced:
            return
        nav = ap.nav
        if self._fix_t0 < 0:
            self._fix_t0 = now
            ap.note(f"at the surface for a fix: sigma {nav.sigma_h:.1f} m")
        if nav.last_fix_us >= self._fix_t0 and nav.sigma_h < self.fix_sigma:
            self.fixing = False
            self.nav_recoveries += 1
            self.recover(NAV, f"sigma {nav.sigma_h:.1f} m after {nav.fixes_taken} fixes, "
                              f"{(now - self._fix_t0) / 1e6:.0f} s at the surface")
            if self.nav_resume and not ap.waypoints.done:
                ap.set_mode(M.MISSION, "position fixed: mission resumed")
            else:
                ap.note("position fixed: the mission ends at the surface")
        elif now - self._fix_t0 >= self.fix_timeout_us:
            self.fixing = False
            ap.note(f"no good fix in {self.fix_timeout_us / 1e6:g} s at the surface: the mission ends there")

    def _overruns(self, now: int) -> None:
        sched = self.ap.scheduler
        n = 0
        for t in sched.tasks:
            if t.name in CONTROL_TASKS:
                n += t.overruns
        marks = self._overrun_marks
        for _ in range(min(n - self._overruns_seen, OVERRUN_MARKS)):
            marks.append(now)
        self._overruns_seen = n
        while marks and now - marks[0] > self.overrun_window_us:
            marks.popleft()
        if len(marks) >= self.overrun_n:
            self.trigger(OVERRUN, f"{len(marks)} control-task overruns within {self.overrun_window_us / 1e6:g} s",
                         now)

    def _escalate(self, now: int) -> None:
        """The last resort: surfacing but not rising - release the drop weight (if configured)."""
        ap = self.ap
        if not (self.dw_enabled and ap.surface_mode.emergency) or self.drop_weight:
            return
        d = ap.sensors.depth
        if d < self._surf_best - self.dw_ascent:
            self._surf_best = d
            self._surf_best_us = now
        elif now - self._surf_best_us >= self.dw_us and d > ap.surface_mode.done_depth:
            self.drop_weight = True
            ap.note(f"drop weight released: rose less than {self.dw_ascent:g} m in {self.dw_us / 1e6:g} s")

    def status(self) -> list[dict]:
        return [{"t_s": t * 1e-6, "name": n, "reason": r, "action": a} for t, n, r, a, _ in self.events]
