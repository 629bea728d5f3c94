"""Sensor models: white noise, bias, latency and dropouts per channel, from one seeded generator.

All imperfections are zero in the shipped config, in which case a channel returns the true
value unchanged and costs one attribute test. Latency is a ring buffer of past true values
sized once at start; nothing is allocated per sample.
"""

from __future__ import annotations

import math
import random
from typing import TYPE_CHECKING

from plant_sim.kinematics import body_to_ned, quat_to_euler

if TYPE_CHECKING:
    from plant_sim.plant import Plant
    from plant_sim.seabed import Seabed


class Channel:
    """One measured quantity (or a fixed-size group of them, e.g. three rates)."""

    __slots__ = ("ideal", "noise", "bias", "delay", "dropout", "_rng", "_buf", "_head", "_width",
                 "_filled", "valid")

    def __init__(self, cfg: dict, width: int, dt_us: int, rng: random.Random) -> None:
        self.noise = cfg["noise_std"]
        self.bias = cfg["bias"]
        self.dropout = cfg["dropout"]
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
                 "energy_used", "power", "beams", "forward")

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


class SensorSuite:
    """Every sensor channel of the vehicle, sampled once per plant step."""

    __slots__ = ("depth", "altitude", "attitude", "rates", "velocity", "position", "tank_pressure",
                 "water_volume", "flow", "max_range", "beam_vertical", "all_ideal", "altimeter_every", "_t1",
                 "_t2", "_t3", "_o1", "_o2", "_o3", "dvl", "fwd", "dvl_dirs", "dvl_range", "fwd_dirs", "fwd_range",
                 "fwd_depressions",
                 "_t4", "_o4", "_t8", "_o8")

    def __init__(self, cfg: dict, n_tanks: int, dt_us: int) -> None:
        rng = random.Random(cfg["seed"])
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
        self.dvl_range = cfg["dvl"]["max_range"]
        self.fwd_depressions = tuple(math.radians(d) for d in cfg["forward_sonar"]["depressions_deg"])
        self.fwd_dirs = tuple((math.cos(d), 0.0, math.sin(d)) for d in self.fwd_depressions)
        self.fwd_range = cfg["forward_sonar"]["max_range"]
        self._t4, self._o4 = [0.0] * 4, [0.0] * 4
        self._t8, self._o8 = [0.0] * len(self.fwd_dirs), [0.0] * len(self.fwd_dirs)
        self.max_range = cfg["altimeter_max_range"]
        self.altimeter_every = max(1, int(round(1e6 / (cfg["altimeter_rate_hz"] * dt_us))))
        self.beam_vertical = cfg["altimeter_beam"] == "vertical"
        self.all_ideal = all(c.ideal for c in (self.depth, self.altitude, self.attitude, self.rates,
                                                self.velocity, self.position, *self.tank_pressure,
                                                *self.water_volume, *self.flow, self.dvl, self.fwd))
        self._t1, self._t2, self._t3 = [0.0], [0.0, 0.0], [0.0, 0.0, 0.0]
        self._o1, self._o2, self._o3 = [0.0], [0.0, 0.0], [0.0, 0.0, 0.0]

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
        t3[0], t3[1], t3[2] = quat_to_euler(*p.quat)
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
        f.roll, f.pitch, f.yaw = quat_to_euler(*p.quat)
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
        return f
