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
    __slots__ = ("thrust_pid", "depth_pid", "pitch_pid", "heading_pid", "fin_limit", "fore", "aft_1", "aft_2",
                 "alpha_f", "alpha_pitch", "alpha_heading")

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
        self.configure(cfg)

    def configure(self, cfg: dict) -> None:
        """(Re)read gains and limits from ``cfg``, keeping the loops' state."""
        lim = cfg["fins"]["limit_deg"] * DEG
        self.fin_limit = lim
        t = cfg["thrust"]
        self.thrust_pid.set_gains(t["kp"], t["ki"], 0.0, t["min"], t["max"], i_limit=t["max"])
        d = cfg["depth"]
        self.depth_pid.set_gains(d["kp_deg_per_m"] * DEG, d["ki_deg_per_m_s"] * DEG, d["kd_deg_s_per_m"] * DEG,
                                 -lim, lim)
        p = cfg["pitch"]
        self.pitch_pid.set_gains(p["kp"], p["ki"], p["kd"], -lim, lim)
        h = cfg["heading"]
        self.heading_pid.set_gains(h["kp"], h["ki"], h["kd"], -lim, lim)

    def thrust(self, speed_set: float, u: float, dt: float) -> float:
        return self.thrust_pid.step(speed_set - u, u, dt, meas_rate=0.0)

    def depth(self, depth_set: float, depth: float, z_rate: float, dt: float, depth_rate_set: float = 0.0) -> float:
        # the PID's output is a downward-force demand; the planes' sign is the opposite. The D
        # term acts on the vertical speed relative to the set point's own rate (zero for a
        # fixed depth, the seabed's rate when following it).
        self.alpha_f = -self.depth_pid.step(depth_set - depth, depth, dt, meas_rate=z_rate - depth_rate_set)
        return self.alpha_f

    def pitch(self, pitch_set: float, pitch: float, q: float, dt: float) -> float:
        self.alpha_pitch = -self.pitch_pid.step(pitch_set - pitch, pitch, dt, meas_rate=q)
        return self.alpha_pitch

    def heading(self, heading_set: float, heading: float, r: float, dt: float) -> float:
        self.alpha_heading = -self.heading_pid.step(wrap_pi(heading_set - heading), heading, dt, meas_rate=r)
        return self.alpha_heading

    def mix(self, fins: list[float], alpha_f: float, alpha_pitch: float, alpha_heading: float) -> None:
        """Write the six fin commands (Eqs. 3.3-3.4), each within the deflection limit."""
        lim = self.fin_limit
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
