"""VBS control (Chapters 5 and 6): what no other autopilot has.

Per tank:
* **water side** (Section 5.1, Table 5.1, Fig. 5.4): from a command signal ``sig`` in [-1, 1]
  (+ fill, - empty) and dP = P_sw - P_a choose No Flow, Free Flow, Pump in or Pump out, with the
  magnitude of ``sig`` as free-flow opening or pump load; below a minimum signal, No Flow;
* **air side** (Section 5.2): one explicit state machine per mode (static, expanded, high-pressure
  air assist, regenerative) with states Null Air, Vent Air, Charge Air, Regen Air;
* **mass control** (Section 5.3): a PD per tank from the mass set point to ``sig``.

For the vehicle, the mass set points come from one of (``vbs.strategy``):
* ``depth`` / ``pitch`` / ``depth_pitch``: VBS-only loops on depth and pitch (Sections 5.4-5.6,
  Eqs. 5.20-5.33): m_f = m_y - m_psi, m_a = m_y + m_psi;
* ``naive``: the same loops on the same depth and pitch errors as the planes (Section 6.1);
* ``coupled``: the thesis' controller (Section 6.2): depth share from the bow-plane angle (PI),
  pitch share from the stern planes' pitch share (P), each through a 2nd-order Bessel low-pass;
* ``guard``: beyond the thesis (its Section 7.2): the coupled controller acting only on the part
  of each filtered plane angle outside a band below saturation, so the VBS works only as much as
  it takes to keep the planes out of saturation;
* ``mass``: fixed mass set points (tests, Fig. 5.18); ``off``: no VBS action.

Sign conventions as in controllers.py: a positive plane angle pushes up. Positive m_y is heavier
(sink); positive m_psi is aft heavier (pitch up).
"""

from __future__ import annotations

import math

from autopilot.authority import Authority, G
from autopilot.control.filters import Biquad, bessel2_lowpass
from autopilot.control.pid import Pid
from autopilot.state import Sensors

DEG = math.pi / 180.0
LEVEL_RAD = 5.0 * math.pi / 180.0  # level enough for the load estimate to judge a weight (a climb's reads high)
LOAD_TAU_S = 5.0                   # the load estimate's time constant (s): the DVL's heave speed is noisy
NF, FF, PIN, POUT = 0, 1, 2, 3
WATER_NAMES = ("NF", "FF", "P+", "P-")
NA, VA, CA, RA = 0, 1, 2, 3
AIR_NAMES = ("NA", "VA", "CA", "RA")
VENT, CHARGE, REGEN = 1, 2, 4            # bits of the DBC 'valves' signal
AIR_MODES = ("static", "expanded", "assist", "regen")
STRATEGIES = ("off", "mass", "depth", "pitch", "depth_pitch", "naive", "coupled", "guard")


def select_water(sig: float, dp: float, min_sig: float, ff_dp: float) -> int:
    """Table 5.1 / Fig. 5.4: the water action for signal ``sig`` and dP = P_sw - P_a (Pa)."""
    if not (abs(sig) >= min_sig):           # also catches NaN
        return NF
    if sig > 0.0:
        return FF if dp > ff_dp else PIN
    return FF if dp < -ff_dp else POUT


class AirSide:
    """The air-mode state machine of one tank (Figs. 5.7, 5.8)."""

    __slots__ = ("mode", "state", "sustain", "vent_above", "transitions", "literal_regen")

    def __init__(self, mode: str, sustain_pa: float, vent_above_pa: float, regen_policy: str = "reserve") -> None:
        self.state = NA
        self.transitions = 0
        self.configure(mode, sustain_pa, vent_above_pa, regen_policy)

    def configure(self, mode: str, sustain_pa: float, vent_above_pa: float, regen_policy: str = "reserve") -> None:
        if mode not in AIR_MODES:
            raise ValueError(f"air mode {mode!r} not one of {AIR_MODES}")
        if regen_policy not in ("reserve", "literal"):
            raise ValueError(f"regen policy {regen_policy!r} not one of reserve, literal")
        self.mode = mode
        self.sustain = sustain_pa
        self.vent_above = vent_above_pa
        self.literal_regen = regen_policy == "literal"

    def step(self, water: int, filling: bool, emptying: bool, p_a: float, p_sw: float, p_c: float) -> int:
        """Next air state from the water action and the three pressures; returns the valve bits."""
        m = self.mode
        if m == "static":
            new = NA
        elif m == "expanded":
            new = CA                 # charge tank joined to the VBS tank (both one-way valves open)
        else:
            new = NA
            if filling and p_a - p_sw > self.vent_above:
                new = VA             # keep the tank within the rating above sea pressure
            elif emptying and p_a - p_sw < self.sustain and p_c > p_a:
                new = CA             # hold P_a 400 kPa above the sea to keep free emptying
            elif m == "regen" and filling and water == PIN and p_a > p_c and (
                    self.literal_regen or (p_c - p_sw >= self.sustain and p_a - p_sw > self.sustain)):
                # pumping in against P_a > P_c: return air to the charge tank (Fig. 5.8), while the
                # charge tank is still a reserve that can hold P_a above the sea on the next
                # emptying (P_c - P_sw >= 400 kPa) and the tank keeps its own 400 kPa margin.
                # Below that depth-dependent point, air moved to the charge tank cannot come back
                # usefully and only moves pump work from this fill to the next emptying.
                # regen_policy 'literal' is Fig. 5.8 as drawn: whenever P_a > P_c while pumping in.
                new = RA
        if new != self.state:
            self.transitions += 1
            self.state = new
        if m == "expanded":
            return CHARGE | REGEN
        return (VENT, VENT, CHARGE, REGEN)[new] if new != NA else 0


class TankControl:
    """Mass PD, water-side selection and air-side state machine of one VBS."""

    __slots__ = ("pd", "air", "min_sig", "ff_dp", "sig", "water", "mass", "mass_set", "pump_level", "pump_dir",
                 "deadband", "bursting",
                 "ff_open", "valves", "ref_water_m3", "rho")

    def __init__(self, cfg: dict, ref_water_l: float) -> None:
        self.pd = Pid(0.0, 0.0, 0.0, -1.0, 1.0)
        self.deadband = 0.0
        self.bursting = False
        self.air = AirSide(cfg["air_mode"], cfg["sustain_kpa"] * 1e3, cfg["vent_above_kpa"] * 1e3,
                           cfg["regen_policy"])
        self.configure(cfg, ref_water_l)
        self.sig = 0.0
        self.water = NF
        self.mass = 0.0
        self.mass_set = 0.0
        self.pump_level = 0.0
        self.pump_dir = 0
        self.ff_open = 0.0
        self.valves = 0

    def configure(self, cfg: dict, ref_water_l: float) -> None:
        m = cfg["mass_pd"]
        self.pd.set_gains(m["kp_per_kg"], 0.0, m["kd_s_per_kg"], -1.0, 1.0)
        self.air.configure(cfg["air_mode"], cfg["sustain_kpa"] * 1e3, cfg["vent_above_kpa"] * 1e3,
                           cfg["regen_policy"])
        self.min_sig = cfg["min_signal"]
        self.ff_dp = cfg["free_flow_dp_kpa"] * 1e3
        self.rho = cfg["water_density"]
        self.ref_water_m3 = ref_water_l * 1e-3

    def step(self, mass_set: float, water_m3: float, flow_m3s: float, p_a: float, p_c: float, p_sw: float,
             dt: float) -> None:
        """One control step: mass set point (kg relative to the reference fill) to hardware commands."""
        self.mass = self.mass_of(water_m3)
        self.mass_set = mass_set
        # PD on the mass error; the derivative acts on the measured mass rate (the flow)
        e = mass_set - self.mass
        sig = self.pd.step(e, self.mass, dt, meas_rate=flow_m3s * self.rho)
        db = self.deadband
        if db > 0.0:
            # water in bursts, not a trickle: a valve costs its 25 W whatever its opening, and a set
            # point creeping at the trim's pace held one open for most of a run (the coupled trim
            # of a 57 N light vehicle at 1.2 m/s: 23.5 kJ of valves for 2.5 kg a tank in 600 s).
            # Flow starts once the error is beyond the deadband and runs, at the full rate, until it is
            # within a tenth
            ae = e if e >= 0.0 else -e
            if self.bursting:
                self.bursting = ae > 0.1 * db
            else:
                self.bursting = ae > db
            if not self.bursting:
                sig = 0.0
            else:
                sig = 1.0 if e > 0.0 else -1.0      # at the full rate: the valves open for the least time
        self.sig = sig
        dp = p_sw - p_a
        w = select_water(sig, dp, self.min_sig, self.ff_dp)
        self.water = w
        mag = min(abs(sig), 1.0)
        self.pump_level = mag if w in (PIN, POUT) else 0.0
        self.pump_dir = 1 if w == PIN else (-1 if w == POUT else 0)
        self.ff_open = mag if w == FF else 0.0
        filling = w != NF and sig > 0.0
        emptying = w != NF and sig < 0.0
        self.valves = self.air.step(w, filling, emptying, p_a, p_sw, p_c)

    def mass_of(self, water_m3: float) -> float:
        """The tank's mass (kg) relative to its reference fill, holding ``water_m3``."""
        return (water_m3 - self.ref_water_m3) * self.rho

    def idle(self) -> None:
        self.sig = 0.0
        self.water = NF
        self.pump_level = self.ff_open = 0.0
        self.pump_dir = 0
        self.valves = 0
        self.pd.reset(0.0)


class VbsControl:
    """The vehicle-level VBS controller: strategy -> two mass set points -> two tanks."""

    def __init__(self, cfg: dict, task_dt: float, ref_water_l: tuple[float, float]) -> None:
        self.task_dt = task_dt
        self.tanks = (TankControl(cfg, ref_water_l[0]), TankControl(cfg, ref_water_l[1]))
        self.depth_pid = Pid(0.0, 0.0, 0.0, -1.0, 1.0)
        self.pitch_pid = Pid(0.0, 0.0, 0.0, -1.0, 1.0)
        self.fore_pi = Pid(0.0, 0.0, 0.0, -1.0, 1.0)
        self.aft_p = Pid(0.0, 0.0, 0.0, -1.0, 1.0)
        self.guard_fore = Pid(0.0, 0.0, 0.0, -1.0, 1.0)
        self.guard_aft = Pid(0.0, 0.0, 0.0, -1.0, 1.0)
        self.f_fore = bessel2_lowpass(cfg["coupled"]["filter_rad_s"], task_dt)
        self.f_aft = bessel2_lowpass(cfg["coupled"]["filter_rad_s"], task_dt)
        # the guard watches the planes through a faster filter: it must see a trend toward
        # saturation before the planes get there, not a 100 s average of it
        self.g_fore = bessel2_lowpass(cfg["guard"]["filter_rad_s"], task_dt)
        self.g_aft = bessel2_lowpass(cfg["guard"]["filter_rad_s"], task_dt)
        self.strategy = "off"
        self.configure(cfg, (ref_water_l[0], ref_water_l[1]))
        self.m_y = 0.0
        self.m_psi = 0.0
        self.alpha_f = 0.0
        self.alpha_psi = 0.0
        self.alpha_f_filt = 0.0
        self.alpha_psi_filt = 0.0
        self.mass_set = [0.0, 0.0]
        self._primed = False
        self.blow = False              # emergency: both tanks to their lightest, by the best path
        self.hold = False              # planes_only (a VBS fault): the tanks hold what they have
        self.neutral = False           # vbs_neutral (the runaway): the tanks go to trim_est and hold there
        self.gated = False             # coupled/guard: a manoeuvre (or its settling) holds the ballast
        self.gated_s = 0.0             # time spent gated (s), for the run's record
        self._settle_left = 0.0
        self._held_y = self._held_psi = False   # a share held last step (trim: re-primed on release)
        self._lift_s = 0.0             # how long ``lift`` has held without a break (s)
        self._unlift_s = 0.0           # how long since ``lift`` last held (s)
        self._assist_from: float | None = None   # the depth share before a lift assist took water off
        self.unloading = 0             # +1 the depth share takes the bow planes' lift off (heavy), -1 their push
        self._unload_s = 0.0           # how long the bow planes have been beyond trim.unload_frac (s)
        self.unload_total_s = 0.0      # time spent unloading (s), for the run's record
        self._z_rate = 0.0             # the vertical speed this step (m/s, down +): the unload's test
        self._faster = False           # over the set speed, level and holding depth: the load is judged
        self._faster_s = 0.0           # ... how long so (s)
        self._u = 0.0                  # the speed this step (m/s)
        self.load = 0.0                # the weight the vehicle's lift carries (kg a tank, heavy +): bow planes and hull
        self.u_set = 0.0               # the set speed (m/s; core sets it): the unload is judged at it
        self.coast = 0                 # speed_hold: +1 the depth share may not go lighter, -1 not heavier
        self._coast_s = 0.0            # how long the present coasting has lasted (s)
        self.force_scale = 1.0         # (u/u_ref)^2: a degree of plane now is this much of one at u_ref
        self.auth: Authority | None = None   # the authority model (core sets it): the carry share needs it
        self.m_carry = 0.0             # the carry share (kg, heavy +) on top of the trim's depth share
        self.carry_i = 0.0             # ... its integral on the vertical speed not made (kg)
        self.w_short = 0.0             # the vertical speed the path needs beyond the planes' (m/s, down +)
        self._carry_settle = 0.0       # the trim share still held after a carry (s left)
        self._after_carry = False      # a carry held the trim: its filters resume from nothing
        self.trim_est = 0.0            # the ballast (kg a tank) that makes the vehicle neutral, from the bow planes
        self.fin_lim = 20.0 * DEG      # the planes' deflection limit (core sets it from fins.limit_deg)

    def configure(self, cfg: dict, ref_water_l: tuple[float, float] | None = None) -> None:
        """(Re)read gains, limits, modes and filter cut-offs, keeping every loop's state.

        A strategy change restarts the strategy loops from zero (their integrators belong to the
        old strategy); the tanks' own mass loops carry on."""
        v = cfg
        if v["strategy"] not in STRATEGIES:
            raise ValueError(f"strategy {v['strategy']!r} not one of {STRATEGIES}")
        self.cfg = v
        ref = ref_water_l if ref_water_l is not None else tuple(v["reference_water_l"])
        for i, t in enumerate(self.tanks):
            t.configure(v, ref[i])
        lim = self.mass_limit = v["mass_limit_kg"]
        d = v["depth_pid"]
        self.depth_pid.set_gains(d["kp_kg_per_m"], d["ki_kg_per_m_s"], d["kd_kg_s_per_m"], -lim, lim)
        p = v["pitch_pid"]
        self.pitch_pid.set_gains(p["kp_kg_per_deg"], p["ki_kg_per_deg_s"], p["kd_kg_s_per_deg"], -lim, lim)
        c = v["coupled"]
        self.fore_pi.set_gains(c["fore_kp_kg_per_deg"], c["fore_ki_kg_per_deg_s"], 0.0, -lim, lim)
        self.aft_p.set_gains(c["aft_kp_kg_per_deg"], 0.0, 0.0, -lim, lim)
        self.use_filter = c["filter"] == "bessel"
        gate = v["manoeuvre_gate"]
        self.gate_on = gate["enabled"]
        self.gate_settle_s = gate["settle_s"]
        tr = v["trim"]
        self.trim_on = tr["enabled"]
        self.mass_deadband = tr["mass_deadband_kg"]
        self.trim_band = tr["band_deg"]
        self.set_rate = tr["set_rate_kg_s"]
        self.lead = tr["lead_kg"]
        self.lift_assist = tr["lift_assist"]
        self.lift_after_s = tr["lift_after_s"]
        self.unload_frac = tr["unload_frac"]
        self.unload_release = tr["unload_release_frac"]
        self.unload_after = tr["unload_after_s"]
        self.unload_rate = tr["unload_rate_mps"]
        sh = v["speed_hold"]
        self.speed_hold = sh["enabled"]
        self.speed_hold_sin = math.sin(math.radians(sh["path_deg"]))
        self.speed_hold_after = sh["after_s"]
        ca = v["carry"]
        self.carry_on = ca["enabled"]
        self.carry_max = ca["max_kg"]
        self.carry_ki = ca["ki_kg_per_m"]
        self.carry_kp = ca["kp"]
        self.carry_neutral = ca["from_neutral"]
        g = v["guard"]
        self.band = g["band_deg"]
        self.guard_fore.set_gains(g["fore_kp_kg_per_deg"], g["fore_ki_kg_per_deg_s"], 0.0, -lim, lim)
        self.guard_aft.set_gains(g["aft_kp_kg_per_deg"], g["aft_ki_kg_per_deg_s"], 0.0, -lim, lim)
        for f in (self.f_fore, self.f_aft):
            bessel2_lowpass(c["filter_rad_s"], self.task_dt, into=f)
        for f in (self.g_fore, self.g_aft):
            bessel2_lowpass(g["filter_rad_s"], self.task_dt, into=f)
        if v["strategy"] != self.strategy:
            self.strategy = v["strategy"]
            self._assist_from = None
            for pid in (self.depth_pid, self.pitch_pid, self.fore_pi, self.aft_p, self.guard_fore, self.guard_aft):
                pid.reset(0.0)

    def can_lift(self, s: Sensors) -> bool:
        """Whether the VBS can make the vehicle lighter now: a strategy that moves ballast, not
        held by a fault (planes_only), and a tank not yet at its lightest."""
        if self.strategy in ("off", "mass") or self.hold or self.neutral:
            return False
        return self._room(s, -1)

    def can_carry(self, s: Sensors, direction: int) -> bool:
        """Whether the carry share can move the vehicle ``direction`` (+1 down: heavier, -1 up:
        lighter) now: coupled or guard with the carry on, not held by a fault, and room that way
        in a tank."""
        if self.strategy not in ("coupled", "guard") or self.hold or self.neutral or not self.carry_on \
                or not self.trim_on or self.auth is None:
            return False
        return self._room(s, direction)

    def _room(self, s: Sensors, direction: int) -> bool:
        """A tank not yet within 0.5 kg of its limit ``direction`` (+1 heaviest, -1 lightest)."""
        lim = self.mass_limit - 0.5
        if direction > 0:
            return any(t.mass_of(s.tank_water[i]) < lim for i, t in enumerate(self.tanks))
        return any(t.mass_of(s.tank_water[i]) > -lim for i, t in enumerate(self.tanks))

    def holds_kg(self, u: float | None = None) -> float:
        """The weight (kg a tank) the bow planes hold at unload_frac of their limit at speed ``u``
        (the set speed if None): beyond it the unload takes it."""
        return self.unload_frac * self._planes_kg(u)

    def _planes_kg(self, u: float | None = None) -> float:
        """The weight (kg a tank) the bow planes lift at their limit at speed ``u`` (the set speed
        if None); 0 without the authority model."""
        au = self.auth
        if au is None:
            return 0.0
        v = self.u_set if u is None else u
        v = v if v > 0.1 else 0.1
        return 0.5 * au.bow_lift(self.fin_lim, v) / G

    def carrying(self) -> bool:
        """Whether the carry share acts now (or is still going back to nothing)."""
        return self.m_carry > 0.2 or self.m_carry < -0.2 or self.w_short != 0.0

    def set_masses(self, fore: float, aft: float) -> None:
        """Mass set points for strategy ``mass`` (kg relative to the reference fill)."""
        self.mass_set[0], self.mass_set[1] = fore, aft

    def _clamp(self, m: float) -> float:
        lim = self.mass_limit
        return lim if m > lim else (-lim if m < -lim else m)

    def step(self, s: Sensors, depth_set: float, pitch_set: float, use_depth: bool,
             alpha_f: float, alpha_psi: float, dt: float, manoeuvre: bool = False,
             no_heavier: bool = False, lift: bool = False, pitch_manoeuvre: bool = False,
             coasting: bool = False, w_need: float = 0.0, carry_cap: float = 1e9) -> None:
        """One VBS step from the sensors ``s``, the planes' targets and their measured angles (rad).

        ``manoeuvre``: the planes are deflected by a commanded manoeuvre (a depth change, a large
        depth change, a climb over terrain), not by a trim error. The coupled and guard strategies
        then hold their ballast and their filters until ``manoeuvre_gate.settle_s`` after it ends:
        a manoeuvre's deflection is not a reason to move water. ``lift``: too deep with the bow
        planes full up, not rising; never held, and with ``trim.lift_assist``, once that has lasted
        ``trim.lift_after_s``, the tanks empty at full rate.
        ``no_heavier``: the depth share may not grow (descending over terrain).
        ``pitch_manoeuvre``: with ``trim`` on, the pitch share holds (a commanded pitch).
        ``coasting``: the speed loop's thrust is at its floor and the vehicle over its set speed.
        With ``speed_hold`` on and the flight path more than ``speed_hold.path_deg`` off level,
        the depth share may not move the way that adds to the push along the path: no lighter
        climbing, no heavier descending (a lift is never held).
        ``w_need``: the vertical speed (m/s, down +) the path needs; with ``carry`` on, what the
        planes cannot give of it at this speed the carry share gives (``_carry``)."""
        st = self.strategy
        self.alpha_f, self.alpha_psi = alpha_f, alpha_psi
        au = self.auth
        self._z_rate = s.z_rate
        self._u = s.u
        # level and holding depth for twice the load's time constant: its reading settled (a
        # sped-up vehicle's pull-out read 3 kg light for an instant and released an unload 8 kg short)
        if s.u > self.u_set + 0.2 and -0.05 < s.z_rate < 0.05 and -LEVEL_RAD < s.pitch < LEVEL_RAD:
            self._faster_s += dt
        else:
            self._faster_s = 0.0
        self._faster = self._faster_s >= 2.0 * LOAD_TAU_S
        if au is not None:
            # the weight (kg a tank) the vehicle's lift carries now: the bow planes' and the hull's
            # and fins' at the angle of attack the body's heave speed says (the heave model); steady
            # over load_tau_s. Where the bow planes' angle alone reads nothing (at 2 m/s a heavy
            # vehicle flies nose up, its hull carrying the weight) this still sees it
            u = s.u if s.u > 0.0 else 0.0
            x = 0.5 * (au.bow_lift(alpha_f, u) + au.heave_weight(s.w, u)) / G
            self.load += (x - self.load) * (dt / LOAD_TAU_S if dt < LOAD_TAU_S else 1.0)
        if self.blow:
            # emptying: the water side picks free flow where the tank's air is far enough above
            # the sea, else the pump (Table 5.1); the air side assists (charges) whatever the mode
            lim = self.mass_limit
            self.mass_set[0] = self.mass_set[1] = -lim
            for i, t in enumerate(self.tanks):
                mode = t.air.mode
                if mode in ("static", "expanded"):
                    t.air.mode = "assist"
                t.step(-lim, s.tank_water[i], s.tank_flow[i], s.tank_p_air[i], s.tank_p_charge[i], s.pressure, dt)
                t.air.mode = mode
            return
        if st == "off" or self.hold:        # hold: planes_only (a VBS fault), the tanks keep their water
            self.m_carry = self.carry_i = self.w_short = 0.0
            for t in self.tanks:
                t.idle()
            return
        if self.neutral:                    # vbs_neutral (the runaway failsafe): no law, the neutral ballast
            self.m_carry = self.carry_i = self.w_short = 0.0
            self.unloading = 0
            self.mass_set[0] = self.mass_set[1] = self._clamp(self.trim_est)
            self._drive(s, dt)
            return
        mf = self.tanks[0].mass_of(s.tank_water[0])          # the tanks' mass now (kg)
        ma = self.tanks[1].mass_of(s.tank_water[1])
        m_tanks = 0.5 * (mf + ma)                            # ... as a depth share
        gated = False
        if lift:
            self._settle_left = 0.0        # a lift is never held by the settling of a manoeuvre
            self._lift_s += dt
            self._unlift_s = 0.0
        else:
            self._lift_s = 0.0
            self._unlift_s += dt
        if self.gate_on and st in ("coupled", "guard"):
            if manoeuvre:
                self._settle_left = self.gate_settle_s
                gated = True
            elif self._settle_left > 0.0:
                self._settle_left -= dt
                gated = True
        self.gated = gated
        carry = self._carry(s, w_need, carry_cap, dt) if st in ("coupled", "guard") else 0.0
        carrying = self.carrying()
        if carrying:
            self._carry_settle = self.gate_settle_s     # the trim holds for settle_s after a carry
            self._after_carry = True
        if gated:
            self.gated_s += dt
            self._held_y = self._held_psi = True
            if self.trim_on and self.unload_frac > 0.0 and au is not None and not carrying:
                # a weight is not a manoeuvre: the planes held beyond unload_frac while the vehicle
                # moves against them (a manoeuvre's planes move it their way). It starts and goes on
                # through one (the speed-up it asks for is one; a payload taken on during a climb
                # sped up to 1.5 m/s came to 11 kg a tank, and sank the vehicle onto the crest once
                # it slowed), released only once steady
                pid = self.guard_fore if st == "guard" else self.fore_pi
                self.m_y = self._unload(alpha_f, self.m_y, m_tanks, no_heavier, pid, dt, steady=False)
            # the trim held where it was; the carry share moves on (it is for the manoeuvre)
            self.mass_set[0] = self._clamp(self.m_y + carry - self.m_psi)
            self.mass_set[1] = self._clamp(self.m_y + carry + self.m_psi)
            self._drive(s, dt)
            return
        if not self._primed:
            for f, a in ((self.f_fore, alpha_f), (self.f_aft, alpha_psi), (self.g_fore, alpha_f),
                         (self.g_aft, alpha_psi)):
                f.reset(a)
            self._primed = True
        ff = self.f_fore.step(alpha_f)
        fa = self.f_aft.step(alpha_psi)
        gf = self.g_fore.step(alpha_f)
        ga = self.g_aft.step(alpha_psi)
        self.alpha_f_filt, self.alpha_psi_filt = ff, fa
        if au is not None and st in ("coupled", "guard") and not carrying and not lift \
                and -0.05 < s.z_rate < 0.05 and -0.9 * self.fin_lim < alpha_f < 0.9 * self.fin_lim:
            # the neutral ballast (kg a tank): the tanks' mass now less what the bow planes' steady
            # lift (the guard's filter) carries, level and unsaturated
            self.trim_est = m_tanks - 0.5 * au.bow_lift(gf, s.u) / G
        m_y = m_psi = 0.0
        if st in ("depth", "depth_pitch", "naive"):
            if use_depth:
                m_y = self.depth_pid.step(depth_set - s.depth, s.depth, dt, meas_rate=s.z_rate)
            else:
                self.depth_pid.reset(self.m_y)
        if st in ("pitch", "depth_pitch", "naive"):
            e = (pitch_set - s.pitch) / DEG
            m_psi = self.pitch_pid.step(e, s.pitch / DEG, dt, meas_rate=s.q / DEG)
        if st in ("coupled", "guard"):
            # the planes' angles read as the force they make at the reference speed: x (u/u_ref)^2.
            # The guard's band is about saturation, an angle: it is applied before the scaling
            k = self.force_scale
            af = (ff if self.use_filter else alpha_f) / DEG * k
            ap = (fa if self.use_filter else alpha_psi) / DEG * k
            fore, aft = self.fore_pi, self.aft_p
            if st == "guard":
                af = _outside(gf / DEG, self.band) * k
                ap = _outside(ga / DEG, self.band) * k
                fore, aft = self.guard_fore, self.guard_aft
            elif self.trim_on and self.trim_band > 0.0:
                # energy: water moves only for the part of the planes' mean angle beyond trim.band_deg;
                # within it the planes hold the trim for nothing (on the envelope the coupled trim of a
                # 57 N light vehicle cost 30 kJ more than planes alone in 600 s, and saved nothing)
                af = _outside((ff if self.use_filter else alpha_f) / DEG, self.trim_band) * k
                ap = _outside((fa if self.use_filter else alpha_psi) / DEG, self.trim_band) * k
            # planes lifting (alpha_f > 0) mean the vehicle is heavy: take mass off (m_y < 0);
            # stern planes pushing the nose down (alpha_psi > 0) mean it is tail heavy: m_psi < 0
            trim = self.trim_on
            hold_y = no_heavier and af < 0.0       # it would add mass (docs/guidance.md)
            # the planes' deflection while the VBS carries the vehicle is the carry's manoeuvre, not a
            # trim error: the trim share holds, and resumes on the angle after (without this, the
            # 100 s filter's memory of a carried descent made the vehicle heavy at the slope's foot)
            carried = carrying
            if not carried and self._carry_settle > 0.0:
                self._carry_settle -= dt          # ... and for the gate's settle_s after it ends
                carried = True
            if carried:
                hold_y = True
            coast = 0
            if coasting and self.speed_hold and not lift:
                # the net buoyancy's share along the flight path, (B - W) sin(gamma), pushes the
                # vehicle past its set speed with the thrust at nothing: ballast that way is more
                # push (climbing: lighter; descending: heavier) than speed control can take away
                sin_g = -s.z_rate / max(math.hypot(s.u, s.z_rate), 0.1)
                if sin_g > self.speed_hold_sin:
                    coast = 1
                elif sin_g < -self.speed_hold_sin:
                    coast = -1
            self.coast = coast
            self._coast_s = self._coast_s + dt if coast else 0.0
            hold_psi = trim and pitch_manoeuvre or carried    # the stern planes hold a commanded pitch
            # after a carry the filters start from nothing: the planes' angle as it ends is the
            # carry's transient, and a share primed on it steps by that transient as the angle
            # settles (180 -> 120 m at 0.8 m/s: the pitch share jumped to -5.8 kg and the depth
            # hunted +-3 m for 300 s)
            fresh = self._after_carry and not carried
            if trim and self._held_y and not hold_y:
                af = self._resume(self.f_fore, self.g_fore, fore, 0.0 if fresh else alpha_f, self.m_y,
                                  st == "guard", k)
            if trim and self._held_psi and not hold_psi:
                ap = self._resume(self.f_aft, self.g_aft, aft, 0.0 if fresh else alpha_psi, self.m_psi,
                                  st == "guard", k)
            if fresh:
                self._after_carry = False
            self._held_y, self._held_psi = hold_y, hold_psi
            if hold_y:
                m_y = self.m_y
            else:
                i0 = fore.i
                m_y = self._share(fore, af, self.m_y, m_tanks, dt, trim)
                if no_heavier and m_y > self.m_y:
                    m_y = self.m_y
                if coast and self._coast_s >= self.speed_hold_after:
                    # speed_hold: coasting this long, the ballast goes the other way at the set
                    # point's slew (within the lead of the tanks), the PI following bumpless
                    tgt = self._toward(self.m_y, coast, m_tanks, dt)
                    if coast * (tgt - m_y) > 0.0:
                        m_y = tgt
                        fore.i = -m_y - fore.p
                elif (coast > 0 and m_y < self.m_y) or (coast < 0 and m_y > self.m_y):
                    m_y = self.m_y             # speed_hold: held, the PI not integrating meanwhile
                    fore.i = i0
            if trim and self.unload_frac > 0.0 and not carried and self.auth is not None:
                m_y = self._unload(alpha_f, m_y, m_tanks, no_heavier, fore, dt)
            else:
                self.unloading = 0
                self._unload_s = 0.0
            if hold_psi:
                m_psi = self.m_psi
            else:
                m_psi = self._share(aft, ap, self.m_psi, 0.5 * (ma - mf), dt, trim)
            if lift and trim and self.lift_assist and self._lift_s >= self.lift_after_s:
                # too deep with the bow planes full up: empty now, at the tanks' full rate (the set
                # point a lead below their mass), the PI continuing from there
                cap = m_tanks - self.lead
                if m_y > cap:
                    if self._assist_from is None:
                        self._assist_from = self.m_y
                    m_y = cap
                    fore.i = -m_y - fore.p
            elif self._assist_from is not None and self._unlift_s >= self.lift_after_s:
                # the lift is over: the assist's water goes back, at the set point's slew and within
                # the lead, up to where the share was before it, unless the planes now lift (the
                # vehicle heavy) or the law itself asks for more. Without this, the guard (whose
                # band reads small deflections as nothing) flew on light over the crest of a slow
                # climb and rose off the seabed (+10 deg at 0.8 m/s: altitude RMS 5.0 m)
                back = min(self._assist_from, self._toward(self.m_y, 1, m_tanks, dt))
                if af > 0.0 or no_heavier or back <= m_y:
                    if af > 0.0 or m_y >= self._assist_from:
                        self._assist_from = None
                else:
                    m_y = back
                    fore.i = -m_y - fore.p
                    if m_y >= self._assist_from:
                        self._assist_from = None
        if st != "mass":
            self.m_y, self.m_psi = m_y, m_psi
            self.mass_set[0] = self._clamp(m_y + carry - m_psi)       # Eq. 5.32 (+ the carry share)
            self.mass_set[1] = self._clamp(m_y + carry + m_psi)       # Eq. 5.33
        self._drive(s, dt)

    def _unload(self, alpha_f: float, m_y: float, m_tanks: float, no_heavier: bool, pid: Pid, dt: float,
                steady: bool = True) -> float:
        """The depth share while the bow planes hold a weight near their limit: beyond
        trim.unload_frac of it (up: the vehicle heavy) for trim.unload_after_s, the share goes a
        lead past the tanks (their full rate) the way that takes the load off (the vehicle not
        moving the way they push faster than trim.unload_rate_mps), until the weight the
        lift carries (``load``, bow planes and hull) is within trim.unload_release_frac of what the
        bow planes lift at the set speed; then it stops at the tanks' mass and the PI resumes from
        there on fresh filters. Through a manoeuvre (not ``steady``: the load read in a pitch
        transient is not the weight) it goes on, released only where a sped-up vehicle flies level
        and holds its depth (``_faster``). The thesis' law reads a 100 s mean of the angle: a
        payload taken on at 0.3 kg/s saturated the planes in 40 s while it moved 4 kg."""
        lim = self.fin_lim
        on = self.unload_frac * lim
        # a weight the planes hold, not a transient they are winning: the vehicle does not move the
        # way they push faster than unload_rate_mps (arriving at 120 m at 0.8 m/s the bow planes
        # pushed -14 deg for 10 s while the vehicle came down toward its set point)
        w = self._z_rate
        d = 1 if alpha_f > on and w > -self.unload_rate else \
            (-1 if alpha_f < -on and w < self.unload_rate and not no_heavier else 0)
        if d == 0 and self._faster:
            # sped up beyond the set speed (the speed assist, the terrain's climb), level and holding
            # depth, the planes' angle understates the weight (their force goes with u^2): the lift's
            # weight beyond what they hold at unload_frac at the set speed is one too
            hold = self.holds_kg()
            d = 1 if self.load > hold else (-1 if self.load < -hold and not no_heavier else 0)
        if self.unloading:
            # done once the weight the lift carries (bow planes and hull: ``load``) is within
            # unload_release_frac of what the bow planes lift at their limit at the set speed (a
            # vehicle sped up flies nose up, its hull carrying the weight with the planes near 0),
            # or the planes push the other way beyond that fraction (the tanks overshot). Through a
            # manoeuvre nothing ends it: its load and the planes' angle are the manoeuvre's (sped up
            # to 2 m/s the pull-out pushed the planes to -8 deg and released an unload 8 kg short:
            # 72 s on the seabed once slowed); level and holding depth sped up, the weight is read
            if steady or self._faster:
                u = self.u_set if self.u_set > 0.1 else 0.1
                room = self.unload_release * self._planes_kg()
                off = self.unload_release * lim
                k = self._u / u if self._u > u else 1.0     # the planes' angle as force at the set speed
                if self.unloading * self.load <= room or self.unloading * alpha_f * k * k < -off \
                        or (self.unloading < 0 and no_heavier):
                    self.unloading = 0
                    self._unload_s = 0.0
                    self._held_y = True            # the PI resumes on the angle now, from the tanks' mass
                    self._assist_from = None       # the weight was real: a lift assist's water does not go back
                    pid.i = -m_tanks - pid.p
                    return m_tanks
        elif d:
            self._unload_s += dt
            if self._unload_s >= self.unload_after:
                self.unloading = d
        else:
            self._unload_s = 0.0
        if not self.unloading:
            return m_y
        self.unload_total_s += dt
        self._held_y = True
        m = m_tanks - self.unloading * self.lead
        pid.i = -m - pid.p
        return m

    def _carry(self, s: Sensors, w_need: float, cap: float, dt: float) -> float:
        """The carry share (kg, heavy +): what the planes cannot give of the vertical speed the path
        needs at this speed, as net weight from the heave model (``authority``), plus the integral
        of the vertical speed not made while short; back to nothing at the trim's set rate when the
        planes suffice. Never beyond ``carry.max_kg``, nor ``cap`` (what the tanks can take back
        within the seabed the mode has seen ahead), nor further than ``trim.lead_kg`` from what
        the tanks hold (a share the tanks cannot follow is not integrated)."""
        au = self.auth
        if not self.carry_on or not self.trim_on or au is None:
            # the carry is today's VBS: the thesis' controller (trim off) has none
            self.w_short = 0.0
            self.m_carry = self.carry_i = 0.0
            return 0.0
        u = s.u if s.u > 0.0 else 0.0
        wp = au.plane_rate(u, au.max_pitch(u))
        short = w_need - (wp if w_need > wp else (-wp if w_need < -wp else w_need))
        self.w_short = short
        lim = self.carry_max if self.carry_max < cap else cap
        step = 0.5 * au.tank_rate * dt          # the share moves no faster than the tanks (each half)
        # the tanks' mass now, and how far it is from the set point (a share the tanks are still
        # moving toward is not the model's error: no integration then)
        mf = self.tanks[0].mass_of(s.tank_water[0])
        ma = self.tanks[1].mass_of(s.tank_water[1])
        behind = 0.5 * (self.mass_set[0] + self.mass_set[1] - mf - ma)
        if short != 0.0:
            # from neutral: the trim share may leave the vehicle light or heavy (the guard leaves
            # what its planes hold within their band: 57 N light at 300 m), and the carry's weight is
            # counted from the neutral ballast the bow planes' angle says (``trim_est``)
            off = self.trim_est - self.m_y if self.carry_neutral else 0.0
            ff = off + 0.5 * au.heave_weight(short, u) / G        # a share is each tank's: half the weight
            err = w_need - s.z_rate                 # the vertical speed not made
            if -1.0 < behind < 1.0:
                i = self.carry_i + self.carry_ki * err * dt
                self.carry_i = lim if i > lim else (-lim if i < -lim else i)
            # and the weight that would correct the vertical speed's error now (the heave model's
            # slope, x carry.kp): the model does not know the pitch the planes fly
            target = ff + self.carry_i + 0.5 * self.carry_kp * au.heave_weight(err, u) / G
            hi, lo = off + lim, off - lim           # the cap counts from neutral (what goes back at the foot)
        else:
            i = self.carry_i
            self.carry_i = i - step if i > step else (i + step if i < -step else 0.0)
            target = 0.0
            hi, lo = lim, -lim
        mx = self.carry_max
        hi = mx if hi > mx else hi
        lo = -mx if lo < -mx else lo
        target = hi if target > hi else (lo if target < lo else target)
        m = self.m_carry
        m += step if target > m + step else (-step if target < m - step else target - m)
        # within the lead of the tanks: the share's part of the set point the tanks hold now
        actual = 0.5 * (mf + ma) - self.m_y
        if m > actual + self.lead and m > self.m_carry:
            m = self.m_carry if self.m_carry > actual + self.lead else actual + self.lead
        elif m < actual - self.lead and m < self.m_carry:
            m = self.m_carry if self.m_carry < actual - self.lead else actual - self.lead
        self.m_carry = m
        return m

    def _toward(self, prev: float, direction: int, actual: float, dt: float) -> float:
        """The share moved from ``prev`` as far as the trim allows in ``direction`` (+1 heavier,
        -1 lighter): set_rate_kg_s for this step, and no further than lead_kg past the tanks'
        ``actual`` mass (the speed hold's turn-back and the lift assist's give-back)."""
        if direction > 0:
            m = prev + self.set_rate * dt
            return m if m < actual + self.lead else actual + self.lead
        m = prev - self.set_rate * dt
        return m if m > actual - self.lead else actual - self.lead

    def _resume(self, filt: Biquad, gfilt: Biquad, pid: Pid, alpha: float, held: float, guard: bool,
                k: float) -> float:
        """A share resumes from where it was held: its filters re-primed on the present angle
        (the manoeuvre's deflection is not history to act on), its PI bumpless from ``held``.
        Returns the (scaled) angle the law reads this step."""
        filt.reset(alpha)
        gfilt.reset(alpha)
        band = self.band if guard else (self.trim_band if self.trim_on else 0.0)
        a = _outside(alpha / DEG, band) * k
        if pid.ki > 0.0:
            pid.i = -held - pid.kp * a
        return a

    def _share(self, pid: Pid, angle: float, prev: float, actual: float, dt: float, trim: bool) -> float:
        """One share of the mass set point (kg) from its PI on the (scaled) plane angle. With
        ``trim`` it moves at most set_rate_kg_s from ``prev`` and stays within lead_kg of the
        tanks' ``actual``; a limited step does not integrate (the integrator is not wound up by
        tanks slower than the law)."""
        i0 = pid.i
        m = -pid.step(angle, -angle, dt, meas_rate=0.0)
        if not trim:
            return m
        lim = m
        step = self.set_rate * dt
        if lim > prev + step:
            lim = prev + step
        elif lim < prev - step:
            lim = prev - step
        if lim > actual + self.lead:
            lim = actual + self.lead
        elif lim < actual - self.lead:
            lim = actual - self.lead
        if lim != m:
            pid.i = i0
        return lim

    def _drive(self, s: Sensors, dt: float) -> None:
        """Each tank's mass loop toward its set point in ``mass_set``: for the trim of coupled and
        guard (trim on), in bursts beyond ``trim.mass_deadband_kg``; while the carry moves the
        vehicle (the VBS its depth actuator at low speed), to the neutral ballast (vbs_neutral) and in
        the thesis' loops, continuously."""
        db = self.mass_deadband if (self.trim_on and self.strategy in ("coupled", "guard")
                                    and not self.carrying() and not self.neutral) else 0.0
        for i, t in enumerate(self.tanks):
            t.deadband = db
            t.step(self.mass_set[i], s.tank_water[i], s.tank_flow[i], s.tank_p_air[i], s.tank_p_charge[i],
                   s.pressure, dt)


def _outside(x: float, band: float) -> float:
    """The part of ``x`` outside +-band (0 inside)."""
    if x > band:
        return x - band
    if x < -band:
        return x + band
    return 0.0
