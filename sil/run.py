"""``python -m sil run SCENARIO.yaml [MORE.yaml ...] [--out DIR] [--bus SPEC]``.

Starts the software bus (unless ``--bus`` names one), the autopilot and the plant as separate
processes, runs each scenario in lockstep, and always tears them down (also on Ctrl-C or when a
child dies, which is reported with its exit status and last output). In DIR: ``summary.json``,
the time series (``NAME.csv``), the CAN log (``NAME.asc``), PNG plots and ``report.md``; several
scenarios are overlaid on the same axes (a with/without-VBS pair). Exit code 0 when every check
passes, 1 when one fails (or a child dies), 2 on bad input.
"""

from __future__ import annotations

import difflib
import json
import math
import os
import sys
import time
from pathlib import Path

import numpy as np

import configs
from plant_sim.record import COLUMNS
from sil.procs import ChildFailed, ProcessGroup, out_dir, sigterm_as_interrupt

DEG = 180.0 / math.pi
SAT_DEG = 19.9
SURFACED_M = 0.5          # the surface mode's done depth
FAULT_EVENTS = ("leak", "sensor_fault", "pump_failure", "air_leak", "inject", "altimeter_range")


def metrics(data: np.ndarray, scenario: dict, plant_summary: dict, ap_status: dict | None) -> dict:
    col = {c: data[:, i] for i, c in enumerate(COLUMNS)}
    t = col["t"]
    m = t >= min(60.0, 0.1 * t[-1])
    cmd = scenario["command"]
    out: dict = {"duration_s": float(t[-1])}
    alt = col["seabed"] - col["depth"]
    # the set point over time: the command, then each command event from its time on
    kind = np.full(len(t), cmd["mode"], dtype=object)
    target = np.full(len(t), cmd["altitude"] if cmd["mode"] == "altitude" else cmd["depth"])
    for e in sorted((e for e in scenario["events"] if e["type"] == "command"), key=lambda e: e["t"]):
        sel = t >= e["t"]
        kind[sel] = e["mode"]
        target[sel] = e["altitude"] if e["mode"] == "altitude" else e["depth"]
    for mode, value, name in (("altitude", alt, "altitude"), ("depth", col["depth"], "depth")):
        sel = m & (kind == mode)
        if sel.any():
            err = value[sel] - target[sel]
            out[f"{name}_rms_m"] = float(np.sqrt(np.mean(err ** 2)))
            out[f"{name}_max_err_m"] = float(np.abs(err).max())
    out["altitude_min_m"] = float(alt.min())
    fore = np.degrees(col["fin0"])
    aft_pitch = 0.5 * np.degrees(col["fin2"] + col["fin4"])
    dt = float(t[1] - t[0]) if len(t) > 1 else 0.0
    out["saturation_fore_s"] = float((np.abs(fore) >= SAT_DEG).sum() * dt)
    out["saturation_aft_s"] = float((np.abs(np.degrees(col["fin2"])) >= SAT_DEG).sum() * dt)
    tail = t >= t[-1] - 200.0
    out["mean_fore_deg"] = float(fore[tail].mean())
    out["mean_aft_pitch_deg"] = float(aft_pitch[tail].mean())
    out["pitch_max_deg"] = float(np.abs(np.degrees(col["pitch"][m])).max())
    out["depth_final_m"] = float(col["depth"][-1])
    out["vbs_mass_change_fore_kg"] = float(col["mass_fore"][-1] - col["mass_fore"][0])
    out["vbs_mass_change_aft_kg"] = float(col["mass_aft"][-1] - col["mass_aft"][0])
    e = plant_summary.get("energy_kJ", {})
    out["energy_total_kj"] = float(sum(e.values()))
    for k, v in e.items():
        out[f"energy_{k}_kj"] = float(v)
    out["energy_vbs_kj"] = float(sum(v for k, v in e.items() if k.startswith(("pump_", "valves_"))))
    out["rt_factor"] = plant_summary.get("rt_factor")
    out["rx_bad_frames"] = plant_summary.get("rx_bad", 0)
    if ap_status:
        tasks = ap_status.get("tasks", [])
        out["overruns"] = int(sum(tk["overruns"] for tk in tasks))
        out["slips"] = int(sum(tk["slips"] for tk in tasks))
        out["skips"] = int(sum(tk["skips"] for tk in tasks))
        out["late_ticks"] = int(ap_status.get("late_ticks", 0))   # lockstep: ticks whose own work overran
        out["plant_stalls"] = int(ap_status.get("plant_stalls", 0))  # lockstep: plant silences that ended
        for tk in tasks:
            out[f"task_{tk['name']}_p99_us"] = tk["p99_us"]
        out["mode_changes"] = len(ap_status.get("mode_log", []))
        out["final_mode"] = ap_status.get("mode")
        out["final_mode_depth"] = 1.0 if ap_status.get("mode") == "depth" else 0.0
        out["items_reached"] = len(ap_status.get("items_reached", []))
        fs = ap_status.get("failsafes") or []
        out["failsafes"] = len(fs)
        out["failsafe_bits"] = int(ap_status.get("failsafe_bits") or 0)
        for e in fs:
            out[f"failsafe_{e['name']}_t_s"] = e["t_s"]
        if fs:
            t_fs = fs[0]["t_s"]
            out["failsafe_t_s"] = t_fs
            out["failsafe_first"] = fs[0]["name"]
            faults = [e["t"] for e in scenario["events"] if e["type"] in FAULT_EVENTS]
            if faults:
                out["failsafe_delay_s"] = t_fs - min(faults)
            up = np.where((t >= t_fs) & (col["depth"] <= SURFACED_M))[0]
            out["surfaced_t_s"] = float(t[up[0]]) if len(up) else None
            out["surface_after_failsafe_s"] = float(t[up[0]] - t_fs) if len(up) else None
        link = ap_status.get("link") or {}
        out["refused"] = {"can_ids_at_autopilot": ap_status.get("refused_ids", {}),
                          "can_ids_at_plant": plant_summary.get("refused_ids", {}),
                          "mavlink": {k: link[k] for k in ("rejected_signature", "denied_sysid", "param_refused",
                                                           "missions_refused", "bad") if k in link}}
        out["refused_frames"] = int(sum(out["refused"]["can_ids_at_autopilot"].values())
                                    + sum(out["refused"]["can_ids_at_plant"].values()))
    bed = plant_summary.get("seabed") or {}
    if bed.get("clearance_min_m") is not None:
        # the hull's lowest point over the seabed; where the plant models the contact force, the
        # largest push of the bottom on the hull
        out["seabed_clearance_min_m"] = float(bed["clearance_min_m"])
        out["seabed_contact_s"] = float(bed["contact_s"])
        if bed.get("first_contact_s") is not None:
            out["seabed_first_contact_s"] = float(bed["first_contact_s"])
        if bed.get("contact_force"):
            out["seabed_force_max_kn"] = float(bed["force_max_n"]) * 1e-3
    if plant_summary.get("drop_weight_released_s") is not None:
        out["drop_weight_released_s"] = plant_summary["drop_weight_released_s"]
    return out


def evaluate(checks: list[dict], mets: dict) -> list[dict]:
    out = []
    for c in checks:
        v = mets.get(c["metric"])
        if v is None or (isinstance(v, float) and not math.isfinite(v)):
            ok = False
        else:
            ok = v <= c["limit"] if c["kind"] == "max" else v >= c["limit"]
        name = f"{c['metric']} {'<=' if c['kind'] == 'max' else '>='} {c['limit']:g}"
        if c["metric"] not in mets:
            close = difflib.get_close_matches(c["metric"], list(mets), n=1)
            name += f" (no such metric in this run{'; did you mean ' + close[0] + '?' if close else ''})"
        out.append({"name": name, "value": v, "limit": c["limit"], "passed": bool(ok)})
    return out


def check_scenario(path: str) -> dict:
    """Validate a scenario fully before any process starts: its own schema, the plant and autopilot
    overrides against theirs, and the names its events refer to."""
    from autopilot.core import load_config as load_ap
    from plant_sim.plant import load_plant_config

    sc = configs.load("scenario", path)
    if sc["kind"] == "tank_bench":
        if sc["bench"].get("test") not in ("cycle", "mass_step"):
            raise configs.ConfigError(path, "bench.test", "must be cycle or mass_step")
        return sc
    plant = load_plant_config(overrides=sc["plant"], overrides_source=path)
    load_ap(None, sc["autopilot"] or None, path)
    names = [p["name"] for p in plant["vehicle"]["payload"]]
    for i, e in enumerate(sc["events"]):
        if e["type"] == "payload_rate" and e["name"] not in names:
            raise configs.ConfigError(path, f"events[{i}].name",
                                      f"no payload {e['name']!r}; the vehicle carries {names}")
    if sc["command"]["mode"] == "mission" and not sc["mission"]:
        raise configs.ConfigError(path, "mission", "mode mission needs at least one waypoint")
    return sc


def run_one(scenario_path: str, out: Path, bus: str | None, group: ProcessGroup, progress: bool,
            realtime: bool = False, gcs: str | None = None, pace_x: float | None = None,
            params: str | None = None, hil_target: str | None = None, ap_extra: list[str] | None = None) -> dict:
    sc = configs.load("scenario", scenario_path)
    name = sc["name"]
    if sc["kind"] == "tank_bench":
        # the autopilot's tank controller against the plant's tank at a fixed sea pressure, in this
        # process (no hull, no bus): how the thesis ran Figs 5.10 and 5.18
        from sil.vbsbench import run_bench

        t0 = time.monotonic()
        mets = run_bench(sc)
        (out / f"{name}.metrics.json").write_text(json.dumps(mets, indent=1, default=str), encoding="utf-8")
        checks = evaluate(sc["checks"], mets)
        return {"name": name, "scenario": scenario_path, "description": sc["description"],
                "wall_s": time.monotonic() - t0, "passed": all(c["passed"] for c in checks), "metrics": mets,
                "checks": checks, "data": None, "command": sc["command"], "kind": "tank_bench"}
    csv = out / f"{name}.csv"
    log = out / f"{name}.asc"
    status = out / f"{name}.autopilot.json"
    prog = out / f".{name}.progress"
    rt = ["--realtime"] if realtime else []
    ap_rt = ["--duration", str(sc["duration_s"] + 2.0)] if realtime else []
    ap_gcs = ["--gcs", gcs or "none"]
    if gcs and params:
        ap_gcs += ["--params", params]
    pace = ["--pace", str(pace_x)] if pace_x and not realtime else []
    ap_bus = bus
    bridge = None
    if hil_target is not None:
        # hardware in the loop: the plant on the simulation bus, the autopilot on the target's,
        # the bridge between them (and between the autopilot's link and the ground station)
        ap_bus = hil_target
        br_argv = [sys.executable, "-m", "hil_bridge", "--sim", bus, "--target", hil_target, "--stats-json",
                   str(out / f"{name}.bridge.json")]
        if gcs:
            import socket

            with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as sk:
                sk.bind(("127.0.0.1", 0))
                vport = sk.getsockname()[1]
            br_argv += ["--mavlink-vehicle", f"udpin:127.0.0.1:{vport}", "--mavlink", gcs]
            ap_gcs = ["--gcs", f"udpout:127.0.0.1:{vport}"] + ap_gcs[2:]
        bridge = group.start(f"{name}.bridge", br_argv)
        deadline = time.monotonic() + 20.0
        while "bridge: running" not in bridge.stdout_text():
            if bridge.poll() is not None or time.monotonic() > deadline:
                raise ChildFailed(f"{name}: the bridge did not start:\n{bridge.tail()}")
            time.sleep(0.05)
    ap = group.start(f"{name}.autopilot", [sys.executable, "-m", "autopilot", "run", "--bus", ap_bus, "--scenario",
                                            scenario_path, "--status-json", str(status), *rt, *ap_rt, *ap_gcs,
                                            *(ap_extra or [])])
    plant = group.start(f"{name}.plant", [sys.executable, "-m", "plant_sim", "node", "--bus", bus, "--scenario",
                                          scenario_path, "--record", str(csv), "--log", str(log), "--progress",
                                          str(prog), *rt, *pace])
    t0 = time.monotonic()
    while plant.poll() is None:
        if ap.poll() not in (None, 0):
            raise ChildFailed(f"{name}: the autopilot exited with status {ap.poll()}; its last output:\n{ap.tail()}",
                              ap.poll())
        if progress and prog.exists():
            try:
                now, total = (float(x) for x in prog.read_text().split())
                bar = int(40 * now / total)
                print(f"\r{name}: [{'#' * bar}{'.' * (40 - bar)}] {now:7.1f}/{total:.0f} s", end="", flush=True)
            except ValueError:
                pass
        time.sleep(0.2)
    if progress:
        print()
    if plant.poll() != 0:
        # what did the autopilot make of it? it notices within its plant timeout and exits after
        # its lockstep timeout, writing its status
        said = ""
        try:
            ap.wait(15.0)
            st = json.loads(status.read_text()) if status.exists() else {}
            fs = st.get("failsafes") or []
            if fs:
                said = (f"; the autopilot took failsafe {fs[0]['name']} ({fs[0]['reason']})"
                        + (f" {st['plant_lost_wall_s']:.2f} s after the last frame" if st.get("plant_lost_wall_s")
                           else "") + f" and exited with status {ap.poll()}")
        except Exception:   # noqa: BLE001 - the report must not hide the plant's failure
            pass
        raise ChildFailed(f"{name}: the plant exited with status {plant.poll()}{said}; its last output:\n"
                          f"{plant.tail()}", plant.poll())
    try:
        ap.wait(15.0)
    except Exception:   # noqa: BLE001 - reaped by the group below either way
        pass
    psum = plant.stdout_json() or {}
    st = json.loads(status.read_text()) if status.exists() else None
    data = np.loadtxt(csv, delimiter=",", skiprows=1)
    mets = metrics(data, sc, psum, st)
    if st and st.get("lateness", {}).get("ticks"):
        mets["tick_lateness_p99_us"] = st["lateness"]["p99_us"]
        mets["tick_lateness_max_us"] = st["lateness"]["max_us"]
    if bridge is not None:
        import signal

        bridge.proc.send_signal(signal.SIGTERM)
        try:
            bridge.wait(20.0)
        except Exception:   # noqa: BLE001 - reaped by the group either way
            pass
        bj = out / f"{name}.bridge.json"
        if bj.exists():
            b = json.loads(bj.read_text())["can"]
            for k, d in b.items():
                mets[f"bridge_{k}_frames"] = d["frames"]
                mets[f"bridge_{k}_dropped"] = d["dropped"]
                mets[f"bridge_{k}_latency_p99_us"] = d["latency_us"]["p99"]
    (out / f"{name}.metrics.json").write_text(json.dumps(mets, indent=1, default=str), encoding="utf-8")
    checks = evaluate(sc["checks"], mets)
    if prog.exists():
        prog.unlink()
    return {"name": name, "scenario": scenario_path, "description": sc["description"], "wall_s": time.monotonic() - t0,
            "passed": all(c["passed"] for c in checks), "metrics": mets, "checks": checks, "data": data,
            "command": sc["command"]}


def plots(results: list[dict], out: Path) -> list[str]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    files = []

    def col(r: dict, c: str) -> np.ndarray:
        return r["data"][:, COLUMNS.index(c)]

    fig, ax = plt.subplots(4, 1, figsize=(9, 11), sharex=True)
    for r in results:
        t = col(r, "t")
        line, = ax[0].plot(t, col(r, "depth"), label=f"{r['name']} depth")
        # each run has its own seabed under it: the runs need not cover the same distance
        ax[0].plot(t, col(r, "seabed"), color=line.get_color(), lw=0.8, alpha=0.6, label=f"{r['name']} seabed")
        if r["command"]["mode"] == "altitude":
            ax[0].plot(t, col(r, "seabed") - r["command"]["altitude"], ":", color=line.get_color(), lw=0.8,
                       label=f"{r['name']} set point")
        ax[1].plot(t, col(r, "pitch") * DEG, label=r["name"])
        ax[2].plot(t, col(r, "fin0") * DEG, label=f"{r['name']} fore")
        ax[2].plot(t, 0.5 * (col(r, "fin2") + col(r, "fin4")) * DEG, "--", label=f"{r['name']} aft (pitch share)")
        ax[3].plot(t, col(r, "mass_fore"), label=f"{r['name']} fore")
        ax[3].plot(t, col(r, "mass_aft"), "--", label=f"{r['name']} aft")
    r0 = results[0]
    if r0["command"]["mode"] == "depth":
        ax[0].axhline(r0["command"]["depth"], color="k", ls=":", label="set point")
    ax[0].invert_yaxis()
    ax[0].set_ylabel("depth (m)")
    ax[1].set_ylabel("pitch (deg)")
    for lim in (20, -20):
        ax[2].axhline(lim, color="r", lw=0.8)
    ax[2].set_ylabel("plane angle (deg)")
    ax[3].set_ylabel("VBS mass (kg)")
    ax[3].set_xlabel("time (s)")
    for a in ax:
        a.grid(True, alpha=0.3)
        a.legend(fontsize=7, loc="best")
    fig.tight_layout()
    fig.savefig(out / "trajectory.png", dpi=90)
    plt.close(fig)
    files.append("trajectory.png")

    fig, ax = plt.subplots(2, 1, figsize=(9, 7))
    for r in results:
        t = col(r, "t")
        ax[0].plot(t, col(r, "energy") / 1e3, label=r["name"])
        ax[1].plot(t, col(r, "p_air_fore") / 1e6, label=f"{r['name']} P_a fore")
        ax[1].plot(t, col(r, "p_charge_fore") / 1e6, ":", label=f"{r['name']} P_c fore")
    ax[0].set_ylabel("energy (kJ)")
    ax[1].set_ylabel("pressure (MPa)")
    ax[1].set_xlabel("time (s)")
    for a in ax:
        a.grid(True, alpha=0.3)
        a.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out / "energy_pressure.png", dpi=90)
    plt.close(fig)
    files.append("energy_pressure.png")

    fig, ax = plt.subplots(figsize=(9, 4))
    names = sorted({k for r in results for k in r["metrics"] if k.startswith("energy_") and k.endswith("_kj")
                    and k not in ("energy_total_kj", "energy_vbs_kj")})
    w = 0.8 / max(1, len(results))
    for i, r in enumerate(results):
        ax.bar(np.arange(len(names)) + i * w, [r["metrics"].get(n, 0.0) for n in names], w, label=r["name"])
    ax.set_xticks(np.arange(len(names)) + 0.4 - w / 2)
    ax.set_xticklabels([n[7:-3] for n in names], rotation=30, fontsize=8)
    ax.set_ylabel("energy (kJ)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "energy_by_consumer.png", dpi=90)
    plt.close(fig)
    files.append("energy_by_consumer.png")
    return files


def contact_warning(metrics: dict) -> str | None:
    """A line saying the hull touched the seabed, or None. With the plant's contact force the bottom
    stopped it (how hard is said); without it (``seabed.contact.enabled: false``) the hull flew on
    through the bottom and the run's figures past then are not physical."""
    if not metrics.get("seabed_contact_s"):
        return None
    when = (f"for {metrics['seabed_contact_s']:.1f} s from {metrics.get('seabed_first_contact_s', float('nan')):.1f} s "
            f"(down to {-metrics['seabed_clearance_min_m']:.2f} m into it")
    if "seabed_force_max_kn" in metrics:
        return (f"the hull was on the seabed {when}, the bottom pushing back with up to "
                f"{metrics['seabed_force_max_kn']:.1f} kN)")
    return f"the hull was in the seabed {when}; no contact force was modelled, so it flew on through it)"


def report(results: list[dict], out: Path, figs: list[str]) -> None:
    lines = ["# SIL report", ""]
    for r in results:
        how = ("the autopilot's tank controller against the plant's tank at a fixed sea pressure"
               if r.get("kind") == "tank_bench" else
               "plant and autopilot as separate processes over the bus, in lockstep")
        lines += [f"## {r['name']}: {'PASSED' if r['passed'] else 'FAILED'}", "", r["description"], "",
                  f"Scenario `{r['scenario']}`; {r['metrics']['duration_s']:.0f} s simulated in {r['wall_s']:.1f} s "
                  f"wall, {how}.", ""]
        touched = contact_warning(r["metrics"])
        if touched:
            lines += [f"**Seabed contact:** {touched}.", ""]
        lines += ["| check | value | limit | passed |", "|---|---|---|---|"]
        for c in r["checks"]:
            v = c["value"]
            lines.append(f"| {c['name']} | {v:.4g} | {c['limit']:g} | {'yes' if c['passed'] else 'NO'} |"
                         if isinstance(v, (int, float)) else f"| {c['name']} | {v} | {c['limit']:g} | NO |")
        lines += ["", "| metric | value |", "|---|---|"]
        for k, v in r["metrics"].items():
            lines.append(f"| {k} | {v:.4g} |" if isinstance(v, float) else f"| {k} | {v} |")
        lines.append("")
    lines += ["## Plots", ""] + [f"![{f}]({f})" for f in figs]
    (out / "report.md").write_text("\n".join(lines) + "\n", encoding="utf-8")


def main(argv: list[str] | None = None) -> int:
    sigterm_as_interrupt()
    import argparse

    ap = argparse.ArgumentParser(prog="python -m sil run", description="run SIL scenarios over the bus")
    ap.add_argument("scenarios", nargs="+", help="scenario YAML files (configs/scenarios/)")
    ap.add_argument("--out", default="out/sil", help="output folder (default out/sil)")
    ap.add_argument("--bus", default=None, help="bus spec; default: start a software bus on free ports")
    ap.add_argument("--realtime", action="store_true", help="pace plant and autopilot on the wall clock")
    ap.add_argument("--gcs", default=None, help="stream to a ground station: a MAVLink endpoint such as "
                                                "udpout:127.0.0.1:14550 (default: no ground link)")
    ap.add_argument("--pace", type=float, default=None, help="lockstep at most this many times real time")
    ap.add_argument("--params", default=None, help="with --gcs: the autopilot's parameter file")
    ap.add_argument("--hil", nargs="?", const="", default=None, metavar="TARGET_BUS",
                    help="hardware in the loop, in real time: the autopilot on TARGET_BUS (default: a second "
                         "software bus) joined to the plant's bus by python -m hil_bridge")
    ap.add_argument("--sched-fifo", type=int, default=None, metavar="PRIO", help="autopilot under SCHED_FIFO")
    ap.add_argument("--cpus", default=None, help="pin the autopilot to these CPUs")
    ap.add_argument("--gc-freeze", action="store_true", help="freeze the autopilot's garbage collector")
    ap.add_argument("--wakeup-latency", type=int, default=None, metavar="US",
                    help="the autopilot holds the CPUs' wake-up latency at most US (/dev/cpu_dma_latency)")
    args = ap.parse_args(argv)
    ap_extra = (["--sched-fifo", str(args.sched_fifo)] if args.sched_fifo is not None else []) + \
        (["--cpus", args.cpus] if args.cpus else []) + (["--gc-freeze"] if args.gc_freeze else []) + \
        (["--wakeup-latency", str(args.wakeup_latency)] if args.wakeup_latency is not None else [])
    if args.hil is not None:
        args.realtime = True
    if args.pace is not None and not args.pace > 0:
        print("sil run: --pace must be > 0", file=sys.stderr)
        return 2
    for s in args.scenarios:
        try:
            check_scenario(s)
        except configs.ConfigError as exc:
            print(f"configuration error: {exc}", file=sys.stderr)
            return 2
    out = out_dir(args.out, "sil run")
    if out is None:
        return 2
    results = []
    tty = sys.stdout.isatty()
    group = ProcessGroup(out / "logs")
    try:
        bus = args.bus
        if bus is None:
            _, ports = group.start_bus()
            bus = f"auvbus:{ports['unix']}"
        target = None
        if args.hil is not None:
            target = args.hil
            if not target:
                _, tports = group.start_bus(name="target_bus")
                target = f"auvbus:{tports['unix']}"
        for s in args.scenarios:
            results.append(run_one(s, out, bus, group, tty, args.realtime, args.gcs, args.pace, args.params,
                                   target, ap_extra))
    except ChildFailed as exc:
        print(f"sil run: {exc}", file=sys.stderr)
        return 2 if exc.status == 2 else 1          # 2: a child refused its configuration
    except KeyboardInterrupt:
        print("sil run: interrupted; children stopped", file=sys.stderr)
        return 1
    finally:
        group.close()
    vehicle = [r for r in results if r.get("data") is not None]
    figs = plots(vehicle, out) if vehicle else []
    report(results, out, figs)
    summary = {"passed": all(r["passed"] for r in results),
               "runs": [{k: v for k, v in r.items() if k != "data"} for r in results]}
    if len(results) == 1:
        summary.update({"metrics": results[0]["metrics"], "checks": results[0]["checks"]})
    else:
        summary["metrics"] = {f"{r['name']}.{k}": v for r in results for k, v in r["metrics"].items()}
        summary["checks"] = [dict(c, name=f"{r['name']}: {c['name']}") for r in results for c in r["checks"]]
    (out / "summary.json").write_text(json.dumps(summary, indent=1, default=str), encoding="utf-8")
    for r in results:
        flag = "passed" if r["passed"] else "FAILED"
        touched = contact_warning(r["metrics"])
        print(f"{r['name']}: {flag} ({sum(c['passed'] for c in r['checks'])}/{len(r['checks'])} checks)"
              + (f"; seabed contact: {touched}" if touched else ""))
    print(f"report: {os.path.abspath(out / 'report.md')}")
    return 0 if summary["passed"] else 1
