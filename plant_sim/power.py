"""Electrical power and energy, per consumer: thruster (Eq. 2.52), fore and aft planes (Eq. 2.53
and the holding power), hotel load, each tank's pump and valves (plant_sim.vbs keeps those).

Config slices: ``vehicle.power``, and the thruster's efficiencies and the planes' actuation arm and
holding power (read from ``Actuators``).
"""

from __future__ import annotations

from plant_sim.actuators import Actuators
from plant_sim.vbs import VbsTank


class PowerModel:
    """``power`` (W) and ``energy`` (J) by consumer; ``e_total`` and ``p_total`` their sums."""

    def __init__(self, power: dict, act: Actuators, tanks: list[VbsTank], dt: float) -> None:
        self.act = act
        self.dt = dt
        self.battery_capacity = float(power["battery_capacity_kj"]) * 1e3
        self.hotel_power = float(power["hotel_load"])
        self.energy: dict[str, float] = {"thrust": 0.0, "planes_fore": 0.0, "planes_aft": 0.0, "hotel": 0.0}
        for t in tanks:
            self.energy[f"pump_{t.name}"] = 0.0
            self.energy[f"valves_{t.name}"] = 0.0
        self.power = dict.fromkeys(self.energy, 0.0)
        self._tank_keys = tuple((t, f"pump_{t.name}", f"valves_{t.name}") for t in tanks)
        self.e_total = 0.0
        self.p_total = 0.0

    def integrate(self, u: float) -> None:
        """One step at the mean surge speed ``u`` over it."""
        dt = self.dt
        pw = self.power
        en = self.energy
        act = self.act
        th = act.thrust
        if th >= 0.0:
            pt = u * th / act.thrust_eff if u > 0.0 else 0.0                                  # Eq. 2.52
        else:
            # reversed (braking while moving ahead): no regeneration, the shaft still works to push
            # water against the flow, at the reversed propeller's lower efficiency (conservative)
            pt = -th * (u if u > 0.0 else -u) / act.thrust_eff_rev
        pf = pa = 0.0
        hold = act.hold_power
        arm = act.arm
        nf, rates, angles = act.plane_normal_force, act.plane_rate_now, act.plane_angle
        i = 0
        for is_fore in act.fin_is_fore:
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
        self.p_total = p_total
        self.e_total = en["thrust"] + en["planes_fore"] + en["planes_aft"] + en["hotel"] + e_vbs
