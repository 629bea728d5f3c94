"""The seabed under the hull: its clearance at the nose, the middle and the tail, checked every
step, and (with ``environment.seabed.contact.enabled``) the bottom's push back at those points.

Config slice: ``environment.seabed.contact``; the hull's length and radius and its mobility (from
the mass properties) bound the contact's stiffness for the explicit integrator. The record
(clearance, contact time, largest force) is what the plant's summary reports.
"""

from __future__ import annotations

import math

from configs import ConfigError
from plant_sim.seabed import Seabed

# the contact forces are evaluated while the seabed check of the last step found the hull this close
# to the bottom: 1 m covers 50 m/s of closing speed in one 20 ms step
CONTACT_MARGIN_M = 1.0


class SeabedContact:
    """Clearance and contact record of one hull over one seabed."""

    def __init__(self, contact: dict, seabed: Seabed, length: float, radius: float, dt_us: int,
                 mobility: float) -> None:
        self.seabed = seabed
        self.length, self.radius = length, radius
        self.dt_us = dt_us
        self.enabled = bool(contact["enabled"])
        self.k, self.c = float(contact["stiffness"]), float(contact["damping"])
        self.mu, self.slip = float(contact["friction"]), float(contact["slip_speed"])
        dt = dt_us * 1e-6
        self.c_max = 0.25 / (mobility * dt)   # damping an explicit step can take: a quarter of the effective mass
        if self.enabled:
            omega_dt = math.sqrt(self.k * mobility) * dt
            if omega_dt > 0.5:
                raise ConfigError(
                    "environment config", "seabed.contact.stiffness",
                    f"{self.k:g} N/m rings at {omega_dt:.2f} rad a step of {dt_us} us on a hull end "
                    f"(effective mass {1.0 / mobility:.0f} kg); the explicit integrator needs <= 0.5: "
                    f"at most {0.25 / (mobility * dt ** 2):.3g} N/m")
        self.near = False                  # the last check found the hull within CONTACT_MARGIN_M
        self.force_max = 0.0               # largest normal force of the bottom on the hull (N)
        self.clearance_min = math.inf
        self.contact_us = 0
        self.first_contact_us = -1
        self.force_now = 0.0               # the bottom's normal force in the last step (N)

    def clearance(self, pos: list[float], quat: list[float]) -> float:
        """Height (m) of the hull's lowest point above the seabed, vertically, at the nose, the
        middle and the tail (a cylinder of the hull's radius and length); negative: that part is in
        the bottom. The points are the ones the contact force acts at (``force``): the lowest
        point of each cross-section, each over the seabed at its own horizontal position."""
        q0, q1, q2, q3 = quat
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
        x, y, z = pos
        ox, oy, oz = r01 * ry + r02 * rz, r11 * ry + r12 * rz, r21 * ry + r22 * rz
        half = 0.5 * self.length
        depth = self.seabed.depth
        best = math.inf
        for bx in (-half, 0.0, half):
            c = depth(x + r00 * bx + ox, y + r10 * bx + oy) - (z + r20 * bx + oz)
            if c < best:
                best = c
        return best

    def force(self, x: float, y: float, z: float, r00: float, r01: float, r02: float, r10: float, r11: float,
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
        k, c_max = self.k, self.c_max
        c = self.c if self.c < c_max else c_max
        mu, slip = self.mu, self.slip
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
            self.force_now = fn_sum
            if fn_sum > self.force_max:
                self.force_max = fn_sum
        return X, Y, Z, K, M, N

    def check(self, clearance: float, t_us: int) -> None:
        """Clearance and contact of the step ending at ``t_us``. Contact is any step in which the
        hull's lowest point was in the bottom or the bottom pushed on it (a force however small)."""
        c = clearance
        self.near = self.enabled and c < CONTACT_MARGIN_M
        if c < self.clearance_min:
            self.clearance_min = c
        if c < 0.0 or self.force_now > 0.0:
            self.contact_us += self.dt_us
            if self.first_contact_us < 0:
                self.first_contact_us = t_us if c < 0.0 else t_us - self.dt_us

    def summary(self) -> dict:
        """The run's seabed record, as the plant's summary reports it (sil/metrics.py reads it)."""
        return {"clearance_min_m": self.clearance_min if math.isfinite(self.clearance_min) else None,
                "contact_s": self.contact_us * 1e-6,
                "first_contact_s": self.first_contact_us * 1e-6 if self.first_contact_us >= 0 else None,
                "contact_force": self.enabled, "force_max_n": self.force_max}
