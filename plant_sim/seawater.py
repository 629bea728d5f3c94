"""Seawater density and pressure against depth, tabulated once at start-up.

With ``model: teos10`` the in-situ density comes from TEOS-10 (``gsw``) over the configured
temperature / practical-salinity profile; pressure is integrated from that density with the
configured gravity, so hydrostatics, the pressure sensor and the VBS all see one consistent
sea.  Lookups in the step are list indexing and one multiply-add: no numpy, no gsw.
"""

from __future__ import annotations

import bisect
import math
from collections.abc import Sequence


class Seawater:
    """Density rho(z) and absolute pressure P(z) on a 1 m grid from the surface down."""

    __slots__ = ("gravity", "atmosphere", "max_depth", "_rho", "_p", "_step", "_inv_step", "_n",
                 "surface_density")

    def __init__(self, density: Sequence[float], pressure: Sequence[float], step: float,
                 gravity: float, atmosphere: float) -> None:
        if len(density) != len(pressure) or len(density) < 2:
            raise ValueError("density and pressure tables must have the same length >= 2")
        self._rho = list(map(float, density))
        self._p = list(map(float, pressure))
        self._step = float(step)
        self._inv_step = 1.0 / self._step
        self._n = len(self._rho)
        self.max_depth = self._step * (self._n - 1)
        self.gravity = float(gravity)
        self.atmosphere = float(atmosphere)
        self.surface_density = self._rho[0]

    @classmethod
    def from_config(cls, env: dict, atmosphere: float, step: float = 1.0) -> Seawater:
        """Build from a validated environment config (``configs/schema/environment.yaml``)."""
        g = env["gravity"]
        dens = env["density"]
        n = int(math.floor(dens["max_depth"] / step)) + 1
        depths = [i * step for i in range(n)]
        if dens["model"] == "constant":
            rho = [dens["constant"]] * n
        else:
            rho = teos10_density(depths, dens["profile"], dens["latitude_deg"], dens["longitude_deg"],
                                 g, atmosphere)
        p = [atmosphere]
        for i in range(1, n):
            p.append(p[-1] + 0.5 * (rho[i - 1] + rho[i]) * g * step)
        return cls(rho, p, step, g, atmosphere)

    def density(self, z: float) -> float:
        """In-situ density at depth z (m, positive down); held at the ends of the table."""
        if z <= 0.0:
            return self._rho[0]
        f = z * self._inv_step
        i = int(f)
        if i >= self._n - 1:
            return self._rho[-1]
        r = self._rho
        return r[i] + (f - i) * (r[i + 1] - r[i])

    def pressure(self, z: float) -> float:
        """Absolute pressure (Pa) at depth z; above the surface it is atmospheric."""
        if z <= 0.0:
            return self.atmosphere
        f = z * self._inv_step
        i = int(f)
        p = self._p
        if i >= self._n - 1:
            return p[-1] + (z - self.max_depth) * self._rho[-1] * self.gravity
        return p[i] + (f - i) * (p[i + 1] - p[i])

    def depth_from_pressure(self, p_abs: float) -> float:
        """Inverse of :meth:`pressure` (what a pressure depth sensor computes)."""
        p = self._p
        if p_abs <= p[0]:
            return 0.0
        if p_abs >= p[-1]:
            return self.max_depth + (p_abs - p[-1]) / (self._rho[-1] * self.gravity)
        i = bisect.bisect_right(p, p_abs) - 1
        return (i + (p_abs - p[i]) / (p[i + 1] - p[i])) * self._step


def teos10_density(depths: Sequence[float], profile: Sequence[Sequence[float]], lat: float, lon: float,
                   gravity: float, atmosphere: float) -> list[float]:
    """In-situ density (kg/m^3) at ``depths`` from a (depth, T degC, practical salinity) profile.

    Sea pressure is found by integrating the density itself (two passes), which agrees with
    ``gsw.p_from_z`` to well under 0.1 % and keeps the table consistent with our gravity.
    """
    import gsw  # simulator-side dependency; imported only where the table is built
    import numpy as np

    z = np.asarray(depths, dtype=float)
    prof = np.asarray(profile, dtype=float)
    t = np.interp(z, prof[:, 0], prof[:, 1])
    sp = np.interp(z, prof[:, 0], prof[:, 2])
    p_dbar = np.asarray(gsw.p_from_z(-z, lat), dtype=float)
    for _ in range(2):
        sa = gsw.SA_from_SP(sp, p_dbar, lon, lat)
        ct = gsw.CT_from_t(sa, t, p_dbar)
        rho = np.asarray(gsw.rho(sa, ct, p_dbar), dtype=float)
        dp = np.concatenate(([0.0], 0.5 * (rho[1:] + rho[:-1]) * gravity * np.diff(z)))
        p_dbar = np.cumsum(dp) / 1.0e4
    _ = atmosphere  # TEOS-10 uses sea pressure (gauge); atmosphere is added by the caller
    return [float(v) for v in rho]
