"""Sensor models: white noise, bias, latency and dropouts per channel, from one seeded generator.

All imperfections are zero in the shipped config, in which case a channel returns the true
value unchanged and costs one attribute test. Latency is a ring buffer of past true values
sized once at start; nothing is allocated per sample.
"""

from __future__ import annotations

import math
import random
from typing import TYPE_CHECKING, Final

from plant_sim.kinematics import body_to_ned, ned_to_body, quat_to_euler, vec3

if TYPE_CHECKING:
    from plant_sim.plant import Plant
    from plant_sim.seabed import Seabed


TWO_PI: Final = 2.0 * math.pi


class Normal:
    """Draws of ``random.Random``: ``gauss`` is CPython's own (Box-Muller, the second of each pair
    kept for the next call), the same values in the same order, written here so that the native
    build calls it without the interpreter. Every gauss of one generator must come through here."""

    __slots__ = ("rng", "_next", "_has_next")

    def __init__(self, seed: int) -> None:
        self.rng = random.Random(seed)
        self._next = 0.0
        self._has_next = False

    def random(self) -> float:
        return self.rng.random()

    def gauss(self, mu: float, sigma: float) -> float:
        if self._has_next:
            z = self._next
            self._has_next = False
        else:
            rnd = self.rng
            x2pi = rnd.random() * TWO_PI
            g2rad = math.sqrt(-2.0 * math.log(1.0 - rnd.random()))
            z = math.cos(x2pi) * g2rad
            self._next = math.sin(x2pi) * g2rad
            self._has_next = True
        return mu + z * sigma


class Channel:
    """One measured quantity (or a fixed-size group of them, e.g. three rates)."""

    __slots__ = ("ideal", "noise", "bias", "delay", "dropout", "_rng", "_buf", "_head", "_width",
                 "_filled", "valid")

    def __init__(self, cfg: dict, width: int, dt_us: int, rng: Normal) -> None:
        # typed as they are read (float()): the native build then keeps them unboxed
        self.noise = float(cfg["noise_std"])
        self.bias = float(cfg["bias"])
        self.dropout = float(cfg["dropout"])
        self.delay = int(round(cfg["latency_ms"] * 1000.0 / dt_us))
        self.ideal = self.noise == 0.0 and self.bias == 0.0 and self.delay == 0 and self.dropout == 0.0
        self._rng = rng
        self._width = width
        self._buf = [[0.0] * width for _ in range(self.delay + 1)]
        self._head = 0
        self._filled = 0
        self.valid = True

    def sample(self, true: list[float], out: list[float]) -> bool:
        """Fill ``out`` with the measurement of ``true``; returns (and stores) validity."""
        if self.ideal:
            for i in range(self._width):
                out[i] = true[i]
            self.valid = True
            return True
        src = true
        if self.delay:
            buf = self._buf
            slot = buf[self._head]
            for i in range(self._width):
                slot[i] = true[i]
            self._head = (self._head + 1) % len(buf)
            if self._filled < self.delay:
                self._filled += 1
                self.valid = False
                return False
            src = buf[self._head]
        rng = self._rng
        for i in range(self._width):
            v = src[i] + self.bias
            if self.noise:
                v += rng.gauss(0.0, self.noise)
            out[i] = v
        self.valid = not (self.dropout and rng.random() < self.dropout)
        return self.valid


class SensorFrame:
    """The plant's measurements at one time, as the bus frames carry them (SI units)."""

    __slots__ = ("t_us", "pressure", "depth", "depth_valid", "altitude", "altitude_valid",
                 "roll", "pitch", "yaw", "attitude_valid", "p", "q", "r", "rates_valid",
                 "u", "v", "w", "velocity_valid", "north", "east", "down", "position_valid",
                 "tank_p_air", "tank_p_charge", "tank_water", "tank_flow", "tank_valid",
                 "energy_used", "power", "beams", "forward", "dvl_lock", "u_water", "v_water", "w_water",
                 "fix_new", "fix_source", "fix_north", "fix_east", "fix_age_us", "fix_sigma", "fix_seq")

    def __init__(self, n_tanks: int) -> None:
        self.t_us = 0
        self.pressure = self.depth = self.altitude = 0.0
        self.roll = self.pitch = self.yaw = 0.0
        self.p = self.q = self.r = 0.0
        self.u = self.v = self.w = 0.0
        self.north = self.east = self.down = 0.0
        self.depth_valid = self.altitude_valid = self.attitude_valid = True
        self.rates_valid = self.velocity_valid = self.position_valid = True
        self.tank_p_air = [0.0] * n_tanks
        self.tank_p_charge = [0.0] * n_tanks
        self.tank_water = [0.0] * n_tanks
        self.tank_flow = [0.0] * n_tanks
        self.tank_valid = [True] * n_tanks
        self.energy_used = 0.0
        self.power = 0.0
        self.beams = [-1.0] * 4        # DVL beam ranges fore, aft, port, starboard (m); -1: no return
        self.forward = [-1.0] * 8      # forward sonar beam ranges (m), as many as it has; -1: no return
        self.dvl_lock = 1              # the DVL: 1 bottom lock, 2 water track only, 0 neither (NAV_DVL)
        self.u_water = self.v_water = self.w_water = 0.0     # water-track velocity, body axes (m/s)
        self.fix_new = False           # a position fix this step (GPS at the surface, USBL when it arrives)
        self.fix_source = 0            # 1 GPS, 2 USBL (NAV_FIX_INFO)
        self.fix_north = self.fix_east = 0.0
        self.fix_age_us = 0            # how old the fix is on arrival (the acoustic path of a USBL fix)
        self.fix_sigma = 0.0           # its stated 1-sigma per axis (m)
        self.fix_seq = 0


class SensorSuite:
    """Every sensor channel of the vehicle, sampled once per plant step."""

    __slots__ = ("depth", "altitude", "attitude", "rates", "velocity", "position", "tank_pressure",
                 "water_volume", "flow", "max_range", "beam_vertical", "all_ideal", "altimeter_every", "_t1",
                 "_t2", "_t3", "_o1", "_o2", "_o3", "dvl", "fwd", "dvl_dirs", "dvl_range", "fwd_dirs", "fwd_range",
                 "fwd_depressions",
                 "_t4", "_o4", "_t8", "_o8", "heading_offset", "dvl_k", "dvl_c", "dvl_s", "dvl_errors",
                 "min_beams", "water_velocity", "_tw", "_ow", "nav_rng", "gps_every", "gps_depth", "gps_ttff_us",
                 "gps_sigma", "surfaced_us", "usbl_on", "usbl_every_us", "usbl_next_us", "usbl_ship", "usbl_frac",
                 "usbl_min", "usbl_latency_us", "usbl_drop", "usbl_c", "usbl_fix", "usbl_due_us", "fix_seq",
                 "gps_fixes", "dt_us")

    def __init__(self, cfg: dict, n_tanks: int, dt_us: int) -> None:
        rng = Normal(cfg["seed"])
        ch = cfg["channels"]
        self.depth = Channel(ch["depth"], 1, dt_us, rng)
        self.altitude = Channel(ch["altitude"], 1, dt_us, rng)
        self.attitude = Channel(ch["attitude"], 3, dt_us, rng)
        self.rates = Channel(ch["rates"], 3, dt_us, rng)
        self.velocity = Channel(ch["velocity"], 3, dt_us, rng)
        self.position = Channel(ch["position"], 3, dt_us, rng)
        self.tank_pressure = [Channel(ch["tank_pressure"], 2, dt_us, rng) for _ in range(n_tanks)]
        self.water_volume = [Channel(ch["water_volume"], 1, dt_us, rng) for _ in range(n_tanks)]
        self.flow = [Channel(ch["flow"], 1, dt_us, rng) for _ in range(n_tanks)]
        self.dvl = Channel(ch["dvl_beams"], 4, dt_us, rng)
        self.fwd = Channel(ch["forward_range"], len(cfg["forward_sonar"]["depressions_deg"]), dt_us, rng)
        b = math.radians(cfg["dvl"]["beam_angle_deg"])
        sb, cb = math.sin(b), math.cos(b)
        self.dvl_dirs = ((sb, 0.0, cb), (-sb, 0.0, cb), (0.0, -sb, cb), (0.0, sb, cb))   # body frame
        self.dvl_range = float(cfg["dvl"]["max_range"])
        self.fwd_depressions = tuple(math.radians(d) for d in cfg["forward_sonar"]["depressions_deg"])
        self.fwd_dirs = tuple((math.cos(d), 0.0, math.sin(d)) for d in self.fwd_depressions)
        self.fwd_range = float(cfg["forward_sonar"]["max_range"])
        self._t4, self._o4 = [0.0] * 4, [0.0] * 4
        self._t8, self._o8 = [0.0] * len(self.fwd_dirs), [0.0] * len(self.fwd_dirs)
        self.max_range = float(cfg["altimeter_max_range"])
        self.altimeter_every = max(1, int(round(1e6 / (cfg["altimeter_rate_hz"] * dt_us))))
        self.beam_vertical = cfg["altimeter_beam"] == "vertical"
        self.all_ideal = all(c.ideal for c in (self.depth, self.altitude, self.attitude, self.rates,
                                                self.velocity, self.position, *self.tank_pressure,
                                                *self.water_volume, *self.flow, self.dvl, self.fwd))
        self._t1, self._t2, self._t3 = [0.0], [0.0, 0.0], [0.0, 0.0, 0.0]
        self._o1, self._o2, self._o3 = [0.0], [0.0, 0.0], [0.0, 0.0, 0.0]
        # navigation sensors (their errors default to none: the thesis' perfect sensors), drawn from a
        # generator of their own, so that the fixes leave the other channels' noise as it was
        self.dt_us = dt_us
        self.nav_rng = Normal(cfg["seed"] + 7919)
        ah = cfg["ahrs"]
        self.heading_offset = math.radians(ah["heading_bias_deg"] - ah["magnetic_variation_deg"])
        dv = cfg["dvl"]
        mis = math.radians(dv["misalignment_deg"])
        self.dvl_k = 1.0 + float(dv["scale_factor"])
        self.dvl_c, self.dvl_s = math.cos(mis), math.sin(mis)
        self.dvl_errors = dv["scale_factor"] != 0.0 or mis != 0.0
        self.min_beams = int(dv["min_beams"])
        self.water_velocity = Channel(ch["water_velocity"], 3, dt_us, rng)
        self._tw, self._ow = [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]
        g = cfg["gps"]
        self.gps_every = max(1, int(round(1e6 / (g["rate_hz"] * dt_us))))
        self.gps_depth = float(g["antenna_depth_m"])
        self.gps_ttff_us = int(g["time_to_fix_s"] * 1e6)
        self.gps_sigma = float(g["noise_m"])
        self.surfaced_us = 0
        self.gps_fixes = 0                       # GPS fixes sent so far (the records' gps_fixes)
        u = cfg["usbl"]
        self.usbl_on = bool(u["enabled"])
        self.usbl_every_us = int(u["interval_s"] * 1e6)
        self.usbl_next_us = self.usbl_every_us
        self.usbl_ship = vec3(u["ship_ned"])
        self.usbl_frac, self.usbl_min = float(u["noise_fraction"]), float(u["noise_min_m"])
        self.usbl_latency_us = int(u["latency_s"] * 1e6)
        self.usbl_drop = float(u["dropout"])
        self.usbl_c = float(u["sound_speed"])
        self.usbl_fix = [0.0, 0.0, 0.0, 0.0]     # north, east, sigma, the time it is of (us): one in flight
        self.usbl_due_us = -1
        self.fix_seq = 0

    # -- sampling: the plant's true state through every channel, into its SensorFrame ----------------

    def altitude_true(self, seabed: Seabed, pos: list[float], quat: list[float]) -> float:
        """Range along the altimeter beam to the seabed, or -1 when out of range."""
        q0, q1, q2, q3 = quat
        if self.beam_vertical:
            dx, dy, dz = 0.0, 0.0, 1.0
        else:
            dx = 2.0 * (q1 * q3 + q0 * q2)
            dy = 2.0 * (q2 * q3 - q0 * q1)
            dz = 1.0 - 2.0 * (q1 * q1 + q2 * q2)
        x, y, z = pos
        r = seabed.range_along(x, y, z, dx, dy, dz, self.max_range)
        if r < 0.0:
            # the fixed-point iteration gives up where the beam is steep to the seabed (a pitched
            # hull over a slope): the ray cast finds it if it is there
            r = seabed.ray(x, y, z, dx, dy, dz, self.max_range)
        return r

    def beams_true(self, seabed: Seabed, pos: list[float], quat: list[float], out: list[float],
                   fwd: list[float] | None = None) -> None:
        """The four DVL beam ranges into ``out`` and the forward sonar's into ``fwd``; -1: none."""
        q0, q1, q2, q3 = quat
        x, y, z = pos
        for i, d in enumerate(self.dvl_dirs):
            nx, ny, nz = body_to_ned(q0, q1, q2, q3, d[0], d[1], d[2])
            out[i] = seabed.ray(x, y, z, nx, ny, nz, self.dvl_range)
        if fwd is not None:
            for i, d in enumerate(self.fwd_dirs):
                nx, ny, nz = body_to_ned(q0, q1, q2, q3, d[0], d[1], d[2])
                fwd[i] = seabed.ray(x, y, z, nx, ny, nz, self.fwd_range)

    def _sample_beams(self, p: Plant, f: SensorFrame) -> None:
        if self.all_ideal:
            self.beams_true(p.seabed, p.pos, p.quat, f.beams, f.forward)
            return
        t4, o4, t8, o8 = self._t4, self._o4, self._t8, self._o8
        self.beams_true(p.seabed, p.pos, p.quat, t4, t8)
        ok = self.dvl.sample(t4, o4)
        for i in range(4):
            f.beams[i] = o4[i] if ok and t4[i] >= 0.0 and o4[i] >= 0.0 else -1.0
        ok = self.fwd.sample(t8, o8)
        for i in range(len(t8)):
            f.forward[i] = o8[i] if ok and t8[i] >= 0.0 and o8[i] >= 0.0 else -1.0

    def sample(self, p: Plant, f: SensorFrame) -> SensorFrame:
        """The plant's state of this step through every channel, into ``f``."""
        f.t_us = p.t_us
        if self.all_ideal:
            return self._sample_ideal(p, f)
        t1, o1, t3, o3, t2, o2 = self._t1, self._o1, self._t3, self._o3, self._t2, self._o2
        t1[0] = p.pos[2]
        f.depth_valid = self.depth.sample(t1, o1)
        f.depth = o1[0]
        f.pressure = p.sea.pressure(o1[0])
        if p.step_index % self.altimeter_every == 0:
            alt = self.altitude_true(p.seabed, p.pos, p.quat)
            t1[0] = alt
            f.altitude_valid = self.altitude.sample(t1, o1) and alt >= 0.0
            f.altitude = o1[0] if alt >= 0.0 else -1.0
            self._sample_beams(p, f)
        qt = p.quat
        t3[0], t3[1], t3[2] = quat_to_euler(qt[0], qt[1], qt[2], qt[3])
        f.attitude_valid = self.attitude.sample(t3, o3)
        f.roll, f.pitch, f.yaw = o3
        nu = p.nu
        t3[0], t3[1], t3[2] = nu[3], nu[4], nu[5]
        f.rates_valid = self.rates.sample(t3, o3)
        f.p, f.q, f.r = o3
        t3[0], t3[1], t3[2] = nu[0], nu[1], nu[2]
        f.velocity_valid = self.velocity.sample(t3, o3)
        f.u, f.v, f.w = o3
        t3[0], t3[1], t3[2] = p.pos
        f.position_valid = self.position.sample(t3, o3)
        f.north, f.east, f.down = o3
        for i, t in enumerate(p.tanks):
            t2[0], t2[1] = t.p_a, t.p_c
            ok = self.tank_pressure[i].sample(t2, o2)
            f.tank_p_air[i], f.tank_p_charge[i] = o2
            t1[0] = t.v_w
            ok = self.water_volume[i].sample(t1, o1) and ok
            f.tank_water[i] = o1[0]
            t1[0] = t.q_pump + t.q_ff
            ok = self.flow[i].sample(t1, o1) and ok
            f.tank_flow[i] = o1[0]
            f.tank_valid[i] = ok
        f.energy_used = p.pwr.e_total
        f.power = p.pwr.p_total
        self._sample_nav(p, f)
        return f

    def _sample_ideal(self, p: Plant, f: SensorFrame) -> SensorFrame:
        """The true state, as perfect sensors give it (the shipped default)."""
        x, y, z = p.pos
        f.depth = z
        f.pressure = p.sea.pressure(z)
        f.depth_valid = True
        if p.step_index % self.altimeter_every == 0:     # a ping; held in between
            alt = self.altitude_true(p.seabed, p.pos, p.quat)
            f.altitude = alt
            f.altitude_valid = alt >= 0.0
            self._sample_beams(p, f)
        qt = p.quat
        f.roll, f.pitch, f.yaw = quat_to_euler(qt[0], qt[1], qt[2], qt[3])
        f.attitude_valid = True
        nu = p.nu
        f.u, f.v, f.w, f.p, f.q, f.r = nu
        f.velocity_valid = f.rates_valid = True
        f.north, f.east, f.down = x, y, z
        f.position_valid = True
        i = 0
        for t in p.tanks:
            f.tank_p_air[i] = t.p_a
            f.tank_p_charge[i] = t.p_c
            f.tank_water[i] = t.v_w
            f.tank_flow[i] = t.q_pump + t.q_ff
            f.tank_valid[i] = True
            i += 1
        f.energy_used = p.pwr.e_total
        f.power = p.pwr.p_total
        self._sample_nav(p, f)
        return f

    def _sample_nav(self, p: Plant, f: SensorFrame) -> None:
        """The navigation sensors of this step: the AHRS heading's error, the DVL's errors, its lock
        and water track, a GPS fix at the surface, a USBL fix when one arrives."""
        if self.heading_offset:
            y = f.yaw + self.heading_offset
            f.yaw = y - 2.0 * math.pi if y > math.pi else (y + 2.0 * math.pi if y < -math.pi else y)
        k, c, sn = self.dvl_k, self.dvl_c, self.dvl_s
        if self.dvl_errors:
            u, v = f.u, f.v
            f.u, f.v, f.w = k * (c * u - sn * v), k * (sn * u + c * v), k * f.w
        n = 0
        for r in f.beams:
            if r >= 0.0:
                n += 1
        z = p.pos[2]
        f.dvl_lock = 1 if n >= self.min_beams else (2 if z > 2.0 else 0)
        # water track: the velocity through the water, body axes (the current turned into them)
        nu = p.nu
        cn, ce, cd = p.current_ned
        if cn or ce or cd:
            ub, vb, wb = ned_to_body(p.quat[0], p.quat[1], p.quat[2], p.quat[3], cn, ce, cd)
        else:
            ub = vb = wb = 0.0
        ur, vr, wr = nu[0] - ub, nu[1] - vb, nu[2] - wb
        if self.dvl_errors:
            ur, vr, wr = k * (c * ur - sn * vr), k * (sn * ur + c * vr), k * wr
        tw, ow = self._tw, self._ow
        tw[0], tw[1], tw[2] = ur, vr, wr
        if not self.water_velocity.sample(tw, ow) and f.dvl_lock == 2:
            f.dvl_lock = 0
        f.u_water, f.v_water, f.w_water = ow[0], ow[1], ow[2]
        if f.dvl_lock == 2:
            # no bottom: the DVL's velocity output is its water track (a DVL has no velocity over
            # ground without the bottom; NAV_VELOCITY said the truth here before)
            f.u, f.v, f.w = ow[0], ow[1], ow[2]
        # position fixes: at most one a step (a GPS fix first; a USBL fix that is due waits a step)
        f.fix_new = False
        t = p.t_us
        if z <= self.gps_depth:
            self.surfaced_us += self.dt_us
            if self.surfaced_us >= self.gps_ttff_us and p.step_index % self.gps_every == 0:
                g = self.gps_sigma
                rng = self.nav_rng
                self._fix(f, 1, p.pos[0] + (rng.gauss(0.0, g) if g else 0.0),
                          p.pos[1] + (rng.gauss(0.0, g) if g else 0.0), g, 0)
        else:
            self.surfaced_us = 0
        if not self.usbl_on:
            return
        if self.usbl_due_us < 0 and t >= self.usbl_next_us:
            self.usbl_next_us += self.usbl_every_us
            sx, sy, sz = self.usbl_ship
            dx, dy, dz = p.pos[0] - sx, p.pos[1] - sy, z - sz
            slant = math.sqrt(dx * dx + dy * dy + dz * dz)
            rng = self.nav_rng
            if rng.random() >= self.usbl_drop:
                sig = self.usbl_frac * slant
                if sig < self.usbl_min:
                    sig = self.usbl_min
                fx = self.usbl_fix
                fx[0], fx[1] = p.pos[0] + rng.gauss(0.0, sig), p.pos[1] + rng.gauss(0.0, sig)
                fx[2], fx[3] = sig, float(t)
                # the reply's way back to the ship, the processing, the modem's way down
                self.usbl_due_us = t + int(2.0 * slant / self.usbl_c * 1e6) + self.usbl_latency_us
        if 0 <= self.usbl_due_us <= t and not f.fix_new:
            fx = self.usbl_fix
            self._fix(f, 2, fx[0], fx[1], fx[2], t - int(fx[3]))
            self.usbl_due_us = -1

    def _fix(self, f: SensorFrame, source: int, north: float, east: float, sigma: float, age_us: int) -> None:
        self.fix_seq = (self.fix_seq + 1) & 0xFF
        if source == 1:
            self.gps_fixes += 1
        f.fix_new = True
        f.fix_source, f.fix_north, f.fix_east, f.fix_sigma, f.fix_age_us = source, north, east, sigma, age_us
        f.fix_seq = self.fix_seq
