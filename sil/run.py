"""``python -m sil run SCENARIO.yaml [MORE.yaml ...] [--out DIR] [--bus SPEC]``.

Starts the software bus (unless ``--bus`` names one), the autopilot and the plant as separate
processes, runs each scenario in lockstep, and always tears them down (also on Ctrl-C or when a
child dies, which is reported with its exit status and last output). In DIR: ``summary.json``,
the time series (``NAME.csv``), the flight log (``NAME.autopilot.bin``, every CAN frame the
autopilot sent and received in it), the plant's CAN log with ``--can-log`` (``NAME.asc``), PNG
plots and ``report.md``; several
scenarios are overlaid on the same axes (a with/without-VBS pair). Exit code 0 when every check
passes, 1 when one fails (or a child dies), 2 on bad input.
"""

from __future__ import annotations

import json
import math
import os
import signal
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path

import configs
from configs import command_name
from plant_sim.record import load as load_record
from sil.metrics import check_names, cpu_clock_step_us, cpu_times, evaluate, metrics, steal_pct
from sil.procs import BROKER, Child, ChildFailed, ProcessGroup, bus_reachable, out_dir, sigterm_as_interrupt
from sil.report import contact_warning, cut_short_text, plots, report, thesis_rows

DEG = 180.0 / math.pi
PROGRESS_EVERY_S = 5.0    # not on a terminal: a progress line this often (the bar on a terminal)


def check_scenario(path: str) -> dict:
    """Validate a scenario fully before any process starts: its own schema, the plant and autopilot
    overrides against theirs, and the names its events refer to."""
    from autopilot.core import load_config as load_ap
    from plant_sim.plant import load_plant_config

    sc = configs.load("scenario", path)
    check_names(sc, path)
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


def run_one(scenario_path: str, out: Path, bus: str | None, group: ProcessGroup, progress: str | None,
            realtime: bool = False, gcs: str | None = None, pace_x: float | None = None,
            params: str | None = None, hil_target: str | None = None, ap_extra: list[str] | None = None,
            record: str = ".csv", can_log: bool = False, spin_us: int | None = None) -> dict:
    """Fly one scenario; its files go to ``out``. ``record``: the trajectory's format, ``.csv`` (for
    people and spreadsheets) or ``.npz`` (exact and far cheaper: sil regress). ``can_log``: the
    plant's CAN log (``NAME.asc``); without it the bus' traffic is still in the flight log, whose
    CANR and CANT records are every frame the autopilot received and sent. ``spin_us``: both nodes'
    ``--spin-us`` (their default where None)."""
    sc = configs.load("scenario", scenario_path)
    check_names(sc, scenario_path)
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
    csv = out / f"{name}{record}"
    log = out / f"{name}.asc"
    status = out / f"{name}.autopilot.json"
    prog = out / f".{name}.progress"
    rt = ["--realtime"] if realtime else []
    ap_rt = ["--duration", str(sc["duration_s"] + 2.0)] if realtime else []
    ap_gcs = ["--gcs", gcs or "none"]
    if gcs and params:
        ap_gcs += ["--params", params]
    pace = ["--pace", str(pace_x)] if pace_x and not realtime else []
    spin = ["--spin-us", str(spin_us)] if spin_us is not None and not realtime else []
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
    # --end-with-plant: the harness agrees that the plant's "stopped" ends the run (on a vehicle it
    # is a lost plant)
    cpu0 = cpu_times()            # the host's steal over the run (sil/metrics.STEAL_JUDGE_PCT)
    ap = group.start(f"{name}.autopilot", [sys.executable, "-m", "sil.apnode", "--bus", ap_bus,
                                            "--end-with-plant", "--scenario", scenario_path, "--status-json",
                                            str(status), "--log", str(out / f"{name}.autopilot.bin"), *rt, *ap_rt,
                                            *ap_gcs, *spin, *(ap_extra or [])])
    plant = group.start(f"{name}.plant", [sys.executable, "-m", "plant_sim", "node", "--bus", bus, "--scenario",
                                          scenario_path, "--record", str(csv), "--progress", str(prog),
                                          *(["--log", str(log)] if can_log else []), *rt, *pace, *spin])
    t0 = time.monotonic()
    last_line = -math.inf          # the first line as soon as the plant is under way
    buses = [c for c in group.children if c.name in ("bus", "target_bus")]

    def progressed() -> float | None:
        # how far the plant's progress file says it got (it writes it about once a wall second)
        try:
            return float(prog.read_text().split()[0])
        except (OSError, ValueError, IndexError):
            return None

    def bus_died(then: Callable[[Child], str]) -> None:
        # both nodes lose their bus at once; say so rather than blame whichever exits first
        for b in buses:
            if b.poll() is not None:
                raise ChildFailed(f"{name}: the software bus ({b.name}) exited with status {b.poll()}: both nodes "
                                  f"lost their bus; {then(b)}", sim_s=progressed())

    ap_first = False               # the autopilot failed first: the harness stopped the plant
    while plant.poll() is None:
        bus_died(lambda b: f"its last output:\n{b.tail()}")
        if ap.poll() not in (None, 0):
            # the autopilot failed: the plant, which would wait out its timeout for it, is stopped
            # now, and the run ends as one cut short (its summary says how far it was flown)
            ap_first = True
            plant.proc.send_signal(signal.SIGTERM)
            try:
                plant.wait(30.0)
            except subprocess.TimeoutExpired:
                plant.proc.kill()
                plant.wait(10.0)
            break
        if progress and prog.exists():
            try:
                now, total = (float(x) for x in prog.read_text().split())
            except ValueError:
                now = total = None
            wall = time.monotonic()
            if now is not None and progress == "bar":
                bar = int(40 * now / total)
                print(f"\r{name}: [{'#' * bar}{'.' * (40 - bar)}] {now:7.1f}/{total:.0f} s", end="", flush=True)
            elif now is not None and now > 0 and wall - last_line >= PROGRESS_EVERY_S:
                # (from the first step on: at step 0 the rate is not yet known, not "0x real time")
                # a log (CI, a pipe): a whole line now and then, never a carriage return
                last_line = wall
                print(f"{name}: {now:.0f} of {total:.0f} s simulated, {now / max(wall - t0, 1e-9):.0f}x real time",
                      flush=True)
        try:
            plant.wait(0.2)       # back as soon as the plant ends, not up to 0.2 s later (a regression's 64 runs)
        except subprocess.TimeoutExpired:
            pass
    if progress == "bar":
        print()
    if plant.poll() != 0:
        bus_died(lambda _b: f"the plant exited with status {plant.poll()}:\n{plant.tail()}")
        if plant.poll() == 2:                    # it refused its configuration: the harness' exit 2
            raise ChildFailed(f"{name}: the plant refused its configuration; its last output:\n{plant.tail()}", 2)
    # the autopilot ends within its lockstep timeout of the plant's end (a lost plant: after its
    # failsafe), writing its status
    try:
        ap.wait(15.0)
    except Exception:   # noqa: BLE001 - reaped by the group below either way
        pass
    psum = plant.stdout_json() or {}
    if "sim_s" not in psum and progressed() is not None:     # no summary (killed): its progress file's account
        psum["sim_s_progress"] = progressed()
    st = json.loads(status.read_text()) if status.exists() else None
    why = cut_short(sc["duration_s"], plant.poll(), psum, st, ap.poll(), ap_first)
    if why is not None:
        print(f"{name}: cut short: {why}; the plant's last output:\n{plant.tail()}"
              + (f"\nthe autopilot's last output:\n{ap.tail()}" if ap.poll() not in (None, 0) else ""),
              file=sys.stderr)
    steal = steal_pct(cpu0, cpu_times())
    try:
        data = load_record(csv)
        mets = metrics(data, sc, psum, st) if len(data) > 1 else {}
    except (OSError, ValueError):
        if why is None:
            raise
        data, mets = None, {}         # killed before it wrote its record: the reason says what was flown
    if "duration_s" not in mets and "sim_s" in psum:
        mets["duration_s"] = float(psum["sim_s"])
    if steal is not None:
        mets["host_steal_pct"] = round(steal, 2)
    clock_step = cpu_clock_step_us()
    if clock_step is not None:
        mets["host_cpu_clock_step_us"] = round(clock_step, 1)
    if st and st.get("lateness", {}).get("ticks"):
        mets["tick_lateness_p99_us"] = st["lateness"]["p99_us"]
        mets["tick_lateness_max_us"] = st["lateness"]["max_us"]
    if bridge is not None:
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
    res = {"name": name, "scenario": scenario_path, "description": sc["description"], "wall_s": time.monotonic() - t0,
           "passed": why is None and all(c["passed"] for c in checks), "metrics": mets, "checks": checks,
           "data": data, "command": sc["command"], "scenario_dict": sc,
           # where each item's leg ended, acquired or missed (the report's set points, as the metrics')
           "reached": sorted([(e[0] * 1e-6, e[1]) for e in (st or {}).get("items_reached", [])]
                             + [(e[0] * 1e-6, e[1]) for e in (st or {}).get("items_missed", [])]),
           "missed": [(e[0] * 1e-6, e[1]) for e in (st or {}).get("items_missed", [])]}
    if why is not None:
        sim = psum.get("sim_s", psum.get("sim_s_progress"))
        res["cut_short"] = {"reason": why, "sim_s": None if sim is None else float(sim), "duration_s": sc["duration_s"],
                            # the plant's summary, or its last progress report (written once a wall second)
                            "sim_s_from": "summary" if "sim_s" in psum else "progress" if sim is not None else None}
    return res


# the plant's and the autopilot's accounts of a run that was flown to its end ("plant stopped": the
# harness' --end-with-plant; "duration": real time's --duration, which the harness sets past the plant's)
PLANT_COMPLETE = "completed"
AUTOPILOT_COMPLETE = ("plant stopped", "duration")


def cut_short(duration_s: float, plant_status: int | None, psum: dict, ap_status: dict | None,
              ap_exit: int | None, ap_first: bool = False) -> str | None:
    """Why a run did not fly its scenario's whole ``duration_s``, or None when it did. A run whose
    plant or autopilot ended before the end, for whatever reason (a signal, a crash, a lost peer),
    is a failed run whatever its checks say of the part that was flown: the checks judge metrics
    over the samples there are. ``psum``: the plant's summary; ``ap_status``: the autopilot's status
    file (None where it wrote none); ``ap_exit``: its exit status (None: still running);
    ``ap_first``: the autopilot failed first and the harness stopped the plant (said first, and the
    plant's end as the harness' doing)."""
    why = []
    sim = psum.get("sim_s", psum.get("sim_s_progress"))
    ended = psum.get("ended")
    ap_failed = f"the autopilot exited with status {ap_exit}" if ap_exit not in (None, 0) else None
    if ap_first and ap_failed:
        why += [ap_failed, f"the harness stopped the plant (status {plant_status})"]
    elif plant_status != 0:
        why.append(f"the plant exited with status {plant_status}" + (f" ({ended})" if ended else ""))
    elif ended != PLANT_COMPLETE:
        why.append(f"the plant ended: {ended or 'no summary written'}")
    # the plant flies round(duration / dt) steps: its end is within half a step of the duration
    # (how far it got is the result's sim_s, not repeated here)
    if sim is None:
        why.append(f"how much of its {duration_s:g} s was simulated is unknown")
    elif float(sim) < duration_s - 0.05 and not why:
        why.append("the plant ended before the scenario's end")
    if ap_failed and not ap_first:
        why.append(ap_failed)
    if ap_status is None:
        why.append("the autopilot wrote no status")
    elif ap_status.get("ended") not in AUTOPILOT_COMPLETE:
        at = ap_status.get("ended_t_s")
        fs = ap_status.get("failsafes") or []
        why.append(f"the autopilot ended: {ap_status.get('ended', 'unknown')}" + (f" at t = {at:.1f} s" if at else "")
                   + (f", having taken failsafe {fs[0]['name']} ({fs[0]['reason']})" if fs else ""))
    return "; ".join(why) if why else None


def _write_stopped(out: Path, results: list[dict], why: str, under_way: bool = False) -> None:
    """summary.json and report.md of a ``sil run`` that did not fly every scenario: ``passed``
    false, the reason, and the runs that did finish. ``under_way``: written as the run starts
    (not yet passed, and not failed either, which the report's first line says)."""
    runs = [{k: v for k, v in r.items() if k not in ("data", "scenario_dict", "reached", "missed")} for r in results]
    summary = {"passed": False, "stopped": why, "runs": runs}
    try:
        (out / "summary.json").write_text(json.dumps(summary, indent=1, default=str), encoding="utf-8")
        (out / "report.md").write_text(
            (f"# SIL report: {why}\n\n" if under_way else f"# SIL report: FAILED: {why}\n\n")
            + "".join(f"- **{r['name']}**: {'PASSED' if r['passed'] else 'FAILED'}"
                      + (f" ({cut_short_text(r)})" if "cut_short" in r else "") + "\n" for r in results),
            encoding="utf-8")
    except OSError as exc:
        print(f"sil run: summary not written: {exc}", file=sys.stderr)


def main(argv: list[str] | None = None) -> int:
    sigterm_as_interrupt()
    import argparse
    ap = argparse.ArgumentParser(prog=command_name("python -m sil run"), description="run SIL scenarios over the bus")
    ap.add_argument("scenarios", nargs="+", help="scenario YAML files (configs/scenarios/)")
    ap.add_argument("--out", default="out/sil", help="output folder (default out/sil)")
    ap.add_argument("--bus", default=None, help="bus spec, or 'broker': start a software bus that other clients "
                    "can join; default: plant and autopilot on a pair of their own (auvpair:, no broker)")
    ap.add_argument("--realtime", action="store_true", help="pace plant and autopilot on the wall clock")
    ap.add_argument("--gcs", default=None, help="stream to a ground station: a MAVLink endpoint such as "
                                                "udpout:127.0.0.1:14550 (default: no ground link)")
    ap.add_argument("--pace", type=float, default=None, help="lockstep at most this many times real time")
    ap.add_argument("--params", default=None, help="with --gcs: the autopilot's parameter file")
    ap.add_argument("--can-log", action="store_true",
                    help="the plant's CAN log of each run too (NAME.asc, ~44 MB and ~3 s of a 900 s scenario): "
                         "without it every frame is still in the flight log (NAME.autopilot.bin, its CANR and "
                         "CANT records)")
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
    if not bus_reachable(args.bus, "sil run") or not bus_reachable(args.hil or None, "sil run", "--hil"):
        return 2
    out = out_dir(args.out, "sil run")
    if out is None:
        return 2
    results: list[dict] = []
    tty = "bar" if sys.stdout.isatty() else "lines"
    # an earlier run's summary must not stand for this one while it flies or if it is stopped
    _write_stopped(out, results, "under way: no verdict yet", under_way=True)
    group = ProcessGroup(out / "logs")
    try:
        bus = args.bus
        if bus == BROKER or (bus is None and args.hil is not None):
            # the bridge is a third node on the simulation's bus: the software bus, not a pair; and
            # --bus broker asks for one that other clients (a sniffer, a test's rogue) can join
            _, ports = group.start_bus()
            bus = f"auvbus:{ports['unix']}"
            print(f"sil run: the software bus: {bus}, socketcand:127.0.0.1:{ports['socketcand']}, "
                  f"auvbus:127.0.0.1:{ports['auvbus']}", flush=True)
        target = None
        if args.hil is not None:
            target = args.hil
            if not target:
                _, tports = group.start_bus(name="target_bus")
                target = f"auvbus:{tports['unix']}"
        for s in args.scenarios:
            # no --bus: plant and autopilot on a pair of their own, no broker between them
            results.append(run_one(s, out, bus or group.pair_spec(Path(s).stem), group, tty, args.realtime, args.gcs,
                                   args.pace, args.params, target, ap_extra, can_log=args.can_log))
    except ChildFailed as exc:
        print(f"sil run: {exc}", file=sys.stderr)
        _write_stopped(out, results, str(exc).splitlines()[0]
                       + (f" (at {exc.sim_s:.1f} s simulated)" if exc.sim_s is not None else ""))
        return 2 if exc.status == 2 else 1          # 2: a child refused its configuration
    except KeyboardInterrupt:
        print("sil run: interrupted; children stopped", file=sys.stderr)
        _write_stopped(out, results, "interrupted (SIGINT or SIGTERM) before every scenario was flown")
        return 1
    finally:
        group.close()
    vehicle = [r for r in results if r.get("data") is not None and len(r["data"]) > 1]
    figs = plots(vehicle, out) if vehicle else []
    try:
        thesis = thesis_rows(results, out)
    except Exception as exc:   # noqa: BLE001 - the report still says what ran
        print(f"sil run: the comparison with the thesis failed ({type(exc).__name__}: {exc})", file=sys.stderr)
        thesis = []
    report(results, out, figs, thesis)
    summary = {"passed": all(r["passed"] for r in results),
               "cut_short": {r["name"]: r["cut_short"] for r in results if "cut_short" in r},
               "runs": [{k: v for k, v in r.items() if k not in ("data", "scenario_dict", "reached", "missed")}
                        for r in results]}
    if len(results) == 1:
        summary.update({"metrics": results[0]["metrics"], "checks": results[0]["checks"]})
    else:
        summary["metrics"] = {f"{r['name']}.{k}": v for r in results for k, v in r["metrics"].items()}
        summary["checks"] = [dict(c, name=f"{r['name']}: {c['name']}") for r in results for c in r["checks"]]
    summary["thesis"] = thesis          # the report's 'beside the thesis' rows
    (out / "summary.json").write_text(json.dumps(summary, indent=1, default=str), encoding="utf-8")
    for r in results:
        flag = "passed" if r["passed"] else "FAILED"
        touched = contact_warning(r["metrics"])
        cut = cut_short_text(r)
        print(f"{r['name']}: {flag} ({sum(c['passed'] for c in r['checks'])}/{len(r['checks'])} checks)"
              + (f"; {cut}" if cut else "") + (f"; seabed contact: {touched}" if touched else ""))
    print(f"report: {os.path.abspath(out / 'report.md')}")
    return 0 if summary["passed"] else 1
