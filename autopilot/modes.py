"""Thin modes over shared controllers (ArduSub's manner): a mode turns its set points into
controller targets; the controllers are shared. Modes are built once; a change checks the new
mode can be entered, exits the old one, enters the new one and records the reason.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

from autopilot.guidance import ALTITUDE, MissionItem

if TYPE_CHECKING:
    from autopilot.interfaces import ModeHost

DEG = math.pi / 180.0

IDLE, DEPTH_HOLD, ALTITUDE_HOLD, MISSION, SURFACE, MANUAL = range(6)
SURFACE_FIX_DEPTH_M = 1.0      # shallower than this a mission's launch is at the surface (a GPS antenna up)
NAMES = {IDLE: "idle", DEPTH_HOLD: "depth", ALTITUDE_HOLD: "altitude", MISSION: "mission", SURFACE: "surface",
         MANUAL: "manual"}
BY_NAME = {v: k for k, v in NAMES.items()}


class Mode:
    number = IDLE
    on_dvl = False     # the altitude modes: flying on the DVL beams' fit (the altimeter lost)
    guarding = False   # the depth modes: the terrain guard holds the set point off the seabed (guard)

    def __init__(self, ap: ModeHost) -> None:
        self.ap = ap

    @property
    def name(self) -> str:
        return NAMES[self.number]

    def configure(self, cfg: dict) -> None:
        """(Re)read this mode's numbers from the config (at start and on a parameter change)."""

    def can_enter(self) -> str | None:
        """None if the mode can be entered now, else the reason it cannot."""
        return None

    def enter(self, now_us: int) -> None:
        pass

    def exit(self) -> None:
        pass

    def run(self, now_us: int, dt: float) -> None:
        t = self.ap.targets
        t.clear_hints()
        t.brake = True
        t.planes_enabled = True
        t.thrust_off = True
        t.use_depth = False
        t.use_fore_fixed = True
        t.fore_fixed = 0.0
        t.pitch = 0.0
        t.use_heading = False


class ManualMode(Mode):
    """Speed, pitch and heading set points; bow planes held at a fixed angle (Figs. 3.4, 3.14, 3.15)."""

    number = MANUAL

    def __init__(self, ap: ModeHost) -> None:
        super().__init__(ap)
        self.speed = 0.0
        self.pitch = 0.0
        self.heading = 0.0
        self.fore = 0.0
        self.hold_heading = True

    def run(self, now_us: int, dt: float) -> None:
        t = self.ap.targets
        t.clear_hints()
        t.brake = True
        t.planes_enabled = True
        t.thrust_off = False
        t.speed = self.speed
        t.use_depth = False
        t.use_fore_fixed = True
        t.fore_fixed = self.fore
        t.pitch = self.pitch
        t.use_heading = self.hold_heading
        t.heading = self.heading


class DepthHoldMode(Mode):
    """Depth on the bow planes, level pitch and heading on the stern planes (Sections 3.2-3.4).

    Beyond the large-depth-change threshold the bow planes go neutral and the vehicle is
    pointed at the depth with +-45 deg of pitch (Section 3.4).
    """

    number = DEPTH_HOLD

    def __init__(self, ap: ModeHost) -> None:
        super().__init__(ap)
        self.configure(ap.cfg)
        self.depth = 0.0
        self.heading = 0.0
        self.speed = ap.cfg["cruise_speed"]
        self.pitch = 0.0
        self.use_planes = True
        self.large_change = False
        self.speeding_up = 0           # speed_assist: +1 too shallow, -1 too deep, the planes short at this speed
        self._stuck_s = 0.0
        self.guarding = False          # the terrain guard holds the depth set point shallower (guard)
        self.guard_pitch = 0.0         # ... and pitches the vehicle up for it (rad)

    def configure(self, cfg: dict) -> None:
        da = cfg["speed_assist"]
        self.assist_on = da["enabled"]
        self.descend_speed = da["descend_speed_mps"]
        self.assist_err = da["error_m"]
        self.assist_after = da["after_s"]
        self.climb_speed = da["climb_speed_mps"]
        self.climb_planes = da["climb_planes"]
        self.climb_after = da["climb_after_s"]
        self.release_planes = da["release_planes"]
        ca = cfg["vbs"]["carry"]
        self.carry_tau = ca["tau_s"]
        self.carry_rate = ca["max_rate_mps"]
        self.carry_lead = ca["lead_s"]
        self.seen_min = ca["preview_min_m"]
        self.carrot_lead = cfg["terrain"]["descent_lead"]
        self.brake_share = ca["brake_share"]
        self.lift_err = cfg["vbs"]["trim"]["lift_error_m"]
        c = cfg["large_depth_change"]
        self.threshold = c["threshold_m"]
        self.hysteresis = c["hysteresis_m"]
        self.dive_pitch = c["pitch_deg"] * DEG
        self.gate_err = cfg["vbs"]["manoeuvre_gate"]["depth_error_m"]
        self.gate_rate = cfg["vbs"]["manoeuvre_gate"]["closing_rate_mps"]
        lim = cfg["limits"]
        self.max_depth = lim["max_depth_m"]
        self.min_depth = lim["min_depth_m"]
        g = cfg["terrain"]
        self.plan_frac = g["climb_fraction"]
        self.max_pitch_ref = g["max_pitch_deg"] * DEG
        self.pitch_lag_s = g["pitch_lag_s"]
        self.pitch_rate = g["pitch_rate_deg_s"] * DEG
        self.depth_guard = g["depth_guard_m"] if g["guidance"] else 0.0
        self.lookahead = g["depth_to_pitch_m"]
        self.ref_speed = cfg["gain_schedule"]["reference_speed_mps"]
        self.floor = cfg["altitude"]["floor_m"]

    def enter(self, now_us: int) -> None:
        self.large_change = False
        self.speeding_up = 0
        self._stuck_s = 0.0
        self.guarding = False

    def clamp_depth(self, d: float) -> float:
        return min(max(d, self.min_depth), self.max_depth)

    def depth_target(self, now_us: int, dt: float) -> float:
        """The depth set point, terrain-guarded; subclasses derive it (altitude keeping)."""
        return self.clamp_depth(self.guard(self.depth))

    def depth_rate(self) -> float:
        """Rate of the depth set point (m/s); a fixed depth has none."""
        return 0.0

    def control_depth(self, depth_set: float, dt: float) -> None:
        ap = self.ap
        t = ap.targets
        err = depth_set - ap.sensors.depth
        if self.large_change:
            if abs(err) < self.threshold - self.hysteresis:
                self.large_change = False
        elif abs(err) > self.threshold:
            self.large_change = True
        # a manoeuvre, for the VBS: a large depth change, or a depth error the planes are closing at
        # a good rate (a commanded change under way), or the guidance's climb. A large error the
        # planes are not closing is a trim error: exactly what the VBS is for
        closing = (ap.sensors.z_rate - self.depth_rate()) * (1.0 if err > 0.0 else -1.0)
        t.manoeuvre = self.large_change or (abs(err) > self.gate_err and closing > self.gate_rate) \
            or self.manoeuvring()
        t.no_heavier = self.descending()
        t.pitch_manoeuvre = self.pitching()
        t.carrot = False               # AltitudeHoldMode's guidance may shorten the set point
        # too deep (by more than trim.lift_error_m) with the bow planes full up and not coming up at
        # the closing rate: the planes alone are not enough, whatever the manoeuvre; the VBS must
        # lift, never held from that, nor by its settling. Too shallow with them full down is left
        # to the gate: a vehicle made heavier while its planes push down arrives heavy at its depth,
        # over the seabed (the envelope sweep at 0.8 m/s: 6 m past the set point, onto the seabed)
        t.lift = err < -self.lift_err and closing <= self.gate_rate and ap.ctl.alpha_f >= 0.95 * ap.ctl.fin_limit
        # the vertical speed the path needs (down +): the set point's own rate and the error closed
        # over carry.tau_s; what the planes cannot give of it at this speed, the VBS carries
        # (at most what the tanks can still stop from within the error: sqrt(2 a |err|), the
        # authority model's deceleration; a vehicle carried down fast overshoots onto the seabed)
        r = err / self.carry_tau
        u = ap.sensors.u
        cap = math.sqrt(2.0 * ap.authority.carry_decel(u) * (err if err > 0.0 else -err))
        if cap > self.carry_rate:
            cap = self.carry_rate
        t.w_need = self.need_rate() + (cap if r > cap else (-cap if r < -cap else r))
        t.carry_cap = self.carry_limit(err)
        self._speed_assist(err, closing, dt)
        if t.lift:
            t.manoeuvre = False
        t.depth = depth_set            # the mode's set point, also during a large change (depth_loss)
        if self.large_change:
            t.use_depth = False
            t.use_fore_fixed = True
            t.fore_fixed = 0.0
            t.pitch = -self.dive_pitch if err > 0.0 else self.dive_pitch
        else:
            t.use_depth = True
            t.use_fore_fixed = False
            t.depth_rate = self.depth_rate()
            t.pitch = self.pitch_target()
            kp = ap.ctl.depth_pid.kp
            if ap.vbs.carrying() and kp > 0.0:
                # the VBS carries the vehicle toward a depth the planes alone cannot reach at this
                # speed: the bow planes see the set point at most half a plane away (terrain's
                # descent_lead), in both directions, and do not integrate. Pinned full up by a 40 m
                # error they climbed the vehicle at 0.5 m/s with 10 kg off each tank, faster than the
                # tanks could stop it (180 -> 120 m at 0.8 m/s: 12 m past the set point)
                # Their D term damps the vertical speed against the one the carry plans (w_need, the
                # tanks' braking law), not against none: it brakes a vehicle arriving too fast
                c = self.carrot_lead * ap.ctl.fin_limit / kp
                d = ap.sensors.depth
                if depth_set > d + c:
                    t.depth, t.carrot = d + c, True
                elif depth_set < d - c and (not self.terrain_guided() or self.planes_short(t.w_need)):
                    t.depth, t.carrot = d - c, True
                t.depth_rate = t.w_need

    def _turn(self, u: float, pitch: float, target: float) -> tuple[float, float, float]:
        """A flight path turning from ``pitch`` to ``target`` (rad): (distance the turn takes, rise
        over it, and the quadratic coefficient of the rise within it). The pitch loop answers after
        pitch_lag_s and turns at pitch_rate_deg_s (the thesis' Fig. 3.14: 10 deg in about 15 s)."""
        lead = u * (self.pitch_lag_s + abs(target - pitch) / self.pitch_rate)
        t0, t1 = math.tan(pitch), math.tan(target)
        if lead <= 0.0:
            return 0.0, 0.0, 0.0
        return lead, 0.5 * lead * (t0 + t1), (t1 - t0) / (2.0 * lead)

    def _envelope(self, want: float, depth: float, u: float, gmax: float, keep: float) -> tuple[float, float]:
        """(depth set point, predicted worst clearance) over the remembered points ahead at speed u:
        the set point (at most ``want``) from which a climb at climb_fraction of gmax arrives
        ``keep`` over each point, and the clearance left over the worst point if the vehicle climbs as
        steeply as it can. Each path turns from the present pitch at the pitch loop's rate, then
        holds its climb."""
        ter = self.ap.terrain
        pitch = self.ap.sensors.pitch
        t0 = math.tan(pitch)
        gp = self.plan_frac * gmax
        if gp < pitch:
            gp = pitch
        tp, t1 = math.tan(gp), math.tan(gmax)
        lp, rp, kp = self._turn(u, pitch, gp)
        lm, rm, km = self._turn(u, pitch, gmax)
        best = want
        worst = math.inf
        for i in range(ter.n_ahead):
            x = ter.ahead_s[i]
            d = ter.ahead_d[i]
            need = d - keep + (x * t0 + kp * x * x if x < lp else rp + (x - lp) * tp)
            if need < best:
                best = need
            rise = x * t0 + km * x * x if x < lm else rm + (x - lm) * t1
            clear = ter.ahead_raw[i] - (depth - rise)      # what was seen, not a wall's margin
            if clear < worst:
                worst = clear
        return best, worst

    def max_climb(self, u: float) -> float:
        """The steepest pitch (rad) the vehicle can hold at speed u: the stern planes' moment goes
        with u^2 against the righting moment, which goes with sin(pitch)."""
        k = u / self.ref_speed if self.ref_speed > 0.0 else 1.0
        x = math.sin(self.max_pitch_ref) * k * k
        g = math.asin(x if x < 1.0 else 1.0)
        return g if g < self.dive_pitch else self.dive_pitch      # never steeper than a large depth change

    def flight_speed(self) -> float:
        """The speed the terrain planning flies at (m/s): the speed loop's filtered one, else the
        measured, at least 0.1."""
        ap = self.ap
        if ap.ctl.speed_filt > 0.1:
            return ap.ctl.speed_filt
        return ap.sensors.u if ap.sensors.u > 0.1 else 0.1

    def guard(self, d_set: float) -> float:
        """The terrain guard of a depth set point (``terrain.depth_guard_m``, G; depth hold, a
        mission's depth legs, the hold after a mission). The climb the remembered seabed ahead asks
        for: the steepest line of sight from the vehicle to G over any point ahead within the
        forward sounder's memory (a level path that would pass closer than G asks for a climb).
        Where it asks for one, the guard takes the set point: the vehicle pitches up along that
        line (at most its steepest climb at this speed, the authority model's), the depth set
        point depth_to_pitch_m ahead on it, never closer than G to the seabed under the vehicle
        either. Conservative: up a 15 deg incline at 1.5 m/s it flies 25-33 m over the seabed
        (its line of sight to the farthest point remembered). A depth raised is a
        declared decision (a note, counted); the set point goes back once the seabed allows it.
        A depth hold over a rising seabed otherwise drove on to the min-altitude failsafe (0.28 m
        of clearance over Section 6.3.1's incline)."""
        g = self.depth_guard
        if g <= 0.0:
            return d_set
        ap = self.ap
        s = ap.sensors
        ter = ap.terrain
        depth = s.depth
        want = 0.0                      # the climb asked for (rad)
        for i in range(ter.n_ahead):
            x = ter.ahead_s[i]
            if x > 1.0:
                a = math.atan((depth - (ter.ahead_d[i] - g)) / x)
                if a > want:
                    want = a
        lim = d_set
        if s.altitude_valid:
            under = depth + s.altitude - g
            if under < lim:
                lim = under
        u = self.flight_speed()
        gmax = self.max_climb(u)
        climb = gmax if want > gmax else want
        if climb > 0.0:
            c = depth - self.lookahead * math.tan(climb)
            if c < lim:
                lim = c
        guarding = lim < d_set if self.guarding else lim < d_set - 0.5
        self.guard_pitch = climb if guarding else 0.0
        if guarding != self.guarding:
            self.guarding = guarding
            if guarding:
                ap.decide("depth_raised", f"terrain ahead: depth {d_set:.1f} m raised ({g:.0f} m over the seabed"
                                          f" ahead: climbing {math.degrees(climb):.0f} deg)")
            else:
                ap.note(f"terrain clear: back to depth {d_set:.1f} m")
        return lim if guarding else d_set

    def _speed_assist(self, err: float, closing: float, dt: float) -> None:
        """The planes' force goes with u^2: where they cannot move the vehicle at its set speed,
        it speeds up (speed_assist; each change a note).

        - Too shallow by more than error_m and not closing for after_s: a light vehicle its
          planes cannot push down (at 0.8 m/s the envelope's 57 N light vehicle rose with its
          planes full down and its nose 9 deg down). Up to descend_speed_mps, back once the error
          is half of error_m. The VBS is not filled for it: a vehicle made heavy on the way down
          arrives heavy over the seabed.
        - Too deep, not closing, with the bow planes lifting at climb_planes of their limit or more
          for climb_after_s, and the VBS unable to lift (off, held by a fault, or its tanks at
          their lightest): a heavy vehicle the planes alone will not hold, or a climb they cannot
          hold at this speed. Up to climb_speed_mps, early: 56 kg taken on with the VBS off sank
          onto the seabed at 1.5 m/s, and sped up only once the planes were pinned it could not
          accelerate (a heavy vehicle flies at a high angle of attack, its drag eating the
          thrust); sped up at 80 % after 6 s it held. Back once within half of error_m, with the
          bow planes at most release_planes of their limit at the set speed (the angle now x
          (u/u_set)^2) and the path holdable at it (``holds_at``), for after_s."""
        ap = self.ap
        if not self.assist_on or self.speed <= 0.0 or not self.use_planes:
            # a hover (speed 0) or the planes off (VBS-only depth control, Figs. 5.21-5.26) is
            # not a vehicle short of plane authority
            self._stuck_s = 0.0
            self.speeding_up = 0
            return
        lim = ap.ctl.fin_limit
        af = ap.ctl.alpha_f
        if self.speeding_up > 0:
            if err < 0.5 * self.assist_err:
                self.speeding_up = 0
                self._stuck_s = 0.0
                ap.note(f"descended: back to {self.speed:.1f} m/s")
            return
        if self.speeding_up < 0:
            u = ap.ctl.speed_filt
            k = (u / self.speed) ** 2 if u > self.speed else 1.0
            if err > -0.5 * self.assist_err and af * k <= self.release_planes * lim and self.holds_at(self.speed) \
                    and ap.vbs.unloading <= 0:
                self._stuck_s += dt
                if self._stuck_s >= self.assist_after:
                    self.speeding_up = 0
                    self._stuck_s = 0.0
                    ap.note(f"the planes hold the vehicle again: back to {self.speed:.1f} m/s")
            else:
                self._stuck_s = 0.0
            return
        if err > self.assist_err and closing <= self.gate_rate and self.speed < self.descend_speed \
                and not ap.vbs.can_carry(ap.sensors, 1):
            self._stuck_s += dt
            if self._stuck_s >= self.assist_after:
                self.speeding_up = 1
                self._stuck_s = 0.0
                ap.note(f"cannot descend at {self.speed:.1f} m/s ({err:.1f} m too shallow, not closing):"
                        f" speeding up to {self.descend_speed:.1f} m/s")
        elif err < 0.0 and af >= self.climb_planes * lim and self.speed < self.climb_speed \
                and closing <= self.gate_rate and (not ap.vbs.can_lift(ap.sensors) or ap.vbs.unloading > 0):
            self._stuck_s += dt
            if self._stuck_s >= self.climb_after:
                self.speeding_up = -1
                self._stuck_s = 0.0
                why = "taking water off at its full rate" if ap.vbs.unloading > 0 else "cannot lift"
                ap.note(f"the planes alone will not hold the vehicle at {self.speed:.1f} m/s (bow planes at"
                        f" {af / lim * 100.0:.0f} %, too deep, the VBS {why}): speeding up to"
                        f" {self.climb_speed:.1f} m/s")
        else:
            self._stuck_s = 0.0

    def need_rate(self) -> float:
        """The set point's rate the VBS's carry plans on (m/s, down +): the depth set point's own."""
        return self.depth_rate()

    def terrain_guided(self) -> bool:
        """The terrain guidance flies the depth set point (subclasses): over terrain the carry's
        carrot on the bow planes holds a climb only where the planes are short of it
        (``planes_short``); where they are not, a climb keeps all their authority (a cliff's climb
        at 1.5 m/s with them at half a plane lost 1.9 m of clearance, env_cliff)."""
        return False

    def planes_short(self, w_need: float) -> bool:
        """The planes give less than half the vertical speed ``w_need`` asks at this speed (the
        authority model): at 0.4 m/s 0.02 m/s, at 0.8 0.13, at 1.5 0.85."""
        au = self.ap.authority
        u = self.ap.sensors.u
        w = w_need if w_need > 0.0 else -w_need
        return au.plane_rate(u, au.max_pitch(u)) < 0.5 * w

    def carry_limit(self, err: float) -> float:
        """The carry share's bound (kg a tank): what the tanks can take back in the time the vehicle
        takes, at its vertical speed, to close the depth error ``err`` (a vehicle carried up at 0.6
        m/s with 10 kg off each tank overshot 180 -> 120 m by 12 m); none while it moves away."""
        w = self.ap.sensors.z_rate
        if err * w <= 0.0:
            return 1e9
        w = w if w > 0.05 else (-w if w < -0.05 else 0.05)
        return 0.5 * self.brake_share * self.ap.authority.tank_rate * (err if err > 0.0 else -err) / w

    def holds_at(self, u: float) -> bool:
        """Whether the path being flown can be held at speed u (subclasses: terrain guidance)."""
        return True

    def pitch_target(self) -> float:
        return self.pitch + self.guard_pitch if self.guarding else self.pitch

    def speed_target(self) -> float:
        if self.speeding_up > 0 and self.speed < self.descend_speed:
            return self.descend_speed
        if self.speeding_up < 0 and self.speed < self.climb_speed:
            return self.climb_speed
        return self.speed

    def manoeuvring(self) -> bool:
        """A manoeuvre the VBS must not read as a trim error, besides a depth error (subclasses)."""
        return False

    def descending(self) -> bool:
        """Following a falling seabed (subclasses): the VBS may not make the vehicle heavier."""
        return False

    def pitching(self) -> bool:
        """A commanded pitch off level (subclasses): the stern planes hold it against the righting
        moment, which the VBS must not read as a pitch trim error."""
        return False

    def run(self, now_us: int, dt: float) -> None:
        t = self.ap.targets
        t.brake = True
        t.thrust_off = False
        t.speed = self.speed_target()
        t.cruise = self.speed
        t.use_heading = True
        t.heading = self.heading
        t.planes_enabled = self.use_planes
        self.control_depth(self.depth_target(now_us, dt), dt)


class AltitudeHoldMode(DepthHoldMode):
    """Holds a commanded altitude over the seabed from the altimeter: the depth set point is the
    seabed's depth (depth + vertical altitude) less the altitude wanted. Below the floor it
    climbs; if the altimeter drops out it keeps the last depth set point, and after the timeout
    takes the configured action."""

    number = ALTITUDE_HOLD

    def __init__(self, ap: ModeHost) -> None:
        super().__init__(ap)
        self.altitude = 10.0
        self.alt_eff = 10.0            # the altitude flown: the commanded one, or raised over rough ground
        self.alt_raised = False
        self._raised_us = 0
        self.roughness = 0.0           # _roughness: the seabed's 4-sigma roughness under the vehicle (m)
        self._rough_d = [0.0] * 600    # ... from 60 s of samples at the mode's 10 Hz, a ring
        self._rough_head = 0
        self._rough_n = 0
        self._rough_us = 0
        self._smooth_since_us = 0
        self.depth_set = 0.0
        self.have_set = False
        self.last_valid_us = 0
        self.below_floor = False
        self.dropouts = 0
        self.floor_events = 0
        self.in_dropout = False
        self.seabed_rate = 0.0
        self.lead_rate = 0.0           # the seabed's rate over the carry's lead (terrain_guidance)
        self.carry_cap = 1e9           # the carry share the tanks can take back within the seabed seen ahead
        self._last_seabed = 0.0
        self.guide_pitch = 0.0         # the guidance's pitch set point (rad)
        self.terrain_state = 0         # 0 follow, 1 slowed (terrain steeper than it can follow), 2 avoid,
                                       #   3 sped up (a climb the planes hold only faster)
        self.slow_helps = False
        self.on_dvl = False            # the altitude comes from the DVL beams' fit (altimeter lost)
        self._dive_rate = 0.0
        self._clear_since_us = 0

    def configure(self, cfg: dict) -> None:
        super().configure(cfg)
        g = cfg["terrain"]
        self.guidance = g["guidance"]
        self.brake_decel = g["brake_decel_mps2"]
        self.stop_range = g["stop_range_m"]
        self.clear_frac = g["clear_fraction"]
        self.max_dive = g["max_dive_deg"] * DEG
        self.dive_frac = g["dive_fraction"]
        self.dive_floor = g["dive_floor_deg"] * DEG
        self.gate_pitch = g["gate_pitch_deg"] * DEG
        self.descent_lead = g["descent_lead"]
        self.lookahead = g["depth_to_pitch_m"]
        self.slow_speed = g["slow_speed_mps"]
        self.fast_speed = g["fast_speed_mps"]
        self.avoid_margin = g["avoid_clearance_m"]
        self.resume_us = int(g["resume_after_s"] * 1e6)
        self.raise_step = g["raise_step_m"]
        self.rough_margin = g["rough_margin"]
        self.raise_max = g["raise_max_m"]
        a = cfg["altitude"]
        self.floor_pitch = a["floor_pitch_deg"] * DEG
        self.dropout_us = int(a["dropout_timeout_s"] * 1e6)
        self.dropout_action = a["dropout_action"]
        self.max_rate = a["max_step_m"]
        self._rate_tau = a["seabed_rate_tau_s"]

    def depth_rate(self) -> float:
        return self.seabed_rate if self.have_set and not self.in_dropout else 0.0

    def need_rate(self) -> float:
        return self.lead_rate if self.guiding() else self.depth_rate()

    def carry_limit(self, err: float) -> float:
        return self.carry_cap if self.guiding() else super().carry_limit(err)

    def terrain_guided(self) -> bool:
        return self.guiding()

    def enter(self, now_us: int) -> None:
        super().enter(now_us)
        self.have_set = False
        self.seabed_rate = 0.0
        self.lead_rate = 0.0
        self.last_valid_us = now_us
        self.in_dropout = False
        self.terrain_state = 0
        self.guide_pitch = 0.0
        self.alt_raised = False
        self.alt_eff = self.altitude
        self._rough_n = self._rough_head = 0
        self._rough_us = 0
        self.roughness = 0.0

    def guiding(self) -> bool:
        return self.guidance and self.have_set and not self.in_dropout

    def pitch_target(self) -> float:
        return self.pitch + self.guide_pitch if self.guiding() else self.pitch

    def speed_target(self) -> float:
        if self.guidance and self.terrain_state == 1 and self.speed > self.slow_speed:
            return self.slow_speed
        if self.guidance and self.terrain_state == 3 and self.speed < self.fast_speed:
            return self.fast_speed
        if self.terrain_state == 0:
            return super().speed_target()
        return self.speed

    def holds_at(self, u: float) -> bool:
        """Under guidance, the pitch flown and the seabed's slope both within 80 % of the steepest
        pitch at speed u: a climb assist that ended on a 30 deg slope at 0.8 m/s (the planes'
        angle there said nothing of the stern planes' authority) left the vehicle unable to hold
        the climb, and it braked to 0.09 m over the seabed in the stop-and-climb."""
        if not self.guiding():
            return True
        g = 0.8 * self.max_climb(u)
        ter = self.ap.terrain
        slope = abs(math.atan(ter.slope)) if ter.slope_valid else 0.0
        return abs(self.ap.sensors.pitch) <= g and slope <= g

    def descending(self) -> bool:
        """Under guidance, over a seabed falling more than 3 deg: a vehicle made heavy on the way
        down arrives at the foot of the slope too heavy to pull up at low speed (the envelope
        sweep at 0.8 m/s); a light one only follows the descent later, higher up."""
        ter = self.ap.terrain
        return self.guiding() and ter.slope_valid and ter.slope > 0.0524

    def pitching(self) -> bool:
        return self.guiding() and abs(self.guide_pitch) > self.gate_pitch

    def manoeuvring(self) -> bool:
        """Under guidance: a slow-down or an avoidance, or the pitch still turning toward the
        guidance's (a climb or descent beginning or ending over terrain)."""
        if not self.guidance:
            return False
        if self.terrain_state != 0:
            return True
        return self.guiding() and abs(self.pitch + self.guide_pitch - self.ap.sensors.pitch) > self.gate_pitch

    def stop_distance(self, u: float) -> float:
        """Distance to stop from speed u braking at brake_decel_mps2, plus stop_range_m."""
        return u * u / (2.0 * self.brake_decel) + self.stop_range

    def dive_rate(self) -> float:
        """The fastest the vehicle descends at its steepest dive (m/s), and with the VBS able to
        carry it heavier, what the carry share gives at this speed on top."""
        ap = self.ap
        u = ap.ctl.speed_filt if ap.ctl.speed_filt > 0.1 else 0.1
        r = u * math.sin(self.max_dive_at(self.max_climb(u)))
        if ap.vbs.can_carry(ap.sensors, 1):
            r += ap.authority.carry_rate(u)
        return r

    def max_dive_at(self, gmax: float) -> float:
        """The steepest dive (rad) at a speed whose steepest pitch is ``gmax``: dive_fraction of it,
        but at least dive_floor_deg and at most max_dive_deg, never beyond ``gmax``. Only a fast
        vehicle dives steeper than the floor: the pull-out at the foot of a slope needs authority
        to spare, and a light vehicle needs its bow planes to push it down as well (at 1.2 m/s a
        25 deg dive limit took the vehicle 33 m high over a -20 deg slope, where 15 deg gave 7 m)."""
        d = self.dive_frac * gmax
        if d < self.dive_floor:
            d = self.dive_floor
        if d > self.max_dive:
            d = self.max_dive
        return d if d < gmax else gmax

    def _roughness(self, seabed: float, now_us: int) -> None:
        """The seabed's roughness under the vehicle (``roughness``, m): four standard deviations of
        the seabed depths the altimeter measured over the last 60 s (from 15 s on) about their
        straight line (a slope is followed, not rough), where they repeat (two bumps at least: a
        kink or a step is not rough), recomputed each second from a ring of the mode's samples (no
        allocation). Section 6.3.1's 75 m sinusoid at 1.5 m/s is not counted (followed at 8-10 m);
        4.2 m of 9-23 m bumps at 1.0 m/s read 2.3-4.3 m (not held at 3.5 m)."""
        r = self._rough_d
        n = len(r)
        i = self._rough_head
        r[i] = seabed
        self._rough_head = i + 1 if i + 1 < n else 0
        if self._rough_n < n:
            self._rough_n += 1
        if now_us - self._rough_us < 1_000_000 or self._rough_n < n // 4:
            return
        self._rough_us = now_us
        m = self._rough_n
        h0 = self._rough_head if m == n else 0      # the oldest sample: x counts from it
        sx = sy = sxx = sxy = 0.0
        for k in range(m):
            y = r[k]
            x = float((k - h0) % n)
            sx += x
            sy += y
            sxx += x * x
            sxy += x * y
        den = m * sxx - sx * sx
        g = (m * sxy - sx * sy) / den if den > 1e-9 else 0.0
        c0 = (sy - g * sx) / m
        ss = 0.0
        for k in range(m):
            e = r[k] - (c0 + g * float((k - h0) % n))
            ss += e * e
        sd = math.sqrt(ss / m)
        # bumps repeat: at least two whole ones (four crossings of +-sd/2, in time order) in the
        # window; a slope's kink or a cliff's step is one deviation (a 25 deg slope's foot read
        # 5.5-6.8 m, a cliff 8-11 m) and is climbed, not flown higher over
        side = 0
        cross = 0
        for j in range(m):
            k = (h0 + j) % n if m == n else j
            e = r[k] - (c0 + g * float(j))
            if e > 0.5 * sd and side <= 0:
                cross += 1 if side < 0 else 0
                side = 1
            elif e < -0.5 * sd and side >= 0:
                cross += 1 if side > 0 else 0
                side = -1
        self.roughness = 4.0 * sd if cross >= 4 else 0.0

    def raise_altitude(self, now_us: int, why: str, to: float = -1.0) -> bool:
        """Under guidance, an altitude the vehicle cannot hold over this seabed is raised, not
        abandoned (3.5 m over 4.2 m of bumps at 1.0 m/s stopped and climbed to the surface, the
        summary saying no failsafe): to ``to`` at once where it is given (the roughness measured),
        else by ``terrain.raise_step_m``, one step each pitch_lag_s; at most ``raise_max_m`` over the
        commanded one. The first raise is a declared decision; the commanded altitude comes back
        once the terrain has been followable for resume_after_s. False where it is raised as far as
        it may be (the caller stops and climbs)."""
        top = self.altitude + self.raise_max
        if to >= 0.0:
            new = to if to < top else top
        else:
            if self.alt_eff + self.raise_step > top + 1e-6:
                return False
            if self.alt_raised and now_us - self._raised_us < int(self.pitch_lag_s * 1e6):
                return True                      # the last step still turning into a climb
            new = self.alt_eff + self.raise_step
        if new <= self.alt_eff or new <= self.altitude:
            return True
        self.alt_eff = new
        self._raised_us = now_us
        self._smooth_since_us = now_us
        if not self.alt_raised:
            self.alt_raised = True
            self.ap.decide("altitude_raised", f"altitude {self.altitude:.1f} m cannot be held over this seabed"
                                              f" ({why}): raised to {self.alt_eff:.1f} m")
        else:
            self.ap.note(f"altitude raised to {self.alt_eff:.1f} m ({why})")
        return True

    def terrain_guidance(self, now_us: int, want: float) -> float:
        """Altitude keeping over the terrain ahead (docs/guidance.md): the depth set point that
        clears every remembered seabed point ahead climbing at the planned angle, the pitch set
        point parallel to the seabed, and the decisions when the vehicle cannot follow."""
        ap = self.ap
        s = ap.sensors
        ter = ap.terrain
        u = self.flight_speed()
        depth = s.depth
        gmax = self.max_climb(u)
        # the planned path keeps clear_fraction of the wanted altitude over every point ahead (the
        # altimeter keeps the whole of it under the vehicle): over a rough seabed the vehicle is
        # not held at the full altitude above its highest bumps
        alt = self.alt_eff
        keep = alt * self.clear_frac
        if keep < self.floor + 1.0:
            keep = self.floor + 1.0 if self.floor + 1.0 < alt else alt
        best, worst = self._envelope(want, depth, u, gmax, keep)
        # would the slow speed do better? Its climb starts sooner (less flight while pitching) but
        # the planes hold less pitch (their moment goes with u^2): slow only where it helps
        if self.speed > self.slow_speed and u > self.slow_speed:
            _, worst_slow = self._envelope(want, depth, self.slow_speed, self.max_climb(self.slow_speed), keep)
            # only where slowing down would clear the floor: a slower vehicle has less authority
            self.slow_helps = worst_slow > worst + 0.5 and worst_slow > self.floor
        else:
            self.slow_helps = False
        # parallel to the seabed, plus a climb (dive) toward the set point over depth_to_pitch_m
        slope = ter.slope if ter.slope_valid else 0.0
        pitch = math.atan(-slope) + math.atan((depth - best) / self.lookahead)
        dive = self.max_dive_at(gmax)
        self.guide_pitch = gmax if pitch > gmax else (-dive if pitch < -dive else pitch)
        dr = self._dive_rate = self.dive_rate()
        if ter.slope_valid:
            gs = s.u * math.cos(s.pitch) + s.w * math.sin(s.pitch)
            r = slope * gs
            self.seabed_rate = dr if r > dr else r
        # the seabed's rate over the carry's lead (the time its share takes to change, and
        # carry.lead_s): the slower descent (the faster climb) of the rate under the vehicle and
        # the mean rate to the farthest point seen within the lead, so that the water goes back
        # before the foot of a slope arrives, and comes off before a rise
        self.lead_rate = self.seabed_rate
        # the carry share is at most what the tanks can take back while flying to the farthest point
        # seen ahead: heavy down a slope, the water must be out by the foot the sonar will show
        au = ap.authority
        gs = s.u if s.u > 0.1 else 0.1
        lead = gs * (au.arrive_s(ap.vbs.m_carry) + self.carry_lead)
        seen = far = 0.0                # the farthest point seen, and the farthest within the lead
        seen_d = ter.seabed_depth
        far_d = 0.0
        for i in range(ter.n_ahead):
            x = ter.ahead_s[i]
            if x > seen:
                seen, seen_d = x, ter.ahead_d[i]
            if far < x <= lead:
                far, far_d = x, ter.ahead_d[i]
        self.carry_cap = 0.5 * au.tank_rate * (seen if seen > self.seen_min else self.seen_min) / gs
        # ... and what they take back before the vehicle reaches the wanted depth over that point
        # at its vertical speed (a -30 deg slope at 0.8 m/s: 27 m high at its foot and still
        # carried down 0.4 m/s, the vehicle hit the flat beyond)
        if seen > 0.0:
            c = super().carry_limit(seen_d - self.alt_eff - depth)
            if c < self.carry_cap:
                self.carry_cap = c
        if ter.seabed_valid and far > 5.0:
            r = (far_d - ter.seabed_depth) / far * gs
            if r < self.lead_rate:
                self.lead_rate = r
        # decisions, each once on its transition (a note, and a STATUSTEXT on the ground link)
        st = self.terrain_state
        # a wall whose top is not seen: slow down once it is within the stopping distance at this
        # speed (time to climb and see its top), stop and climb within the one at the slow speed
        wall = ter.wall_ahead
        why = f"{worst:.1f} m predicted at the steepest climb"
        if wall < self.stop_distance(self.slow_speed):
            if worst > self.avoid_margin:
                worst = -math.inf
                why = f"a wall {wall:.0f} m ahead, its top not seen"
        elif wall < self.stop_distance(u) and self.speed > self.slow_speed:
            self.slow_helps = True
            if worst >= self.floor:
                worst = self.floor - 1e-6
                why = f"a wall {wall:.0f} m ahead, its top not seen"
        # would a faster speed clear what the set speed cannot? A climb needs vertical speed in
        # proportion to u, the planes give it with u^2 (at 0.8 m/s they climb 0.16 m/s against a
        # +20 deg slope's 0.29, at 1.5 m/s 1.0 against 0.55): speed up rather than stop and climb.
        # Judged at the set speed (the one it goes back to), never toward a wall whose top is not
        # seen (the stopping distance grows with u^2), and not where slowing down helps
        trouble = self.floor + 0.5 * (alt - self.floor if alt > self.floor else 0.0)
        fast = False
        if self.fast_speed > self.speed and (worst < trouble or st == 3) and st != 1 and not self.slow_helps \
                and wall >= self.stop_distance(self.fast_speed):
            ws = self._envelope(want, depth, self.speed, self.max_climb(self.speed), keep)[1] if st == 3 else worst
            wf = self._envelope(want, depth, self.fast_speed, self.max_climb(self.fast_speed), keep)[1]
            fast = ws < trouble and wf > self.floor and wf > ws + 0.5
        if worst < trouble:
            self._smooth_since_us = now_us     # a raised altitude is not given back yet
        if worst < self.avoid_margin and not fast and wall == math.inf and worst > 0.0 and st != 2 \
                and self.raise_altitude(now_us, why):
            pass                               # bumps it cannot clear at this altitude, no wall: higher, not stopped
        elif worst < self.avoid_margin and not fast:
            if st != 2:
                self.terrain_state = 2
                ap.decide("stop_and_climb", f"terrain ahead cannot be cleared ({why}): stop and climb")
                ap.surface_mode.stop_for_obstacle = True
                ap.failsafes.emergency_surface("terrain ahead")
        elif fast:
            if st != 3:
                self.terrain_state = 3
                ap.decide("sped_up", f"terrain ahead steeper than the vehicle can follow at {self.speed:.1f} m/s"
                                     f" ({why}): speeding up to {self.fast_speed:.1f} m/s to climb it")
            self._clear_since_us = now_us
        elif worst < trouble and (self.slow_helps or st == 1):
            if st == 0:
                self.terrain_state = 1
                ap.decide("slowed", f"terrain ahead steeper than the vehicle can follow ({why}):"
                                    f" slowing to {self.slow_speed:.1f} m/s and climbing early")
            self._clear_since_us = now_us
        elif st == 3 and (ap.vbs.unloading or ap.vbs.load > ap.vbs.holds_kg(self.speed)):
            # not back to the set speed while heavier than its planes hold (a payload taken on
            # through a sped-up climb: 11 kg a tank at the crest; slowed there, it sank onto it)
            self._clear_since_us = now_us
        elif st in (1, 3) and now_us - self._clear_since_us >= self.resume_us:
            self.terrain_state = 0
            ap.note("terrain ahead can be followed again: cruise speed")
        return best

    def control_depth(self, depth_set: float, dt: float) -> None:
        super().control_depth(depth_set, dt)
        t = self.ap.targets
        kp = self.ap.ctl.depth_pid.kp
        if self.guiding() and t.use_depth and kp > 0.0:
            # a carrot: the depth loop sees the set point at most as far below the vehicle as gives
            # descent_lead of a full plane from its P term (the gain is the scheduled one), so a
            # vehicle far above it descends at the guidance's dive pitch instead of with its bow
            # planes pinned down and its integrator winding, and arrives without the speed to
            # overshoot onto the seabed (a light vehicle at 0.8 m/s, the envelope sweep). Climbs
            # are never limited
            carrot = self.ap.sensors.depth + self.descent_lead * self.ap.ctl.fin_limit / kp
            t.carrot = t.depth > carrot
            if t.carrot:
                t.depth = carrot

    def depth_target(self, now_us: int, dt: float) -> float:
        ap = self.ap
        s = ap.sensors
        ter = ap.terrain
        dvl = self.guidance and not s.altitude_valid and ter.seabed_valid
        if s.altitude_valid or dvl:
            self.last_valid_us = now_us
            if self.in_dropout:
                self.in_dropout = False
                ap.note("altimeter back")
            if dvl != self.on_dvl:
                self.on_dvl = dvl
                ap.note("altimeter lost: altitude from the DVL's beams" if dvl else "altitude from the altimeter")
            # under guidance the altitude is the vertical one from the beams' fit (the seabed's
            # depth right under the vehicle): over a slope the altimeter's range x cos(pitch) is
            # not vertical (pitched parallel to a 15 deg slope it reads 7 % short)
            h = ter.seabed_depth - s.depth if self.guidance and ter.seabed_valid else s.altitude
            seabed = s.depth + h
            if self.guidance:
                # the altimeter's own seabed (a narrow beam; the DVL's fit spans its beams' footprint)
                self._roughness(s.depth + s.altitude if s.altitude_valid else seabed, now_us)
                need = self.floor + (0.5 + self.rough_margin) * self.roughness
                if need > self.altitude and self.alt_raised:
                    self._smooth_since_us = now_us      # still too rough for the commanded one
                if need > self.alt_eff + 0.25:
                    # the bumps measured under it: the altitude it can hold, at once, declared
                    self.raise_altitude(now_us, f"the seabed {self.roughness:.1f} m rough under it",
                                        math.ceil(need * 2.0) * 0.5)
            if not self.alt_raised:
                self.alt_eff = self.altitude
            elif now_us - self._smooth_since_us >= self.resume_us:
                self.alt_raised = False
                self.alt_eff = self.altitude
                ap.note(f"the seabed allows the commanded altitude again: {self.altitude:.1f} m")
            want = seabed - self.alt_eff
            if not self.have_set:
                self.depth_set = want
                self.have_set = True
                self._last_seabed = seabed
            # seabed rate under the vehicle, low-passed (first order, tau from the config)
            raw = (seabed - self._last_seabed) / dt
            self._last_seabed = seabed
            k = dt / (self._rate_tau + dt)
            self.seabed_rate += k * (raw - self.seabed_rate)
            step = self.max_rate * dt
            down = step
            if self.guidance:
                want = self.terrain_guidance(now_us, want)
                # a set point that descends faster than the vehicle can dive only saturates the
                # planes (and the VBS would read that as a trim error): it descends at most at
                # the steepest dive's rate; a steeper falling seabed is followed late, higher up
                dive_rate = self._dive_rate * dt     # terrain_guidance's, this update
                if dive_rate < down:
                    down = dive_rate
            d = want - self.depth_set
            self.depth_set += down if d > down else (-step if d < -step else d)
            below = h < self.floor
            if below and not self.below_floor:
                self.floor_events += 1
                ap.note("below altitude floor")
                if self.guidance:
                    self.raise_altitude(now_us, f"{h:.1f} m, under the {self.floor:.0f} m floor")
            self.below_floor = below
            if below:   # climb now: a set point above us by what is missing, unlimited by the rate
                self.depth_set = min(self.depth_set, s.depth - (self.floor - h) - 1.0)
        else:
            if not self.have_set:
                self.depth_set = s.depth
                self.have_set = True
            if not self.in_dropout:
                self.in_dropout = True
                self.dropouts += 1
                ap.note("altimeter lost: holding depth")
            if now_us - self.last_valid_us >= self.dropout_us and self.dropout_action == "surface":
                ap.request_mode(SURFACE, "altimeter lost")
        return self.clamp_depth(self.depth_set)


class MissionMode(AltitudeHoldMode):
    """Waypoints in order, each with a depth or an altitude; heading by line of sight. After the last
    item, the mission's end action (``mission_end.action``, or the mission's own: a MAVLink mission
    ending in NAV_LOITER_UNLIM): ``surface`` (the default: a surfacing, not an emergency),
    ``loiter`` (circles the last item at its depth or altitude, the terrain guidance on, until
    commanded otherwise) or ``depth_hold`` (holds the depth and heading it ends at and drives on:
    the thesis' figures; a vehicle left so flew 5 km on)."""

    number = MISSION

    def __init__(self, ap: ModeHost) -> None:
        super().__init__(ap)
        self.loitering = False
        self._seen = 0
        self.fix_wait_until_us = -1    # waiting at the surface for a first fix until then (-1: not)

    def configure(self, cfg: dict) -> None:
        super().configure(cfg)
        me = cfg["mission_end"]
        self.fix_wait_us = int(cfg["navigation"]["launch_fix_wait_s"] * 1e6)
        self.end_action = me["action"]
        self.loiter_radius = me["loiter_radius_lengths"] * cfg["vehicle_length"]
        self.loiter_lookahead = cfg["waypoints"]["turn_radius_lengths"] * cfg["vehicle_length"]

    def can_enter(self) -> str | None:
        return None if self.ap.waypoints.items and not self.ap.waypoints.done else "no mission loaded"

    def enter(self, now_us: int) -> None:
        super().enter(now_us)
        self._seen = self.ap.waypoints.index
        self.loitering = False
        # a launch at the surface with no fix yet waits there for one (navigation.launch_fix_wait_s)
        ap = self.ap
        self.fix_wait_until_us = -1
        if self.fix_wait_us > 0 and ap.nav.fixes_taken == 0 and ap.sensors.depth < SURFACE_FIX_DEPTH_M:
            self.fix_wait_until_us = now_us + self.fix_wait_us
            ap.note(f"at the surface: waiting up to {self.fix_wait_us / 1e6:.0f} s for a GPS fix before diving")

    def _end_item(self) -> MissionItem | None:
        wpf = self.ap.waypoints
        return wpf.items[-1] if wpf.items else None

    def depth_target(self, now_us: int, dt: float) -> float:
        wp = self._end_item() if self.loitering else self.ap.waypoints.active
        if wp is None:
            return self.clamp_depth(self.ap.sensors.depth)
        if wp.kind == ALTITUDE:
            self.altitude = wp.value
            return super().depth_target(now_us, dt)
        self.have_set = False
        return self.clamp_depth(self.guard(wp.value))

    def loiter_heading(self, north: float, east: float) -> float:
        """Clockwise round the last item at loiter_radius: the course along the tangent, turned
        toward the circle by atan((rho - r) / R) (R the turn radius: a join the vehicle can turn),
        and the heading that makes that course good in the estimated current (its crab angle; a
        circle flown on heading alone in a 0.3 m/s current reached 580 m downstream of a 222 m one)."""
        c = self._end_item()
        ap = self.ap
        if c is None:
            return ap.sensors.yaw
        dn, de = north - c.north, east - c.east
        rho = math.hypot(dn, de)
        la = self.loiter_lookahead if self.loiter_lookahead > 1.0 else 1.0
        chi = math.atan2(de, dn) + 0.5 * math.pi + math.atan((rho - self.loiter_radius) / la)
        cn, ce = ap.nav.current
        u = ap.sensors.u if ap.sensors.u > 0.3 else 0.3
        x = (-cn * math.sin(chi) + ce * math.cos(chi)) / u       # the current across the course
        x = 0.9 if x > 0.9 else (-0.9 if x < -0.9 else x)
        return chi - math.asin(x)

    def run(self, now_us: int, dt: float) -> None:
        ap = self.ap
        s = ap.sensors
        wpf = ap.waypoints
        if self.fix_wait_until_us >= 0:
            if ap.nav.fixes_taken > 0:
                self.fix_wait_until_us = -1
                ap.note(f"GPS fix (sigma {ap.nav.sigma_h:.1f} m): diving")
            elif now_us >= self.fix_wait_until_us:
                self.fix_wait_until_us = -1
                ap.decide("launched_without_fix", f"no GPS fix in {self.fix_wait_us / 1e6:.0f} s at the surface:"
                                                  f" diving on the launch point (sigma {ap.nav.sigma_h:.1f} m)")
            else:
                Mode.run(self, now_us, dt)       # at the surface, thrust off, planes neutral: waiting
                return
        hdg = wpf.update(ap.nav.north, ap.nav.east, dt)      # on the autopilot's own estimate
        if wpf.index < self._seen:                   # set back (MAVLink set current)
            self._seen = wpf.index
            self.loitering = False
        if self._seen < wpf.index:                   # items ended this tick: reached or missed
            ev = wpf.events()
            while self._seen < wpf.index:
                i = self._seen
                how, dist = next(((h, d) for j, h, d in reversed(ev) if j == i), (-1, 0.0))
                if how == 2:
                    ap.on_item_missed(i, dist)
                elif how >= 0:                       # (-1: skipped by set current, neither)
                    ap.on_item_reached(i)
                self._seen += 1
        if wpf.done:
            end = wpf.end_action or self.end_action
            if end == "loiter":
                if not self.loitering:
                    self.loitering = True
                    c = self._end_item()
                    ap.note(f"mission complete: loitering {self.loiter_radius:.0f} m round item {len(wpf.items) - 1}"
                            + (f" ({'altitude' if c.kind == ALTITUDE else 'depth'} {c.value:.1f} m)" if c else ""))
                self.heading = self.loiter_heading(ap.nav.north, ap.nav.east)
                self.speed = ap.cfg["cruise_speed"]
                super().run(now_us, dt)
                return
            if end == "surface":
                ap.request_mode(SURFACE, "mission complete: surfacing")
                return
            ap.depth_mode.depth = s.depth
            ap.depth_mode.heading = s.yaw
            ap.request_mode(DEPTH_HOLD, "mission complete")
            return
        self.heading = hdg
        wp = wpf.active                  # not done: an item is active
        self.speed = wp.speed if wp is not None and wp.speed > 0.0 else ap.cfg["cruise_speed"]
        super().run(now_us, dt)


class SurfaceMode(Mode):
    """Go up: pitch up, bow planes full up, thrust as configured. Surfaced below the done depth."""

    number = SURFACE

    def __init__(self, ap: ModeHost) -> None:
        super().__init__(ap)
        self.configure(ap.cfg)
        self.surfaced = False
        self.emergency = False         # entered by a failsafe: the VBS blows (autopilot/failsafe.py)
        self.stop_for_obstacle = False  # entered to avoid terrain: stopped while the sonar sees it ahead

    def configure(self, cfg: dict) -> None:
        c = cfg["surface"]
        self.stop_range = cfg["terrain"]["stop_range_m"]
        self.pitch = c["pitch_deg"] * DEG
        self.speed = c["speed"]
        self.done_depth = c["done_depth_m"]

    def enter(self, now_us: int) -> None:
        self.surfaced = False

    def exit(self) -> None:
        self.stop_for_obstacle = False

    def obstacle_ahead(self, now_us: int) -> bool:
        s = self.ap.sensors
        for i in range(len(s.t_forward)):
            recent = s.t_forward[i] >= 0 and now_us - s.t_forward[i] < 1_000_000
            if recent and 0.0 < s.forward_range[i] < self.stop_range:
                return True
        return False

    def run(self, now_us: int, dt: float) -> None:
        ap = self.ap
        t = ap.targets
        t.planes_enabled = True
        t.clear_hints()
        t.manoeuvre = True
        t.brake = False                # going up: more speed is more plane authority, never brake
        if ap.sensors.depth <= self.done_depth:
            if not self.surfaced:
                self.surfaced = True
                ap.note("surfaced")
            t.thrust_off = True
            t.use_fore_fixed = True
            t.fore_fixed = 0.0
            t.use_depth = False
            t.pitch = 0.0
            t.use_heading = False
            return
        t.thrust_off = self.speed <= 0.0
        t.speed = self.speed
        if self.stop_for_obstacle and self.obstacle_ahead(now_us):
            # terrain avoidance: stop (braking) while the forward sonar sees it close ahead, and
            # climb on the VBS; go on surfacing at speed once it is clear
            t.thrust_off = False
            t.speed = 0.0
            t.brake = True
        t.use_depth = False
        t.use_fore_fixed = True
        t.fore_fixed = ap.ctl.fin_limit
        t.pitch = self.pitch
        t.use_heading = False
