"""VBS bench runs (Figs. 5.10, 5.18): one tank at a fixed sea pressure, as the thesis tested them.

The autopilot's own tank controller (autopilot.vbs.TankControl: mass PD, water-side selection, air
state machine) runs at the VBS task's 10 Hz against the plant's tank model (plant_sim.vbs.VbsTank)
stepped at the plant's 20 ms, with the commands and measurements quantised exactly as the DBC
carries them. No hull: the thesis held P_sw constant for these runs.
"""

from __future__ import annotations

import math

from autopilot.core import load_config as load_ap_config
from autopilot.vbs import TankControl
from configs.wire import Contract
from plant_sim.plant import load_plant_config
from plant_sim.vbs import VbsParams, VbsTank

RHO = 1025.0
_C = Contract()
_Q: dict[str, tuple] = {}      # a frame's codec, its buffer, its values in and out: made once a frame


def _quantise(name: str, values: list[float]) -> list[float]:
    q = _Q.get(name)
    if q is None:
        cod = _C[name]
        q = _Q[name] = (cod, cod.new_buffer(), cod.new_values(), cod.new_values())
    cod, buf, inp, out = q
    n = len(values)
    inp[:n] = values                              # the fields after them stay 0
    cod.encode_into(inp, buf)                     # the E2E bytes are the codec's
    cod.decode_into(buf, out)
    return out[:n]


class Bench:
    def __init__(self, air_mode: str, p_sw: float, water_l: float = 30.0, p_a: float = 101e3, p_c: float = 30e6,
                 ap_overrides: dict | None = None) -> None:
        ov = {"vbs": {"air_mode": air_mode}}
        if ap_overrides:
            ov["vbs"].update(ap_overrides)
        self.cfg = load_ap_config(overrides=ov)["vbs"]
        self.ctl = TankControl(self.cfg, self.cfg["reference_water_l"][0])
        self.tank = VbsTank("bench", VbsParams(load_plant_config()["vbs"]), (0.0, 0.0, 0.0), water_l, p_a, p_c, RHO)
        self.p_sw = p_sw
        self.t = 0.0
        self.dt = 0.02
        self.k = 0

    def step(self, mass_set: float) -> None:
        if self.k % 5 == 0:      # the VBS task at 10 Hz on the 10 Hz tank frames
            t = self.tank
            p_air, p_charge, water, flow = _quantise("VBS_FORE_STATE", [t.p_a, t.p_c, t.v_w, t.q_pump + t.q_ff])
            self.ctl.step(mass_set, water, flow, p_air, p_charge, self.p_sw, 0.1)
            lvl, d, ff, valves = _quantise("VBS_FORE_CMD", [self.ctl.pump_level, self.ctl.pump_dir,
                                                            self.ctl.ff_open, self.ctl.valves])
            c = t.cmd
            c.pump_level, c.pump_dir, c.ff_open = lvl, int(d), ff
            v = int(valves)
            c.vent, c.charge, c.regen = bool(v & 1), bool(v & 2), bool(v & 4)
        self.tank.step(self.dt, self.p_sw, RHO)
        self.k += 1
        self.t = self.k * self.dt

    @property
    def energy(self) -> float:
        return self.tank.energy_pump + self.tank.energy_valves


def cycle(air_mode: str, p_sw: float, legs: tuple[float, ...] = (45.0, 15.0, 30.0) * 3, tol_l: float = 0.3,
          leg_timeout_s: float = 3000.0) -> dict:
    """Fig. 5.10: cycle the water 30 -> 45 -> 15 -> 30 L three times; energy (pump + valves)."""
    b = Bench(air_mode, p_sw)
    ref = b.cfg["reference_water_l"][0]
    for i, target in enumerate(legs):
        mset = (target - ref) * 1e-3 * b.cfg["water_density"]
        start = b.t
        settled = 0.0
        while True:
            b.step(mset)
            if abs(b.tank.v_w * 1e3 - target) <= tol_l:
                settled += b.dt
                if settled >= 5.0:
                    break
            else:
                settled = 0.0
            if b.t - start > leg_timeout_s:
                return {"mode": air_mode, "p_sw": p_sw, "completed": False, "failed_leg": i,
                        "failure_s": b.t, "energy_J": b.energy, "water_l": b.tank.v_w * 1e3,
                        "stalled": b.tank.pump_stalled}
    return {"mode": air_mode, "p_sw": p_sw, "completed": True, "duration_s": b.t, "energy_J": b.energy,
            "p_c_end": b.tank.p_c}


def mass_step(air_mode: str = "regen", p_sw: float = 10.0e6, target_kg: float = 20.0, t_up: float = 30.0,
              t_down: float = 160.0, duration: float = 600.0) -> dict:
    """Fig. 5.18: 0 -> 20 kg at 30 s, back to 0 at 160 s, at 1000 m (P_sw 10 MPa), P_c 30 MPa."""
    b = Bench(air_mode, p_sw)
    rows = []
    while b.t < duration:
        m = target_kg if t_up <= b.t < t_down else 0.0
        b.step(m)
        rows.append((b.t, b.ctl.mass, b.ctl.water, b.tank.p_a))
    def first(cond: object, after: float) -> float:
        for t, mass, *_ in rows:
            if t >= after and cond(mass):
                return t - after
        return math.inf
    up = first(lambda m: m >= 0.95 * target_kg, t_up)
    down = first(lambda m: m <= 0.05 * target_kg, t_down)
    peak = max(m for t, m, *_ in rows if t < t_down)
    return {"rise_s": up, "fall_s": down, "peak_kg": peak, "energy_J": b.energy, "rows": rows}


def run_bench(sc: dict) -> dict:
    """A tank_bench scenario's metrics (see configs/schema/scenario.yaml)."""
    b = sc["bench"]
    test = b.get("test")
    if test == "cycle":
        modes = b.get("modes", ["static", "expanded", "assist", "regen"])
        ps = b.get("pressures_mpa", [2.5, 5, 10, 15, 20, 30, 40])
        res = {(m, p): cycle(m, p * 1e6) for p in ps for m in modes}
        out: dict = {"duration_s": max(r.get("duration_s", r.get("failure_s", 0.0)) for r in res.values())}
        for (m, p), r in res.items():
            out[f"energy_{m}_{p:g}mpa_kj"] = r["energy_J"] / 1e3
            out[f"completed_{m}_{p:g}mpa"] = 1.0 if r["completed"] else 0.0
        if "regen" in modes and "assist" in modes:
            out["regen_minus_assist_max_kj"] = max(
                (res[("regen", p)]["energy_J"] - res[("assist", p)]["energy_J"]) / 1e3 for p in ps)
            out["regen_incomplete_runs"] = float(sum(not res[("regen", p)]["completed"] for p in ps))
        return out
    if test == "mass_step":
        r = mass_step(b.get("air_mode", "regen"), b.get("p_sw_mpa", 10.0) * 1e6, b.get("target_kg", 20.0),
                      b.get("t_up", 30.0), b.get("t_down", 160.0), sc["duration_s"])
        return {"duration_s": sc["duration_s"], "rise_s": r["rise_s"], "fall_s": r["fall_s"], "peak_kg": r["peak_kg"],
                "energy_vbs_kj": r["energy_J"] / 1e3}
    raise ValueError(f"tank_bench scenario {sc['name']}: bench.test must be cycle or mass_step, got {test!r}")
