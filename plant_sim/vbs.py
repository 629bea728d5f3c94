"""Seawater variable ballast system: tank, pump, directional and free-flow valves, charge tank.

One :class:`VbsTank` is one VBS of Chapter 4 (Fig. 4.1). The plant takes the commands the
hardware takes and does what the hardware would:

* pump level ``n`` (0..1) and direction (+1 into the tank, -1 out, 0 directional valve centred);
  flow ``Q = eta_v(load) Q_p100 n`` (Eq. 4.5) with ``eta_v = eta_v0 - drop * load`` (Eq. 4.6),
  zero when the load is beyond what the pump can deliver;
* free-flow valve opening (0..1): orifice flow ``C A sqrt(2 dP / rho_upstream)`` (Eqs. 4.14-4.15)
  in the direction the pressures give, never past equal pressure;
* vent valve: tank air to the sea while ``P_a > P_sw`` (Eq. 4.17);
* charge valve: charge tank to VBS tank while ``P_c > P_a`` (Eq. 4.16 with ``P_c - P_a``, the
  tank-to-tank difference; Eq. B.11 writes ``P_c - P_w``, see RESULTS.md);
* regen valve: VBS tank back to the charge tank while ``P_a > P_c`` (Section 5.2.2).

Air is an ideal gas at constant temperature (Eqs. 4.7-4.9). Masses follow Eqs. 4.18-4.21.
All pressures are absolute, in Pa; volumes in m^3; flows in m^3/s; mass flows in kg/s.

Orifice flows are SI. The thesis evaluated them with dP in kPa; the config holds the
correspondingly calibrated effective areas (A_thesis / sqrt(1000)), RESULTS.md quirk 1.
"""

from __future__ import annotations

import math


def pump_flow(par: VbsParams, level: float, load: float) -> float:
    """Delivered pump flow (m^3/s) at load level 0..1 against ``load`` Pa (Eqs. 4.5-4.6)."""
    eta = par.eta0 - par.eta_drop * (load if load > 0.0 else 0.0)
    return (eta if eta > 0.0 else 0.0) * par.q100 * level


def orifice_water_flow(par: VbsParams, opening: float, dp: float, rho: float) -> float:
    """Free flow (m^3/s) through the free-flow valve, ``dp`` > 0 Pa, upstream density ``rho``."""
    return par.cd * par.a_water * opening * math.sqrt(2.0 * dp / rho)


def orifice_air_flow(par: VbsParams, dp: float, rho_up: float) -> float:
    """Air mass flow (kg/s) through a charge, regen or vent valve (Eqs. 4.13, 4.16-4.17)."""
    return par.cd * par.y_air * par.a_air * math.sqrt(2.0 * rho_up * dp)


class VbsCommand:
    """What the hardware of one VBS is told to do (the DBC's per-tank actuator frame)."""

    __slots__ = ("pump_level", "pump_dir", "ff_open", "vent", "charge", "regen")

    def __init__(self) -> None:
        self.pump_level = 0.0
        self.pump_dir = 0
        self.ff_open = 0.0
        self.vent = False
        self.charge = False
        self.regen = False

    def clear(self) -> None:
        self.pump_level = 0.0
        self.pump_dir = 0
        self.ff_open = 0.0
        self.vent = self.charge = self.regen = False


class VbsParams:
    """Constants shared by every tank of one vehicle (from configs/vbs.yaml)."""

    __slots__ = ("rt", "v_tank", "v_air_min", "v_charge", "p_charge_max", "q100", "eta0", "eta_drop",
                 "pump_eff", "pump_min_power", "valve_power", "cd", "a_water", "a_air", "y_air",
                 "atmosphere")

    def __init__(self, cfg: dict) -> None:
        # typed as they are read (float()): the native build then keeps them unboxed
        self.rt = float(cfg["gas"]["gas_constant"] * cfg["gas"]["temperature"])
        self.atmosphere = float(cfg["gas"]["atmosphere"])
        self.v_tank = float(cfg["tank_volume_l"]) * 1e-3
        self.v_air_min = float(cfg["min_air_volume_l"]) * 1e-3
        if self.v_air_min >= self.v_tank:
            raise ValueError("min_air_volume_l must be below tank_volume_l")
        self.v_charge = float(cfg["charge_volume_l"]) * 1e-3
        self.p_charge_max = float(cfg["charge_max_pressure_kpa"]) * 1e3
        pump = cfg["pump"]
        self.q100 = float(pump["max_flow_l_min"]) * 1e-3 / 60.0
        self.eta0 = float(pump["eta_v0"])
        self.eta_drop = float(pump["eta_v_drop_per_mpa"]) * 1e-6  # per Pa
        self.pump_eff = float(pump["efficiency"])
        self.pump_min_power = float(pump["min_power"])
        self.valve_power = float(cfg["valve_power"])
        o = cfg["orifice"]
        self.cd = float(o["discharge_coefficient"])
        self.a_water = float(o["water_area"])
        self.a_air = float(o["air_area"])
        self.y_air = float(o["air_expansion_factor"])


class VbsTank:
    """State and physics of one VBS. :meth:`step` advances it by ``dt`` at a given sea state."""

    __slots__ = ("name", "par", "position", "v_w", "m_w", "m_a", "m_c", "cmd",
                 "q_pump", "q_ff", "mdot_charge", "mdot_regen", "mdot_vent", "mdot_relief",
                 "power_pump", "power_valves", "energy_pump", "energy_valves", "pump_stalled", "pump_failed",
                 "leak_air", "leak_charge")

    def __init__(self, name: str, par: VbsParams, position: tuple[float, float, float],
                 water_l: float, air_pressure: float, charge_pressure: float, sea_density: float) -> None:
        self.name = name
        self.par = par
        self.position = position
        if not 0.0 <= water_l * 1e-3 <= par.v_tank - par.v_air_min:
            raise ValueError(f"VBS {name}: water_l {water_l} outside 0..{(par.v_tank - par.v_air_min) * 1e3} L")
        self.v_w = water_l * 1e-3
        self.m_w = self.v_w * sea_density
        self.m_a = air_pressure * (par.v_tank - self.v_w) / par.rt
        self.m_c = charge_pressure * par.v_charge / par.rt
        self.cmd = VbsCommand()
        self.q_pump = self.q_ff = 0.0
        self.mdot_charge = self.mdot_regen = self.mdot_vent = self.mdot_relief = 0.0
        self.power_pump = self.power_valves = 0.0
        self.energy_pump = self.energy_valves = 0.0
        self.pump_stalled = False
        self.pump_failed = False      # a failed pump (scenario event): the motor runs, nothing flows
        self.leak_air = 0.0           # air leaking out of the tank (kg/s, scenario event)
        self.leak_charge = 0.0        # air leaking out of the charge tank (kg/s, scenario event)

    # -- derived quantities ---------------------------------------------------------------
    @property
    def v_a(self) -> float:
        return self.par.v_tank - self.v_w

    @property
    def p_a(self) -> float:
        return self.m_a * self.par.rt / (self.par.v_tank - self.v_w)

    @property
    def p_c(self) -> float:
        return self.m_c * self.par.rt / self.par.v_charge

    @property
    def mass(self) -> float:
        """Variable mass of this VBS: water, tank air and charge air (Eq. 4.21)."""
        return self.m_w + self.m_a + self.m_c

    def set_state(self, water_l: float | None = None, air_pressure: float | None = None,
                  charge_pressure: float | None = None, sea_density: float = 1025.0) -> None:
        """Set the tank directly (validation experiments and scenario initial states)."""
        par = self.par
        if water_l is not None:
            self.v_w = water_l * 1e-3
            self.m_w = self.v_w * sea_density
        if air_pressure is not None:
            self.m_a = air_pressure * (par.v_tank - self.v_w) / par.rt
        if charge_pressure is not None:
            self.m_c = charge_pressure * par.v_charge / par.rt

    # -- physics ----------------------------------------------------------------------------
    def step(self, dt: float, p_sw: float, rho_sw: float) -> None:
        """Advance by ``dt`` seconds with sea pressure ``p_sw`` (Pa abs) and density ``rho_sw``."""
        par = self.par
        cmd = self.cmd
        rt = par.rt
        v_t = par.v_tank
        v_w = self.v_w
        m_a = self.m_a
        m_c = self.m_c
        v_a = v_t - v_w
        p_a = m_a * rt / v_a
        rho_t = self.m_w / v_w if v_w > 1e-9 else rho_sw
        v_w_max = v_t - par.v_air_min

        # Pump (Eqs. 4.5-4.6). Load = outlet pressure - inlet pressure.
        n = cmd.pump_level
        d = cmd.pump_dir
        q_pump = 0.0
        power_pump = 0.0
        stalled = False
        if d != 0 and n > 0.0:
            if n > 1.0:
                n = 1.0
            load = (p_a - p_sw) if d > 0 else (p_sw - p_a)
            q_pump = 0.0 if self.pump_failed else pump_flow(par, n, load)
            stalled = q_pump <= 0.0
            if d < 0:
                q_pump = -q_pump
            hyd = par.q100 * n * (load if load > 0.0 else 0.0) / par.pump_eff  # Eq. 4.24
            power_pump = hyd if hyd > par.pump_min_power else par.pump_min_power
        dv_pump = q_pump * dt
        if v_w + dv_pump > v_w_max:
            dv_pump = v_w_max - v_w
        elif v_w + dv_pump < 0.0:
            dv_pump = -v_w
        # Water that a pump moves has the density of where it came from (Eq. 4.20).
        m_w = self.m_w + dv_pump * (rho_sw if dv_pump > 0.0 else rho_t)
        v_w += dv_pump
        v_a = v_t - v_w
        p_a = m_a * rt / v_a

        # Free flow (Eqs. 4.14-4.15), never past the volume where the pressures balance.
        q_ff = 0.0
        ff = cmd.ff_open
        if ff > 0.0:
            if ff > 1.0:
                ff = 1.0
            dp = p_sw - p_a
            v_a_eq = m_a * rt / p_sw if p_sw > 0.0 else v_t
            if dp > 0.0 and v_w < v_w_max:  # free fill
                dv = orifice_water_flow(par, ff, dp, rho_sw) * dt
                room = v_a - v_a_eq
                if dv > room:
                    dv = room
                if v_w + dv > v_w_max:
                    dv = v_w_max - v_w
                if dv > 0.0:
                    v_w += dv
                    m_w += dv * rho_sw
                    q_ff = dv / dt
            elif dp < 0.0 and v_w > 0.0:  # free empty
                dv = orifice_water_flow(par, ff, -dp, rho_t) * dt
                room = v_a_eq - v_a
                if dv > room:
                    dv = room
                if dv > v_w:
                    dv = v_w
                if dv > 0.0:
                    v_w -= dv
                    m_w -= dv * rho_t
                    q_ff = -dv / dt
            v_a = v_t - v_w
            p_a = m_a * rt / v_a

        # Air side (Eqs. 4.16-4.17), each flow limited to what equalises its two pressures.
        v_c = par.v_charge
        mdot_charge = mdot_regen = mdot_vent = mdot_relief = 0.0
        p_c = m_c * rt / v_c
        if cmd.charge and p_c > p_a:
            dm = orifice_air_flow(par, p_c - p_a, m_c / v_c) * dt
            eq = (m_c * v_a - m_a * v_c) / (v_a + v_c)
            if dm > eq:
                dm = eq
            m_c -= dm
            m_a += dm
            mdot_charge = dm / dt
        elif cmd.regen and p_a > p_c:
            dm = orifice_air_flow(par, p_a - p_c, m_a / v_a) * dt
            eq = (m_a * v_c - m_c * v_a) / (v_a + v_c)
            if dm > eq:
                dm = eq
            m_a -= dm
            m_c += dm
            mdot_regen = dm / dt
        p_a = m_a * rt / v_a
        if cmd.vent and p_a > p_sw:
            dm = orifice_air_flow(par, p_a - p_sw, m_a / v_a) * dt
            eq = m_a - p_sw * v_a / rt
            if dm > eq:
                dm = eq
            m_a -= dm
            mdot_vent = dm / dt
        # Charge tank relief valve at its rating (hardware, not a command).
        m_c_max = par.p_charge_max * v_c / rt
        if m_c > m_c_max:
            mdot_relief = (m_c - m_c_max) / dt
            m_c = m_c_max

        if self.leak_air:
            m_a = max(m_a - self.leak_air * dt, 1e-6)
        if self.leak_charge:
            m_c = max(m_c - self.leak_charge * dt, 1e-6)
        valves = (1 if d != 0 else 0) + (1 if ff > 0.0 else 0) + (1 if cmd.vent else 0) \
            + (1 if cmd.charge else 0) + (1 if cmd.regen else 0)
        power_valves = valves * par.valve_power

        self.v_w = v_w
        self.m_w = m_w if m_w > 0.0 else 0.0
        self.m_a = m_a
        self.m_c = m_c
        self.q_pump = dv_pump / dt
        self.q_ff = q_ff
        self.mdot_charge = mdot_charge
        self.mdot_regen = mdot_regen
        self.mdot_vent = mdot_vent
        self.mdot_relief = mdot_relief
        self.power_pump = power_pump
        self.power_valves = power_valves
        self.energy_pump += power_pump * dt
        self.energy_valves += power_valves * dt
        self.pump_stalled = stalled
