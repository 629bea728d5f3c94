"""The thesis' VBS experiments (Chapters 5 and 6) as closed-loop runs over the bus contract.

Each function runs one experiment in lockstep (in one process, in-memory link: the trajectory is
the one two processes give) and returns its metrics. ``sil compare`` and the tests read them.
"""

from __future__ import annotations

import math

import numpy as np

import configs
from sil.lockstep import InProcessLoop
from sil.metrics import settle_time
from sil.vbsbench import cycle, mass_step

DEG = math.pi / 180.0
DT = 0.02
SAT_DEG = 19.9          # a plane at or beyond this counts as saturated (limit 20 deg)


def _loop(depth: float, speed: float, strategy: str, seabed: dict | None = None, vbs: dict | None = None,
          vehicle: dict | None = None, env: dict | None = None) -> InProcessLoop:
    pov = {"plant": {"initial": {"position_ned": [0.0, 0.0, depth], "body_velocity": [speed, 0.0, 0.0],
                                 "thrust": round(31.4 * speed * speed, 1)}},
           "sensors": configs.perfect_overrides("sensors")}         # the thesis' perfect sensors
    e = dict(env or {})
    if seabed is not None:
        e["seabed"] = seabed
    if e:
        pov["environment"] = e
    if vehicle:
        pov["vehicle"] = vehicle
    # the thesis' controller: its fixed gains and its altitude keeping (pitch set point 0, the
    # altimeter alone, and its coupled law without the trim limits)
    aov = {"vbs": dict({"strategy": strategy, "trim": {"enabled": False},
                          "speed_hold": {"enabled": False}}, **(vbs or {})),
           "terrain": {"guidance": False}, "gain_schedule": {"enabled": False}, "fins": {"mix": "thesis"},
           "speed_assist": {"enabled": False}}
    return InProcessLoop(plant_overrides=pov, ap_overrides=aov)


def _energy(loop: InProcessLoop) -> dict:
    return energy_metrics(loop.plant.energy)


def energy_metrics(e: dict) -> dict:
    """Energy metrics (kJ) from the plant's per-consumer energy (J)."""
    vbs = sum(v for k, v in e.items() if k.startswith(("pump_", "valves_")))
    return {"energy_kJ": sum(e.values()) / 1e3, "vbs_energy_kJ": vbs / 1e3, "thrust_energy_kJ": e["thrust"] / 1e3,
            "planes_energy_kJ": (e["planes_fore"] + e["planes_aft"]) / 1e3,
            "by_consumer_kJ": {k: v / 1e3 for k, v in e.items()}}


def _plane_metrics(r: object, t_from: float) -> dict:
    t = r.col("t")
    m = t >= t_from
    fore = r.col("fin0")[m] / DEG
    aft = 0.5 * (r.col("fin2")[m] + r.col("fin4")[m]) / DEG
    sat = np.abs(fore) >= SAT_DEG
    tail = t[m] >= t[-1] - 200.0
    return {"saturation_s": float(sat.sum() * DT), "mean_fore_deg": float(np.mean(fore[tail])),
            "mean_aft_deg": float(np.mean(aft[tail])), "max_fore_deg": float(np.abs(fore).max())}


# ----------------------------------------------------------------------------------- Chapter 5
def fig5_10(modes: tuple[str, ...] = ("static", "expanded", "assist", "regen"),
            pressures_mpa: tuple[float, ...] = (2.5, 5, 10, 15, 20, 30, 40)) -> dict:
    return {(m, p): cycle(m, p * 1e6) for p in pressures_mpa for m in modes}


def fig5_18() -> dict:
    r = mass_step()
    r.pop("rows")
    return r


def fig5_21(speed: float = 0.0, duration: float = 800.0) -> dict:
    """VBS-only depth, 0 to 20 m (PD 0.3/6), planes neutral, hovering (the thesis gives no speed)."""
    loop = _loop(1.0, speed, "depth")
    loop.at(DT, lambda lp: lp.ap.hold_depth(1.0, 0.0, speed, use_planes=False))
    loop.at(30.0, lambda lp: lp.ap.hold_depth(21.0, 0.0, speed, use_planes=False))
    return measure_5_21(loop.run(duration), loop.plant.energy)


def measure_5_21(r: object, energy_j: dict) -> dict:
    t, z = r.col("t"), r.col("depth")
    return {"settle_s": settle_time(t, z, 21.0, 0.5, 30.0) - 30.0, "overshoot_m": float(max(z.max() - 21.0, 0.0)),
            **energy_metrics(energy_j)}


def fig5_24(speed: float = 0.0, duration: float = 800.0) -> dict:
    """VBS-only pitch, 0 to 10 deg (PID 1/0.01/20), planes neutral, depth left alone."""
    loop = _loop(50.0, speed, "pitch")
    loop.at(DT, lambda lp: lp.ap.hold_depth(50.0, 0.0, speed, use_planes=False))
    loop.at(30.0, lambda lp: lp.ap.hold_depth(50.0, 0.0, speed, pitch=10 * DEG, use_planes=False))
    return measure_5_24(loop.run(duration), loop.plant.energy)


def measure_5_24(r: object, energy_j: dict) -> dict:
    t, th = r.col("t"), r.col("pitch") / DEG
    first = t[np.argmax(th >= 9.5)] - 30.0 if (th >= 9.5).any() else math.inf
    z = r.col("depth")
    after = t >= 30.0
    return {"reach_s": float(first), "settle_s": settle_time(t, th, 10.0, 1.0, 30.0) - 30.0,
            "final_deg": float(th[-1]), "rise_m": float(z[after][0] - z[after].min()), **energy_metrics(energy_j)}


def fig5_26(speed: float = 0.0, duration: float = 900.0) -> dict:
    """VBS-only depth and pitch together (Eqs. 5.32-5.33): 20 m deeper and 10 deg."""
    loop = _loop(1.0, speed, "depth_pitch")
    loop.at(DT, lambda lp: lp.ap.hold_depth(1.0, 0.0, speed, use_planes=False))
    loop.at(30.0, lambda lp: lp.ap.hold_depth(21.0, 0.0, speed, pitch=10 * DEG, use_planes=False))
    return measure_5_26(loop.run(duration), loop.plant.energy)


def measure_5_26(r: object, energy_j: dict) -> dict:
    t, z, th = r.col("t"), r.col("depth"), r.col("pitch") / DEG
    return {"depth_reach_s": float(t[np.argmax(z >= 20.5)] - 30.0) if (z >= 20.5).any() else math.inf,
            "depth_settle_s": settle_time(t, z, 21.0, 0.5, 30.0) - 30.0,
            "pitch_settle_s": settle_time(t, th, 10.0, 1.0, 30.0) - 30.0, **energy_metrics(energy_j)}


# ----------------------------------------------------------------------------------- Chapter 6
PITCH_STEP_SEABED = {"azimuth_deg": 0.0, "components": [{"type": "flat", "depth": 1000.0}]}


def pitch_step(strategy: str, speed: float = 1.5, duration: float = 600.0, vbs: dict | None = None) -> dict:
    """Figs 6.1 (``naive``: the VBS on the pitch error) and 6.6 (``coupled``: on the stern planes'
    pitch share): a 10 deg pitch step at 30 s at 1.5 m/s, planes and VBS together, no depth commanded
    (the bow planes held at 0). The thesis' captions say 20 deg, its text and plots 10. From 400 m:
    at 10 deg the vehicle climbs 0.26 m/s, 150 m in the run."""
    loop = _loop(400.0, speed, strategy, seabed=PITCH_STEP_SEABED, vbs=vbs)
    loop.at(DT, lambda lp: lp.ap.manual(speed, 0.0, 0.0))
    loop.at(30.0, lambda lp: lp.ap.manual(speed, 10 * DEG, 0.0))
    return measure_pitch_step(loop.run(duration), loop.plant.energy)


def measure_pitch_step(r: object, energy_j: dict) -> dict:
    """The stern planes' pitch share (magnitude): its peak in the step, its level once the pitch is
    there (55-65 s, 30 s after the step), its least after that and its mean over the last 60 s; each
    tank's mass change from the step to the end."""
    t, th = r.col("t"), r.col("pitch") / DEG
    aft = np.abs(0.5 * (r.col("fin2") + r.col("fin4")) / DEG)          # the stern planes' pitch share
    after = t >= 30.0
    i30 = int(np.argmax(after))
    reach = float(t[after][np.argmax(th[after] >= 9.5)] - 30.0) if (th[after] >= 9.5).any() else math.inf
    return {"reach_s": reach, "aft_peak_deg": float(aft[after].max()),
            "aft_steady_deg": float(aft[(t >= 55.0) & (t <= 65.0)].mean()),
            "aft_min_deg": float(aft[t >= 60.0].min()), "aft_final_deg": float(aft[t >= t[-1] - 60.0].mean()),
            "mass_fore_change_kg": float(r.col("mass_fore")[-1] - r.col("mass_fore")[i30]),
            "mass_aft_change_kg": float(r.col("mass_aft")[-1] - r.col("mass_aft")[i30]),
            **energy_metrics(energy_j)}


def incline(slope_deg: float = 15.0, start: float = 200.0, amplitude: float = 0.0, base: float = 430.0) -> dict:
    comps = [{"type": "flat", "depth": base},
             {"type": "incline", "slope_deg": slope_deg, "start": start, "end": 1.0e6}]
    if amplitude:
        comps.append({"type": "sinusoid", "amplitude": amplitude, "wavelength": 75.0, "phase_deg": 0.0})
    return {"azimuth_deg": 0.0, "components": comps}


def bottom_follow(strategy: str, seabed: dict, speed: float = 1.5, duration: float = 900.0, altitude: float = 10.0,
                  start_depth: float | None = None, vbs: dict | None = None, vehicle: dict | None = None,
                  events: tuple = ()) -> dict:
    """Altitude keeping at pitch 0 over ``seabed`` with the VBS strategy given ("off": no VBS)."""
    from plant_sim.seabed import Seabed

    z0 = (Seabed(seabed).depth(0.0, 0.0) - altitude) if start_depth is None else start_depth
    loop = _loop(z0, speed, strategy, seabed=seabed, vbs=vbs, vehicle=vehicle)
    loop.at(DT, lambda lp: lp.ap.hold_altitude(altitude, 0.0, speed))
    return _run_measured(loop, events, duration, lambda r, e: measure_follow(r, e, altitude))


def _run_measured(loop: InProcessLoop, events: tuple, duration: float, measure: object) -> dict:
    """Schedule ``events``, run, and measure; the record rides along under ``_rec``."""
    for t_s, fn in events:
        loop.at(t_s, fn)
    r = loop.run(duration)
    out = measure(r, loop.plant.energy)
    out["_rec"] = r
    return out


def filtered_planes(r: object, wc_rad_s: float) -> tuple[np.ndarray, np.ndarray]:
    """The fore planes' angle and the stern planes' pitch share (deg) through the autopilot's own
    2nd-order Bessel low-pass at ``wc_rad_s`` (Figs 6.11 and 6.16 plot them), primed at the first
    sample as the VBS task primes its filters."""
    from autopilot.control.filters import bessel2_lowpass

    out = []
    for x in (r.col("fin0") / DEG, 0.5 * (r.col("fin2") + r.col("fin4")) / DEG):
        f = bessel2_lowpass(wc_rad_s, DT)
        f.reset(float(x[0]))
        step = f.step
        out.append(np.fromiter((step(v) for v in x.tolist()), float, len(x)))
    return out[0], out[1]


def _filter_metrics(r: object) -> dict:
    """The filtered fore angle's fluctuation (std after 300 s, when the slower filter has settled)
    at 0.1 and 0.01 rad/s, and both filtered angles at the end of the run (0.01 rad/s)."""
    t = r.col("t")
    late = t >= 300.0
    out: dict = {}
    for wc, tag in ((0.1, "0.1"), (0.01, "0.01")):
        fore, aft = filtered_planes(r, wc)
        out[f"fore_filt_std_{tag}_deg"] = float(np.std(fore[late])) if late.any() else math.nan
        if tag == "0.01":
            out["fore_filt_end_deg"], out["aft_filt_end_deg"] = float(fore[-1]), float(aft[-1])
    return out


def measure_follow(r: object, energy_j: dict, altitude: float) -> dict:
    """Metrics of a bottom-following run from its record and per-consumer energy (J)."""
    t = r.col("t")
    alt = r.col("seabed") - r.col("depth")
    m = t >= 60.0
    err = alt[m] - altitude
    out = {"depth_rms_m": float(np.sqrt(np.mean(err ** 2))), "depth_max_err_m": float(np.abs(err).max()),
           **_run_metrics(r, energy_j), **_filter_metrics(r)}
    # failure: the first time the altitude error exceeds 5 m for good (depth no longer followed)
    bad = np.abs(alt - altitude) > 5.0
    out["failure_s"] = float(t[np.argmax(bad)]) if bad.any() else None
    return out


def level_hold(strategy: str, depth: float, speed: float = 1.5, duration: float = 1200.0, vbs: dict | None = None,
               vehicle: dict | None = None, events: tuple = ()) -> dict:
    """Depth hold at pitch 0 (6.3.3, 6.3.4)."""
    loop = _loop(depth, speed, strategy, seabed={"azimuth_deg": 0.0,
                                                  "components": [{"type": "flat", "depth": depth + 200.0}]},
                 vbs=vbs, vehicle=vehicle)
    loop.at(DT, lambda lp: lp.ap.hold_depth(depth, 0.0, speed))
    return _run_measured(loop, events, duration, lambda r, e: measure_level(r, e, depth))


def measure_level(r: object, energy_j: dict, depth: float) -> dict:
    """Metrics of a level depth hold from its record and per-consumer energy (J)."""
    t, z = r.col("t"), r.col("depth")
    err = z[t >= 60.0] - depth
    bad = np.abs(z - depth) > 2.0
    return {"depth_rms_m": float(np.sqrt(np.mean(err ** 2))), "depth_max_err_m": float(np.abs(err).max()),
            "pitch_max_deg": float(np.abs(r.col("pitch")[t >= 60.0]).max() / DEG),
            "failure_s": float(t[np.argmax(bad)]) if bad.any() else None, **_run_metrics(r, energy_j)}


def _run_metrics(r: object, energy_j: dict) -> dict:
    """What every Chapter 6 run reports besides its tracking: planes, energy, VBS mass change, the
    time a tank spends at its mass limit (and when it first gets there), and the speed and the
    thrust at zero after 300 s (a vehicle the VBS pushes along its path coasts)."""
    from autopilot.core import load_config
    from sil.metrics import THRUST_ZERO_N, VBS_LIMIT_BAND_KG

    v = load_config()["vbs"]
    t = r.col("t")
    at = np.zeros(len(t), dtype=bool)
    for i, name in enumerate(("fore", "aft")):
        m_rel = (r.col(f"water_{name}") - v["reference_water_l"][i]) * 1e-3 * v["water_density"]
        at |= np.abs(m_rel) >= v["mass_limit_kg"] - VBS_LIMIT_BAND_KG
    late = t >= 300.0
    return {**_plane_metrics(r, 60.0), **energy_metrics(energy_j),
            "mass_fore_change_kg": float(r.col("mass_fore")[-1] - r.col("mass_fore")[0]),
            "mass_aft_change_kg": float(r.col("mass_aft")[-1] - r.col("mass_aft")[0]),
            "vbs_at_limit_s": float(at.sum() * DT), "vbs_limit_first_s": float(t[np.argmax(at)]) if at.any() else None,
            "speed_mean_late_mps": float(r.col("u")[late].mean()) if late.any() else math.nan,
            "thrust_zero_late_pct": float(100.0 * np.mean(r.col("thrust")[late] <= THRUST_ZERO_N))
            if late.any() else math.nan}


CABLE = {"payload": [{"name": "cable", "mass": 80.0, "volume_l": 0.0, "position": [0.0, 0.0, 0.0]}]}


def pay_out(lp: InProcessLoop) -> None:
    lp.plant.payload_rate[0] = -0.09          # 80 kg at 0.09 kg/s (Section 6.3.3)


def s6_3_3(strategy: str, duration: float = 1200.0) -> dict:
    # trimmed neutral with the cable aboard (its 80 kg counted in the trim)
    veh = dict(CABLE, trim={"depth": 0.0, "tank_water_l": [30.0, 30.0], "net_buoyancy": 0.0})
    return level_hold(strategy, 50.0, 1.5, duration, vehicle=veh, events=((10.0, pay_out),))


def s6_3_4(strategy: str, duration: float = 1500.0) -> dict:
    return level_hold(strategy, 4000.0, 1.5, duration)
