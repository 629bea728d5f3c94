"""The seabed ahead: slope along track from the DVL's four beams, and the profile ahead from the
forward echo sounder (as DUNE's BottomTracker uses forward range and slope).

Everything is in the *track frame*: level, along the heading (a, positive ahead), across it
(c, positive to starboard), depth down. Each update (the mode task's rate) turns the valid beam
ranges into seabed points relative to the vehicle, fits ``D = D0 + g a + h c`` by least squares
(three or more points with spread; the along-track slope alone from two), and low-passes the
slope. Forward-sounder returns are kept, with the distance flown, in a fixed ring: the profile
ahead. No allocation per update.
"""

from __future__ import annotations

import math

from autopilot.state import Sensors

RING = 64


class Terrain:
    __slots__ = ("beam_dirs", "slope", "slope_valid", "cross_slope", "n_points", "odometer", "tau",
                 "_ps", "_pd", "_head", "_count", "horizon", "ahead_s", "ahead_d", "n_ahead", "last_fwd_us",
                 "_pa", "_pc", "_pz", "raw_slope", "seabed_depth", "seabed_valid",
                 "wall_margin", "wall_sin", "_fx", "_fz", "_fl", "_pr", "ahead_raw",
                 "_pw", "wall_ahead", "_ft", "_ux", "_uz")

    def __init__(self, cfg: dict) -> None:
        self.slope = 0.0               # d depth / d a of the seabed (positive: deeper ahead), low-passed
        self.raw_slope = 0.0
        self.cross_slope = 0.0
        self.slope_valid = False
        self.seabed_depth = 0.0        # the fit's seabed depth under the vehicle (m)
        self.seabed_valid = False
        self.n_points = 0
        self.odometer = 0.0            # horizontal distance flown along track (m)
        self._ps = [0.0] * RING        # profile ahead: along-track position (odometer frame), seabed depth
        self._pd = [0.0] * RING
        self._pr = [0.0] * RING        # ... and the depth where the beam met it (no wall margin)
        self._pw = [False] * RING      # ... and whether it is on a wall whose top is not seen
        self.wall_ahead = math.inf     # the nearest such wall ahead (m along track)
        self._head = 0
        self._count = 0
        self.ahead_s = [0.0] * RING    # the points still ahead, filled by ahead(): distance from here
        self.ahead_d = [0.0] * RING
        self.ahead_raw = [0.0] * RING  # the seen depth (ahead_d has a wall's margin on)
        self.n_ahead = 0
        self.last_fwd_us = [-1] * 8
        self._pa = [0.0] * 5
        self._pc = [0.0] * 5
        self._pz = [0.0] * 5
        self._fx = [0.0] * 8           # this update's forward-sonar points (along track, depth, near level)
        self._fz = [0.0] * 8
        self._fl = [False] * 8
        self._ft = [0.0] * 8           # ... and the beam's vertical component
        self._ux = [0.0] * 8           # beams with no return this update: their direction
        self._uz = [0.0] * 8
        self.configure(cfg)

    def configure(self, cfg: dict) -> None:
        t = cfg["terrain"]
        b = math.radians(t["dvl_beam_angle_deg"])
        sb, cb = math.sin(b), math.cos(b)
        self.beam_dirs = ((sb, 0.0, cb), (-sb, 0.0, cb), (0.0, -sb, cb), (0.0, sb, cb))
        self.tau = t["slope_tau_s"]
        self.wall_margin = t["wall_margin_m"]
        self.wall_sin = math.sin(math.radians(t["wall_beam_deg"]))
        self.horizon = t["memory_m"]

    @staticmethod
    def _level(bx: float, by: float, bz: float, sr: float, cr: float, sp: float, cp: float) -> tuple:
        # body -> track frame: roll then pitch (the heading is the frame's own axis)
        vy = cr * by - sr * bz
        vz0 = sr * by + cr * bz
        return cp * bx + sp * vz0, vy, -sp * bx + cp * vz0

    def update(self, s: Sensors, dt: float, now_us: int) -> None:
        """One update from the sensors ``s`` (autopilot.state.Sensors)."""
        sr, cr = math.sin(s.roll), math.cos(s.roll)
        sp, cp = math.sin(s.pitch), math.cos(s.pitch)
        # distance flown along track, from the DVL's body velocity
        ground = s.u * cp + s.w * sp
        if math.isfinite(ground):
            self.odometer += ground * dt
        depth = s.depth
        pa, pc, pz = self._pa, self._pc, self._pz
        n = 0
        b = s.beams
        for i in range(4):
            r = b[i]
            if r > 0.0 and math.isfinite(r):
                bd = self.beam_dirs[i]
                vx, vy, vz = self._level(bd[0], bd[1], bd[2], sr, cr, sp, cp)
                pa[n], pc[n], pz[n] = r * vx, r * vy, depth + r * vz
                n += 1
        ar = s.altitude_range
        if ar > 0.0 and s.altitude_ok:
            vx, vy, vz = self._level(0.0, 0.0, 1.0, sr, cr, sp, cp)
            pa[n], pc[n], pz[n] = ar * vx, ar * vy, depth + ar * vz
            n += 1
        self.n_points = n
        g = _fit_slope(pa, pc, pz, n)
        if g is not None and math.isfinite(g[0]):
            self.raw_slope, self.cross_slope, self.seabed_depth = g
            self.seabed_valid = n >= 3
            if not self.slope_valid:
                self.slope = g[0]
                self.slope_valid = True
            else:
                self.slope += dt / (self.tau + dt) * (g[0] - self.slope)
        else:
            self.slope_valid = self.seabed_valid = False
        # each forward-sonar beam's new point, remembered where it lies along track
        tf, seen = s.t_forward, self.last_fwd_us
        fx, fz, fl, ft = self._fx, self._fz, self._fl, self._ft
        ux, uz = self._ux, self._uz
        m = n_up = 0
        for bi in range(len(tf)):
            if tf[bi] < 0 or tf[bi] == seen[bi]:
                continue
            seen[bi] = tf[bi]
            dep = s.forward_depression[bi]
            vx, vy, vz = self._level(math.cos(dep), 0.0, math.sin(dep), sr, cr, sp, cp)
            r = s.forward_range[bi]
            if r > 0.0 and math.isfinite(r):
                fx[m], fz[m], fl[m], ft[m] = r * vx, depth + r * vz, -self.wall_sin < vz < self.wall_sin, vz
                m += 1
            elif vx > 0.1:               # no return: the seabed is below this ray out to its range
                ux[n_up], uz[n_up] = vx, vz
                n_up += 1
        for j in range(m):
            d = fz[j]
            wall = False
            if fl[j]:
                # a near-level beam on a face that another beam meets nearly below it (steeper than
                # ~70 deg) is on a wall. If a beam above it passes over (no return), the top is
                # below that beam's ray: it is remembered there. Otherwise its top is not seen:
                # it is remembered wall_margin_m higher, so that the climb starts early enough
                for i in range(m):
                    if i != j and fz[i] > d + 1.0 and abs(fx[i] - fx[j]) < 0.35 * (fz[i] - d):
                        wall = True
                        break
                if wall:
                    top = -math.inf
                    for i in range(n_up):
                        if uz[i] < ft[j]:          # above this beam
                            t_ = depth + fx[j] * uz[i] / ux[i]
                            if t_ > top:
                                top = t_
                    if top > -math.inf:
                        d = top if top < d else d
                        wall = False
                    else:
                        d -= self.wall_margin
            k = self._head
            self._ps[k] = self.odometer + fx[j]
            self._pd[k] = d
            self._pr[k] = fz[j]
            self._pw[k] = wall
            self._head = (k + 1) % RING
            if self._count < RING:
                self._count += 1
        self._collect()

    def _collect(self) -> None:
        """Fill ahead_s/ahead_d with the remembered points still ahead (distance from here)."""
        m = 0
        odo = self.odometer
        wall = math.inf
        for j in range(self._count):
            x = self._ps[j] - odo
            if self._pw[j] and 0.0 < x < wall:
                wall = x
            if -2.0 < x < self.horizon:
                self.ahead_s[m] = x if x > 0.0 else 0.0
                self.ahead_d[m] = self._pd[j]
                self.ahead_raw[m] = self._pr[j]
                m += 1
        self.n_ahead = m
        self.wall_ahead = wall


def _fit_slope(a: list[float], c: list[float], z: list[float], n: int) -> tuple[float, float, float] | None:
    """Least squares of z = z0 + g a + h c over n points: (g, h, z0); h = 0 if the points have no
    spread across track; None if they have none along it."""
    if n < 2:
        return None
    ma = sum(a[i] for i in range(n)) / n
    mc = sum(c[i] for i in range(n)) / n
    mz = sum(z[i] for i in range(n)) / n
    saa = sac = scc = saz = scz = 0.0
    for i in range(n):
        da, dc, dz = a[i] - ma, c[i] - mc, z[i] - mz
        saa += da * da
        sac += da * dc
        scc += dc * dc
        saz += da * dz
        scz += dc * dz
    if saa < 1e-6:
        return None
    det = saa * scc - sac * sac
    if scc < 1e-6 or det < 1e-9:
        g = saz / saa
        return g, 0.0, mz - g * ma
    g = (scc * saz - sac * scz) / det
    h = (saa * scz - sac * saz) / det
    return g, h, mz - g * ma - h * mc
