"""Mass properties: the dry hull at its CoG, the VBS tanks' water and gas and the payload as point
masses; their total, first moment, rigid-body and added mass matrices and the inverse of the sum.

Config slices: ``vehicle.mass``, ``vehicle.hull`` (CoG, size, surge added mass), ``vehicle.planes``
(strip theory), ``vehicle.payload``. Gravity always uses the exact masses (summed every step by the plant);
the inertia is rebuilt (``refresh``) when the mass or the water's density has moved (0.1 kg,
0.05 kg/m^3), so only it lags, by < 0.1 kg of ~2.5 t (4e-5).
"""

from __future__ import annotations

import numpy as np

from plant_sim.hull import added_mass_matrix, cylinder_inertia, strip_sections
from plant_sim.kinematics import Vec3, vec3
from plant_sim.vbs import VbsTank


def _skew(a: np.ndarray) -> np.ndarray:
    return np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])


def inverse6(a: list[list[float]]) -> list[list[float]]:
    """The inverse of a 6 x 6 matrix by Gauss-Jordan elimination with partial pivoting, in Python
    floats: the same bits on every machine. (``np.linalg.inv`` gives the last bits of the kernel
    OpenBLAS picks for the CPU, and a run's trajectory follows them: env_following_current's
    navigation drift margin moved 0.7 % between two kernels of one machine, out of its baseline.)"""
    n = 6
    m = [list(a[i]) + [1.0 if j == i else 0.0 for j in range(n)] for i in range(n)]
    for c in range(n):
        p = c
        for r in range(c + 1, n):
            if abs(m[r][c]) > abs(m[p][c]):
                p = r
        if m[p][c] == 0.0:
            raise ValueError("the mass matrix is singular")
        if p != c:
            m[c], m[p] = m[p], m[c]
        row = m[c]
        d = row[c]
        for j in range(2 * n):
            row[j] /= d
        for r in range(n):
            if r != c:
                other = m[r]
                f = other[c]
                if f != 0.0:
                    for j in range(2 * n):
                        other[j] -= f * row[j]
    return [m[i][n:] for i in range(n)]


def _matvec6(a: list[list[float]], x: list[float]) -> list[float]:
    return [a[i][0] * x[0] + a[i][1] * x[1] + a[i][2] * x[2] + a[i][3] * x[3] + a[i][4] * x[4] + a[i][5] * x[5]
            for i in range(6)]


def _cross(a: list[float], b: list[float]) -> list[float]:
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def _inertia_about_origin(m: float, r: tuple[float, float, float] | list[float]) -> list[list[float]]:
    """m (r.r I - r r^T), in Python floats (no BLAS: the same bits on every machine)."""
    rr = r[0] * r[0] + r[1] * r[1] + r[2] * r[2]
    return [[m * ((rr if i == j else 0.0) - r[i] * r[j]) for j in range(3)] for i in range(3)]


# fixed tuples of floats, which the native build keeps unboxed
Vec6 = tuple[float, float, float, float, float, float]
Mat3 = tuple[Vec3, Vec3, Vec3]
Mat6 = tuple[Vec6, Vec6, Vec6, Vec6, Vec6, Vec6]
_Z6: Vec6 = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)


def _vec6(row: list[float]) -> Vec6:
    return (row[0], row[1], row[2], row[3], row[4], row[5])


class MassProperties:
    """What the dynamics read: ``m_tot``, ``h_grav`` (exact, this step), ``h``, ``io``, ``ma``
    (the added-mass terms of the Coriolis matrix), ``ma_lin``, ``minv`` (at the last refresh).
    The plant's step sums ``m_tot`` and ``h_grav`` itself, inline in its hot path."""

    def __init__(self, vehicle: dict, tanks: list[VbsTank], use_added_mass: bool) -> None:
        hull = vehicle["hull"]
        # typed as they are read (float()): the native build then keeps them unboxed
        self.length, self.radius = float(hull["length"]), float(hull["radius"])
        self.m_dry = float(vehicle["mass"])
        self.r_g: Vec3 = vec3(hull["cog"])
        self.i_dry = cylinder_inertia(self.m_dry, self.radius, self.length)
        self.tanks = tanks
        self.use_added_mass = use_added_mass
        self._planes = vehicle["planes"]
        self._surge_fraction = float(hull["surge_added_mass_fraction"])
        # payload point masses (a cable paid out, a drop weight)
        pay = vehicle["payload"]
        self.payload_names = [p["name"] for p in pay]
        self.payload_mass: list[float] = [float(p["mass"]) for p in pay]
        self.payload_volume: list[float] = [float(p["volume_l"]) * 1e-3 for p in pay]
        self.payload_pos: list[Vec3] = [vec3(p["position"]) for p in pay]
        self.payload_rate = [0.0] * len(self.payload_mass)
        self.payload_floor = [0.0] * len(self.payload_mass)
        self.any_payload_volume = any(self.payload_volume)
        self.drop_weight_released_us = -1
        self.key = (0.0, 0.0)              # (mass, density) of the last refresh
        self._ma_unit: np.ndarray | None = None
        self.mobility: float | None = None
        self.m_tot = self.total()
        rg = self.r_g
        self.h_grav: Vec3 = (self.m_dry * rg[0], self.m_dry * rg[1], self.m_dry * rg[2])
        # set by refresh(), below, from the plant's first step on
        self.h: Vec3 = self.h_grav
        self.io: Mat3 = ((0.0, 0.0, 0.0), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0))
        self.ma: tuple[float, float, float, float, float, float, float, float] = (0.0, 0.0, 0.0, 0.0, 0.0,
                                                                                  0.0, 0.0, 0.0)
        self.ma_lin: tuple[Vec6, Vec6, Vec6] = (_Z6, _Z6, _Z6)
        self.minv: Mat6 = (_Z6, _Z6, _Z6, _Z6, _Z6, _Z6)

    def point_masses(self) -> list[tuple[float, tuple[float, float, float]]]:
        pts = [(t.mass, t.position) for t in self.tanks]
        pts += list(zip(self.payload_mass, self.payload_pos))
        return pts

    def total(self) -> float:
        return self.m_dry + sum(t.mass for t in self.tanks) + sum(self.payload_mass)

    def refresh(self, rho: float) -> None:
        """Rebuild M_RB, M_A and the inverse mass matrix at the water density ``rho``."""
        m_tot = self.total()
        self.m_tot = m_tot
        self.key = (m_tot, rho)
        rg = self.r_g
        hl = [self.m_dry * rg[0], self.m_dry * rg[1], self.m_dry * rg[2]]
        iol = _inertia_about_origin(self.m_dry, rg)
        for i in range(3):
            iol[i][i] = self.i_dry[i] + iol[i][i]
        for m, pos in self.point_masses():
            hl = [hl[i] + m * pos[i] for i in range(3)]
            ip = _inertia_about_origin(m, pos)
            iol = [[iol[i][j] + ip[i][j] for j in range(3)] for i in range(3)]
        h = np.array(hl)
        io = np.array(iol)
        m_rb = np.zeros((6, 6))
        m_rb[:3, :3] = m_tot * np.eye(3)
        sh = _skew(h)
        m_rb[:3, 3:] = -sh
        m_rb[3:, :3] = sh
        m_rb[3:, 3:] = io
        if self.use_added_mass:
            if self._ma_unit is None:     # strip theory is linear in the density: build it once
                pl = self._planes
                secs = strip_sections(self.length, self.radius, pl["span"], pl["chord"],
                                      [(g["x"], g["fins_deg"]) for g in pl["groups"]], 1.0)
                self._ma_unit = added_mass_matrix(secs, 0.0)
            m_a = rho * self._ma_unit
            m_a[0, 0] = self._surge_fraction * self.m_dry
        else:
            m_a = np.zeros((6, 6))
        self.m_rb = m_rb
        self.m_a = m_a
        mt = m_rb + m_a
        minv = inverse6([[float(mt[i, j]) for j in range(6)] for i in range(6)])
        self.minv = (_vec6(minv[0]), _vec6(minv[1]), _vec6(minv[2]), _vec6(minv[3]), _vec6(minv[4]),
                     _vec6(minv[5]))
        if self.mobility is None:
            # mobility (1 / effective mass) of the hull's ends and middle, on the axis and a radius
            # below it, to a force along each body axis: the largest bounds the seabed contact's
            # stiffness and damping. Once, from the mass at the start: the VBS moves it by a few per
            # cent, well inside the contact cap's factor of 4 (and this runs whenever the mass moves)
            mob = 0.0
            for bx in (-0.5 * self.length, 0.0, 0.5 * self.length):
                for rp in ([bx, 0.0, 0.0], [bx, 0.0, self.radius], [bx, self.radius, 0.0]):
                    for k in range(3):
                        e = [1.0 if i == k else 0.0 for i in range(3)]
                        a = _matvec6(minv, e + _cross(rp, e))
                        tip = _cross(a[3:], rp)
                        mob = max(mob, a[k] + tip[k])          # e . (a_lin + a_ang x rp)
            self.mobility = mob
        self.h = vec3(hl)                    # the values h holds
        self.h_grav = self.h
        self.io = ((float(io[0, 0]), float(io[0, 1]), float(io[0, 2])),
                   (float(io[1, 0]), float(io[1, 1]), float(io[1, 2])),
                   (float(io[2, 0]), float(io[2, 1]), float(io[2, 2])))
        self.ma = (float(m_a[0, 0]), float(m_a[1, 1]), float(m_a[2, 2]), float(m_a[3, 3]), float(m_a[4, 4]),
                   float(m_a[5, 5]), float(m_a[1, 5]), float(m_a[2, 4]))
        self.ma_lin = (_vec6([float(v) for v in m_a[:, 0]]), _vec6([float(v) for v in m_a[:, 1]]),
                       _vec6([float(v) for v in m_a[:, 2]]))

    def step_payload(self, dt: float) -> None:
        """Payload mass changes over one step (a cable paid out, down to its floor)."""
        for j, rate in enumerate(self.payload_rate):
            if rate:
                m = self.payload_mass[j] + rate * dt
                if m <= self.payload_floor[j]:
                    m = self.payload_floor[j]
                    self.payload_rate[j] = 0.0
                self.payload_mass[j] = m

    def release_drop_weight(self, t_us: int) -> bool:
        """Let go of the payload named ``drop_weight`` (its mass and volume leave the vehicle).
        False if the vehicle carries none or it has gone already."""
        if "drop_weight" not in self.payload_names or self.drop_weight_released_us >= 0:
            return False
        j = self.payload_names.index("drop_weight")
        self.payload_mass[j] = 0.0
        self.payload_volume[j] = 0.0
        self.payload_rate[j] = 0.0
        self.payload_floor[j] = 0.0
        self.drop_weight_released_us = t_us
        return True
