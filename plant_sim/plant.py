"""The 6-DOF plant: vehicle, six hydroplanes, thruster, two VBS, seawater, seabed, sensors, power.

Equations (Fossen, SNAME names, NED earth frame, body x forward / y starboard / z down)::

    (M_RB + M_A) nu_dot = tau - C_RB(nu) nu - C_A(nu_r) nu_r - D(nu_r) nu_r - g(eta)

with nu_r = nu - nu_current (an irrotational current constant in the earth frame), M_RB built
from the dry mass at its CoG plus every point mass (VBS water and air, payload), and the
Coriolis-centripetal terms from Kirchhoff's equations, ``[w x p1; w x p2 + v x p1]`` with
``p = M nu``. Attitude is a unit quaternion (no gimbal lock at the +-45 deg dives and beyond).

Integration: Heun's method (explicit trapezoidal RK2) on the rigid body at a fixed step
``dt_us`` (integer microseconds, t = i * dt); actuator lags are discretised exactly for a
held input; the VBS advances once per step with flows capped at pressure equilibrium.

The step is written for speed in plain Python floats: no numpy, no allocation beyond the
tuples CPython makes for returned values. The forces are evaluated here in one function (the hot
path, twice a step); the subsystems each take their own slice of the config and keep their state:

    mass.py        MassProperties: dry hull, tanks and payload as point masses, M_RB, M_A, inverse
    actuators.py   Actuators, Commands: planes and thruster (saturation, rate limit, lag)
    vbs.py         VbsTank: each tank's water, air and charge gas, pump and valves
    contact.py     SeabedContact: clearance, the bottom's push back, the contact record
    power.py       PowerModel: power and energy per consumer
    sensors.py     SensorSuite: every sensor channel and the sampling of this step's state
    kinematics.py  quaternions and Euler angles
"""

from __future__ import annotations

import math

import configs
from plant_sim.actuators import Actuators, Commands
from plant_sim.config import load_plant_config
from plant_sim.contact import CONTACT_MARGIN_M, SeabedContact
from plant_sim.errors import PlantDiverged
from plant_sim.hull import submerged_fraction
from plant_sim.kinematics import euler_to_quat, quat_to_euler, vec3
from plant_sim.mass import MassProperties
from plant_sim.power import PowerModel
from plant_sim.seabed import Seabed
from plant_sim.seawater import Seawater
from plant_sim.sensors import SensorFrame, SensorSuite
from plant_sim.vbs import VbsParams, VbsTank

DEG = math.pi / 180.0
# a start deeper in the bottom than this would be thrown out of it by the contact spring
START_IN_SEABED_M = 0.1

__all__ = ["CONTACT_MARGIN_M", "Commands", "Plant", "PlantDiverged", "euler_to_quat", "load_plant_config",
           "quat_to_euler"]




# the state's derivative (x, y, z, q0..q3, u, v, w, p, q, r): a fixed tuple of floats, which the
# native build keeps unboxed
Deriv = tuple[float, float, float, float, float, float, float, float, float, float, float, float, float]


def _ab2(k1: Deriv, k0: Deriv) -> Deriv:
    """2 k1 - k0, the Adams-Bashforth 2 extrapolation written for the trapezoid of Plant._step."""
    return (2.0 * k1[0] - k0[0], 2.0 * k1[1] - k0[1], 2.0 * k1[2] - k0[2], 2.0 * k1[3] - k0[3],
            2.0 * k1[4] - k0[4], 2.0 * k1[5] - k0[5], 2.0 * k1[6] - k0[6], 2.0 * k1[7] - k0[7],
            2.0 * k1[8] - k0[8], 2.0 * k1[9] - k0[9], 2.0 * k1[10] - k0[10], 2.0 * k1[11] - k0[11],
            2.0 * k1[12] - k0[12])


class Plant:
    """One simulated vehicle. ``step()`` advances it by ``dt_us``."""

    def __init__(self, cfg: dict) -> None:
        self.cfg = cfg
        veh, vbs_cfg, env = cfg["vehicle"], cfg["vbs"], cfg["environment"]
        pc = cfg["plant"]
        self.dt_us = int(pc["dt_us"])
        self.ab2 = pc["integrator"] == "ab2"
        self._k_prev: Deriv | None = None
        self.dt = self.dt_us * 1e-6
        self.step_index = 0
        self.t_us = 0
        mdl = veh["model"]
        # typed as they are read (float(), bool()): the native build then keeps them unboxed
        self.use_added_mass = bool(mdl["added_mass"])
        self.use_coriolis = bool(mdl["coriolis"])
        self.use_added_mass_coriolis = bool(mdl["added_mass_coriolis"])
        self.use_planes = bool(mdl["planes"])
        self.use_hydrostatics = bool(mdl["hydrostatics"])

        # Environment
        self.g = float(env["gravity"])
        self.sea = Seawater.from_config(env, vbs_cfg["gas"]["atmosphere"])
        self.seabed = Seabed(env["seabed"])
        self.k_hull = float(env["hull_compressibility"])
        self.current_ned = [float(c) for c in env["current_ned"]]

        # Hull geometry and drag constants (Table 2.2, Eqs. 2.19-2.38)
        hull = veh["hull"]
        L, r = float(hull["length"]), float(hull["radius"])
        self.length, self.radius = L, r
        s_x = 2.0 * math.pi * r * (r + L)
        s_y = s_z = 2.0 * r * L
        cd_x, cd_y, cd_z = float(hull["cd_x"]), float(hull["cd_y"]), float(hull["cd_z"])
        self._dx = 0.5 * cd_x * s_x
        self._dy = 0.5 * cd_y * s_y
        self._dz = 0.5 * cd_z * s_z
        self._dk = 0.5 * cd_x * 2.0 * math.pi * r ** 4 * L           # Eq. 2.24
        self._dm = 0.5 * cd_z * s_z * L ** 3 / 32.0                    # Eq. 2.38
        self._dn = 0.5 * cd_y * s_y * L ** 3 / 32.0                    # Eq. 2.36
        self.r_b = vec3(hull["cob"])
        self._drag = (self._dx, self._dy, self._dz, self._dk, self._dm, self._dn)
        self._surf_b = float(hull["surface_damping"])
        self._surf_bq = self._surf_b * L * L / 12.0

        # Planes and thruster
        self.act = Actuators(veh["planes"], veh["thruster"], self.dt, pc["initial"]["thrust"])
        a = self.act
        self.fins, self.fin_names, self.fin_group, self.group_names = a.fins, a.fin_names, a.fin_group, a.group_names
        self.plane_angle, self.plane_rate_now = a.plane_angle, a.plane_rate_now
        self.plane_max, self.thrust_min, self.thrust_max = a.plane_max, a.thrust_min, a.thrust_max

        # VBS tanks
        self.vbs_par = VbsParams(vbs_cfg)
        z0 = pc["initial"]["position_ned"][2]
        rho0 = self.sea.density(z0)
        self.tanks = [VbsTank(t["name"], self.vbs_par, vec3(t["position"]), float(t["water_l"]),
                              float(t["air_pressure_kpa"]) * 1e3,
                              float(t["charge_pressure_kpa"]) * 1e3, rho0)
                      for t in vbs_cfg["tanks"]]

        # Dry mass, tanks and payload point masses
        self.mass = ms = MassProperties(veh, self.tanks, self.use_added_mass)
        self.payload_names, self.payload_mass, self.payload_rate = ms.payload_names, ms.payload_mass, ms.payload_rate
        self.leak = 0                         # the pressure hull's leak sensor (scenario event 'leak')

        # Hull volume from the trim condition: neutral (plus net_buoyancy) at the trim depth
        # with the trim water in the tanks.
        trim = veh["trim"]
        zt = trim["depth"]
        rho_t = self.sea.density(zt)
        if len(trim["tank_water_l"]) != len(self.tanks):
            raise configs.ConfigError("vehicle config", "trim.tank_water_l",
                                      f"needs one value per VBS tank ({len(self.tanks)})")
        m_trim = ms.m_dry + sum(ms.payload_mass)
        for tank, w in zip(self.tanks, trim["tank_water_l"]):
            m_trim += w * 1e-3 * rho_t + tank.m_a + tank.m_c
        b_trim = m_trim + trim["net_buoyancy"] / self.g
        vol_payload = sum(ms.payload_volume)
        self.hull_volume0 = float((b_trim / rho_t - vol_payload) / (1.0 - self.k_hull * zt))

        # Power and energy, per consumer (J)
        self.pwr = PowerModel(veh["power"], self.act, self.tanks, self.dt)
        self.energy, self.power, self.battery_capacity = self.pwr.energy, self.pwr.power, self.pwr.battery_capacity

        # State: position NED, quaternion (body to NED), body velocity and rates
        ini = pc["initial"]
        self.pos = list(ini["position_ned"])
        self.quat = list(euler_to_quat(*(a * DEG for a in ini["euler_deg"])))
        self.nu = list(ini["body_velocity"]) + list(ini["body_rates"])
        self.external = [0.0] * 6      # body-frame force/moment applied from outside (tests, events)

        self.commands = Commands(len(a.fins), len(self.tanks))
        self.commands.vbs = [t.cmd for t in self.tanks]   # the tanks act on exactly these commands
        self.sensors = SensorSuite(cfg["sensors"], len(self.tanks), self.dt_us)
        self.frame = SensorFrame(len(self.tanks))

        self._refresh_mass()
        # Seabed contact: the clearance of the hull's lowest points (nose, middle, tail) is checked at
        # every step and reported; with seabed.contact.enabled the bottom pushes back at those points,
        # evaluated only while the last step's check found the hull within CONTACT_MARGIN_M of it
        assert ms.mobility is not None        # set by the first refresh, above
        self.contact = SeabedContact(env["seabed"]["contact"], self.seabed, L, r, self.dt_us, ms.mobility)
        if self.contact.enabled:
            start = self.seabed_clearance()
            if start < -START_IN_SEABED_M:
                raise configs.ConfigError(
                    "plant config", "plant.initial.position_ned",
                    f"{list(self.pos)} puts the hull {-start:.2f} m into the seabed (at "
                    f"{self.seabed.depth(self.pos[0], self.pos[1]):.1f} m there); start above it (at most "
                    f"{START_IN_SEABED_M} m in, resting) or set environment seabed.contact.enabled: false")
            self.contact.near = start < CONTACT_MARGIN_M
        self.sample_sensors()

    # ------------------------------------------------------------------ the subsystems' state
    @property
    def thrust(self) -> float:
        """The thrust developed (N), after the thruster's lag."""
        return self.act.thrust

    @thrust.setter
    def thrust(self, value: float) -> None:
        self.act.thrust = value

    @property
    def drop_weight_released_us(self) -> int:
        return self.mass.drop_weight_released_us

    def release_drop_weight(self) -> bool:
        """Let go of the payload named ``drop_weight`` (its mass and volume leave the vehicle).
        False if the vehicle carries none or it has gone already."""
        return self.mass.release_drop_weight(self.t_us)

    def point_masses(self) -> list[tuple[float, tuple[float, float, float]]]:
        return self.mass.point_masses()

    def total_mass(self) -> float:
        return self.mass.total()

    def _refresh_mass(self) -> None:
        """Rebuild M_RB, M_A and the inverse mass matrix (when mass or density has moved)."""
        self.mass.refresh(self.sea.density(self.pos[2]))

    @property
    def m_a(self) -> object:
        """The added mass matrix (numpy, 6 x 6) at the last refresh."""
        return self.mass.m_a

    @property
    def seabed_force(self) -> float:
        return self.contact.force_now

    @property
    def seabed_force_max(self) -> float:
        return self.contact.force_max

    @property
    def seabed_clearance_min(self) -> float:
        return self.contact.clearance_min

    @property
    def seabed_contact_us(self) -> int:
        return self.contact.contact_us

    @property
    def seabed_first_contact_us(self) -> int:
        return self.contact.first_contact_us

    # ------------------------------------------------------------------ dynamics
    def _forces_and_accel(self, x: float, y: float, z: float, q0: float, q1: float, q2: float, q3: float,
                          u: float, v: float, w: float, p: float, q: float, r: float,
                          thrust: float, angles: list[float], record: bool) -> Deriv:
        """Body accelerations and NED velocity for one state; ``record`` keeps plane forces."""
        ms = self.mass
        # Rotation body -> NED
        r00 = 1.0 - 2.0 * (q2 * q2 + q3 * q3)
        r01 = 2.0 * (q1 * q2 - q0 * q3)
        r02 = 2.0 * (q1 * q3 + q0 * q2)
        r10 = 2.0 * (q1 * q2 + q0 * q3)
        r11 = 1.0 - 2.0 * (q1 * q1 + q3 * q3)
        r12 = 2.0 * (q2 * q3 - q0 * q1)
        r20 = 2.0 * (q1 * q3 - q0 * q2)
        r21 = 2.0 * (q2 * q3 + q0 * q1)
        r22 = 1.0 - 2.0 * (q1 * q1 + q2 * q2)

        # Relative velocity through the water
        cn, ce, cd = self.current_ned
        if cn or ce or cd:
            ucb = r00 * cn + r10 * ce + r20 * cd
            vcb = r01 * cn + r11 * ce + r21 * cd
            wcb = r02 * cn + r12 * ce + r22 * cd
            ur, vr, wr = u - ucb, v - vcb, w - wcb
        else:
            ucb = vcb = wcb = 0.0
            ur, vr, wr = u, v, w

        rho = self.sea.density(z)
        fsub = 1.0 if z >= self.radius else submerged_fraction(z, self.radius)

        # Hull drag (Table 2.2, Eqs. 2.19-2.38), scaled by the wetted share at the surface
        kd = rho * fsub
        cdx, cdy, cdz, cdk, cdm, cdn = self._drag
        X = -kd * cdx * ur * abs(ur) + thrust
        Y = -kd * cdy * vr * abs(vr)
        Z = -kd * cdz * wr * abs(wr)
        K = -kd * cdk * p * abs(p)
        M = -kd * cdm * q * abs(q)
        N = -kd * cdn * r * abs(r)

        # Hydroplanes (Eqs. 2.39-2.49)
        if self.use_planes:
            act = self.act
            half_rho_s = 0.5 * rho * act.plane_area
            tab = act.section
            cl_t, cd_t, inv, nmax = tab.cl, tab.cd, tab.inv_step, tab.n
            plate = act.plate_cd
            plate_area = act.plane_area
            atan2, sqrt, pi, two_pi = math.atan2, math.sqrt, math.pi, 2.0 * math.pi
            nf_rec = act.plane_normal_force
            i = -1
            for rx, ry, rz, ny, nz in act.fins:
                i += 1
                if z + r20 * rx + r21 * ry + r22 * rz <= 0.0:   # fin out of the water
                    if record:
                        nf_rec[i] = 0.0
                    continue
                lu = ur + q * rz - r * ry
                vn = (vr + r * rx - p * rz) * ny + (wr + p * ry - q * rx) * nz
                u2 = lu * lu + vn * vn
                if u2 < 1e-12:
                    if record:
                        nf_rec[i] = 0.0
                    continue
                a = angles[i]
                aoa = a - atan2(vn, lu)
                if aoa > pi:
                    aoa -= two_pi
                elif aoa < -pi:
                    aoa += two_pi
                f = (aoa + pi) * inv
                k = int(f)
                if k >= nmax:
                    k = nmax - 1
                fr = f - k
                cl = cl_t[k] + fr * (cl_t[k + 1] - cl_t[k])
                cdd = cd_t[k] + fr * (cd_t[k + 1] - cd_t[k])
                qs = half_rho_s * sqrt(u2)
                fx = qs * (-cdd * lu - cl * vn)      # drag opposes motion, lift normal to it
                fn = qs * (-cdd * vn + cl * lu)
                if plate or record:
                    sa, ca = math.sin(a), math.cos(a)
                    if plate:                           # Eq. 2.46, normal to the chord
                        vnc = -lu * sa + vn * ca
                        fp = -0.5 * rho * plate * plate_area * vnc * abs(vnc)
                        fx -= fp * sa
                        fn += fp * ca
                    if record:
                        nf_rec[i] = -fx * sa + fn * ca  # F_Y of Eq. 2.53
                fy_b = fn * ny
                fz_b = fn * nz
                X += fx
                Y += fy_b
                Z += fz_b
                K += ry * fz_b - rz * fy_b
                M += rz * fx - rx * fz_b
                N += rx * fy_b - ry * fx

        # Hydrostatics: weight at the mass centre, buoyancy at the CoB (+ payload volumes)
        if self.use_hydrostatics:
            g = self.g
            kx, ky, kz = r20, r21, r22          # earth z (down) in body axes
            W = ms.m_tot * g
            vol = self.hull_volume0 * (1.0 - self.k_hull * (z if z > 0.0 else 0.0)) * fsub
            B = rho * vol * g
            X += (W - B) * kx
            Y += (W - B) * ky
            Z += (W - B) * kz
            hx, hy, hz = ms.h_grav
            bx, by, bz = self.r_b
            K += g * (hy * kz - hz * ky) - B * (by * kz - bz * ky)
            M += g * (hz * kx - hx * kz) - B * (bz * kx - bx * kz)
            N += g * (hx * ky - hy * kx) - B * (bx * ky - by * kx)
            for j in (range(len(ms.payload_volume)) if ms.any_payload_volume else ()):
                vb = ms.payload_volume[j]
                if vb:
                    bp = rho * vb * g * fsub
                    px, py, pz = ms.payload_pos[j]
                    X -= bp * kx
                    Y -= bp * ky
                    Z -= bp * kz
                    K -= bp * (py * kz - pz * ky)
                    M -= bp * (pz * kx - px * kz)
                    N -= bp * (px * ky - py * kx)

        if 0.0 < fsub < 1.0 and self._surf_b:
            # wave-radiation damping of the hull piercing the surface (earth-vertical velocity)
            fz = -self._surf_b * (r20 * u + r21 * v + r22 * w)
            X += fz * r20
            Y += fz * r21
            Z += fz * r22
            M -= self._surf_bq * q
            K -= self._surf_bq * 0.01 * p

        if self.contact.near:
            cx, cy, cz, ck, cm, cn = self.contact.force(x, y, z, r00, r01, r02, r10, r11, r12, r20, r21, r22,
                                                   u, v, w, p, q, r, record)
            X += cx
            Y += cy
            Z += cz
            K += ck
            M += cm
            N += cn

        ext = self.external
        X += ext[0]
        Y += ext[1]
        Z += ext[2]
        K += ext[3]
        M += ext[4]
        N += ext[5]

        # Coriolis and centripetal terms (Kirchhoff): [w x p1; w x p2 + v x p1]
        if self.use_coriolis:
            mt = ms.m_tot
            hx, hy, hz = ms.h
            io = ms.io
            p1x = mt * u + (q * hz - r * hy)
            p1y = mt * v + (r * hx - p * hz)
            p1z = mt * w + (p * hy - q * hx)
            p2x = hy * w - hz * v + io[0][0] * p + io[0][1] * q + io[0][2] * r
            p2y = hz * u - hx * w + io[1][0] * p + io[1][1] * q + io[1][2] * r
            p2z = hx * v - hy * u + io[2][0] * p + io[2][1] * q + io[2][2] * r
            X -= q * p1z - r * p1y
            Y -= r * p1x - p * p1z
            Z -= p * p1y - q * p1x
            K -= q * p2z - r * p2y + v * p1z - w * p1y
            M -= r * p2x - p * p2z + w * p1x - u * p1z
            N -= p * p2y - q * p2x + u * p1y - v * p1x
        if self.use_added_mass_coriolis and self.use_added_mass:
            a11, a22, a33, a44, a55, a66, a26, a35 = ms.ma
            p1x = a11 * ur
            p1y = a22 * vr + a26 * r
            p1z = a33 * wr + a35 * q
            p2x = a44 * p
            p2y = a35 * wr + a55 * q
            p2z = a26 * vr + a66 * r
            X -= q * p1z - r * p1y
            Y -= r * p1x - p * p1z
            Z -= p * p1y - q * p1x
            K -= q * p2z - r * p2y + vr * p1z - wr * p1y
            M -= r * p2x - p * p2z + wr * p1x - ur * p1z
            N -= p * p2y - q * p2x + ur * p1y - vr * p1x

        if self.use_added_mass and (ucb or vcb or wcb):
            # M_A nu_r_dot = M_A nu_dot - M_A [vc_dot; 0], vc_dot = -w x vc (constant NED current)
            ax = -(q * wcb - r * vcb)
            ay = -(r * ucb - p * wcb)
            az = -(p * vcb - q * ucb)
            c0, c1, c2 = ms.ma_lin
            X += c0[0] * ax + c1[0] * ay + c2[0] * az
            Y += c0[1] * ax + c1[1] * ay + c2[1] * az
            Z += c0[2] * ax + c1[2] * ay + c2[2] * az
            K += c0[3] * ax + c1[3] * ay + c2[3] * az
            M += c0[4] * ax + c1[4] * ay + c2[4] * az
            N += c0[5] * ax + c1[5] * ay + c2[5] * az

        m0, m1, m2, m3, m4, m5 = ms.minv
        a0 = m0[0] * X + m0[1] * Y + m0[2] * Z + m0[3] * K + m0[4] * M + m0[5] * N
        a1 = m1[0] * X + m1[1] * Y + m1[2] * Z + m1[3] * K + m1[4] * M + m1[5] * N
        a2 = m2[0] * X + m2[1] * Y + m2[2] * Z + m2[3] * K + m2[4] * M + m2[5] * N
        a3 = m3[0] * X + m3[1] * Y + m3[2] * Z + m3[3] * K + m3[4] * M + m3[5] * N
        a4 = m4[0] * X + m4[1] * Y + m4[2] * Z + m4[3] * K + m4[4] * M + m4[5] * N
        a5 = m5[0] * X + m5[1] * Y + m5[2] * Z + m5[3] * K + m5[4] * M + m5[5] * N
        # Kinematics
        xd = r00 * u + r01 * v + r02 * w
        yd = r10 * u + r11 * v + r12 * w
        zd = r20 * u + r21 * v + r22 * w
        q0d = 0.5 * (-q1 * p - q2 * q - q3 * r)
        q1d = 0.5 * (q0 * p + q2 * r - q3 * q)
        q2d = 0.5 * (q0 * q - q1 * r + q3 * p)
        q3d = 0.5 * (q0 * r + q1 * q - q2 * p)
        return (xd, yd, zd, q0d, q1d, q2d, q3d, a0, a1, a2, a3, a4, a5)

    def step(self) -> None:
        """Advance the plant by one step of ``dt_us``; a non-finite state raises PlantDiverged."""
        try:
            self._step()
        except (ValueError, OverflowError, ZeroDivisionError) as exc:
            raise PlantDiverged(self._diverged_message([*self.pos, *self.quat, *self.nu])
                                + f" ({type(exc).__name__}: {exc})") from exc

    def _step(self) -> None:
        dt = self.dt
        # Exact mass and first moment of mass for gravity, one pass, no allocation (inline: the
        # hot path, see MassProperties)
        ms = self.mass
        mt = ms.m_dry
        gx, gy, gz = ms.r_g
        hx, hy, hz = mt * gx, mt * gy, mt * gz
        for t in self.tanks:
            m = t.m_w + t.m_a + t.m_c
            px, py, pz = t.position
            mt += m
            hx += m * px
            hy += m * py
            hz += m * pz
        pm = ms.payload_mass
        for j, (px, py, pz) in enumerate(ms.payload_pos):
            m = pm[j]
            mt += m
            hx += m * px
            hy += m * py
            hz += m * pz
        ms.m_tot = mt
        ms.h_grav = (hx, hy, hz)
        last_m, last_rho = ms.key
        if abs(mt - last_m) >= 0.1 or abs(self.sea.density(self.pos[2]) - last_rho) >= 0.05:
            self._refresh_mass()

        act = self.act
        old_angles = list(act.plane_angle) if self.use_planes else act.plane_angle
        old_thrust = act.thrust
        act.update(self.commands)

        x, y, z = self.pos
        q0, q1, q2, q3 = self.quat
        u, v, w, p, q, r = self.nu
        self.contact.force_now = 0.0
        k1 = self._forces_and_accel(x, y, z, q0, q1, q2, q3, u, v, w, p, q, r, old_thrust, old_angles, True)
        (xd, yd, zd, q0d, q1d, q2d, q3d, ud, vd, wd, pd, qd, rd) = k1
        prev = self._k_prev
        if self.ab2 and prev is not None:
            # Adams-Bashforth 2: x += dt (3/2 f_n - 1/2 f_{n-1}), written as the trapezoid below
            k2 = _ab2(k1, prev)
        else:
            k2 = self._forces_and_accel(x + dt * xd, y + dt * yd, z + dt * zd, q0 + dt * q0d, q1 + dt * q1d,
                                        q2 + dt * q2d, q3 + dt * q3d, u + dt * ud, v + dt * vd, w + dt * wd,
                                        p + dt * pd, q + dt * qd, r + dt * rd, act.thrust, act.plane_angle, False)
        self._k_prev = k1
        h = 0.5 * dt
        x += h * (xd + k2[0])
        y += h * (yd + k2[1])
        z += h * (zd + k2[2])
        q0 += h * (q0d + k2[3])
        q1 += h * (q1d + k2[4])
        q2 += h * (q2d + k2[5])
        q3 += h * (q3d + k2[6])
        u += h * (ud + k2[7])
        v += h * (vd + k2[8])
        w += h * (wd + k2[9])
        p += h * (pd + k2[10])
        q += h * (qd + k2[11])
        r += h * (rd + k2[12])
        n = math.sqrt(q0 * q0 + q1 * q1 + q2 * q2 + q3 * q3)
        if not math.isfinite(x + y + z + n + u + v + w + p + q + r) or n == 0.0:
            raise PlantDiverged(self._diverged_message([x, y, z, q0, q1, q2, q3, u, v, w, p, q, r]))
        pos = self.pos
        pos[0], pos[1], pos[2] = x, y, z
        n = 1.0 / n
        quat = self.quat
        quat[0], quat[1], quat[2], quat[3] = q0 * n, q1 * n, q2 * n, q3 * n
        nu = self.nu
        u_start = nu[0]
        nu[0], nu[1], nu[2], nu[3], nu[4], nu[5] = u, v, w, p, q, r

        # VBS at the new depth
        p_sw = self.sea.pressure(z)
        rho = self.sea.density(z)
        for t in self.tanks:
            t.step(dt, p_sw, rho)

        ms.step_payload(dt)                  # payload mass changes (a cable paid out)
        self.pwr.integrate(0.5 * (u_start + u))
        self.step_index += 1
        self.t_us = self.step_index * self.dt_us
        self.contact.check(self.contact.clearance(self.pos, self.quat), self.t_us)
        self.sensors.sample(self, self.frame)

    # ------------------------------------------------------------------ seabed
    def seabed_clearance(self) -> float:
        """Height (m) of the hull's lowest point above the seabed at the nose, middle and tail."""
        return self.contact.clearance(self.pos, self.quat)

    def seabed_summary(self) -> dict:
        """The run's seabed record, as the plant's summary reports it (sil/metrics.py reads it)."""
        return self.contact.summary()

    def _check_seabed(self) -> None:
        self.contact.check(self.seabed_clearance(), self.t_us)

    def energy_total(self) -> float:
        return self.pwr.e_total

    # ------------------------------------------------------------------ sensors
    def altitude_true(self) -> float:
        """Range along the altimeter beam to the seabed, or -1 when out of range."""
        return self.sensors.altitude_true(self.seabed, self.pos, self.quat)

    def beams_true(self, out: list[float], fwd: list[float] | None = None) -> None:
        """The four DVL beam ranges into ``out`` and the forward sonar's into ``fwd``; -1: none."""
        self.sensors.beams_true(self.seabed, self.pos, self.quat, out, fwd)

    def sample_sensors(self) -> SensorFrame:
        return self.sensors.sample(self, self.frame)

    # ------------------------------------------------------------------ helpers
    def accelerations(self) -> tuple[float, float, float, float, float, float]:
        """Body accelerations (u_dot .. r_dot) at the present state and actuator positions."""
        self.mass.m_tot = self.total_mass()
        x, y, z = self.pos
        q0, q1, q2, q3 = self.quat
        u, v, w, p, q, r = self.nu
        d = self._forces_and_accel(x, y, z, q0, q1, q2, q3, u, v, w, p, q, r, self.act.thrust, self.act.plane_angle,
                                   False)
        return d[7], d[8], d[9], d[10], d[11], d[12]

    def euler(self) -> tuple[float, float, float]:
        qt = self.quat
        return quat_to_euler(qt[0], qt[1], qt[2], qt[3])

    def state_vector(self) -> list[float]:
        return [*self.pos, *self.euler(), *self.nu]

    def net_buoyancy(self, z: float | None = None) -> float:
        """Buoyancy minus weight (N, positive up) at depth z with the present masses."""
        zz = self.pos[2] if z is None else z
        vol = self.hull_volume0 * (1.0 - self.k_hull * max(zz, 0.0)) * submerged_fraction(zz, self.radius)
        rho = self.sea.density(zz)
        return (rho * (vol + sum(self.mass.payload_volume)) - self.total_mass()) * self.g

    def _diverged_message(self, s: list[float]) -> str:
        names = ("north", "east", "down", "q0", "q1", "q2", "q3", "u", "v", "w", "p", "q", "r")
        st = ", ".join(f"{n}={val:.6g}" for n, val in zip(names, s))
        return (f"plant state became non-finite at t = {self.t_us + self.dt_us} us "
                f"(step {self.step_index + 1}); state: {st}")
