"""Attitude kinematics: unit quaternions (body to NED, scalar first) and ZYX Euler angles."""

from __future__ import annotations

import math
from collections.abc import Sequence

# a fixed tuple of three floats, which the native build keeps unboxed
Vec3 = tuple[float, float, float]


def vec3(v: Sequence) -> Vec3:
    """Three numbers (a config's list, a numpy vector) as a Vec3 of floats."""
    return (float(v[0]), float(v[1]), float(v[2]))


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


def body_to_ned(q0: float, q1: float, q2: float, q3: float, bx: float, by: float,
                bz: float) -> tuple[float, float, float]:
    """The body-frame vector (bx, by, bz) in NED axes, rotated by the attitude quaternion."""
    return ((1.0 - 2.0 * (q2 * q2 + q3 * q3)) * bx + 2.0 * (q1 * q2 - q0 * q3) * by + 2.0 * (q1 * q3 + q0 * q2) * bz,
            2.0 * (q1 * q2 + q0 * q3) * bx + (1.0 - 2.0 * (q1 * q1 + q3 * q3)) * by + 2.0 * (q2 * q3 - q0 * q1) * bz,
            2.0 * (q1 * q3 - q0 * q2) * bx + 2.0 * (q2 * q3 + q0 * q1) * by + (1.0 - 2.0 * (q1 * q1 + q2 * q2)) * bz)


def ned_to_body(q0: float, q1: float, q2: float, q3: float, n: float, e: float,
                d: float) -> tuple[float, float, float]:
    """The NED vector (n, e, d) in body axes: the transpose of ``body_to_ned``'s rotation."""
    return (((1.0 - 2.0 * (q2 * q2 + q3 * q3)) * n + 2.0 * (q1 * q2 + q0 * q3) * e
             + 2.0 * (q1 * q3 - q0 * q2) * d),
            (2.0 * (q1 * q2 - q0 * q3) * n + (1.0 - 2.0 * (q1 * q1 + q3 * q3)) * e
             + 2.0 * (q2 * q3 + q0 * q1) * d),
            (2.0 * (q1 * q3 + q0 * q2) * n + 2.0 * (q2 * q3 - q0 * q1) * e
             + (1.0 - 2.0 * (q1 * q1 + q2 * q2)) * d))
