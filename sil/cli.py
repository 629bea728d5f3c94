"""``python -m sil {bus,bench}``."""

from __future__ import annotations

import argparse
import json
import sys

from configs import command_name


def build() -> dict:
    """Which build of the loop's modules this process runs (configs/native.py): every bench says it."""
    import configs.native as nat

    return {"native": nat.active(), "why_not": nat.why_not()}


def _say_build() -> None:
    import configs.native as nat

    print(f"build: {nat.describe()}")


def cmd_bench(args: argparse.Namespace) -> int:
    from sil import bench

    b = build()

    if args.peer:
        from sil import peer

        try:
            res = peer.run(args.peer, rounds=args.rounds, sim_s=args.sim_s)
        except (FileNotFoundError, ImportError) as exc:
            print(f"sil bench: --peer {args.peer}: {exc}", file=sys.stderr)
            return 2
        res["build"] = b
        if args.json:
            print(json.dumps(res))
            return 0
        _say_build()
        p, lp, r = res["plant_step_us"], res["loop_rt_factor"], res["ratios"]
        print(f"beside {res['peer']}, {res['rounds']} rounds alternated, medians:")
        print(f"  plant step: ours {p['ours']:.1f} us, peer {p['peer']:.1f} us: ours costs "
              f"{r['plant_cost_per_sim_s']:.2f}x the peer's per simulated second (target <= 0.35)")
        print(f"  closed loop in one process: ours {lp['ours_inprocess']:.0f}x real time, peer {lp['peer']:.0f}x: "
              f"{r['loop_inprocess_rt']:.2f}x the peer (target >= 1.5)")
        print(f"  two processes in lockstep on a pair (no broker): {lp['ours_two_process']:.0f}x real time, "
              f"{r['loop_two_process_rt']:.2f}x the peer's in-process loop (target >= 0.5); through the "
              f"software bus' broker {lp['ours_two_process_broker']:.0f}x")
        return 0
    if args.bus:
        from configs.wire import BusSpecError, open_bus

        try:
            open_bus(args.bus).shutdown()
        except BusSpecError as exc:
            print(f"sil bench: --bus {args.bus}: {exc}", file=sys.stderr)
            return 2
        res = bench.run_bus(args.bus, sim_s=args.sim_s)
        res["build"] = b
        if args.json:
            print(json.dumps(res))
            return 0
        _say_build()
        print(f"bus round trip over {args.bus} (two processes): median {res['bus_rtt_us']['median']:.0f} us, "
              f"p99 {res['bus_rtt_us']['p99']:.0f} us")
        print(f"closed loop, {args.sim_s:.0f} s simulated, plant and autopilot in lockstep over {args.bus}: "
              f"{res['rt_factor_bus']:.0f}x real time")
        return 0
    res = bench.run(sim_s=args.sim_s)
    res["build"] = b
    if args.json:
        print(json.dumps(res))
        return 0
    _say_build()
    tick = res["tick_us"]
    print(f"autopilot tick, every task due: median {tick['median']:.1f} us, p99 {tick['p99']:.1f} us")
    print("  its tasks, avg/p99 (us): " + ", ".join(f"{k} {v['avg']:.1f}/{v['p99']:.1f}"
                                                    for k, v in res["tasks_us"].items()))
    fl = res["with_flight_log"]
    print(f"with the flight log writing (a file, its writer thread): tick median {fl['tick_us']['median']:.1f} us, "
          f"p99 {fl['tick_us']['p99']:.1f} us; its records after the tick's frames went out: median "
          f"{fl['after_tick_us']['median']:.1f} us, p99 {fl['after_tick_us']['p99']:.1f} us; blocks left after "
          f"10 240 ticks {fl['alloc_blocks_per_10k_ticks']}")
    print("  its tasks, avg/p99 (us): " + ", ".join(f"{k} {v['avg']:.1f}/{v['p99']:.1f}"
                                                    for k, v in fl["tasks_us"].items()))
    print(f"bus round trip (software bus, two processes): median {res['bus_rtt_us']['median']:.0f} us, "
          f"p99 {res['bus_rtt_us']['p99']:.0f} us")
    print(f"closed loop, {args.sim_s:.0f} s simulated: {res['rt_factor_inprocess']:.0f}x real time in one process, "
          f"{res['rt_factor_bus']:.0f}x between two processes on a pair (no broker), "
          f"{res['rt_factor_broker']:.0f}x through the software bus' broker")
    print(f"allocated blocks left by autopilot/ after 10 000 ticks: {res['alloc_blocks_per_10k_ticks']}")
    gl = res["with_ground_link"]
    print(f"with the ground link streaming (every stream due, 4 sends a tick): tick median "
          f"{gl['tick_us']['median']:.1f} us, p99 {gl['tick_us']['p99']:.1f} us; "
          f"telemetry task avg {gl['telemetry_us']['avg']:.1f} us, "
          f"p99 {gl['telemetry_us']['p99']:.1f} us, runs last")
    print("  control tasks' p99 beside it (us): " + ", ".join(f"{k} {v:.1f}" for k, v in gl["control_us"].items())
          + f"; blocks left after 10 000 ticks {gl['alloc_blocks_per_10k_ticks']}")
    return 0


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog=command_name("python -m sil"), description="SIL harness")
    sub = ap.add_subparsers(dest="cmd", required=True)
    b = sub.add_parser("bus", help="run the software CAN bus (loopback broker)", add_help=False)
    b.set_defaults(func=None)
    rn = sub.add_parser("run", help="run scenarios over the bus, write summary, logs, plots, report", add_help=False)
    rn.set_defaults(func=None)
    rg = sub.add_parser("regress", help="run the scenario library against its checks and baselines", add_help=False)
    rg.set_defaults(func=None)
    sw = sub.add_parser("sweep", help="parameter grid or seeded Monte Carlo of one scenario", add_help=False)
    sw.set_defaults(func=None)
    be = sub.add_parser("bench", help="tick, bus and closed-loop speed, allocations")
    be.add_argument("--json", action="store_true")
    be.add_argument("--sim-s", type=float, default=600.0, help="length of the closed-loop runs (simulated s)")
    be.add_argument("--bus", default=None, help="only the figures that depend on the bus (round trip, "
                    "two-process lockstep), over this bus spec, e.g. socketcan:vcan0 (default: every figure, "
                    "a private software bus)")
    be.add_argument("--peer", default=None, metavar="DIR",
                    help="time ours beside PythonVehicleSimulator from its checkout's src folder (sil/peer.py)")
    be.add_argument("--rounds", type=int, default=3, help="--peer: ours and the peer alternated this many times")
    be.set_defaults(func=cmd_bench)
    rp = sub.add_parser("report", help="metrics, figures and report from an autopilot's flight log (.bin)",
                        add_help=False)
    rp.set_defaults(func=None)
    co = sub.add_parser("compare", help="the thesis' results rerun beside ours, each on the thesis' own words")
    co.add_argument("--json", action="store_true")
    co.add_argument("--workers", type=int, default=2)
    co.add_argument("--from", dest="from_dir", default=None,
                    help="read the vehicle runs from this sil regress output folder instead of running them")
    co.add_argument("--against", default=None, metavar="OLD.json",
                    help="also list the rows whose verdict differs from those of an earlier `sil compare --json`")
    co.add_argument("--cluster", default=None, metavar="ADDRESS",
                    help="run the jobs on this Dask scheduler (default: $AUV_DASK_SCHEDULER, else a local cluster "
                         "of --workers processes; --workers 1: one after another in this process)")
    co.set_defaults(func=lambda a: __import__("sil.compare", fromlist=["main"]).main(a.json, a.workers, a.from_dir,
                                                                                      a.against, a.cluster))
    argv = sys.argv[1:] if argv is None else argv
    if argv and argv[0] == "bus":
        from sil.bus.broker import main as bus_main

        return bus_main(argv[1:])
    if argv and argv[0] == "report":
        from sil.fromlog import main as report_main

        return report_main(argv[1:])
    if argv and argv[0] == "run":
        from sil.run import main as run_main

        return run_main(argv[1:])
    if argv and argv[0] == "sweep":
        from sil.sweep import main as sweep_main

        return sweep_main(argv[1:])
    if argv and argv[0] == "regress":
        from sil.regress import main as regress_main

        return regress_main(argv[1:])
    args = ap.parse_args(argv)
    return args.func(args)
