"""The actuators: six hydroplanes and the thruster, each saturated, rate-limited and lagged.

Config slices: ``vehicle.planes`` and ``vehicle.thruster``. The plant's dynamics read the fins'
geometry and the planes' section table from here; ``update`` advances every actuator by one step
on the commands as received (``Commands``, the DBC's actuator frames).
"""

from __future__ import annotations

import math

from plant_sim.foil import SectionTable

DEG = math.pi / 180.0


class Commands:
    """Actuator commands as the plant receives them (the DBC's actuator frames)."""

    __slots__ = ("thrust", "planes", "vbs")

    def __init__(self, n_planes: int, n_tanks: int) -> None:
        from plant_sim.vbs import VbsCommand

        self.thrust = 0.0
        self.planes = [0.0] * n_planes  # rad, one per fin
        self.vbs = [VbsCommand() for _ in range(n_tanks)]


class Actuators:
    """Planes (Section 3.2, Fig. 3.6) and thruster (Section 3.1) with their state."""

    def __init__(self, planes: dict, thruster: dict, dt: float, thrust0: float) -> None:
        pl = planes
        self.dt = dt
        self.section = SectionTable.from_csv(pl["section_table"])
        # typed as they are read (float()): the native build then keeps them unboxed
        self.plane_area = float(pl["span"] * pl["chord"])
        self.plate_cd = float(pl["plate_cd"])
        self.plane_max = float(pl["max_angle_deg"] * DEG)
        self.plane_rate = float(pl["rate_limit_deg_s"] * DEG)
        self.plane_lag = math.exp(-pl["lag_rad_s"] * dt)
        self.hold_power = float(pl["hold_power"])
        self.arm = float(pl["actuation_arm"])
        fins: list[tuple[float, float, float, float, float]] = []
        names = []
        groups = []
        for gi, grp in enumerate(pl["groups"]):
            for phi_deg in grp["fins_deg"]:
                phi = phi_deg * DEG
                cy, sz = math.cos(phi), math.sin(phi)
                ny, nz = -sz, cy          # a unit normal to the span axis in the y-z plane
                if nz > 1e-9 or (abs(nz) <= 1e-9 and ny < 0.0):
                    ny, nz = -ny, -nz     # positive deflection pushes up (vertical fins: starboard)
                rad = float(pl["force_radius"])
                fins.append((float(grp["x"]), rad * cy, rad * sz, ny, nz))
                names.append(f"{grp['name']}_{int(round(phi_deg))}")
                groups.append(gi)
        self.fins = tuple(fins)
        self.fin_names = tuple(names)
        self.fin_group = tuple(groups)
        self.group_names = tuple(g["name"] for g in pl["groups"])
        self.fin_is_fore = tuple(self.group_names[g].startswith("fore") for g in self.fin_group)
        n_fins = len(fins)
        self.plane_angle = [0.0] * n_fins        # actual deflection (rad)
        self.plane_ramp = [0.0] * n_fins         # rate-limited command before the lag
        self.plane_rate_now = [0.0] * n_fins     # d(angle)/dt over the last step
        self.plane_normal_force = [0.0] * n_fins  # each fin's F_Y (Eq. 2.53), kept by the dynamics

        th = thruster
        self.thrust_min, self.thrust_max = float(th["min_thrust"]), float(th["max_thrust"])
        self.thrust_lag = math.exp(-th["lag_rad_s"] * dt)
        self.thrust_eff = float(th["efficiency"])
        self.thrust_eff_rev = float(th["reverse_efficiency"])
        self.thrust = float(thrust0)

    def update(self, cmd: Commands) -> None:
        """One step: thrust saturated, then the lag 10/(s+10); planes saturated, rate limited,
        then the lag 2/(s+2). A non-finite command holds the last one."""
        dt = self.dt
        tc = cmd.thrust
        if not math.isfinite(tc):
            tc = 0.0
        tc = min(max(tc, self.thrust_min), self.thrust_max)
        a = self.thrust_lag
        self.thrust = a * self.thrust + (1.0 - a) * tc
        lim = self.plane_max
        step = self.plane_rate * dt
        a = self.plane_lag
        b = 1.0 - a
        ramps = self.plane_ramp
        angles = self.plane_angle
        rates = self.plane_rate_now
        inv_dt = 1.0 / dt
        i = 0
        for c in cmd.planes:
            ramp = ramps[i]
            if not (c == c and -1e9 < c < 1e9):        # NaN or inf: hold the last command
                c = ramp
            if c > lim:
                c = lim
            elif c < -lim:
                c = -lim
            d = c - ramp
            if d > step:
                d = step
            elif d < -step:
                d = -step
            ramp += d
            ramps[i] = ramp
            old = angles[i]
            new = a * old + b * ramp
            angles[i] = new
            rates[i] = (new - old) * inv_dt
            i += 1
