"""Trajectory recording in preallocated arrays (one row per plant step)."""

from __future__ import annotations

import numpy as np

from plant_sim.plant import Plant

COLUMNS = ("t", "north", "east", "depth", "roll", "pitch", "yaw", "u", "v", "w", "p", "q", "r",
           "fin0", "fin1", "fin2", "fin3", "fin4", "fin5", "thrust", "altitude", "seabed", "energy",
           "mass_fore", "mass_aft", "mode", "p_air_fore", "p_air_aft", "p_charge_fore", "p_charge_aft",
           "water_fore", "water_aft", "nav_north", "nav_east", "nav_sigma", "nav_sig_n", "nav_sig_e", "nav_rho",
           "gps_fixes", "dvl_lock")


class Recorder:
    """Time series in preallocated arrays (one row per plant step)."""

    def __init__(self, n: int) -> None:
        self.data = np.zeros((n + 1, len(COLUMNS)))
        self.n = 0

    def record(self, plant: Plant, ap: object | None, nav: tuple[float, ...] | None = None) -> None:
        """One row. ``nav`` is the autopilot's navigation estimate as the plant node last received it
        (AP_NAV, AP_NAV_STATUS, AP_NAV_COV: ``PlantNode.nav_estimate``), the same in one process and
        over a bus; NaN before the first. ``gps_fixes`` counts the GPS fixes the plant has sent; ``dvl_lock`` is the
        DVL's lock as sent (NAV_DVL: 0 none, 1 bottom, 2 water)."""
        if self.n >= len(self.data):
            return
        row = self.data[self.n]
        x, y, z = plant.pos
        roll, pitch, yaw = plant.euler()
        row[0] = plant.t_us * 1e-6
        row[1:4] = (x, y, z)
        row[4:7] = (roll, pitch, yaw)
        row[7:13] = plant.nu
        row[13:19] = plant.plane_angle
        row[19] = plant.thrust
        row[20] = plant.altitude_true()
        row[21] = plant.seabed.depth(x, y)
        row[22] = plant.energy_total()
        row[23] = plant.tanks[0].mass if plant.tanks else 0.0
        row[24] = plant.tanks[1].mass if len(plant.tanks) > 1 else 0.0
        row[25] = ap.mode.number if ap is not None else -1
        if len(plant.tanks) > 1:
            t0, t1 = plant.tanks[0], plant.tanks[1]
            row[26], row[27], row[28], row[29] = t0.p_a, t1.p_a, t0.p_c, t1.p_c
            row[30], row[31] = t0.v_w * 1e3, t1.v_w * 1e3          # litres of water
        if nav is not None:
            row[32:38] = nav
        else:
            row[32:38] = np.nan
        row[38] = plant.sensors.gps_fixes
        row[39] = plant.frame.dvl_lock
        self.n += 1

    def col(self, name: str) -> np.ndarray:
        return self.data[: self.n, COLUMNS.index(name)]
