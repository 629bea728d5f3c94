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
tuples CPython makes for returned values.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

import configs
from plant_sim.foil import SectionTable
from plant_sim.hull import added_mass_matrix, cylinder_inertia, strip_sections, submerged_fraction
from plant_sim.seabed import Seabed
from plant_sim.seawater import Seawater
from plant_sim.sensors import SensorFrame, SensorSuite
from plant_sim.vbs import VbsParams, VbsTank

DEG = math.pi / 180.0
# the contact forces are evaluated while the seabed check of the last step found the hull this close
# to the bottom: 1 m covers 50 m/s of closing speed in one 20 ms step
CONTACT_MARGIN_M = 1.0
# a start deeper in the bottom than this would be thrown out of it by the contact spring
START_IN_SEABED_M = 0.1


class PlantDiverged(RuntimeError):
    """The state became non-finite; the message holds the time and the state."""


def load_plant_config(path: str | Path | None = None, overrides: dict | None = None,
                      overrides_source: str | None = None) -> dict:
    """Load configs/plant.yaml (or ``path``) and every file it names, validated.

    ``overrides`` may hold keys ``plant``, ``vehicle``, ``vbs``, ``environment``, ``sensors``,
    each merged into the matching file before validation.
    """
    p = Path(path) if path is not None else configs.path("plant.yaml")
    ov = overrides or {}
    unknown = set(ov) - {"plant", "vehicle", "vbs", "environment", "sensors"}
    if unknown:
        raise configs.ConfigError(overrides_source or "overrides", sorted(unknown)[0],
                                  "unknown section; allowed: plant, vehicle, vbs, environment, sensors")
    plant = configs.load("plant", p, ov.get("plant"), overrides_source)
    out = {"plant": plant}
    for kind in ("vehicle", "vbs", "environment", "sensors"):
        out[kind] = configs.load(kind, plant[kind], ov.get(kind), overrides_source)
    return out


class Commands:
    """Actuator commands as the plant receives them (the DBC's actuator frames)."""

    __slots__ = ("thrust", "planes", "vbs")

    def __init__(self, n_planes: int, n_tanks: int) -> None:
        from plant_sim.vbs import VbsCommand

        self.thrust = 0.0
        self.planes = [0.0] * n_planes  # rad, one per fin
        self.vbs = [VbsCommand() for _ in range(n_tanks)]


class Plant:
    """One simulated vehicle. ``step()`` advances it by ``dt_us``."""

    def release_drop_weight(self) -> bool:
        """Let go of the payload named ``drop_weight`` (its mass and volume leave the vehicle).
        False if the vehicle carries none or it has gone already."""
        if "drop_weight" not in self.payload_names or self.drop_weight_released_us >= 0:
            return False
        j = self.payload_names.index("drop_weight")
        self.payload_mass[j] = 0.0
        self.payload_volume[j] = 0.0
        self.payload_rate[j] = 0.0
        self.payload_floor[j] = 0.0
        self.drop_weight_released_us = self.t_us
        return True

    def __init__(self, cfg: dict) -> None:
        self.cfg = cfg
        veh, vbs_cfg, env = cfg["vehicle"], cfg["vbs"], cfg["environment"]
        pc = cfg["plant"]
        self.dt_us = int(pc["dt_us"])
        self.ab2 = pc["integrator"] == "ab2"
        self._k_prev = None
        self.dt = self.dt_us * 1e-6
        self.step_index = 0
        self.t_us = 0
        mdl = veh["model"]
        self.use_added_mass = mdl["added_mass"]
        self.use_coriolis = mdl["coriolis"]
        self.use_added_mass_coriolis = mdl["added_mass_coriolis"]
        self.use_planes = mdl["planes"]
        self.use_hydrostatics = mdl["hydrostatics"]

        # Environment
        self.g = env["gravity"]
        self.sea = Seawater.from_config(env, vbs_cfg["gas"]["atmosphere"])
        self.seabed = Seabed(env["seabed"])
        self.k_hull = env["hull_compressibility"]
        self.current_ned = list(env["current_ned"])

        # Hull geometry and drag constants (Table 2.2, Eqs. 2.19-2.38)
        hull = veh["hull"]
        L, r = hull["length"], hull["radius"]
        self.length, self.radius = L, r
        s_x = 2.0 * math.pi * r * (r + L)
        s_y = s_z = 2.0 * r * L
        self._dx = 0.5 * hull["cd_x"] * s_x
        self._dy = 0.5 * hull["cd_y"] * s_y
        self._dz = 0.5 * hull["cd_z"] * s_z
        self._dk = 0.5 * hull["cd_x"] * 2.0 * math.pi * r ** 4 * L           # Eq. 2.24
        self._dm = 0.5 * hull["cd_z"] * s_z * L ** 3 / 32.0                    # Eq. 2.38
        self._dn = 0.5 * hull["cd_y"] * s_y * L ** 3 / 32.0                    # Eq. 2.36
        self.r_b = tuple(hull["cob"])
        self._drag = (self._dx, self._dy, self._dz, self._dk, self._dm, self._dn)
        self._surf_b = hull["surface_damping"]
        self._surf_bq = hull["surface_damping"] * L * L / 12.0

        # Dry mass and inertia about its CoG (Eqs. 2.5-2.7)
        self.m_dry = veh["mass"]
        self.r_g = tuple(hull["cog"])
        self.i_dry = cylinder_inertia(self.m_dry, r, L)

        # Planes
        pl = veh["planes"]
        self.section = SectionTable.from_csv(pl["section_table"])
        self.plane_area = pl["span"] * pl["chord"]
        self.plate_cd = pl["plate_cd"]
        self.plane_max = pl["max_angle_deg"] * DEG
        self.plane_rate = pl["rate_limit_deg_s"] * DEG
        self.plane_lag = math.exp(-pl["lag_rad_s"] * self.dt)
        self.plane_hold_power = pl["hold_power"]
        self.plane_arm = pl["actuation_arm"]
        fins = []
        names = []
        groups = []
        for gi, grp in enumerate(pl["groups"]):
            for phi_deg in grp["fins_deg"]:
                phi = phi_deg * DEG
                cy, sz = math.cos(phi), math.sin(phi)
                ny, nz = -sz, cy          # a unit normal to the span axis in the y-z plane
                if nz > 1e-9 or (abs(nz) <= 1e-9 and ny < 0.0):
                    ny, nz = -ny, -nz     # positive deflection pushes up (vertical fins: starboard)
                rad = pl["force_radius"]
                fins.append((grp["x"], rad * cy, rad * sz, ny, nz))
                names.append(f"{grp['name']}_{int(round(phi_deg))}")
                groups.append(gi)
        self.fins = tuple(fins)
        self.fin_names = tuple(names)
        self.fin_group = tuple(groups)
        self.group_names = tuple(g["name"] for g in pl["groups"])
        n_fins = len(fins)
        self.plane_angle = [0.0] * n_fins        # actual deflection (rad)
        self.plane_ramp = [0.0] * n_fins         # rate-limited command before the lag
        self.plane_rate_now = [0.0] * n_fins     # d(angle)/dt over the last step
        self.plane_normal_force = [0.0] * n_fins

        # Thruster
        th = veh["thruster"]
        self.thrust_min, self.thrust_max = th["min_thrust"], th["max_thrust"]
        self.thrust_lag = math.exp(-th["lag_rad_s"] * self.dt)
        self.thrust_eff = th["efficiency"]
        self.thrust_eff_rev = th["reverse_efficiency"]
        self.thrust = float(pc["initial"]["thrust"])

        # VBS tanks
        self.vbs_par = VbsParams(vbs_cfg)
        z0 = pc["initial"]["position_ned"][2]
        rho0 = self.sea.density(z0)
        self.tanks = [VbsTank(t["name"], self.vbs_par, tuple(t["position"]), t["water_l"],
                              t["air_pressure_kpa"] * 1e3, t["charge_pressure_kpa"] * 1e3, rho0)
                      for t in vbs_cfg["tanks"]]

        # Payload point masses
        self.payload_names = [p["name"] for p in veh["payload"]]
        self.payload_mass = [p["mass"] for p in veh["payload"]]
        self.payload_volume = [p["volume_l"] * 1e-3 for p in veh["payload"]]
        self.payload_pos = [tuple(p["position"]) for p in veh["payload"]]
        self.payload_rate = [0.0] * len(self.payload_mass)
        self._any_payload_volume = any(self.payload_volume)
        self.payload_floor = [0.0] * len(self.payload_mass)
        self.leak = 0                         # the pressure hull's leak sensor (scenario event 'leak')
        self.drop_weight_released_us = -1
        # Seabed contact: the clearance of the hull's lowest points (nose, middle, tail) is checked at
        # every step and reported; with seabed.contact.enabled the bottom pushes back at those points
        # (spring-damper along the seabed's normal, regularised Coulomb friction along it), evaluated
        # only while the last step's check found the hull within CONTACT_MARGIN_M of the bottom.
        ct = env["seabed"]["contact"]
        self.contact_on = bool(ct["enabled"])
        self._ck, self._cc, self._cmu, self._cslip = ct["stiffness"], ct["damping"], ct["friction"], ct["slip_speed"]
        self._contact_near = False
        self.seabed_force_max = 0.0          # largest normal force of the bottom on the hull (N)
        self.seabed_clearance_min = math.inf
        self.seabed_contact_us = 0
        self.seabed_first_contact_us = -1
        self.seabed_force = 0.0              # the bottom's normal force in the last step (N)

        # Hull volume from the trim condition: neutral (plus net_buoyancy) at the trim depth
        # with the trim water in the tanks.
        trim = veh["trim"]
        zt = trim["depth"]
        rho_t = self.sea.density(zt)
        if len(trim["tank_water_l"]) != len(self.tanks):
            raise configs.ConfigError("vehicle config", "trim.tank_water_l",
                                      f"needs one value per VBS tank ({len(self.tanks)})")
        m_trim = self.m_dry + sum(self.payload_mass)
        for tank, w in zip(self.tanks, trim["tank_water_l"]):
            m_trim += w * 1e-3 * rho_t + tank.m_a + tank.m_c
        b_trim = m_trim + trim["net_buoyancy"] / self.g
        vol_payload = sum(self.payload_volume)
        self.hull_volume0 = (b_trim / rho_t - vol_payload) / (1.0 - self.k_hull * zt)

        # Power and energy, per consumer (J)
        self.battery_capacity = veh["power"]["battery_capacity_kj"] * 1e3
        self.hotel_power = veh["power"]["hotel_load"]
        self.energy = {"thrust": 0.0, "planes_fore": 0.0, "planes_aft": 0.0, "hotel": 0.0}
        for t in self.tanks:
            self.energy[f"pump_{t.name}"] = 0.0
            self.energy[f"valves_{t.name}"] = 0.0
        self.power = dict.fromkeys(self.energy, 0.0)
        self._tank_keys = tuple((t, f"pump_{t.name}", f"valves_{t.name}") for t in self.tanks)
        self._e_total = 0.0
        self._p_total = 0.0
        self._fin_is_fore = tuple(self.group_names[g].startswith("fore") for g in self.fin_group)

        # State: position NED, quaternion (body to NED), body velocity and rates
        ini = pc["initial"]
        self.pos = list(ini["position_ned"])
        self.quat = list(euler_to_quat(*(a * DEG for a in ini["euler_deg"])))
        self.nu = list(ini["body_velocity"]) + list(ini["body_rates"])
        self.external = [0.0] * 6      # body-frame force/moment applied from outside (tests, events)

        self.commands = Commands(n_fins, len(self.tanks))
        self.commands.vbs = [t.cmd for t in self.tanks]   # the tanks act on exactly these commands
        self.sensors = SensorSuite(cfg["sensors"], len(self.tanks), self.dt_us)
        self.frame = SensorFrame(len(self.tanks))

        self._mass_key = (0.0, 0.0)
        self._ma_unit = None
        self._mobility: float | None = None
        self._refresh_mass()
        if self.contact_on:
            omega_dt = math.sqrt(self._ck * self._mobility) * self.dt
            if omega_dt > 0.5:
                raise configs.ConfigError(
                    "environment config", "seabed.contact.stiffness",
                    f"{self._ck:g} N/m rings at {omega_dt:.2f} rad a step of {self.dt_us} us on a hull end "
                    f"(effective mass {1.0 / self._mobility:.0f} kg); the explicit integrator needs <= 0.5: "
                    f"at most {0.25 / (self._mobility * self.dt ** 2):.3g} N/m")
            start = self.seabed_clearance()
            if start < -START_IN_SEABED_M:
                raise configs.ConfigError(
                    "plant config", "plant.initial.position_ned",
                    f"{list(self.pos)} puts the hull {-start:.2f} m into the seabed (at "
                    f"{self.seabed.depth(self.pos[0], self.pos[1]):.1f} m there); start above it (at most "
                    f"{START_IN_SEABED_M} m in, resting) or set environment seabed.contact.enabled: false")
            self._contact_near = start < CONTACT_MARGIN_M
        self.sample_sensors()

    # ------------------------------------------------------------------ mass properties
    def point_masses(self) -> list[tuple[float, tuple[float, float, float]]]:
        pts = [(t.mass, t.position) for t in self.tanks]
        pts += list(zip(self.payload_mass, self.payload_pos))
        return pts

    def total_mass(self) -> float:
        return self.m_dry + sum(t.mass for t in self.tanks) + sum(self.payload_mass)

    def _refresh_mass(self) -> None:
        """Rebuild M_RB, M_A and the inverse mass matrix (when mass or density has moved).

        Gravity always uses the exact masses; only the inertia lags, by < 0.1 kg of ~2.5 t (4e-5).
        """
        m_tot = self.total_mass()
        rho = self.sea.density(self.pos[2])
        self._m_tot = m_tot
        self._mass_key = (m_tot, rho)
        self._h_grav = tuple(self.m_dry * c for c in self.r_g)
        rg = np.array(self.r_g)
        h = self.m_dry * rg
        io = np.diag(self.i_dry) + self.m_dry * (rg @ rg * np.eye(3) - np.outer(rg, rg))
        for m, pos in self.point_masses():
            rp = np.array(pos)
            h = h + m * rp
            io = io + m * (rp @ rp * np.eye(3) - np.outer(rp, rp))
        m_rb = np.zeros((6, 6))
        m_rb[:3, :3] = m_tot * np.eye(3)
        sh = _skew(h)
        m_rb[:3, 3:] = -sh
        m_rb[3:, :3] = sh
        m_rb[3:, 3:] = io
        if self.use_added_mass:
            if self._ma_unit is None:     # strip theory is linear in the density: build it once
                veh = self.cfg["vehicle"]
                pl = veh["planes"]
                secs = strip_sections(self.length, self.radius, pl["span"], pl["chord"],
                                      [(g["x"], g["fins_deg"]) for g in pl["groups"]], 1.0)
                self._ma_unit = added_mass_matrix(secs, 0.0)
                self._ma_surge = veh["hull"]["surge_added_mass_fraction"] * self.m_dry
            m_a = rho * self._ma_unit
            m_a[0, 0] = self._ma_surge
        else:
            m_a = np.zeros((6, 6))
        self.m_rb = m_rb
        self.m_a = m_a
        minv = np.linalg.inv(m_rb + m_a)
        self._minv = tuple(tuple(float(v) for v in row) for row in minv)
        if self._mobility is None:
            # mobility (1 / effective mass) of the hull's ends and middle, on the axis and a radius
            # below it, to a force along each body axis: the largest bounds the contact's stiffness and
            # damping. Once, from the mass at the start: the VBS moves it by a few per cent, well inside
            # the cap's factor of 4 (and this runs whenever the mass moves by 0.1 kg)
            mob = 0.0
            for bx in (-0.5 * self.length, 0.0, 0.5 * self.length):
                for rp in (np.array([bx, 0.0, 0.0]), np.array([bx, 0.0, self.radius]),
                           np.array([bx, self.radius, 0.0])):
                    for e in np.eye(3):
                        a = minv @ np.concatenate([e, np.cross(rp, e)])
                        mob = max(mob, float(e @ (a[:3] + np.cross(a[3:], rp))))
            self._mobility = mob
            self._c_max = 0.25 / (mob * self.dt)
        self._h = tuple(float(v) for v in h)
        self._h_grav = self._h
        self._io = tuple(tuple(float(v) for v in row) for row in io)
        self._ma = tuple(float(m_a[i, j]) for i, j in ((0, 0), (1, 1), (2, 2), (3, 3), (4, 4), (5, 5),
                                                         (1, 5), (2, 4)))
        self._ma_lin = tuple(tuple(float(v) for v in m_a[:, i]) for i in range(3))

    # ------------------------------------------------------------------ dynamics
    def _forces_and_accel(self, x: float, y: float, z: float, q0: float, q1: float, q2: float, q3: float,
                          u: float, v: float, w: float, p: float, q: float, r: float,
                          thrust: float, angles: list[float], record: bool) -> tuple:
        """Body accelerations and NED velocity for one state; ``record`` keeps plane forces."""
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
            half_rho_s = 0.5 * rho * self.plane_area
            tab = self.section
            cl_t, cd_t, inv, nmax = tab.cl, tab.cd, tab.inv_step, tab.n
            plate = self.plate_cd
            atan2, sqrt, pi, two_pi = math.atan2, math.sqrt, math.pi, 2.0 * math.pi
            nf_rec = self.plane_normal_force
            i = -1
            for rx, ry, rz, ny, nz in self.fins:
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
                        fp = -0.5 * rho * plate * self.plane_area * vnc * abs(vnc)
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
            W = self._m_tot * g
            vol = self.hull_volume0 * (1.0 - self.k_hull * (z if z > 0.0 else 0.0)) * fsub
            B = rho * vol * g
            X += (W - B) * kx
            Y += (W - B) * ky
            Z += (W - B) * kz
            hx, hy, hz = self._h_grav
            bx, by, bz = self.r_b
            K += g * (hy * kz - hz * ky) - B * (by * kz - bz * ky)
            M += g * (hz * kx - hx * kz) - B * (bz * kx - bx * kz)
            N += g * (hx * ky - hy * kx) - B * (bx * ky - by * kx)
            for j in (range(len(self.payload_volume)) if self._any_payload_volume else ()):
                vb = self.payload_volume[j]
                if vb:
                    bp = rho * vb * g * fsub
                    px, py, pz = self.payload_pos[j]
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

        if self._contact_near:
            cx, cy, cz, ck, cm, cn = self._contact(x, y, z, r00, r01, r02, r10, r11, r12, r20, r21, r22,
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
            mt = self._m_tot
            hx, hy, hz = self._h
            io = self._io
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
            a11, a22, a33, a44, a55, a66, a26, a35 = self._ma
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
            c0, c1, c2 = self._ma_lin
            X += c0[0] * ax + c1[0] * ay + c2[0] * az
            Y += c0[1] * ax + c1[1] * ay + c2[1] * az
            Z += c0[2] * ax + c1[2] * ay + c2[2] * az
            K += c0[3] * ax + c1[3] * ay + c2[3] * az
            M += c0[4] * ax + c1[4] * ay + c2[4] * az
            N += c0[5] * ax + c1[5] * ay + c2[5] * az

        m0, m1, m2, m3, m4, m5 = self._minv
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

    def _update_actuators(self) -> None:
        dt = self.dt
        cmd = self.commands
        # Thrust: saturate, then the lag 10/(s+10) (Section 3.1)
        tc = cmd.thrust
        if not math.isfinite(tc):
            tc = 0.0
        tc = min(max(tc, self.thrust_min), self.thrust_max)
        a = self.thrust_lag
        self.thrust = a * self.thrust + (1.0 - a) * tc
        # Planes: saturate, rate limit, then the lag 2/(s+2) (Section 3.2, Fig. 3.6)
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

    def step(self) -> None:
        """Advance the plant by one step of ``dt_us``; a non-finite state raises PlantDiverged."""
        try:
            self._step()
        except (ValueError, OverflowError, ZeroDivisionError) as exc:
            raise PlantDiverged(self._diverged_message([*self.pos, *self.quat, *self.nu])
                                + f" ({type(exc).__name__}: {exc})") from exc

    def _step(self) -> None:
        dt = self.dt
        # Exact mass and first moment of mass for gravity, one pass, no allocation
        mt = self.m_dry
        gx, gy, gz = self.r_g
        hx, hy, hz = mt * gx, mt * gy, mt * gz
        for t in self.tanks:
            m = t.m_w + t.m_a + t.m_c
            px, py, pz = t.position
            mt += m
            hx += m * px
            hy += m * py
            hz += m * pz
        pm = self.payload_mass
        for j, (px, py, pz) in enumerate(self.payload_pos):
            m = pm[j]
            mt += m
            hx += m * px
            hy += m * py
            hz += m * pz
        self._m_tot = mt
        self._h_grav = (hx, hy, hz)
        last_m, last_rho = self._mass_key
        if abs(mt - last_m) >= 0.1 or abs(self.sea.density(self.pos[2]) - last_rho) >= 0.05:
            self._refresh_mass()

        old_angles = list(self.plane_angle) if self.use_planes else self.plane_angle
        old_thrust = self.thrust
        self._update_actuators()

        x, y, z = self.pos
        q0, q1, q2, q3 = self.quat
        u, v, w, p, q, r = self.nu
        self.seabed_force = 0.0
        k1 = self._forces_and_accel(x, y, z, q0, q1, q2, q3, u, v, w, p, q, r, old_thrust, old_angles, True)
        (xd, yd, zd, q0d, q1d, q2d, q3d, ud, vd, wd, pd, qd, rd) = k1
        prev = self._k_prev
        if self.ab2 and prev is not None:
            # Adams-Bashforth 2: x += dt (3/2 f_n - 1/2 f_{n-1}), written as the trapezoid below
            k2 = tuple(2.0 * a - b for a, b in zip(k1, prev))
        else:
            k2 = self._forces_and_accel(x + dt * xd, y + dt * yd, z + dt * zd, q0 + dt * q0d, q1 + dt * q1d,
                                        q2 + dt * q2d, q3 + dt * q3d, u + dt * ud, v + dt * vd, w + dt * wd,
                                        p + dt * pd, q + dt * qd, r + dt * rd, self.thrust, self.plane_angle, False)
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

        # Payload mass changes (a cable paid out, a weight dropped)
        for j, rate in enumerate(self.payload_rate):
            if rate:
                m = self.payload_mass[j] + rate * dt
                if m <= self.payload_floor[j]:
                    m = self.payload_floor[j]
                    self.payload_rate[j] = 0.0
                self.payload_mass[j] = m

        self._integrate_power(u_start)
        self.step_index += 1
        self.t_us = self.step_index * self.dt_us
        self._check_seabed()
        self.sample_sensors()

    def seabed_clearance(self) -> float:
        """Height (m) of the hull's lowest point above the seabed, vertically, at the nose, the
        middle and the tail (a cylinder of the hull's radius and length); negative: that part is in
        the bottom. The points are the ones the contact force acts at (``_contact``): the lowest
        point of each cross-section, each over the seabed at its own horizontal position."""
        q0, q1, q2, q3 = self.quat
        r00 = 1.0 - 2.0 * (q2 * q2 + q3 * q3)
        r01 = 2.0 * (q1 * q2 - q0 * q3)
        r02 = 2.0 * (q1 * q3 + q0 * q2)
        r10 = 2.0 * (q1 * q2 + q0 * q3)
        r11 = 1.0 - 2.0 * (q1 * q1 + q3 * q3)
        r12 = 2.0 * (q2 * q3 - q0 * q1)
        r20 = 2.0 * (q1 * q3 - q0 * q2)
        r21 = 2.0 * (q2 * q3 + q0 * q1)
        r22 = 1.0 - 2.0 * (q1 * q1 + q2 * q2)
        sxy = math.sqrt(max(0.0, 1.0 - r20 * r20))
        if sxy > 1e-9:       # the lowest point of a cross-section: a radius along earth-down's y-z part
            ry, rz = self.radius * r21 / sxy, self.radius * r22 / sxy
        else:
            ry = rz = 0.0
        x, y, z = self.pos
        ox, oy, oz = r01 * ry + r02 * rz, r11 * ry + r12 * rz, r21 * ry + r22 * rz
        half = 0.5 * self.length
        depth = self.seabed.depth
        best = math.inf
        for bx in (-half, 0.0, half):
            c = depth(x + r00 * bx + ox, y + r10 * bx + oy) - (z + r20 * bx + oz)
            if c < best:
                best = c
        return best

    def _contact(self, x: float, y: float, z: float, r00: float, r01: float, r02: float, r10: float, r11: float,
                 r12: float, r20: float, r21: float, r22: float, u: float, v: float, w: float, p: float, q: float,
                 r: float, record: bool) -> tuple[float, float, float, float, float, float]:
        """Body force and moment of the seabed on the hull (Kelvin-Voigt spring-damper, never pulling).

        At the nose, the middle and the tail, the lowest point of the hull's cross-section that is in
        the bottom gets a normal force ``k * depth + c * speed into it`` (never pulling) along the
        seabed's upward normal and a friction force ``mu * normal`` against its sliding, linear below
        ``slip_speed``. Damping and the friction's linear part are capped at what one explicit step
        can take (a quarter of the hull's effective mass per step): at an impact the friction is then
        below Coulomb until the hull slides slower.
        """
        sb = self.seabed
        ca, sa = sb.direction()
        half = 0.5 * self.length
        sxy = math.sqrt(max(0.0, 1.0 - r20 * r20))
        if sxy > 1e-9:       # the lowest point of a cross-section: a radius along earth-down's y-z part
            ry, rz = self.radius * r21 / sxy, self.radius * r22 / sxy
        else:
            ry = rz = 0.0
        k, c_max = self._ck, self._c_max
        c = self._cc if self._cc < c_max else c_max
        mu, slip = self._cmu, self._cslip
        X = Y = Z = K = M = N = 0.0
        fn_sum = 0.0
        for bx in (-half, 0.0, half):
            px = x + r00 * bx + r01 * ry + r02 * rz
            py = y + r10 * bx + r11 * ry + r12 * rz
            pz = z + r20 * bx + r21 * ry + r22 * rz
            s_al = px * ca + py * sa
            pen = pz - sb.depth_along(s_al)
            if pen <= 0.0:
                continue
            g = sb.slope_along(s_al)
            inv = 1.0 / math.sqrt(1.0 + g * g)
            nx, ny, nz = g * ca * inv, g * sa * inv, -inv         # the seabed's upward normal (NED)
            vbx = u + q * rz - r * ry                             # the point's velocity, body axes
            vby = v + r * bx - p * rz
            vbz = w + p * ry - q * bx
            vx = r00 * vbx + r01 * vby + r02 * vbz
            vy = r10 * vbx + r11 * vby + r12 * vbz
            vz = r20 * vbx + r21 * vby + r22 * vbz
            vn = vx * nx + vy * ny + vz * nz                      # < 0: moving into the bottom
            fn = k * pen * inv - c * vn
            if fn <= 0.0:
                continue                                          # separating faster than it presses
            tx, ty, tz = vx - vn * nx, vy - vn * ny, vz - vn * nz
            vt = math.sqrt(tx * tx + ty * ty + tz * tz)
            ct = mu * fn / (vt if vt > slip else slip)
            if ct > c_max:
                ct = c_max
            fx, fy, fz = fn * nx - ct * tx, fn * ny - ct * ty, fn * nz - ct * tz
            fbx = r00 * fx + r10 * fy + r20 * fz                  # to body axes
            fby = r01 * fx + r11 * fy + r21 * fz
            fbz = r02 * fx + r12 * fy + r22 * fz
            X += fbx
            Y += fby
            Z += fbz
            K += ry * fbz - rz * fby
            M += rz * fbx - bx * fbz
            N += bx * fby - ry * fbx
            fn_sum += fn
        if record:
            self.seabed_force = fn_sum
            if fn_sum > self.seabed_force_max:
                self.seabed_force_max = fn_sum
        return X, Y, Z, K, M, N

    def seabed_summary(self) -> dict:
        """The run's seabed record, as the plant's summary reports it (sil/metrics.py reads it)."""
        return {"clearance_min_m": self.seabed_clearance_min if math.isfinite(self.seabed_clearance_min) else None,
                "contact_s": self.seabed_contact_us * 1e-6,
                "first_contact_s": self.seabed_first_contact_us * 1e-6 if self.seabed_first_contact_us >= 0 else None,
                "contact_force": self.contact_on, "force_max_n": self.seabed_force_max}

    def _check_seabed(self) -> None:
        """Clearance and contact of this step. Contact is any step in which the hull's lowest
        point was in the bottom or the bottom pushed on it (a force however small)."""
        c = self.seabed_clearance()
        self._contact_near = self.contact_on and c < CONTACT_MARGIN_M
        if c < self.seabed_clearance_min:
            self.seabed_clearance_min = c
        if c < 0.0 or self.seabed_force > 0.0:
            self.seabed_contact_us += self.dt_us
            if self.seabed_first_contact_us < 0:
                self.seabed_first_contact_us = self.t_us if c < 0.0 else self.t_us - self.dt_us

    def _integrate_power(self, u_start: float) -> None:
        dt = self.dt
        pw = self.power
        en = self.energy
        u = 0.5 * (u_start + self.nu[0])
        th = self.thrust
        if th >= 0.0:
            pt = u * th / self.thrust_eff if u > 0.0 else 0.0                                 # Eq. 2.52
        else:
            # reversed (braking while moving ahead): no regeneration, the shaft still works to push
            # water against the flow, at the reversed propeller's lower efficiency (conservative)
            pt = -th * (u if u > 0.0 else -u) / self.thrust_eff_rev
        pf = pa = 0.0
        hold = self.plane_hold_power
        arm = self.plane_arm
        nf, rates, angles = self.plane_normal_force, self.plane_rate_now, self.plane_angle
        i = 0
        for is_fore in self._fin_is_fore:
            pi_ = abs(nf[i] * rates[i]) * arm                                                # Eq. 2.53
            a = angles[i]
            if a > 1e-4 or a < -1e-4:
                pi_ += hold
            if is_fore:
                pf += pi_
            else:
                pa += pi_
            i += 1
        hotel = self.hotel_power
        pw["thrust"] = pt
        pw["planes_fore"] = pf
        pw["planes_aft"] = pa
        pw["hotel"] = hotel
        en["thrust"] += pt * dt
        en["planes_fore"] += pf * dt
        en["planes_aft"] += pa * dt
        en["hotel"] += hotel * dt
        p_total = pt + pf + pa + hotel
        e_vbs = 0.0
        for t, kp, kv in self._tank_keys:
            pw[kp] = t.power_pump
            pw[kv] = t.power_valves
            en[kp] = t.energy_pump
            en[kv] = t.energy_valves
            p_total += t.power_pump + t.power_valves
            e_vbs += t.energy_pump + t.energy_valves
        self._p_total = p_total
        self._e_total = en["thrust"] + en["planes_fore"] + en["planes_aft"] + en["hotel"] + e_vbs

    def energy_total(self) -> float:
        return self._e_total

    # ------------------------------------------------------------------ sensors
    def altitude_true(self) -> float:
        """Range along the altimeter beam to the seabed, or -1 when out of range."""
        q0, q1, q2, q3 = self.quat
        if self.sensors.beam_vertical:
            dx, dy, dz = 0.0, 0.0, 1.0
        else:
            dx = 2.0 * (q1 * q3 + q0 * q2)
            dy = 2.0 * (q2 * q3 - q0 * q1)
            dz = 1.0 - 2.0 * (q1 * q1 + q2 * q2)
        x, y, z = self.pos
        r = self.seabed.range_along(x, y, z, dx, dy, dz, self.sensors.max_range)
        if r < 0.0:
            # the fixed-point iteration gives up where the beam is steep to the seabed (a pitched
            # hull over a slope): the ray cast finds it if it is there
            r = self.seabed.ray(x, y, z, dx, dy, dz, self.sensors.max_range)
        return r

    def _body_ray(self, d: tuple[float, float, float], max_range: float) -> float:
        """Range along the body-frame unit vector ``d`` to the seabed, or -1 (no return)."""
        q0, q1, q2, q3 = self.quat
        bx, by, bz = d
        # body -> NED: the rotation matrix of the attitude quaternion, applied to d
        nx = (1.0 - 2.0 * (q2 * q2 + q3 * q3)) * bx + 2.0 * (q1 * q2 - q0 * q3) * by + 2.0 * (q1 * q3 + q0 * q2) * bz
        ny = 2.0 * (q1 * q2 + q0 * q3) * bx + (1.0 - 2.0 * (q1 * q1 + q3 * q3)) * by + 2.0 * (q2 * q3 - q0 * q1) * bz
        nz = 2.0 * (q1 * q3 - q0 * q2) * bx + 2.0 * (q2 * q3 + q0 * q1) * by + (1.0 - 2.0 * (q1 * q1 + q2 * q2)) * bz
        x, y, z = self.pos
        return self.seabed.ray(x, y, z, nx, ny, nz, max_range)

    def beams_true(self, out: list[float], fwd: list[float] | None = None) -> None:
        """The four DVL beam ranges into ``out`` and the forward sonar's into ``fwd``; -1: none."""
        ss = self.sensors
        for i, d in enumerate(ss.dvl_dirs):
            out[i] = self._body_ray(d, ss.dvl_range)
        if fwd is not None:
            for i, d in enumerate(ss.fwd_dirs):
                fwd[i] = self._body_ray(d, ss.fwd_range)

    def _sample_beams(self, f: SensorFrame) -> None:
        ss = self.sensors
        if ss.all_ideal:
            self.beams_true(f.beams, f.forward)
            return
        t4, o4, t8, o8 = ss._t4, ss._o4, ss._t8, ss._o8
        self.beams_true(t4, t8)
        ok = ss.dvl.sample(t4, o4)
        for i in range(4):
            f.beams[i] = o4[i] if ok and t4[i] >= 0.0 and o4[i] >= 0.0 else -1.0
        ok = ss.fwd.sample(t8, o8)
        for i in range(len(t8)):
            f.forward[i] = o8[i] if ok and t8[i] >= 0.0 and o8[i] >= 0.0 else -1.0

    def sample_sensors(self) -> SensorFrame:
        f = self.frame
        ss = self.sensors
        f.t_us = self.t_us
        if ss.all_ideal:
            return self._sample_ideal(f)
        t1, o1, t3, o3, t2, o2 = ss._t1, ss._o1, ss._t3, ss._o3, ss._t2, ss._o2
        t1[0] = self.pos[2]
        f.depth_valid = ss.depth.sample(t1, o1)
        f.depth = o1[0]
        f.pressure = self.sea.pressure(o1[0])
        if self.step_index % ss.altimeter_every == 0:
            alt = self.altitude_true()
            t1[0] = alt
            f.altitude_valid = ss.altitude.sample(t1, o1) and alt >= 0.0
            f.altitude = o1[0] if alt >= 0.0 else -1.0
            self._sample_beams(f)
        t3[0], t3[1], t3[2] = quat_to_euler(*self.quat)
        f.attitude_valid = ss.attitude.sample(t3, o3)
        f.roll, f.pitch, f.yaw = o3
        nu = self.nu
        t3[0], t3[1], t3[2] = nu[3], nu[4], nu[5]
        f.rates_valid = ss.rates.sample(t3, o3)
        f.p, f.q, f.r = o3
        t3[0], t3[1], t3[2] = nu[0], nu[1], nu[2]
        f.velocity_valid = ss.velocity.sample(t3, o3)
        f.u, f.v, f.w = o3
        t3[0], t3[1], t3[2] = self.pos
        f.position_valid = ss.position.sample(t3, o3)
        f.north, f.east, f.down = o3
        for i, t in enumerate(self.tanks):
            t2[0], t2[1] = t.p_a, t.p_c
            ok = ss.tank_pressure[i].sample(t2, o2)
            f.tank_p_air[i], f.tank_p_charge[i] = o2
            t1[0] = t.v_w
            ok = ss.water_volume[i].sample(t1, o1) and ok
            f.tank_water[i] = o1[0]
            t1[0] = t.q_pump + t.q_ff
            ok = ss.flow[i].sample(t1, o1) and ok
            f.tank_flow[i] = o1[0]
            f.tank_valid[i] = ok
        f.energy_used = self._e_total
        f.power = self._p_total
        return f

    def _sample_ideal(self, f: SensorFrame) -> SensorFrame:
        """The true state, as perfect sensors give it (the shipped default)."""
        x, y, z = self.pos
        f.depth = z
        f.pressure = self.sea.pressure(z)
        f.depth_valid = True
        if self.step_index % self.sensors.altimeter_every == 0:     # a ping; held in between
            alt = self.altitude_true()
            f.altitude = alt
            f.altitude_valid = alt >= 0.0
            self._sample_beams(f)
        f.roll, f.pitch, f.yaw = quat_to_euler(*self.quat)
        f.attitude_valid = True
        nu = self.nu
        f.u, f.v, f.w, f.p, f.q, f.r = nu
        f.velocity_valid = f.rates_valid = True
        f.north, f.east, f.down = x, y, z
        f.position_valid = True
        i = 0
        for t in self.tanks:
            f.tank_p_air[i] = t.p_a
            f.tank_p_charge[i] = t.p_c
            f.tank_water[i] = t.v_w
            f.tank_flow[i] = t.q_pump + t.q_ff
            f.tank_valid[i] = True
            i += 1
        f.energy_used = self._e_total
        f.power = self._p_total
        return f

    # ------------------------------------------------------------------ helpers
    def accelerations(self) -> tuple[float, float, float, float, float, float]:
        """Body accelerations (u_dot .. r_dot) at the present state and actuator positions."""
        self._m_tot = self.total_mass()
        d = self._forces_and_accel(*self.pos, *self.quat, *self.nu, self.thrust, self.plane_angle, False)
        return d[7], d[8], d[9], d[10], d[11], d[12]

    def euler(self) -> tuple[float, float, float]:
        return quat_to_euler(*self.quat)

    def state_vector(self) -> list[float]:
        return [*self.pos, *self.euler(), *self.nu]

    def net_buoyancy(self, z: float | None = None) -> float:
        """Buoyancy minus weight (N, positive up) at depth z with the present masses."""
        zz = self.pos[2] if z is None else z
        vol = self.hull_volume0 * (1.0 - self.k_hull * max(zz, 0.0)) * submerged_fraction(zz, self.radius)
        rho = self.sea.density(zz)
        return (rho * (vol + sum(self.payload_volume)) - self.total_mass()) * self.g

    def _diverged_message(self, s: list[float]) -> str:
        names = ("north", "east", "down", "q0", "q1", "q2", "q3", "u", "v", "w", "p", "q", "r")
        st = ", ".join(f"{n}={val:.6g}" for n, val in zip(names, s))
        return (f"plant state became non-finite at t = {self.t_us + self.dt_us} us "
                f"(step {self.step_index + 1}); state: {st}")


def _skew(a: np.ndarray) -> np.ndarray:
    return np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])


def euler_to_quat(phi: float, theta: float, psi: float) -> tuple[float, float, float, float]:
    """Unit quaternion (w, x, y, z) of ZYX Euler angles roll phi, pitch theta, yaw psi."""
    cr, sr = math.cos(0.5 * phi), math.sin(0.5 * phi)
    cp, sp = math.cos(0.5 * theta), math.sin(0.5 * theta)
    cy, sy = math.cos(0.5 * psi), math.sin(0.5 * psi)
    return (cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy,
            cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy)


def quat_to_euler(q0: float, q1: float, q2: float, q3: float) -> tuple[float, float, float]:
    """ZYX Euler angles (roll, pitch, yaw) in radians of a unit quaternion."""
    s = 2.0 * (q0 * q2 - q3 * q1)
    s = 1.0 if s > 1.0 else (-1.0 if s < -1.0 else s)
    return (math.atan2(2.0 * (q0 * q1 + q2 * q3), 1.0 - 2.0 * (q1 * q1 + q2 * q2)),
            math.asin(s),
            math.atan2(2.0 * (q0 * q3 + q1 * q2), 1.0 - 2.0 * (q2 * q2 + q3 * q3)))
