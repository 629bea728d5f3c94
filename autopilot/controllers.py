"""The thesis' hydroplane and thrust controllers (Chapter 3), as one shared object.

Sign conventions (the plant's and the DBC's): a positive fin deflection pushes the fin "up";
positive bow planes lift the bow, equal positive stern angles lift the stern (nose down),
opposite stern angles push the stern to starboard (nose to port). So:

* depth:   alpha_f   = -PID(depth_set - depth)            (too shallow -> planes down)
* pitch:   alpha_psi = -PID(pitch_set - pitch)            (nose too low -> stern down)
* heading: alpha_h   = -PID(wrap(heading_set - heading))  (turn to starboard -> stern to port)
* X stern mixing (Eqs. 3.3-3.4): alpha_a1 = alpha_psi + alpha_h, alpha_a2 = alpha_psi - alpha_h.
"""

from __future__ import annotations

import math

from autopilot.control.pid import Pid

DEG = math.pi / 180.0


def wrap_pi(a: float) -> float:
    return (a + math.pi) % (2.0 * math.pi) - math.pi


class HydroplaneControl:
    __slots__ = ("thrust_pid", "depth_pid", "pitch_pid", "heading_pid", "fin_limit", "pitch_first",
                 "fore", "aft_1", "aft_2",
                 "alpha_f", "alpha_pitch", "alpha_heading",
                 "thrust_min", "brake_margin", "braking", "sched_on", "sched_ref", "sched_lo", "sched_hi",
                 "sched_tau", "speed_filt", "scale", "_base", "_have_speed", "yaw_reserve", "hp_exp", "hd_exp",
                 "hd_max", "depth_hi")

    def __init__(self, cfg: dict) -> None:
        lim = cfg["fins"]["limit_deg"] * DEG
        self.thrust_pid = Pid(0.0, 0.0, 0.0, -1.0, 1.0)
        self.depth_pid = Pid(0.0, 0.0, 0.0, -lim, lim)
        self.pitch_pid = Pid(0.0, 0.0, 0.0, -lim, lim)
        self.heading_pid = Pid(0.0, 0.0, 0.0, -lim, lim)
        self.fore = tuple(cfg["fins"]["fore"])
        self.aft_1 = tuple(cfg["fins"]["aft_1"])
        self.aft_2 = tuple(cfg["fins"]["aft_2"])
        self.alpha_f = self.alpha_pitch = self.alpha_heading = 0.0
        self.braking = False
        self.speed_filt = 0.0
        self._have_speed = False
        self.scale = 1.0
        self.configure(cfg)

    def configure(self, cfg: dict) -> None:
        """(Re)read gains and limits from ``cfg``, keeping the loops' state."""
        lim = cfg["fins"]["limit_deg"] * DEG
        self.fin_limit = lim
        self.pitch_first = cfg["fins"]["mix"] == "pitch_first"
        self.yaw_reserve = cfg["fins"]["yaw_reserve_deg"] * DEG
        t = cfg["thrust"]
        self.thrust_pid.set_gains(t["kp"], t["ki"], 0.0, t["min"], t["max"], i_limit=t["max"])
        self.thrust_min = t["min"]
        self.brake_margin = t["brake_margin_mps"]
        d = cfg["depth"]
        p = cfg["pitch"]
        h = cfg["heading"]
        self._base = ((d["kp_deg_per_m"] * DEG, d["ki_deg_per_m_s"] * DEG, d["kd_deg_s_per_m"] * DEG),
                      (p["kp"], p["ki"], p["kd"]), (h["kp"], h["ki"], h["kd"]))
        g = cfg["gain_schedule"]
        self.sched_on = g["enabled"]
        self.sched_ref = g["reference_speed_mps"]
        self.sched_lo, self.sched_hi = g["min_scale"], g["max_scale"]
        self.sched_tau = g["speed_tau_s"]
        self.hp_exp = g["heading_kp_exponent"]
        self.depth_hi = g["depth_max_scale"]
        self.hd_exp = g["heading_kd_exponent"]
        self.hd_max = g["heading_kd_max_scale"]
        self._apply_scale(self.scale if self.sched_on else 1.0)

    def _apply_scale(self, k: float) -> None:
        lim = self.fin_limit
        self.scale = k
        # the bow planes, like the stern, turn at 1 deg/s whatever the speed: raised beyond
        # depth_max_scale their loop bangs them +-20 deg (180 -> 120 m at 0.8 m/s arrived 3.5 m
        # past and hunted +-2 m with x3.5; with x2, within 2 m)
        d = k if k <= self.depth_hi else self.depth_hi
        sp = sd = k
        if self.sched_on and k > 1.0:
            # the heading below the reference speed: its fins move at 1 deg/s whatever the speed, and
            # a proportional gain raised with (u_ref/u)^2 asks them to swing faster than they can (a
            # 30 deg heading step at 0.8 m/s: a +-12 deg limit cycle, the fins banging +-20 deg, with
            # the thesis' gains x3.5; unscheduled too, +-5 deg). The derivative alone goes up: the
            # gains go with (u_ref/u)^heading_kp_exponent and ^heading_kd_exponent (docs/guidance.md
            # "Heading at low speed")
            r = k ** 0.5                          # u_ref / u
            sp = min(r ** self.hp_exp, self.sched_hi)
            sd = min(r ** self.hd_exp, self.hd_max)
        for pid, (kp, ki, kd), s_pi, s_d in zip((self.depth_pid, self.pitch_pid, self.heading_pid), self._base,
                                               (d, k, sp), (d, k, sd)):
            pid.set_gains(kp * s_pi, ki * s_pi, kd * s_d, -lim, lim)

    def schedule(self, u: float, dt: float) -> float:
        """Scale the plane loops' gains with speed: a plane's force goes with u^2, so the same
        deflection does (u/u_ref)^2 as much; the gains go with (u_ref/u)^2 within the configured
        bounds, on a low-passed measured speed. Returns the present scale (1 when off)."""
        if not self.sched_on:
            if self.scale != 1.0:
                self._apply_scale(1.0)
            return 1.0
        if not self._have_speed or not math.isfinite(self.speed_filt):
            self.speed_filt = u
            self._have_speed = True
        elif math.isfinite(u):
            self.speed_filt += dt / (self.sched_tau + dt) * (u - self.speed_filt)
        v = self.speed_filt if self.speed_filt > 0.05 else 0.05
        r = self.sched_ref / v
        k = r * r
        k = self.sched_lo if k < self.sched_lo else (self.sched_hi if k > self.sched_hi else k)
        if abs(k - self.scale) > 0.005 * self.scale:       # re-set gains only on a real change
            self._apply_scale(k)
        return self.scale

    def force_scale(self) -> float:
        """(u/u_ref)^2 on the scheduler's filtered speed, within [0, 4] (1 when the schedule is off):
        how much force a degree of plane makes now against one at the reference speed."""
        if not self.sched_on:
            return 1.0
        k = self.speed_filt / self.sched_ref
        k *= k
        return 4.0 if k > 4.0 else k

    def thrust(self, speed_set: float, u: float, dt: float, brake: bool = True) -> float:
        """Speed PI. Reverse thrust (braking, ``thrust.min`` < 0) only once the vehicle is more than
        ``brake_margin_mps`` over its set speed, until it is back under it: braking wastes energy
        (a reversed propeller is inefficient), so small overspeeds are left to the drag."""
        pid = self.thrust_pid
        over = u - speed_set
        if self.thrust_min < 0.0:
            if not brake:
                self.braking = False
            elif self.braking:
                self.braking = over > 0.0
            else:
                self.braking = over > self.brake_margin
            lo = self.thrust_min if self.braking else 0.0
            if pid.out_min != lo:
                pid.out_min = lo
                if pid.i < lo:
                    pid.i = lo
        return pid.step(speed_set - u, u, dt, meas_rate=0.0)

    def depth(self, depth_set: float, depth: float, z_rate: float, dt: float, depth_rate_set: float = 0.0,
              hold_integrator: bool = False) -> float:
        # the PID's output is a downward-force demand; the planes' sign is the opposite. The D
        # term acts on the vertical speed relative to the set point's own rate (zero for a
        # fixed depth, the seabed's rate when following it). ``hold_integrator``: the set point
        # is a carrot short of the real one (the error is not the loop's to integrate)
        self.alpha_f = -self.depth_pid.step(depth_set - depth, depth, dt, meas_rate=z_rate - depth_rate_set,
                                            hold_integrator=hold_integrator)
        return self.alpha_f

    def pitch(self, pitch_set: float, pitch: float, q: float, dt: float) -> float:
        self.alpha_pitch = -self.pitch_pid.step(pitch_set - pitch, pitch, dt, meas_rate=q)
        return self.alpha_pitch

    def heading(self, heading_set: float, heading: float, r: float, dt: float) -> float:
        self.alpha_heading = -self.heading_pid.step(wrap_pi(heading_set - heading), heading, dt, meas_rate=r)
        return self.alpha_heading

    def mix(self, fins: list[float], alpha_f: float, alpha_pitch: float, alpha_heading: float) -> None:
        """Write the six fin commands (Eqs. 3.3-3.4), each within the deflection limit. ``pitch_first``:
        where pitch and heading together ask more of a diagonal than the limit, the pitch share is
        kept and the heading share cut to what is left (as PX4's and ArduPilot's mixers put roll and
        pitch before yaw), except ``fins.yaw_reserve_deg`` that the heading always keeps; otherwise
        each diagonal is clipped alone, as the thesis' model does, and a saturated turn takes the
        pitch share with it (a1 at the limit, a2 at 0 in a diving turn)."""
        lim = self.fin_limit
        if self.pitch_first:
            # the heading keeps up to yaw_reserve of each diagonal, whatever pitch asks: a vehicle
            # at low speed with its stern planes pinned in pitch otherwise cannot steer (180 -> 120 m
            # at 0.8 m/s: all four stern fins at -20 deg for 880 s and the heading frozen)
            ha = alpha_heading if alpha_heading >= 0.0 else -alpha_heading
            keep = ha if ha < self.yaw_reserve else self.yaw_reserve
            pl = lim - keep
            p = min(max(alpha_pitch, -pl), pl)
            room = lim - (p if p >= 0.0 else -p)
            h = min(max(alpha_heading, -room), room)
            a1 = p + h
            a2 = p - h
        else:
            a1 = alpha_pitch + alpha_heading
            a2 = alpha_pitch - alpha_heading
        for i in self.fore:
            fins[i] = min(max(alpha_f, -lim), lim)
        for i in self.aft_1:
            fins[i] = min(max(a1, -lim), lim)
        for i in self.aft_2:
            fins[i] = min(max(a2, -lim), lim)

    def reset(self) -> None:
        for pid in (self.thrust_pid, self.depth_pid, self.pitch_pid, self.heading_pid):
            pid.reset()
