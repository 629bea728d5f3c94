"""The SIL's report drawn from an autopilot's flight log: ``python -m sil report LOG.bin [--out DIR]``.

A flight on a real vehicle has no plant and no scenario, only the autopilot's log
(``autopilot/flightlog.py``). This turns the log into the rows a SIL run records (the plant's
columns, ``plant_sim/record.py``), at the attitude task's rate, from what the autopilot measured and
decided: depth, altitude, pitch, heading and speed with their set points (CTUN), the plane and
thrust commands (ACT) or the planes' measured angles (PLANE_FB frames), attitude, rates and
velocity (NAV_* frames), the tanks (VBS), the energy (POWER_STATE), the estimate (NAV); modes
(MODE), failsafes and notes (MSG) and the task timing (PM). The same metrics (``sil.metrics``) and
the same figures and report (``sil.report``) follow, with the set points the log says instead of
a scenario's. What needs the simulation's truth is not there: the seabed under the vehicle is its
depth plus the altimeter's range, and there is no navigation error (the true position is
unknown); the metrics that need it are left out rather than guessed.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

from configs import command_name
from plant_sim.record import COLUMNS

DEG = np.pi / 180.0
# CANR frames whose signals fill a column: frame -> ((signal, column), ...)
FRAMES = {"NAV_ATTITUDE": (("roll", "roll"), ("yaw", "yaw")),
          "NAV_RATES": (("p", "p"), ("q", "q"), ("r", "r")),
          "NAV_VELOCITY": (("v", "v"), ("w", "w")),
          "POWER_STATE": (("energy_used", "energy"),),
          "PLANE_FB_1": (("fin0", "fin0"), ("fin1", "fin1"), ("fin2", "fin2"), ("fin3", "fin3")),
          "PLANE_FB_2": (("fin4", "fin4"), ("fin5", "fin5"))}


def load(path: str | Path) -> dict:
    """The log as a SIL run's result (``data`` in COLUMNS, the set points, status, metrics)."""
    from autopilot.dflog import read
    from autopilot.modes import ALTITUDE_HOLD, MISSION
    from configs.wire import Contract

    recs = read(path)
    by: dict[str, list[tuple]] = {}
    for name, v in recs:
        by.setdefault(name, []).append(v)
    ctun = np.array(by.get("CTUN", []), dtype=float)
    if len(ctun) < 2:
        raise ValueError(f"{path}: no CTUN records: not a flight log of this autopilot, or under a second long")
    t = ctun[:, 0] * 1e-6
    n = len(t)
    data = np.full((n, len(COLUMNS)), np.nan)
    col = {c: i for i, c in enumerate(COLUMNS)}
    data[:, col["t"]] = t
    # CTUN: TimeUS,DSet,D,ASet,Alt,PSet,P,HSet,H,SSet,S
    data[:, col["depth"]] = ctun[:, 2]
    data[:, col["altitude"]] = ctun[:, 4]
    data[:, col["seabed"]] = ctun[:, 2] + ctun[:, 4]
    data[:, col["pitch"]] = ctun[:, 6] * DEG
    data[:, col["yaw"]] = ctun[:, 8] * DEG
    data[:, col["u"]] = ctun[:, 10]

    def hold(ts: np.ndarray, vals: np.ndarray) -> np.ndarray:
        """Sample-and-hold onto the CTUN times (NaN before the first sample)."""
        k = np.searchsorted(ts, t, side="right") - 1
        out = np.where(k >= 0, vals[np.clip(k, 0, len(vals) - 1)], np.nan)
        return out

    act = np.array(by.get("ACT", []), dtype=float)
    if len(act):
        at = act[:, 0] * 1e-6
        for i in range(6):
            data[:, col[f"fin{i}"]] = hold(at, act[:, 1 + i] * DEG)
        data[:, col["thrust"]] = hold(at, act[:, 7])
    vbs = np.array(by.get("VBS", []), dtype=float)
    if len(vbs):
        vt = vbs[:, 0] * 1e-6
        for k, c in ((1, "mass_fore"), (2, "mass_aft"), (5, "water_fore"), (6, "water_aft"), (7, "p_air_fore"),
                     (8, "p_air_aft"), (9, "p_charge_fore"), (10, "p_charge_aft")):
            data[:, col[c]] = hold(vt, vbs[:, k])
    nav = np.array(by.get("NAV", []), dtype=float)
    if len(nav):
        nt = nav[:, 0] * 1e-6
        for k, c in ((1, "nav_north"), (2, "nav_east"), (3, "nav_sigma")):
            data[:, col[c]] = hold(nt, nav[:, k])
    # the frames the autopilot received: decoded as it decoded them (the measured planes replace the
    # commands where the log has them, as the plant records the planes' angles)
    c = Contract()
    series: dict[str, list[tuple[float, list[float]]]] = {}
    want = {c[f].frame_id: f for f in FRAMES}
    for v in by.get("CANR", []):
        fname = want.get(v[1])
        if fname is None:
            continue
        vals = c[fname].new_values()
        if not c[fname].decode_logged(v[3], v[2], vals):
            continue
        series.setdefault(fname, []).append((v[0] * 1e-6, list(vals)))
    for fname, rows in series.items():
        ts = np.array([r[0] for r in rows])
        vals = np.array([r[1] for r in rows])
        cod = c[fname]
        for sig, column in FRAMES[fname]:
            data[:, col[column]] = hold(ts, vals[:, cod.index[sig]])
    # the modes: from MODE records; the set points from CTUN in that mode
    modes = by.get("MODE", [])
    mt = np.array([m[0] * 1e-6 for m in modes]) if modes else np.zeros(0)
    mn = np.array([m[2] for m in modes], dtype=float) if modes else np.zeros(0)
    mode = hold(mt, mn) if len(mt) else np.zeros(n)
    data[:, col["mode"]] = mode
    # a mission's legs are depth or altitude by their items, which CTUN does not say: not scored
    kind = np.where(mode == ALTITUDE_HOLD, "altitude", np.where(mode == MISSION, "mission", "depth")).astype(object)
    target = np.where(mode == ALTITUDE_HOLD, ctun[:, 3], ctun[:, 1])
    speed = ctun[:, 9]
    status = _status(by)
    return {"data": data, "set_points": (kind, target, speed), "status": status,
            "version": by["VER"][0][1].decode(errors="replace") if by.get("VER") else "unknown"}


def _status(by: dict[str, list[tuple]]) -> dict:
    """The parts of the autopilot's status JSON the metrics read, from the log: the last PM record
    of each task (runs, average, largest time, overruns), the mode log, the failsafes."""
    last: dict[str, tuple] = {}
    for v in by.get("PM", []):
        last[v[1].decode()] = v
    # PM has each task's largest time, not its 99th percentile: task_*_p99_us are left out
    tasks = [{"name": k, "runs": v[2], "avg_us": v[3], "max_us": v[4], "p99_us": None, "overruns": v[5],
              "slips": 0, "skips": 0} for k, v in last.items()]
    from autopilot.modes import NAMES

    mode_log = [(v[0], "", NAMES.get(v[2], str(v[2])), "") for v in by.get("MODE", [])]
    failsafes = []
    for v in by.get("MSG", []):
        text = v[1].decode(errors="replace")
        if text.startswith("FAILSAFE "):
            name = text[len("FAILSAFE "):].split(":")[0]
            failsafes.append({"name": name, "t_s": v[0] * 1e-6, "reason": text})
    return {"tasks": tasks, "mode_log": mode_log, "mode": mode_log[-1][2] if mode_log else "idle",
            "failsafes": failsafes, "items_reached": [], "notes": [(v[0], v[1].decode(errors="replace"))
                                                                   for v in by.get("MSG", [])]}


def report_from_log(path: str | Path, out: str | Path) -> dict:
    """metrics, figures and report.md of one flight log, into ``out``."""
    from sil.metrics import metrics
    from sil.report import plots, report

    path, out = Path(path), Path(out)
    out.mkdir(parents=True, exist_ok=True)
    r = load(path)
    data = r["data"]
    energy = data[:, COLUMNS.index("energy")]
    e_total = float(np.nanmax(energy) - np.nanmin(energy)) * 1e-3 if np.isfinite(energy).any() else None
    scenario = {"command": {"mode": "depth", "depth": 0.0, "altitude": 0.0, "speed": 0.0}, "events": [],
                "autopilot": None, "plant": None, "mission": []}
    mets = metrics(data, scenario,
                   {"energy_kJ": {"total": e_total} if e_total is not None else {}}, r["status"],
                   sp=r["set_points"], truth=False)
    mets = {k: v for k, v in mets.items() if v is not None and not (isinstance(v, float) and not np.isfinite(v))}
    for k in ("energy_vbs_kj", "failsafe_bits"):   # no per-consumer energy in a log, no failsafe bits kept
        mets.pop(k, None)
    for tk in r["status"]["tasks"]:
        mets[f"task_{tk['name']}_max_us"] = tk["max_us"]
    name = path.stem
    result = {"name": name, "scenario": str(path), "description": f"flight log {path.name} ({r['version']})",
              "wall_s": 0.0, "passed": True, "metrics": mets, "checks": [], "data": data, "kind": "flight_log",
              "scenario_dict": scenario, "set_points": r["set_points"], "reached": []}
    figs = plots([result], out)
    report([result], out, figs)
    (out / f"{name}.metrics.json").write_text(json.dumps(mets, indent=1, default=str), encoding="utf-8")
    return mets


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog=command_name("python -m sil report"),
                                description="the SIL's metrics, figures and report from an autopilot's flight log")
    p.add_argument("log", help="a flight log (.bin) written by autopilot run --log / --log-dir")
    p.add_argument("--out", default=None, help="output folder (default: beside the log, LOGNAME.report/)")
    args = p.parse_args(argv)
    path = Path(args.log)
    if not path.is_file():
        print(f"configuration error: command line: log: {path}: no such file", file=sys.stderr)
        return 2
    out = Path(args.out) if args.out else path.with_suffix(".report")
    try:
        mets = report_from_log(path, out)
    except ValueError as exc:
        print(f"sil report: {exc}", file=sys.stderr)
        return 2
    print(f"{path}: {mets['duration_s']:.0f} s; report {out / 'report.md'}")
    return 0
