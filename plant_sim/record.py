"""Trajectory recording in preallocated arrays (one row per plant step)."""

from __future__ import annotations

import math
import os
from array import array
from pathlib import Path
from typing import Any

import numpy as np

from plant_sim.plant import Plant

COLUMNS = ("t", "north", "east", "depth", "roll", "pitch", "yaw", "u", "v", "w", "p", "q", "r",
           "fin0", "fin1", "fin2", "fin3", "fin4", "fin5", "thrust", "altitude", "seabed", "energy",
           "mass_fore", "mass_aft", "mode", "p_air_fore", "p_air_aft", "p_charge_fore", "p_charge_aft",
           "water_fore", "water_aft", "nav_north", "nav_east", "nav_sigma", "nav_sig_n", "nav_sig_e", "nav_rho",
           "gps_fixes", "dvl_lock")


NCOL = len(COLUMNS)


class Recorder:
    """Time series in a preallocated buffer (one row per plant step), ``data`` an array view of it.

    Compiled with the loop (configs/native.py): a row is 40 numbers written into an
    ``array('d')``, where numpy's row assignments cost ~15 us a step (0.7 s of a 900 s scenario)."""

    def __init__(self, n: int) -> None:
        self._buf = array("d", bytes(8 * (n + 1) * NCOL))
        self.data: np.ndarray = np.frombuffer(self._buf, dtype=np.float64).reshape(n + 1, NCOL)
        self.n = 0

    def record(self, plant: Plant, ap: Any | None, nav: tuple[float, ...] | None = None) -> None:
        """One row. ``nav`` is the autopilot's navigation estimate as the plant node last received it
        (AP_NAV, AP_NAV_STATUS, AP_NAV_COV: ``PlantNode.nav_estimate``), the same in one process and
        over a bus; NaN before the first. ``gps_fixes`` counts the GPS fixes the plant has sent; ``dvl_lock`` is the
        DVL's lock as sent (NAV_DVL: 0 none, 1 bottom, 2 water)."""
        k = self.n * NCOL
        buf = self._buf
        if k + NCOL > len(buf):
            return
        x, y, z = plant.pos[0], plant.pos[1], plant.pos[2]
        roll, pitch, yaw = plant.euler()
        buf[k] = plant.t_us * 1e-6
        buf[k + 1], buf[k + 2], buf[k + 3] = x, y, z
        buf[k + 4], buf[k + 5], buf[k + 6] = roll, pitch, yaw
        nu = plant.nu
        for i in range(6):
            buf[k + 7 + i] = nu[i]
        fins = plant.plane_angle
        for i in range(6):
            buf[k + 13 + i] = fins[i]
        buf[k + 19] = plant.thrust
        buf[k + 20] = plant.altitude_true()
        buf[k + 21] = plant.seabed.depth(x, y)
        buf[k + 22] = plant.energy_total()
        tanks = plant.tanks
        buf[k + 23] = tanks[0].mass if tanks else 0.0
        buf[k + 24] = tanks[1].mass if len(tanks) > 1 else 0.0
        buf[k + 25] = float(ap.mode.number) if ap is not None else -1.0
        if len(tanks) > 1:
            t0, t1 = tanks[0], tanks[1]
            buf[k + 26], buf[k + 27], buf[k + 28], buf[k + 29] = t0.p_a, t1.p_a, t0.p_c, t1.p_c
            buf[k + 30], buf[k + 31] = t0.v_w * 1e3, t1.v_w * 1e3          # litres of water
        for i in range(6):
            buf[k + 32 + i] = nav[i] if nav is not None else math.nan
        buf[k + 38] = float(plant.sensors.gps_fixes)
        buf[k + 39] = float(plant.frame.dvl_lock)
        self.n += 1

    def col(self, name: str) -> np.ndarray:
        return self.data[: self.n, COLUMNS.index(name)]


RECORD_FORMATS = (".csv", ".npz")


def save(path: str | os.PathLike, data: np.ndarray) -> None:
    """Write a record by its file's extension: ``.csv`` (a header of :data:`COLUMNS`, each value
    to 19 significant digits, so it reads back to the bit) or ``.npz`` (numpy's own: the array and
    its column names, exact, ~100x cheaper to write and read than the CSV: what ``sil regress``
    keeps of each run)."""
    ext = Path(path).suffix.lower()
    if ext == ".npz":
        with open(path, "wb") as fh:               # np.savez would add '.npz' to a name without it
            np.savez(fh, data=data, columns=np.array(COLUMNS))
    elif ext == ".csv":
        np.savetxt(path, data, delimiter=",", header=",".join(COLUMNS), comments="")
    else:
        raise ValueError(f"{path}: a record is {' or '.join(RECORD_FORMATS)}, not {ext or 'no extension'}")


def load(path: str | os.PathLike) -> np.ndarray:
    """A record written by :func:`save` (either format), one row a step, columns :data:`COLUMNS`.
    A file of other columns (another version's) is refused, saying which."""
    p = Path(path)
    if p.suffix.lower() == ".npz":
        with np.load(p) as z:
            columns, data = tuple(str(c) for c in z["columns"]), z["data"]
    else:
        with open(p, encoding="utf-8") as fh:
            columns = tuple(fh.readline().strip().split(","))
        data = np.loadtxt(p, delimiter=",", skiprows=1, ndmin=2)
    if columns != COLUMNS:
        raise ValueError(f"{p}: its columns {','.join(columns)} are not this version's ({','.join(COLUMNS)})")
    return data


def find(folder: str | os.PathLike, name: str) -> Path | None:
    """``NAME.npz`` or ``NAME.csv`` in ``folder`` (sil regress keeps the first, sil run the second)."""
    for ext in RECORD_FORMATS[::-1]:
        p = Path(folder) / f"{name}{ext}"
        if p.exists():
            return p
    return None
