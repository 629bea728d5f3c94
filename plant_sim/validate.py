"""The thesis' validation experiments (Appendices A and B, Figs. 2.7 and 5.3, top speed), rerun.

Each experiment runs our plant or VBS model under the thesis' stated conditions and returns
rows ``{id, thesis, ours, unit, rel_error, tolerance, holds, note}``. Tolerances come from
``../shared/reference/RESULTS.md``: 5 % on A.1/A.2/A.4 (the thesis' positions are ~3 % above
what m = 2200 kg allows), 1 % on B.1-B.3, 5 % on the pump/free-flow crossing. Rows with
``tolerance: None`` are reported, not judged, and their note says why.
"""

from __future__ import annotations

import math
from collections.abc import Callable

from plant_sim.plant import Plant, load_plant_config
from plant_sim.vbs import VbsParams, VbsTank, orifice_water_flow, pump_flow

RHO_A = 1022.7  # kg/m^3, Appendix A and B.4


def _row(id_: str, thesis: float | None, ours: float | None, unit: str, tol: float | None, note: str = "",
         decimals: int | None = None) -> dict:
    """One comparison. With ``decimals`` (the places the thesis printed), the tolerance is at
    least half a unit of the last printed digit: a value printed as 0.001 means 0.0005..0.0015,
    and cannot be compared more finely than that."""
    if ours is None:  # the quantity does not exist in our model (e.g. no zero crossing)
        return {"id": id_, "thesis": thesis, "ours": None, "unit": unit, "rel_error": None,
                "tolerance": tol, "holds": False if tol is not None else None, "note": note}
    rel = None if thesis in (None, 0) else abs(ours - thesis) / abs(thesis)
    if tol is not None and decimals is not None and thesis:
        quant = 0.5 * 10.0 ** (-decimals) / abs(thesis)
        if quant > tol:
            tol = quant
            half = 0.5 * 10.0 ** (-decimals)
            note = (note + "; " if note else "") + f"tolerance is the printed precision (+-{half:g})"
    holds = None if tol is None or rel is None else rel <= tol
    return {"id": id_, "thesis": thesis, "ours": ours, "unit": unit, "rel_error": rel,
            "tolerance": tol, "holds": holds, "note": note}


# ------------------------------------------------------------------------ Appendix A
def appendix_a_overrides(dt_us: int = 20000, config: str | None = None) -> dict:
    """Appendix A conditions: body drag only, CoG at CoB, neutral, rho 1022.7, no VBS mass."""
    empty = {"water_l": 0.0, "air_pressure_kpa": 0.0, "charge_pressure_kpa": 0.0}
    base = load_plant_config(config)
    tanks = [dict(t, **empty) for t in base["vbs"]["tanks"]]
    return {
        "plant": {"dt_us": dt_us, "initial": {"position_ned": [0.0, 0.0, 100.0]}},
        "vehicle": {"hull": {"cog": [0.0, 0.0, 0.0]},
                    "trim": {"tank_water_l": [0.0] * len(tanks)},
                    "payload": [],
                    "model": {"added_mass": False, "coriolis": True, "planes": False, "hydrostatics": False}},
        "vbs": {"tanks": tanks},
        # open water: the default seabed (flat at 100 m) would meet the hull where these runs start
        "environment": {"density": {"model": "constant", "constant": RHO_A},
                        "seabed": {"components": [{"type": "flat", "depth": 1000.0}]}},
    }


def run_applied(load: list[float], duration: float = 30.0, dt_us: int = 20000,
                overrides: dict | None = None, config: str | None = None) -> tuple[Plant, list[float], float]:
    """Apply a constant body-frame force/moment for ``duration``; returns plant, accel, roll integral."""
    ov = overrides or appendix_a_overrides(dt_us, config)
    plant = Plant(load_plant_config(config, overrides=ov))
    plant.external[:] = load
    n = int(round(duration * 1e6 / plant.dt_us))
    roll = 0.0
    for _ in range(n):
        p0 = plant.nu[3]
        plant.step()
        roll += 0.5 * (p0 + plant.nu[3]) * plant.dt
    acc = list(plant.accelerations())
    return plant, acc, roll


def appendix_a(config: str | None = None) -> list[dict]:
    rows = []
    pl, acc, _ = run_applied([25.0, 0, 0, 0, 0, 0], config=config)
    rows += [_row("A.1.x", 5.170, abs(pl.pos[0]), "m", 0.05, decimals=3),
             _row("A.1.u", 0.337, abs(pl.nu[0]), "m/s", 0.05, decimals=3),
             _row("A.1.udot", 0.010, abs(acc[0]), "m/s^2", 0.05, decimals=3)]
    pl, acc, _ = run_applied([0, 0, 25.0, 0, 0, 0], config=config)
    rows += [_row("A.2.z", 5.006, abs(pl.pos[2] - 100.0), "m", 0.05, decimals=3),
             _row("A.2.w", 0.317, abs(pl.nu[2]), "m/s", 0.05, decimals=3),
             _row("A.2.wdot", 0.008, abs(acc[2]), "m/s^2", 0.05, decimals=3)]
    pl, acc, roll = run_applied([0, 0, 0, 10.0, 0, 0], config=config)
    note = ("reported: Table A.3's p = 1.279 rad/s and p_dot = 0.014 rad/s^2 at 30 s need a roll damping of "
            "~4.8 p^2, 3.6x Eq. 2.24 (1.34 p^2); we keep Eq. 2.24 (see tests/plant_sim/test_validation.py)")
    rows += [_row("A.3.phi", 23.888, abs(roll), "rad", None, note),
             _row("A.3.p", 1.279, abs(pl.nu[3]), "rad/s", None, note),
             _row("A.3.pdot", 0.014, abs(acc[3]), "rad/s^2", None, note)]
    # A.4 is the moment about the thesis' vertical axis, i.e. yaw (N) in our frame; the thesis
    # calls heading theta. I_y = I_z, so pitch gives the same numbers.
    pl, acc, _ = run_applied([0, 0, 0, 0, 0, 10.0], config=config)
    rows += [_row("A.4.theta", 0.454, abs(pl.euler()[2]), "rad", 0.05, decimals=3),
             _row("A.4.q", 0.030, abs(pl.nu[5]), "rad/s", 0.05, decimals=3),
             _row("A.4.qdot", 0.001, abs(acc[5]), "rad/s^2", 0.05, decimals=3)]
    return rows


# ------------------------------------------------------------------------ Appendix B
def _tank(config: str | None = None, **state: float) -> VbsTank:
    cfg = load_plant_config(config)["vbs"]
    t = VbsTank("test", VbsParams(cfg), (0.0, 0.0, 0.0), 30.0, 101325.0, 30e6, RHO_A)
    t.set_state(sea_density=RHO_A, **state)
    return t


def run_tank(tank: VbsTank, p_sw: float, duration: float = 60.0, dt: float = 0.02,
             command: Callable[[VbsTank], None] | None = None) -> VbsTank:
    if command:
        command(tank)
    for _ in range(int(round(duration / dt))):
        tank.step(dt, p_sw, RHO_A)
    return tank


def appendix_b(config: str | None = None) -> list[dict]:
    rows = []

    def pump(d: int) -> Callable[[VbsTank], None]:
        def f(t: VbsTank) -> None:
            t.cmd.pump_dir, t.cmd.pump_level = d, 1.0
        return f

    def ff(t: VbsTank) -> None:
        t.cmd.ff_open = 1.0

    def vent(t: VbsTank) -> None:
        t.cmd.vent = True

    def charge(t: VbsTank) -> None:
        t.cmd.charge = True

    # B.1: no load. Pumping in with P_a <= P_sw, out with P_sw <= P_a.
    t = run_tank(_tank(config, water_l=30.0, air_pressure=101325.0), 1.0e6, command=pump(+1))
    rows.append(_row("B.1.pump_in_dV", 4.0, (t.v_w * 1e3 - 30.0), "L", 0.01))
    t = run_tank(_tank(config, water_l=30.0, air_pressure=1.0e6), 101325.0, command=pump(-1))
    rows.append(_row("B.1.pump_out_dV", 4.0, (30.0 - t.v_w * 1e3), "L", 0.01))
    # B.2: free empty and free fill at |dP| = 4000 kPa, V_a = 30 L, 60 s
    t = run_tank(_tank(config, water_l=30.0, air_pressure=5.0e6), 1.0e6, command=ff)
    rows += [_row("B.2.empty.Va", 43.3, t.v_a * 1e3, "L", 0.01), _row("B.2.empty.Pa", 3466.0, t.p_a / 1e3, "kPa", 0.01)]
    t = run_tank(_tank(config, water_l=30.0, air_pressure=1.0e6), 5.0e6, command=ff)
    rows += [_row("B.2.fill.Va", 15.6, t.v_a * 1e3, "L", 0.01), _row("B.2.fill.Pa", 1923.0, t.p_a / 1e3, "kPa", 0.01)]
    # B.3: vent from 5000 kPa into 1000 kPa sea; charge from a 15 MPa charge tank into an
    # evacuated 30 L tank (start values not stated; these match the reported end state).
    t = run_tank(_tank(config, water_l=30.0, air_pressure=5.0e6), 1.0e6, command=vent)
    rows += [_row("B.3.vent.Pa", 1448.4, t.p_a / 1e3, "kPa", 0.01), _row("B.3.vent.ma", 0.517, t.m_a, "kg", 0.01)]
    t = run_tank(_tank(config, water_l=30.0, air_pressure=0.0, charge_pressure=15.0e6), 1.0e6, command=charge)
    rows += [_row("B.3.charge.Pc", 7501.8, t.p_c / 1e3, "kPa", 0.01,
                  "start: P_c 15 MPa, P_a 0 (101 kPa gives 7550 kPa, +0.6 %)"),
             _row("B.3.charge.mc", 2.68, t.m_c, "kg", 0.01)]
    rows.append(_row("fig5.3.crossing_dP", 275.0, crossing_dp(config) / 1e3, "kPa", 0.05))
    return rows


def table_5_2(config: str | None = None, p1: float = 1.0e6) -> list[dict]:
    """Table 5.2, static vs expanded volume: the tank half full (V1 = 30 L of air, as large as the
    charge tank: the thesis' V_c = V1), its air and the charge air at P1; the pump fills it to 75 %
    (V2 = 0.5 V1) or empties it to 25 % (V3 = 1.5 V1) against a sea at P1, the charge valve shut
    (static) or open both ways (expanded: charge and regen, the air flowing through the orifice
    whichever way the pressures say), then 60 s to settle. P_a as a percentage of P1."""
    par = VbsParams(load_plant_config(config)["vbs"])
    v1 = par.v_tank / 2.0
    note = f"V_c = {par.v_charge * 1e3:g} L, V1 = {v1 * 1e3:g} L (the thesis: V_c = V1)"
    rows = []
    for mode, thesis, open_valve in (("static", (200.0, 66.6), False), ("expanded", (133.3, 80.0), True)):
        for label, water_l, d, want in (("V2", 75.0, +1, thesis[0]), ("V3", 25.0, -1, thesis[1])):
            t = _tank(config, water_l=v1 * 1e3, air_pressure=p1, charge_pressure=p1)
            t.cmd.charge = t.cmd.regen = open_valve
            t.cmd.pump_dir, t.cmd.pump_level = d, 1.0
            target = water_l / 100.0 * par.v_tank
            for _ in range(200_000):              # 4000 s: far more than 15 L at the pump's rate
                if (t.v_w - target) * d >= 0.0:
                    break
                t.step(0.02, p1, RHO_A)
            t.cmd.pump_dir, t.cmd.pump_level = 0, 0.0
            run_tank(t, p1, 60.0)
            rows.append(_row(f"table5.2.{mode}.{label}", want, 100.0 * t.p_a / p1, "%", 0.005,
                             f"{note}; water {t.v_w * 1e3:.2f} L", decimals=1))
    return rows


def crossing_dp(config: str | None = None) -> float:
    """dP (Pa) where fully open free fill equals the no-load pump flow (Fig. 5.3)."""
    par = VbsParams(load_plant_config(config)["vbs"])
    target = pump_flow(par, 1.0, 0.0)
    lo, hi = 1.0, 5.0e6
    for _ in range(100):
        mid = 0.5 * (lo + hi)
        if orifice_water_flow(par, 1.0, mid, RHO_A) < target:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


# ------------------------------------------------------------------------ speed, buoyancy
def top_speed(thrust: float = 400.0, max_time: float = 600.0, config: str | None = None) -> float:
    """Steady surge speed at constant thrust, full model, planes neutral, level at 50 m."""
    ov = {"plant": {"initial": {"position_ned": [0.0, 0.0, 50.0], "thrust": thrust}},
          }
    plant = Plant(load_plant_config(config, overrides=ov))
    plant.commands.thrust = thrust
    last = 0.0
    for k in range(int(max_time / plant.dt)):
        plant.step()
        if k % 500 == 499:
            if abs(plant.nu[0] - last) < 1e-5:
                break
            last = plant.nu[0]
    return plant.nu[0]


def buoyancy_curve(compressibility: float | None = None, step: float = 1.0,
                   max_depth: float = 5000.0, config: str | None = None) -> list[tuple[float, float]]:
    """(depth, relative change of net buoyancy) for the default vehicle from 0 to max_depth.

    Net buoyancy change is relative to the displacement at the surface, with the hull
    compressing by ``compressibility`` per metre and TEOS-10 in-situ density.
    """
    ov = {"environment": {"hull_compressibility": compressibility}} if compressibility is not None else None
    plant = Plant(load_plant_config(config, overrides=ov))
    k = plant.k_hull
    rho0 = plant.sea.density(0.0)
    out = []
    n = int(max_depth / step)
    for i in range(n + 1):
        z = i * step
        out.append((z, plant.sea.density(z) / rho0 * (1.0 - k * z) - 1.0))
    return out


def buoyancy_features(curve: list[tuple[float, float]]) -> tuple[float, float | None]:
    """Depth of the peak and of the first zero crossing below 10 m (None if it never crosses)."""
    peak = max(curve, key=lambda c: c[1])[0]
    zero = next((z for z, b in curve if z > 10.0 and b < 0.0), None)
    return peak, zero


def speed_and_buoyancy(config: str | None = None) -> list[dict]:
    rows = [_row("top_speed_400N", 2.5, top_speed(400.0, config=config), "m/s", None,
                 "reported: body + plane drag as written balance 400 N near 3.55 m/s, not 2.5 (RESULTS.md)")]
    peak, zero = buoyancy_features(buoyancy_curve(config=config))
    note = ("thesis values read off Fig. 2.7; our T/S profile is a representative one for 17N 162W, and the "
            "default hull compressibility (6.7e-6 /m) was chosen to give this shape")
    rows.append(_row("buoyancy.peak_depth", 500.0, peak, "m", 0.25, note + "; the curve is flat 400-600 m"))
    rows.append(_row("buoyancy.zero_depth", 2000.0, zero, "m", 0.10, note))
    return rows


def convergence(duration: float = 60.0, dt_us: int = 20000, config: str | None = None,
                vehicle_overrides: dict | None = None) -> dict:
    """Final-state change when dt is halved, on a manoeuvre that exercises every part."""
    finals = []
    for d in (dt_us, dt_us // 2):
        # open water: with the Munk moment the dive reaches the default seabed (100 m) in 60 s
        ov = {"plant": {"dt_us": d, "initial": {"position_ned": [0.0, 0.0, 50.0],
                                                  "body_velocity": [1.5, 0.0, 0.0], "thrust": 150.0}},
              "environment": {"seabed": {"components": [{"type": "flat", "depth": 1000.0}]}}}
        if vehicle_overrides:
            ov["vehicle"] = vehicle_overrides
        plant = Plant(load_plant_config(config, overrides=ov))
        c = plant.commands
        c.thrust = 300.0
        for i, name in enumerate(plant.fin_names):
            c.planes[i] = math.radians(3.0 if name.startswith("fore") else (3.0 if "aft_1" in name else 1.0))
        c.vbs[0].pump_dir, c.vbs[0].pump_level = 1, 1.0
        c.vbs[1].ff_open = 0.5
        for _ in range(int(round(duration * 1e6 / d))):
            plant.step()
        finals.append(plant.state_vector())
    groups = {"position": slice(0, 3), "attitude": slice(3, 6), "velocity": slice(6, 9), "rates": slice(9, 12)}
    rel = {}
    for name, sl in groups.items():
        a, b = finals[0][sl], finals[1][sl]
        num = math.sqrt(sum((x - y) ** 2 for x, y in zip(a, b)))
        den = math.sqrt(sum(y * y for y in b))
        rel[name] = num / den if den > 0 else num
    return {"dt_us": dt_us, "duration_s": duration, "relative_change": rel,
            "max_relative_change": max(rel.values()), "final_state": finals[1]}


def run_all(config: str | None = None) -> dict:
    """Every experiment on the plant described by ``config`` (default configs/plant.yaml)."""
    results = appendix_a(config) + appendix_b(config) + table_5_2(config) + speed_and_buoyancy(config)
    curve = buoyancy_curve(step=250.0, config=config)
    star = buoyancy_features(buoyancy_curve(compressibility=2.63e-6, config=config))
    return {"results": results,
            "buoyancy_curve": [{"depth_m": z, "net_buoyancy_pct": 100.0 * b} for z, b in curve],
            "buoyancy_star_ii": {"compressibility": 2.63e-6, "peak_depth": star[0], "zero_depth": star[1]},
            "convergence": convergence(config=config)}
