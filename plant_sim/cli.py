"""Command line of the plant simulator: ``python -m plant_sim {validate,bench,node}``."""

from __future__ import annotations

import argparse
import json
import math
import sys

from configs import ConfigError, command_name
from configs.wire import BusSpecError
from configs.wire.spec import add_spin_argument, catch_stop_signals, check_lockstep_arguments


def _fmt(v: float | None) -> str:
    if v is None:
        return "-"
    if isinstance(v, float) and math.isnan(v):
        return "none"
    return f"{v:.5g}"


def cmd_validate(args: argparse.Namespace) -> int:
    from plant_sim import validate

    report = validate.run_all(args.config)
    if args.json:
        print(json.dumps(report, indent=2, allow_nan=False, default=str))
        return 0 if all(r["holds"] is not False for r in report["results"]) else 1
    print(f"{'id':22} {'thesis':>9} {'ours':>10} {'unit':8} {'error':>8} {'tol':>6}  holds")
    for r in report["results"]:
        err = "-" if r["rel_error"] is None else f"{100 * r['rel_error']:.2f}%"
        tol = "-" if r["tolerance"] is None else f"{100 * r['tolerance']:.3g}%"
        holds = {True: "yes", False: "NO", None: "reported"}[r["holds"]]
        print(f"{r['id']:22} {_fmt(r['thesis']):>9} {_fmt(r['ours']):>10} {r['unit']:8} {err:>8} {tol:>6}  {holds}")
    notes = {r["note"] for r in report["results"] if r["note"]}
    if notes:
        print("\nnotes:")
        for n in sorted(notes):
            print(f"  - {n}")
    print("\nnet buoyancy change vs depth (default profile and hull):")
    print("  " + "  ".join(f"{c['depth_m']:.0f} m: {c['net_buoyancy_pct']:+.3f} %" for c in report["buoyancy_curve"]))
    s = report["buoyancy_star_ii"]
    print(f"  with the STAR II hull ({s['compressibility']:g} /m): peak at {s['peak_depth']:.0f} m, "
          f"zero crossing: {'none above 5000 m' if s['zero_depth'] is None else s['zero_depth']}")
    c = report["convergence"]
    print(f"\nintegrator: halving dt from {c['dt_us']} us over a {c['duration_s']:.0f} s manoeuvre changes "
          f"the final state by at most {100 * c['max_relative_change']:.4f} % "
          f"({', '.join(f'{k} {100 * v:.4f} %' for k, v in c['relative_change'].items())})")
    failed = [r["id"] for r in report["results"] if r["holds"] is False]
    if failed:
        print(f"\nFAILED: {', '.join(failed)}")
        return 1
    return 0


def cmd_bench(args: argparse.Namespace) -> int:
    import configs.native as nat
    from plant_sim import bench

    res = bench.run(steps=args.steps, hour_s=args.memory_sim_s)
    res["build"] = {"native": nat.active(), "why_not": nat.why_not()}
    if args.json:
        print(json.dumps(res))
        return 0
    print(f"build: {nat.describe()}")
    s = res["plant_step_us"]
    print(f"plant step (dt {res['dt_us']} us): median {s['median']:.1f} us, p99 {s['p99']:.1f} us")
    print(f"cost of one simulated second: {res['ms_per_sim_s']:.3f} ms "
          f"({res['ms_per_sim_s_with_driver']:.3f} ms with the benchmark's command driver)")
    print(f"memory growth from minute 1 to {res['memory_run_sim_s']:.0f} s simulated: "
          f"{res['memory_growth_kb']} kB resident, {res['memory_growth_blocks']} Python blocks")
    return 0


def cmd_node(args: argparse.Namespace) -> int:
    import signal

    from configs import read_yaml
    from configs.wire import CanPort, Contract, LoggingPort, open_bus
    from configs.wire.ports import LOCKSTEP_SPIN_S
    from plant_sim.node import AutopilotLost, PlantNode
    from plant_sim.plant import Plant, PlantDiverged, load_plant_config
    from plant_sim.record import RECORD_FORMATS

    check_lockstep_arguments(args)
    if args.record and not args.record.lower().endswith(RECORD_FORMATS):
        raise ConfigError("command line", "--record", f"{args.record}: a record is "
                          f"{' or '.join(RECORD_FORMATS)} (by its extension)")
    overrides = None
    source = args.overrides
    scenario = None
    if args.scenario:
        import configs

        scenario = configs.load("scenario", args.scenario)
        overrides, source = scenario["plant"], args.scenario
        if args.duration is None:
            args.duration = scenario["duration_s"]
    if args.overrides:
        overrides = read_yaml(args.overrides)
        if not isinstance(overrides, dict):
            raise ConfigError(args.overrides, "",
                              "overrides must be a mapping of plant/vehicle/vbs/environment/sensors")
    if args.duration is None:
        args.duration = 60.0
    plant = Plant(load_plant_config(args.config, overrides, source))
    from plant_sim.events import PlantEvents

    try:
        events = PlantEvents(scenario["events"] if scenario else [], plant)
    except ValueError as exc:
        raise ConfigError(args.scenario, "events", str(exc)) from None
    contract = Contract()
    port = CanPort(open_bus(args.bus), list(contract.by_id))
    if not args.realtime:
        port.spin_s = LOCKSTEP_SPIN_S if args.spin_us is None else args.spin_us * 1e-6
    if args.log:
        port = LoggingPort(port, args.log, lambda: plant.t_us * 1e-6)
    node = PlantNode(plant, port, contract, sync_timeout_s=args.timeout,
                     start_timeout_s=args.start_timeout)
    stop: dict[str, object] = {"flag": False, "signal": None}

    def _stop(signum: int, _frame: object) -> None:
        stop["flag"] = True
        stop["signal"] = signal.Signals(signum).name
        node.stopping = True          # a wait for the autopilot gives up too (at the start: 60 s)

    catch_stop_signals(_stop)
    steps = int(round(args.duration * 1e6 / plant.dt_us))
    rec = None
    if args.record:
        from plant_sim.record import Recorder

        rec = Recorder(steps)
        rec.record(plant, None)
    status = 0
    import time

    t0 = time.perf_counter()
    info = {}
    ended = "error"                   # what ended the run (the summary's 'ended')
    write_errors: list[str] = []      # files that could not be written (a full disk): reported, never fatal
    try:
        progress = open(args.progress, "w", encoding="ascii") if args.progress else None  # noqa: SIM115

        # 'sim_s duration_s' for sil run's progress bar (and tests waiting on a run): every 500
        # steps in lockstep, every simulated second in real time
        every = max(1, round(1e6 / plant.dt_us)) if args.realtime else 500

        def report(k: int) -> None:
            if progress is not None and k % every == 0:
                try:
                    progress.seek(0)
                    progress.write(f"{plant.t_us * 1e-6:.1f} {args.duration:.1f}\n")
                    progress.flush()
                except OSError as exc:       # a full disk: counted, the run goes on
                    write_errors.append(f"{args.progress}: {exc.strerror or exc}")

        if args.realtime:
            def on_step(n: object) -> None:
                if rec is not None:
                    rec.record(n.plant, None, n.nav_estimate())
                events.apply_due()            # due before the next step, as in lockstep
                report(n.plant.step_index - 1)

            events.apply_due()
            info = node.run_realtime(steps, on_step=on_step, stop=lambda: stop["flag"])
        else:
            pace_ns = plant.dt_us * 1000 / args.pace if args.pace else 0.0
            t_start = time.monotonic_ns()
            for k in range(steps):
                if stop["flag"]:
                    break
                if pace_ns:
                    ahead = t_start + k * pace_ns - time.monotonic_ns()
                    if ahead > 0:
                        time.sleep(ahead / 1e9)
                events.apply_due()
                if not node.step_lockstep():      # stopped while waiting for the autopilot
                    break
                if rec is not None:
                    rec.record(plant, None, node.nav_estimate())
                report(k)
            node.publish()
        if progress is not None:
            try:
                progress.close()
            except OSError as exc:
                write_errors.append(f"{args.progress}: {exc.strerror or exc}")
    except AutopilotLost as exc:
        print(f"plant: {exc} (t = {plant.t_us} us)", file=sys.stderr)
        status, ended = 3, "autopilot lost"
    except PlantDiverged as exc:
        print(f"plant: {exc}", file=sys.stderr)
        status, ended = 4, "diverged"
    else:
        # a run stopped before its duration is not a run that ended: a signal's conventional status
        # (128 + its number, as a shell reports it), so no caller takes it for a whole run
        if plant.step_index >= steps:
            ended = "completed"
        elif stop["signal"]:
            ended = f"stopped by {stop['signal']}"
            status = 128 + int(signal.Signals[str(stop["signal"])])
            print(f"plant: {ended} at {plant.t_us * 1e-6:.2f} of {args.duration:g} s simulated", file=sys.stderr)
        else:
            ended = "stopped early"
            status = 5
    finally:
        wall = time.perf_counter() - t0
        try:
            node.stop()
        except Exception as exc:  # the bus may be gone already; the result still gets written
            print(f"plant: could not send the stop heartbeat: {exc}", file=sys.stderr)
        port.close()
        if isinstance(port, LoggingPort) and port.error:
            write_errors.append(f"CAN log {port.error}, {port.unlogged} frames not logged")
        if rec is not None:
            from plant_sim.record import save

            try:
                save(args.record, rec.data[: rec.n])
            except OSError as exc:
                write_errors.append(f"{args.record}: {exc.strerror or exc}")
        for w in write_errors[:1] + ([f"... and {len(write_errors) - 1} more"] if len(write_errors) > 1 else []):
            print(f"plant: not written: {w}", file=sys.stderr)
        summary = {"steps": plant.step_index, "sim_s": plant.t_us * 1e-6, "duration_s": args.duration,
                   "ended": ended, "wall_s": wall,
                   "energy_kJ": {k: v / 1e3 for k, v in plant.energy.items()}, "events": events.applied,
                   "rt_factor": (plant.t_us * 1e-6 / wall) if wall > 0 else None, "rx_frames": node.rx_frames,
                   "rx_bad": node.rx_bad, "rx_unknown": node.rx_unknown, "status": status,
                   "refused_ids": {f"0x{k:03X}": v for k, v in node.refused.items()},
                   "impostor_ids": {f"0x{k:03X}": v for k, v in node.impostor.items()},
                   "sync_duplicates": node.sync_duplicates,
                   "e2e_rx": {c.name: dict(c.e2e_stats) for c in node._e2e_rx},
                   "drop_refused": node.drop_refused, "write_errors": len(write_errors),
                   "drop_weight_released_s": plant.drop_weight_released_us * 1e-6
                   if plant.drop_weight_released_us >= 0 else None,
                   "seabed": plant.seabed_summary(), **info}
        print(json.dumps(summary), flush=True)
    return status


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog=command_name("python -m plant_sim"), description="AUV plant simulator")
    sub = ap.add_subparsers(dest="cmd", required=True)
    v = sub.add_parser("validate", help="rerun the thesis' validation experiments")
    v.add_argument("--json", action="store_true", help="machine-readable report")
    v.add_argument("--config", default=None, help="plant config (default configs/plant.yaml)")
    v.set_defaults(func=cmd_validate)
    b = sub.add_parser("bench", help="time one plant step and check memory growth")
    b.add_argument("--json", action="store_true")
    b.add_argument("--steps", type=int, default=20000, help="steps to time (default 20000)")
    b.add_argument("--memory-sim-s", type=float, default=3600.0, help="simulated seconds for the memory check")
    b.set_defaults(func=cmd_bench)
    n = sub.add_parser("node", help="run the plant as a node on a bus")
    n.add_argument("--bus", required=True, help="bus spec (docs/bus.md): auvbus:127.0.0.1:29537, socketcan:vcan0, ...")
    n.add_argument("--config", default=None, help="plant config (default configs/plant.yaml)")
    n.add_argument("--overrides", default=None, help="YAML with plant/vehicle/vbs/environment/sensors overrides")
    n.add_argument("--realtime", action="store_true", help="step on the wall clock instead of in lockstep")
    n.add_argument("--pace", type=float, default=None, help="lockstep, but at most this many times real time "
                                                           "(a ground station can follow the run)")
    n.add_argument("--duration", type=float, default=None, help="simulated seconds (default 60, or the scenario's)")
    n.add_argument("--scenario", default=None, help="scenario YAML: plant overrides, duration and plant-side events")
    n.add_argument("--progress", default=None, help="write 'sim_s duration_s' here every 500 steps (lockstep) "
                                                    "or every simulated second (real time)")
    n.add_argument("--timeout", type=float, default=5.0, help="lockstep: seconds to wait for the autopilot")
    add_spin_argument(n)
    n.add_argument("--start-timeout", type=float, default=60.0,
                   help="lockstep: seconds to wait for the autopilot's first answer (its start-up)")
    n.add_argument("--log", default=None, help="CAN log file (.asc, .blf or .log)")
    n.add_argument("--record", default=None, help="write the trajectory here: .csv, or .npz (numpy's: exact, "
                                                  "far cheaper to write and read)")
    n.set_defaults(func=cmd_node)
    return ap


def main(argv: list[str] | None = None) -> int:
    ap = build_parser()
    args = ap.parse_args(argv)
    try:
        return args.func(args)
    except (ConfigError, BusSpecError) as exc:
        print(f"configuration error: {exc}", file=sys.stderr)
        return 2
