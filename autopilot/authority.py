"""What the actuators can do at this speed and depth (issue 36): the authority model the terrain
guidance and the VBS share.

* **Planes.** A plane's force goes with u^2. The steepest pitch the stern planes hold against the
  righting moment (which goes with sin(pitch)) is asin(sin(max_pitch_ref) (u/u_ref)^2); the
  vertical speed the planes alone give is u sin(that pitch) (a dive: ``dive_fraction`` of it,
  the guidance's own rule, ``terrain.max_dive_at``).
* **VBS.** Net weight dW (N, heavy positive) against the hull's and fins' lift with angle of
  attack and their cross-flow drag gives a steady vertical speed w (down positive) at forward
  speed u: dW = k_lift u w + k_cross w |w| (``authority.heave``). The two coefficients are
  the plant's, measured (docs/guidance.md "The authority model"): with the stern planes holding
  level, 100 N heavy sinks 0.37 m/s at 0.3 m/s, 0.13 m/s at 0.8 and 0.09 m/s at 1.2. At low
  speed the VBS is the actuator that still moves the vehicle up and down; at 1.5 m/s the planes
  give ~1 m/s of vertical speed and the VBS is only trim.
* The water moves at the tanks' rate (``authority.tank_rate_kg_s``, both tanks together): a
  share of ballast takes |m| / rate to arrive, the lead a plan ahead needs.

No allocation: plain float arithmetic, called from the mode and VBS tasks.
"""

from __future__ import annotations

import math

G = 9.81


class Authority:
    __slots__ = ("ref_speed", "sin_max_pitch", "dive_pitch_cap", "k_lift", "k_cross", "tank_rate", "plane_share",
                 "carry_max", "bow_k")

    def __init__(self, cfg: dict) -> None:
        self.configure(cfg)

    def configure(self, cfg: dict) -> None:
        a = cfg["authority"]
        self.ref_speed = cfg["gain_schedule"]["reference_speed_mps"]
        self.sin_max_pitch = math.sin(math.radians(cfg["terrain"]["max_pitch_deg"]))
        self.dive_pitch_cap = math.radians(cfg["large_depth_change"]["pitch_deg"])
        self.k_lift = a["heave"]["k_lift_n_s2_m2"]
        self.k_cross = a["heave"]["k_cross_n_s2_m2"]
        self.tank_rate = a["tank_rate_kg_s"]
        self.plane_share = a["plane_share"]
        self.bow_k = a["bow_lift_n_per_deg_m2_s2"]
        self.carry_max = cfg["vbs"]["carry"]["max_kg"]

    # ------------------------------------------------------------------ planes
    def max_pitch(self, u: float) -> float:
        """The steepest pitch (rad) the stern planes hold at speed u."""
        k = u / self.ref_speed if self.ref_speed > 0.0 else 1.0
        x = self.sin_max_pitch * k * k
        g = math.asin(x if x < 1.0 else 1.0)
        return g if g < self.dive_pitch_cap else self.dive_pitch_cap

    def plane_rate(self, u: float, pitch: float) -> float:
        """The vertical speed (m/s) flying at ``pitch`` (rad) gives at speed u, the planes holding it,
        ``plane_share`` of it: the rest is the planes' margin for disturbances."""
        return self.plane_share * u * math.sin(pitch if pitch > 0.0 else -pitch)

    def bow_lift(self, alpha: float, u: float) -> float:
        """The bow planes' lift (N, up +) at deflection ``alpha`` (rad, up +) and speed u."""
        return self.bow_k * u * u * math.degrees(alpha)

    # ------------------------------------------------------------------ VBS
    def heave_weight(self, w: float, u: float) -> float:
        """The net weight (N, heavy positive) that gives vertical speed ``w`` (m/s, down positive)
        at forward speed u (m/s)."""
        uu = u if u > 0.0 else 0.0
        return self.k_lift * uu * w + self.k_cross * w * (w if w > 0.0 else -w)

    def heave_rate(self, dw: float, u: float) -> float:
        """The inverse: the vertical speed (m/s, down positive) net weight ``dw`` (N) gives at speed u."""
        a = self.k_cross
        b = self.k_lift * (u if u > 0.0 else 0.0)
        x = dw if dw > 0.0 else -dw
        if a <= 0.0:
            w = x / b if b > 0.0 else 0.0
        else:
            w = (-b + math.sqrt(b * b + 4.0 * a * x)) / (2.0 * a)
        return w if dw >= 0.0 else -w

    def carry_rate(self, u: float) -> float:
        """The vertical speed (m/s) the VBS's carry share at its largest (``vbs.carry.max_kg`` in
        each tank) gives at speed u, either way."""
        return self.heave_rate(2.0 * self.carry_max * G, u)

    def carry_decel(self, u: float) -> float:
        """How fast (m/s^2) the tanks change the vertical speed the VBS gives at speed u: the
        weight's rate (tank_rate g) over the heave model's slope dW/dw at small w."""
        k = self.k_lift * (u if u > 0.05 else 0.05)
        return self.tank_rate * G / k

    def arrive_s(self, kg: float) -> float:
        """How long the tanks take to move ``kg`` of water (s)."""
        m = kg if kg > 0.0 else -kg
        return m / self.tank_rate if self.tank_rate > 0.0 else math.inf
