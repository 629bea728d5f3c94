"""Mass, inertia and strip-theory added mass of the hull with its two plane stations.

Body frame x forward, y starboard, z down, origin O at the hull's geometric centre.

Rigid body (Eqs. 2.5-2.7): a solid cylinder of mass m about its own centre of gravity.
Added mass (Eqs. 2.8-2.15): strip theory over the hull, the fore-plane section and the aft
(X, treated as cruciform for added mass as the thesis does) section. Per unit length, a circle
of radius a with fins to half-span b has ``rho pi (b^2 - a^2 + a^4/b^2)`` normal to the fins and
``rho pi a^2`` along them; the bare hull ``rho pi a^2`` both ways. Roll added inertia of a finned
section uses the flat-plate value ``(pi/8) rho (b^2 - a^2)^2`` per fin pair (Newman), an
approximation the thesis does not state; the bare circle adds none.
"""

from __future__ import annotations

import math

import numpy as np


class Section:
    """One strip of the hull between x_aft and x_fore with its per-length added masses."""

    __slots__ = ("x_aft", "x_fore", "m_y", "m_z", "k_p")

    def __init__(self, x_aft: float, x_fore: float, m_y: float, m_z: float, k_p: float) -> None:
        self.x_aft, self.x_fore, self.m_y, self.m_z, self.k_p = x_aft, x_fore, m_y, m_z, k_p


def strip_sections(length: float, radius: float, span: float, chord: float,
                   stations: list[tuple[float, list[float]]], rho: float) -> list[Section]:
    """Split the hull into bare and finned strips; ``stations`` are (x_quarter_chord, fin angles)."""
    a = radius
    b = radius + span
    finned = []
    for x_qc, fins in stations:
        x_fore = x_qc + 0.25 * chord
        x_aft = x_qc - 0.75 * chord
        horiz = any(abs(math.sin(math.radians(f))) < 0.5 for f in fins)
        vert = any(abs(math.cos(math.radians(f))) < 0.5 for f in fins)
        diag = not horiz and not vert
        fin_term = rho * math.pi * (b * b - a * a + a ** 4 / (b * b))
        bare = rho * math.pi * a * a
        pairs = max(1, len(fins) // 2)
        if diag:  # X fins: cruciform approximation in both directions (Section 2.2.1)
            m_y = m_z = fin_term
        else:
            m_z = fin_term if horiz else bare
            m_y = fin_term if vert else bare
        k_p = pairs * (math.pi / 8.0) * rho * (b * b - a * a) ** 2
        finned.append(Section(x_aft, x_fore, m_y, m_z, k_p))
    finned.sort(key=lambda s: s.x_aft)
    out: list[Section] = []
    x = -0.5 * length
    bare = rho * math.pi * a * a
    for s in finned:
        if s.x_aft > x:
            out.append(Section(x, s.x_aft, bare, bare, 0.0))
        out.append(s)
        x = s.x_fore
    if x < 0.5 * length:
        out.append(Section(x, 0.5 * length, bare, bare, 0.0))
    return out


def added_mass_matrix(sections: list[Section], surge: float) -> np.ndarray:
    """6x6 added-mass matrix M_A (positive definite, symmetric) from strip theory.

    Sway-yaw and heave-pitch couple through the first moment of the section masses: a strip
    at x moves with v + x r sideways and w - x q vertically.
    """
    m = np.zeros((6, 6))
    m[0, 0] = surge
    for s in sections:
        l1 = s.x_fore - s.x_aft
        l2 = 0.5 * (s.x_fore ** 2 - s.x_aft ** 2)
        l3 = (s.x_fore ** 3 - s.x_aft ** 3) / 3.0
        m[1, 1] += s.m_y * l1
        m[2, 2] += s.m_z * l1
        m[3, 3] += s.k_p * l1
        m[4, 4] += s.m_z * l3  # Eq. 2.14
        m[5, 5] += s.m_y * l3  # Eq. 2.15
        m[1, 5] += s.m_y * l2
        m[5, 1] += s.m_y * l2
        m[2, 4] -= s.m_z * l2
        m[4, 2] -= s.m_z * l2
    return m


def cylinder_inertia(mass: float, radius: float, length: float) -> tuple[float, float, float]:
    """(I_x, I_y, I_z) of a solid cylinder about its centre (Eqs. 2.5-2.7)."""
    ix = 0.5 * mass * radius * radius
    iy = mass * (3.0 * radius * radius + length * length) / 12.0
    return ix, iy, iy


def submerged_fraction(depth: float, radius: float) -> float:
    """Fraction of a horizontal circular section of ``radius`` centred at ``depth`` under water."""
    if depth >= radius:
        return 1.0
    if depth <= -radius:
        return 0.0
    d = depth / radius
    return (math.acos(-d) + d * math.sqrt(1.0 - d * d)) / math.pi
