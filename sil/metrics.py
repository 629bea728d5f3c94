"""The metrics of a SIL run and the checks on them.

``metrics`` turns a run's time series (``plant_sim.record.COLUMNS``), its scenario, the plant's
summary and the autopilot's status into one flat dict (``summary.json``'s ``metrics``); ``evaluate``
judges the scenario's checks on it; ``check_names`` refuses, before anything runs, a check that
names no metric a run can have. ``docs/metrics.md`` describes every name.

Tracking figures (depth, altitude and speed errors, saturation, time at the VBS limit) are taken
after the first 60 s (or a tenth of the run) and **up to the first failsafe**: what a failsafe does
next (surface, hold) is the outcome, judged by ``failsafe_first``, ``failsafe_first_s`` and the
``*_whole_*`` figures, which run to the end.
"""

from __future__ import annotations

import difflib
import math
import re

import numpy as np

import configs
from plant_sim.record import COLUMNS

SAT_DEG = 19.9            # a plane at >= this is saturated (the limit is 20 deg)
SURFACED_M = 0.5          # the surface mode's done depth
THRUST_ZERO_N = 0.5       # thrust at or below this is "no thrust"
VBS_LIMIT_BAND_KG = 0.5   # a tank within this of its mass limit is "at the limit"
FAULT_EVENTS = ("leak", "sensor_fault", "pump_failure", "air_leak", "inject", "altimeter_range")
SPEED_MODES = ("depth", "altitude", "manual", "mission")
# the metrics a run's wall clock decides (its machine's load), not its flight; with the task_*
# times, what two runs of one lockstep scenario may differ in (sil sweep --verify, sil regress)
WALL_CLOCK = ("overruns", "slips", "skips", "late_ticks", "plant_stalls", "rt_factor", "host_steal_pct",
              "host_cpu_clock_step_us")


def flight_metrics(metrics: dict) -> dict:
    """``metrics`` without those the wall clock decides (WALL_CLOCK and the task_* times)."""
    return {k: v for k, v in metrics.items() if k not in WALL_CLOCK and not k.startswith("task_")}


# Every metric a vehicle run can have (families below); tank_bench runs have their own (TANK_BENCH).
VEHICLE = (
    "duration_s", "altitude_rms_m", "altitude_max_err_m", "altitude_rms_whole_m", "altitude_max_err_whole_m",
    "depth_rms_m", "depth_max_err_m", "depth_rms_whole_m", "depth_max_err_whole_m", "altitude_min_m",
    "saturation_fore_s", "saturation_aft_s", "mean_fore_deg", "mean_aft_pitch_deg", "pitch_max_deg",
    "depth_final_m", "depth_arrive_s", "depth_after_arrive_max_err_m", "heading_late_max_err_deg",
    "vbs_mass_change_fore_kg", "vbs_mass_change_aft_kg", "vbs_at_limit_s",
    "vbs_at_limit_fore_s", "vbs_at_limit_aft_s", "speed_rms_err_mps", "speed_max_err_mps",
    "speed_mean_err_mps", "speed_rms_err_whole_mps", "thrust_zero_s", "energy_total_kj", "energy_vbs_kj",
    "rt_factor", "rx_bad_frames", "overruns", "slips", "skips", "late_ticks", "plant_stalls", "stale_syncs",
    "time_backward",
    "mode_changes", "final_mode", "final_mode_depth", "decisions", "decision_first", "items_reached",
    "items_acquired", "items_missed", "items_total",
    "failsafes", "failsafe_bits", "failsafe_first", "failsafe_first_s", "failsafe_delay_s", "surfaced_t_s",
    "surface_after_failsafe_s", "refused", "refused_frames", "seabed_clearance_min_m", "seabed_contact_s",
    "seabed_first_contact_s", "seabed_force_max_kn", "drop_weight_released_s", "tick_lateness_p99_us",
    "tick_lateness_max_us", "nav_error_rms_m", "nav_error_max_m", "nav_error_final_m", "nav_sigma_final_m",
    "nav_distance_m", "nav_drift_pct", "cross_track_rms_m", "cross_track_max_m", "nav_drift_bound_pct",
    "nav_drift_margin_pct", "nav_water_track_s", "nav_error_water_track_growth_m", "nav_error_at_fix_m",
    "nav_fix_settle_s", "nav_error_over_sigma_max", "nav_within_2sigma_pct", "line_rms_m", "line_max_m",
    "leg_overrun_max_m", "nav_error_rms_late_m", "nav_recoveries",
    "host_steal_pct", "host_cpu_clock_step_us")
CONSUMERS = ("thrust", "planes_fore", "planes_aft", "hotel", "pump_fore", "valves_fore", "pump_aft", "valves_aft")
FAMILIES = (
    (re.compile(r"energy_(" + "|".join(CONSUMERS) + r")_kj"), "energy_thrust_kj"),
    (re.compile(r"task_[a-z_]+_p99_us"), "task_attitude_p99_us"),
    (re.compile(r"failsafe_[a-z_]+_t_s"), "failsafe_min_altitude_t_s"),
    (re.compile(r"decision_(stop_and_climb|depth_raised|altitude_raised|slowed|sped_up|item_missed"
                r"|launched_without_fix)"),
     "decision_stop_and_climb"),
    (re.compile(r"item_\d+_(reached|acquired_s|missed_s|err_m|leg_rms_m|closest_m)"), "item_0_reached"),
    (re.compile(r"bridge_[a-z_]+_(frames|dropped|latency_p99_us)"), "bridge_sim_to_target_frames"),
)
TANK_BENCH = (
    (re.compile(r"energy_[a-z]+_[0-9.]+mpa_kj"), "energy_regen_30mpa_kj"),
    (re.compile(r"completed_[a-z]+_[0-9.]+mpa"), "completed_regen_30mpa"),
)
TANK_BENCH_NAMES = ("duration_s", "regen_minus_assist_max_kj", "regen_incomplete_runs", "rise_s", "fall_s",
                    "peak_kg", "energy_vbs_kj")


def known(name: str, kind: str = "vehicle") -> bool:
    """Whether a run of this kind can have a metric of this name."""
    if kind == "tank_bench":
        return name in TANK_BENCH_NAMES or any(rx.fullmatch(name) for rx, _ in TANK_BENCH)
    return name in VEHICLE or any(rx.fullmatch(name) for rx, _ in FAMILIES)


def check_names(sc: dict, source: str) -> None:
    """Refuse a scenario whose checks name no known metric, or lack what their kind compares with."""
    kind = sc.get("kind", "vehicle")
    names = (TANK_BENCH_NAMES + tuple(ex for _, ex in TANK_BENCH)) if kind == "tank_bench" else \
        (VEHICLE + tuple(ex for _, ex in FAMILIES) + tuple(f"energy_{c}_kj" for c in CONSUMERS))
    for i, c in enumerate(sc["checks"]):
        m = c["metric"]
        if not known(m, kind):
            close = difflib.get_close_matches(m, names, n=3)
            hint = f"; did you mean {' or '.join(close)}?" if close else ""
            raise configs.ConfigError(source, f"checks[{i}].metric",
                                      f"no such metric {m!r} in a {kind} run{hint} (docs/metrics.md lists them)")
        k = c["kind"]
        if k in ("max", "min") and c.get("limit") is None:
            raise configs.ConfigError(source, f"checks[{i}].limit", f"a '{k}' check needs a limit (a number)")
        if k == "equals" and c.get("value") is None:
            raise configs.ConfigError(source, f"checks[{i}].value", "an 'equals' check needs a value")
        if k == "in" and not c.get("values"):
            raise configs.ConfigError(source, f"checks[{i}].values", "an 'in' check needs a list of values")


def set_points(t: np.ndarray, scenario: dict, ended: list[tuple[float, int]], cruise: float,
               depth: np.ndarray, end_action: str = "depth_hold") -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The commanded mode, depth-or-altitude set point and speed set point at each sample: the
    command, then each command event from its time on; in a mission, each leg's item until its leg
    ended (``ended``: (time, index), acquired or missed), then the end action's (``mission_end.action``):
    the surface, the last item's depth or altitude (loiter), or the depth it ended at (depth_hold)."""
    cmd = scenario["command"]
    kind = np.full(len(t), cmd["mode"], dtype=object)
    target = np.full(len(t), cmd["altitude"] if cmd["mode"] == "altitude" else cmd["depth"], dtype=float)
    speed = np.full(len(t), cmd["speed"], dtype=float)
    items = scenario.get("mission") or []
    if cmd["mode"] == "mission" and items:
        start = 0.0
        for i, it in enumerate(items):
            end = next((ts for ts, j in ended if j == i), math.inf)
            sel = (t >= start) & (t < end)
            kind[sel] = it["kind"]
            target[sel] = it["value"]
            speed[sel] = it["speed"] if it["speed"] > 0.0 else cruise
            if not math.isfinite(end):
                break
            start = end
        else:
            sel = t >= start
            speed[sel] = cruise
            if end_action == "surface":
                kind[sel] = "surface"
                target[sel] = 0.0
            elif end_action == "loiter":
                kind[sel] = items[-1]["kind"]
                target[sel] = items[-1]["value"]
            else:       # depth_hold: the depth it is at then, at cruise speed
                kind[sel] = "depth"
                target[sel] = depth[min(int(np.searchsorted(t, start)), len(t) - 1)]
    for e in sorted((e for e in scenario["events"] if e["type"] == "command"), key=lambda e: e["t"]):
        sel = t >= e["t"]
        kind[sel] = e["mode"]
        target[sel] = e["altitude"] if e["mode"] == "altitude" else e["depth"]
        speed[sel] = e["speed"]
    return kind, target, speed


def _err(out: dict, name: str, err: np.ndarray, part: str = "") -> None:
    """``NAME_rmsPART_m`` and ``NAME_max_errPART_m`` of the errors ``err`` (none if there are none)."""
    if len(err):
        out[f"{name}_rms{part}_m"] = float(np.sqrt(np.mean(err ** 2)))
        out[f"{name}_max_err{part}_m"] = float(np.abs(err).max())


def metrics(data: np.ndarray, scenario: dict, plant_summary: dict, ap_status: dict | None,
            ap_cfg: dict | None = None, sp: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None,
            truth: bool = True) -> dict:
    """The metrics of one vehicle run (see the module's docstring and docs/metrics.md). ``sp``: the
    set points (kind, target, speed) at each sample where they are known otherwise than from the
    scenario (a flight log's CTUN); ``truth`` False: the data are what the vehicle measured (a
    flight log, sil.fromlog), so no navigation error against a truth."""
    if ap_cfg is None:
        from autopilot.core import load_config

        ap_cfg = load_config(None, scenario.get("autopilot") or None, "scenario")
    col = {c: data[:, i] for i, c in enumerate(COLUMNS)}
    t = col["t"]
    dt = float(t[1] - t[0]) if len(t) > 1 else 0.0
    settled = t >= min(60.0, 0.1 * t[-1])
    out: dict = {"duration_s": float(t[-1])}
    st = ap_status or {}
    fs = st.get("failsafes") or []
    t_fs = fs[0]["t_s"] if fs else math.inf
    before = t < t_fs
    reached = [(t_us * 1e-6, i) for t_us, i in st.get("items_reached", [])]
    missed = [(e[0] * 1e-6, e[1]) for e in st.get("items_missed", [])]
    # where each item's leg ended, acquired or missed (its end passed): the set points and the lines
    ended = sorted(reached + missed)
    kind, target, speed_set = sp if sp is not None else set_points(t, scenario, ended, ap_cfg["cruise_speed"],
                                                                    col["depth"], ap_cfg["mission_end"]["action"])
    alt = col["seabed"] - col["depth"]

    # tracking: up to the first failsafe, and over the whole run
    for mode, value in (("altitude", alt), ("depth", col["depth"])):
        sel = settled & (kind == mode)
        _err(out, mode, (value - target)[sel & before])
        _err(out, mode, (value - target)[sel], "_whole")
    # speed: wherever a mode holds a speed (a hovering VBS-only run holds 0: its error is its drift)
    held = settled & np.isin(kind, SPEED_MODES)
    sp_err = (col["u"] - speed_set)
    sel = held & before
    if sel.any():
        out["speed_rms_err_mps"] = float(np.sqrt(np.mean(sp_err[sel] ** 2)))
        out["speed_max_err_mps"] = float(np.abs(sp_err[sel]).max())
        out["speed_mean_err_mps"] = float(sp_err[sel].mean())
        out["thrust_zero_s"] = float((col["thrust"][sel & (speed_set > 0.0)] <= THRUST_ZERO_N).sum() * dt)
    if held.any():
        out["speed_rms_err_whole_mps"] = float(np.sqrt(np.mean(sp_err[held] ** 2)))

    # a depth change's arrival (issue 36): the first time within 2 m of the last depth set point,
    # and the largest error after it (its overshoot and hunting), up to the first failsafe; none if
    # it never arrives (a check on it then fails: sil.metrics.evaluate)
    dsel = (kind == "depth") & before
    if dsel.any():
        last = float(target[dsel][-1])
        same = dsel & (np.abs(target - last) < 0.5)     # a completed mission holds where it ended
        near = same & (np.abs(col["depth"] - last) <= 2.0)
        if near.any():
            i0 = int(np.argmax(near))
            out["depth_arrive_s"] = float(t[i0])
            out["depth_after_arrive_max_err_m"] = float(np.abs(col["depth"][i0:][same[i0:]] - last).max())
    # the heading's error against the last commanded heading over the run's last quarter (depth,
    # altitude and manual modes: a mission steers by its lines)
    cmd = scenario["command"]
    hdg = [(0.0, cmd.get("heading_deg", 0.0), cmd.get("mode", ""))]
    for e in sorted((e for e in scenario["events"] if e["type"] == "command"), key=lambda e: e["t"]):
        hdg.append((e["t"], e.get("heading_deg", 0.0), e.get("mode", "")))
    t_h, h_set, h_mode = hdg[-1]
    late = (t >= max(t_h, 0.75 * t[-1])) & before
    if h_mode in ("depth", "altitude", "manual") and late.any():
        e = (np.degrees(col["yaw"][late]) - h_set + 180.0) % 360.0 - 180.0
        out["heading_late_max_err_deg"] = float(np.abs(e).max())
    out["altitude_min_m"] = float(alt.min())
    fore = np.degrees(col["fin0"])
    aft_pitch = 0.5 * np.degrees(col["fin2"] + col["fin4"])
    out["saturation_fore_s"] = float((np.abs(fore) >= SAT_DEG)[before].sum() * dt)
    out["saturation_aft_s"] = float((np.abs(np.degrees(col["fin2"])) >= SAT_DEG)[before].sum() * dt)
    tail = t >= t[-1] - 200.0
    out["mean_fore_deg"] = float(fore[tail].mean())
    out["mean_aft_pitch_deg"] = float(aft_pitch[tail].mean())
    out["pitch_max_deg"] = float(np.abs(np.degrees(col["pitch"][settled])).max()) if settled.any() else 0.0
    out["depth_final_m"] = float(col["depth"][-1])
    out["vbs_mass_change_fore_kg"] = float(col["mass_fore"][-1] - col["mass_fore"][0])
    out["vbs_mass_change_aft_kg"] = float(col["mass_aft"][-1] - col["mass_aft"][0])
    v = ap_cfg["vbs"]
    lim, rho = v["mass_limit_kg"], v["water_density"]
    at_lim = np.zeros(len(t), dtype=bool)
    for i, name in enumerate(("fore", "aft")):
        m_rel = (col[f"water_{name}"] - v["reference_water_l"][i]) * 1e-3 * rho
        at = np.abs(m_rel) >= lim - VBS_LIMIT_BAND_KG
        out[f"vbs_at_limit_{name}_s"] = float((at & before).sum() * dt)
        at_lim |= at
    out["vbs_at_limit_s"] = float((at_lim & before).sum() * dt)

    e = plant_summary.get("energy_kJ", {})
    out["energy_total_kj"] = float(sum(e.values()))
    for k, val in e.items():
        out[f"energy_{k}_kj"] = float(val)
    out["energy_vbs_kj"] = float(sum(val for k, val in e.items() if k.startswith(("pump_", "valves_"))))
    out["rt_factor"] = plant_summary.get("rt_factor")
    out["rx_bad_frames"] = plant_summary.get("rx_bad", 0)
    if ap_status:
        tasks = ap_status.get("tasks", [])
        out["overruns"] = int(sum(tk["overruns"] for tk in tasks))
        out["slips"] = int(sum(tk["slips"] for tk in tasks))
        out["skips"] = int(sum(tk["skips"] for tk in tasks))
        out["late_ticks"] = int(ap_status.get("late_ticks", 0))   # lockstep: ticks whose own work overran
        out["plant_stalls"] = int(ap_status.get("plant_stalls", 0))  # lockstep: plant silences that ended
        out["stale_syncs"] = int(ap_status.get("stale_syncs", 0))    # lockstep: steps the plant sent again
        out["time_backward"] = int(ap_status.get("time_backward", 0))  # lockstep: PLANT_TIMEs back in time
        for tk in tasks:
            out[f"task_{tk['name']}_p99_us"] = tk["p99_us"]
        out["mode_changes"] = len(ap_status.get("mode_log", []))
        out["final_mode"] = ap_status.get("mode")
        out["final_mode_depth"] = 1.0 if ap_status.get("mode") == "depth" else 0.0
        # the decisions the autopilot took on its own (a stop and climb, a raised depth or altitude,
        # a slow-down or speed-up for terrain, a missed waypoint): counted apart from the failsafes
        dec = ap_status.get("decisions") or {}
        out["decisions"] = int(sum(dec.values()))
        for k, v in dec.items():
            out[f"decision_{k}"] = int(v)
        first = ap_status.get("decision_first")
        out["decision_first"] = first[1] if first else "none"
        _mission(out, scenario, reached, t, kind, target, col["depth"], alt, missed)
        out["failsafes"] = len(fs)
        out["failsafe_bits"] = int(ap_status.get("failsafe_bits") or 0)
        for ev in fs:
            out.setdefault(f"failsafe_{ev['name']}_t_s", ev["t_s"])
        if fs:
            out["failsafe_first"] = fs[0]["name"]
            out["failsafe_first_s"] = t_fs
            faults = [ev["t"] for ev in scenario["events"] if ev["type"] in FAULT_EVENTS]
            if faults:
                out["failsafe_delay_s"] = t_fs - min(faults)
            up = np.where((t >= t_fs) & (col["depth"] <= SURFACED_M))[0]
            out["surfaced_t_s"] = float(t[up[0]]) if len(up) else None
            out["surface_after_failsafe_s"] = float(t[up[0]] - t_fs) if len(up) else None
        else:
            out["failsafe_first"] = "none"
        link = ap_status.get("link") or {}
        out["refused"] = {"can_ids_at_autopilot": ap_status.get("refused_ids", {}),
                          "can_ids_at_plant": plant_summary.get("refused_ids", {}),
                          "mavlink": {k: link[k] for k in ("rejected_signature", "denied_sysid", "param_refused",
                                                           "missions_refused", "bad") if k in link}}
        out["refused_frames"] = int(sum(out["refused"]["can_ids_at_autopilot"].values())
                                    + sum(out["refused"]["can_ids_at_plant"].values()))
    bed = plant_summary.get("seabed") or {}
    if bed.get("clearance_min_m") is not None:
        # the hull's lowest point over the seabed, at every step; where the plant models the contact
        # force, the largest push of the bottom on the hull
        out["seabed_clearance_min_m"] = float(bed["clearance_min_m"])
        out["seabed_contact_s"] = float(bed["contact_s"])
        if bed.get("first_contact_s") is not None:
            out["seabed_first_contact_s"] = float(bed["first_contact_s"])
        if bed.get("contact_force"):
            out["seabed_force_max_kn"] = float(bed["force_max_n"]) * 1e-3
    if plant_summary.get("drop_weight_released_s") is not None:
        out["drop_weight_released_s"] = plant_summary["drop_weight_released_s"]
    if truth:
        _navigation(out, col, scenario, ended, ap_cfg)
    if "nav_recoveries" in st:
        out["nav_recoveries"] = float(st["nav_recoveries"])
    return out


def drift_bound(sens: dict, ap_cfg: dict, distance: float, duration: float) -> float:
    """The dead-reckoning error (m) that the configured sensor errors bound on bottom track, after
    ``distance`` m in ``duration`` s: the DVL's scale error along the track and the heading error
    (the AHRS bias, the magnetic variation the autopilot does not take out, the DVL's misalignment)
    across it, worst case all in one direction, ``(|s| + |theta| (1 + |s|)) d``; plus three sigma of
    the DVL's white noise integrated by the navigation task, ``3 sqrt(2) s_v sqrt(dt T)``. ``sens``
    is the run's sensors config."""
    ahrs, dvl = sens["ahrs"], sens["dvl"]
    heading = ahrs["heading_bias_deg"] - ahrs["magnetic_variation_deg"] + ap_cfg["navigation"]["magnetic_variation_deg"]
    theta = abs(math.radians(heading)) + abs(math.radians(dvl["misalignment_deg"]))
    sf = abs(dvl["scale_factor"])
    nav_hz = next((t["rate_hz"] for t in ap_cfg["tasks"] if t["name"] == "nav"), 50.0)
    noise = 3.0 * math.sqrt(2.0) * sens["channels"]["velocity"]["noise_std"] * math.sqrt(duration / nav_hz)
    return (sf + theta * (1.0 + sf)) * distance + noise


def _navigation(out: dict, col: dict, scenario: dict, ended: list[tuple[float, int]], ap_cfg: dict) -> None:
    """The autopilot's navigation error against the plant's truth (its AP_NAV estimate, recorded by
    the plant), the drift over the distance travelled and the bound the sensor errors set on it,
    the error's growth without bottom lock, the correction by the first GPS fix, and, in a mission,
    the true track's distance from the mission's lines (the start, then each waypoint in turn) until
    the last is acquired, and from each survey line beyond its run-in."""
    from plant_sim.plant import load_plant_config

    n, e, t = col["north"], col["east"], col["t"]
    if len(n) < 2:
        return
    sens = load_plant_config(overrides=scenario.get("plant") or None)["sensors"]
    step = np.hypot(np.diff(n), np.diff(e))
    dist = float(np.sum(step))
    est_n, est_e = col["nav_north"], col["nav_east"]
    ok = np.isfinite(est_n) & np.isfinite(est_e)
    if ok.any():
        err_all = np.full(len(n), np.nan)
        err_all[ok] = np.hypot(n[ok] - est_n[ok], e[ok] - est_e[ok])
        err = err_all[ok]
        out["nav_error_rms_m"] = float(np.sqrt(np.mean(err ** 2)))
        out["nav_error_max_m"] = float(np.max(err))
        out["nav_error_final_m"] = float(err[-1])
        out["nav_sigma_final_m"] = float(col["nav_sigma"][ok][-1])
        out["nav_distance_m"] = dist
        late = ok & (t >= 2.0 * t[-1] / 3.0)
        if late.any():
            out["nav_error_rms_late_m"] = float(np.sqrt(np.mean(err_all[late] ** 2)))
        if dist >= 100.0:
            out["nav_drift_pct"] = 100.0 * float(err[-1]) / dist
            bound = 100.0 * drift_bound(sens, ap_cfg, dist, float(t[-1])) / dist
            out["nav_drift_bound_pct"] = bound
            out["nav_drift_margin_pct"] = bound - out["nav_drift_pct"]
        # consistency: the error against the filter's own DRMS (sigma_h) after the first minute; a
        # consistent filter keeps it within 2 sigma_h (~98 % for a circular error)
        sig = col["nav_sigma"]
        sel = ok & (t >= 60.0) & (sig > 0.0)
        if sel.any():
            ratio = err_all[sel] / sig[sel]
            out["nav_error_over_sigma_max"] = float(np.max(ratio))
            out["nav_within_2sigma_pct"] = 100.0 * float(np.mean(ratio <= 2.0))
        _water_track(out, t, col["dvl_lock"], err_all)
        _first_fix(out, t, col["gps_fixes"], err_all, sens["gps"]["noise_m"])
    items = scenario.get("mission") or []
    if scenario["command"]["mode"] != "mission" or not items:
        return
    last = max((ts for ts, i in ended if i == len(items) - 1), default=None)
    if last is not None:
        keep = col["t"] <= last
        n, e = n[keep], e[keep]
    vx = np.array([n[0]] + [w["north"] for w in items])
    vy = np.array([e[0]] + [w["east"] for w in items])
    best = np.full(len(n), np.inf)
    for k in range(len(vx) - 1):
        ax, ay, bx, by = vx[k], vy[k], vx[k + 1], vy[k + 1]
        dx, dy = bx - ax, by - ay
        L2 = dx * dx + dy * dy
        u = np.clip(((n - ax) * dx + (e - ay) * dy) / L2, 0.0, 1.0) if L2 > 0 else np.zeros(len(n))
        d = np.hypot(n - (ax + u * dx), e - (ay + u * dy))
        best = np.minimum(best, d)
    out["cross_track_rms_m"] = float(np.sqrt(np.mean(best ** 2)))
    out["cross_track_max_m"] = float(np.max(best))
    _legs(out, col, items, ended)
    _lines(out, col, items, ended, float(scenario.get("line_run_in_m", 200.0)),
           float(scenario.get("line_min_length_m", 500.0)))


FIX_SETTLED_DRMS = 2.0    # the estimate is corrected once within this many of the GPS's DRMS


def _water_track(out: dict, t: np.ndarray, lock: np.ndarray, err: np.ndarray) -> None:
    """Time without bottom lock, and the error's growth over the longest stretch of it."""
    off = lock != 1
    if not off.any():
        return
    dt = float(t[1] - t[0])
    out["nav_water_track_s"] = float(off.sum() * dt)
    edges = np.flatnonzero(np.diff(np.concatenate(([0], off.astype(np.int8), [0]))))
    starts, ends = edges[::2], edges[1::2] - 1
    k = int(np.argmax(ends - starts))
    a, b = starts[k], ends[k]
    if np.isfinite(err[a]) and np.isfinite(err[b]):
        out["nav_error_water_track_growth_m"] = float(err[b] - err[a])


def _first_fix(out: dict, t: np.ndarray, fixes: np.ndarray, err: np.ndarray, gps_sigma: float) -> None:
    """The error when the first GPS fix was sent, and how long after it the estimate came within
    FIX_SETTLED_DRMS times the GPS's DRMS (2 x sqrt(2) x 2.5 m = 7.1 m with the shipped receiver;
    at least 1 m)."""
    first = np.flatnonzero(fixes > 0)
    if not len(first):
        return
    i = int(first[0])
    out["nav_error_at_fix_m"] = float(err[i - 1] if i > 0 and np.isfinite(err[i - 1]) else err[i])
    out["nav_fix_settle_s"] = math.inf
    within = np.flatnonzero(err[i:] <= max(1.0, FIX_SETTLED_DRMS * math.sqrt(2.0) * gps_sigma))
    if len(within):
        out["nav_fix_settle_s"] = float(t[i + int(within[0])] - t[i])


def _legs(out: dict, col: dict, items: list[dict], ended: list[tuple[float, int]]) -> None:
    """Per leg (the start or item k-1 to item k) while it was the active one: how far along it the
    true track went beyond its end (``leg_overrun_max_m``, the largest over the legs: a leg followed
    past its end; at most a tick's travel with along-track sequencing), and each item's closest
    approach while its leg or the next was active (``item_N_closest_m``: a fly-by turn cuts the
    corner by about R (1/cos(dchi/2) - 1))."""
    t, n, e = col["t"], col["north"], col["east"]
    acq = {i: ts for ts, i in sorted(ended, reverse=True)}     # the first end of each item
    t0 = float(t[0])
    pn, pe = float(n[0]), float(e[0])
    over = -math.inf
    for k, it in enumerate(items):
        t1 = acq.get(k, math.inf)
        sel = (t >= t0) & (t <= t1)
        bx, by = it["north"], it["east"]
        L = math.hypot(bx - pn, by - pe)
        if sel.any() and L > 1e-6:
            ux, uy = (bx - pn) / L, (by - pe) / L
            along = (n[sel] - pn) * ux + (e[sel] - pe) * uy
            over = max(over, float(np.max(along)) - L)
        t2 = acq.get(k + 1, t1) if t1 < math.inf else math.inf
        win = (t >= t0) & (t <= t2)
        if win.any():
            out[f"item_{k}_closest_m"] = float(np.min(np.hypot(n[win] - bx, e[win] - by)))
        if t1 == math.inf:
            break
        t0, pn, pe = t1, bx, by
    if over > -math.inf:
        out["leg_overrun_max_m"] = over


def _lines(out: dict, col: dict, items: list[dict], ended: list[tuple[float, int]], run_in: float,
           min_length: float) -> None:
    """Line keeping on the survey lines: the true track's cross-track distance from each leg
    between two waypoints (k-1 to k) of at least ``min_length`` m (a shorter one joins two lines:
    the vehicle turns on it) while it is the active one, beyond ``run_in`` m along it (the turn onto
    the line is not the line)."""
    t, n, e = col["t"], col["north"], col["east"]
    acq = {i: ts for ts, i in ended}
    parts = []
    for k in range(1, len(items)):
        if k - 1 not in acq:
            break
        t0, t1 = acq[k - 1], acq.get(k, math.inf)
        ax, ay, bx, by = items[k - 1]["north"], items[k - 1]["east"], items[k]["north"], items[k]["east"]
        L = math.hypot(bx - ax, by - ay)
        if L <= run_in or L < min_length:
            continue
        ux, uy = (bx - ax) / L, (by - ay) / L
        sel = (t >= t0) & (t < t1)
        along = (n[sel] - ax) * ux + (e[sel] - ay) * uy
        cross = -(n[sel] - ax) * uy + (e[sel] - ay) * ux
        parts.append(cross[(along >= run_in) & (along <= L)])
    d = np.concatenate(parts) if parts else np.zeros(0)
    if len(d):
        out["line_rms_m"] = float(np.sqrt(np.mean(d ** 2)))
        out["line_max_m"] = float(np.max(np.abs(d)))


def _mission(out: dict, scenario: dict, reached: list[tuple[float, int]], t: np.ndarray, kind: np.ndarray,
             target: np.ndarray, depth: np.ndarray, alt: np.ndarray,
             missed: list[tuple[float, int]] | None = None) -> None:
    """Per mission item: acquired (the autopilot's horizontal test) and when, the depth or altitude
    error then, the RMS error over its leg, and reached = acquired with that error within the
    scenario's ``mission_tolerance_m``. ``items_reached`` counts the reached ones; a missed item (its
    leg's end passed outside the close-enough radius: ``item_N_missed_s``) is not reached, and the
    items after it are judged on."""
    missed = missed or []
    out["items_acquired"] = len(reached)
    out["items_missed"] = len(missed)
    items = scenario.get("mission") or []
    if scenario["command"]["mode"] != "mission" or not items:
        out["items_reached"] = len(reached)     # a mission from the ground: no item values to judge by
        return
    tol = scenario.get("mission_tolerance_m", 2.0)
    out["items_total"] = len(items)
    n_ok = 0
    start = 0.0
    for i, it in enumerate(items):
        when = next((ts for ts, j in reached if j == i), None)
        value = alt if it["kind"] == "altitude" else depth
        ok = False
        if when is not None:
            k = min(int(np.searchsorted(t, when)), len(t) - 1)
            err = float(value[k] - it["value"])
            out[f"item_{i}_acquired_s"] = float(when)
            out[f"item_{i}_err_m"] = abs(err)
            ok = abs(err) <= tol
        else:
            when = next((ts for ts, j in missed if j == i), None)
            if when is not None:
                out[f"item_{i}_missed_s"] = float(when)
        leg = (t >= start) & (t <= (when if when is not None else t[-1]))
        if leg.any():
            out[f"item_{i}_leg_rms_m"] = float(np.sqrt(np.mean((value[leg] - it["value"]) ** 2)))
        out[f"item_{i}_reached"] = 1.0 if ok else 0.0
        n_ok += ok
        if when is None:
            break
        start = when
    out["items_reached"] = n_ok


def _compare(c: dict, v: object) -> tuple[bool, str]:
    k = c["kind"]
    if k == "equals":
        return v == c["value"], f"{c['metric']} == {c['value']}"
    if k == "in":
        return v in c["values"], f"{c['metric']} in {c['values']}"
    op = "<=" if k == "max" else ">="
    name = f"{c['metric']} {op} {c['limit']:g}"
    if not isinstance(v, (int, float)) or isinstance(v, bool) or not math.isfinite(v):
        return False, name
    return (v <= c["limit"] if k == "max" else v >= c["limit"]), name


# The timing checks read the autopilot's thread CPU time. On a virtual machine the time the host
# takes the virtual CPU away (steal) while a task runs counts as that task's: on this project's 2-core
# VMs, with 35-50 % steal, a scenario counted 73-174 overruns where 0-26 are usual. Above this share of
# steal over a run the timing checks are reported but not judged (the run's host_steal_pct says so).
STEAL_JUDGE_PCT = 5.0
_TIMING = re.compile(r"overruns$|task_[a-z_]+_p99_us$")


# The same checks on a machine whose thread CPU-time clock advances in steps coarser than this: a
# task of 50 us reads 0 or a whole step (a user-mode Linux guest's 10 ms jiffy: scripts/uml-run.sh),
# so its overruns and p99 times are the clock's, not the autopilot's.
CLOCK_JUDGE_US = 100.0


def cpu_clock_step_us(samples: int = 3, within_s: float = 0.5) -> float | None:
    """The smallest step (us) of this thread's CPU-time clock (what the autopilot times its tasks
    with in lockstep) over ``samples`` steps, spinning at most ``within_s`` of wall time; None where
    it did not advance. A usual Linux host: about 1 us (the loop's own time); a user-mode Linux
    guest: 10000 us."""
    import time

    steps: list[int] = []
    t = time.thread_time_ns()
    end = time.perf_counter() + within_s
    while len(steps) < samples and time.perf_counter() < end:
        u = time.thread_time_ns()
        if u != t:
            steps.append(u - t)
            t = u
    return min(steps) / 1e3 if steps else None


def cpu_times() -> tuple[int, int] | None:
    """(steal, total) clock ticks of all CPUs since boot (/proc/stat), None where there is none."""
    try:
        with open("/proc/stat", encoding="ascii") as f:
            fields = f.readline().split()
    except OSError:
        return None
    if not fields or fields[0] != "cpu" or len(fields) < 9:
        return None
    ticks = [int(x) for x in fields[1:]]
    return ticks[7], sum(ticks[:8])          # steal; user .. steal (guest time is inside user)


def steal_pct(before: tuple[int, int] | None, after: tuple[int, int] | None) -> float | None:
    """The share (%) of the CPUs' time the host stole between two cpu_times() readings."""
    if before is None or after is None or after[1] <= before[1]:
        return None
    return 100.0 * (after[0] - before[0]) / (after[1] - before[1])


def evaluate(checks: list[dict], mets: dict) -> list[dict]:
    """Each check judged on the metrics: {name, value, limit (or value/values), passed}. A metric
    the run does not have (a failsafe that never came, a mission item never reached) fails. With more
    than STEAL_JUDGE_PCT of steal over the run (host_steal_pct), or a CPU-time clock that steps by
    more than CLOCK_JUDGE_US (host_cpu_clock_step_us), a timing check is not judged: passed, with
    judged False and the reason in its name."""
    out = []
    steal = mets.get("host_steal_pct")
    step = mets.get("host_cpu_clock_step_us")
    for c in checks:
        v = mets.get(c["metric"])
        ok, name = _compare(c, v)
        if c["metric"] not in mets:
            name += " (this run has no such metric)"
            ok = False
        judged = True
        if isinstance(steal, (int, float)) and steal > STEAL_JUDGE_PCT and _TIMING.match(c["metric"]) and v is not None:
            judged, ok = False, True
            name += f" (not judged: the host stole {steal:.0f} % of the CPU time, which thread time counts)"
        elif isinstance(step, (int, float)) and step > CLOCK_JUDGE_US and _TIMING.match(c["metric"]) and v is not None:
            judged, ok = False, True
            name += f" (not judged: this machine's CPU-time clock advances in {step:.0f} us steps)"
        row = {"name": name, "value": v, "passed": bool(ok), "judged": judged}
        row["limit"] = c["limit"] if c["kind"] in ("max", "min") else (c["value"] if c["kind"] == "equals"
                                                                       else c["values"])
        out.append(row)
    return out


def settle_time(t: np.ndarray, y: np.ndarray, target: float, band: float, t0: float = 0.0) -> float:
    """First time after t0 from which y stays within +-band of target (inf if never)."""
    inside = np.abs(y - target) <= band
    mask = t >= t0
    idx = np.where(mask)[0]
    if len(idx) == 0:
        return math.inf
    ins = inside[idx]
    if not ins[-1]:
        return math.inf
    bad = np.where(~ins)[0]
    first = idx[bad[-1] + 1] if len(bad) else idx[0]
    return float(t[first])
