"""``python -m hil_bridge --sim SPEC --target SPEC [--mavlink-vehicle EP --mavlink EP ...]``."""

from __future__ import annotations

import argparse
import json
import signal
import sys
import time

from configs import ConfigError, command_name
from configs.wire import BusSpecError


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog=command_name("python -m hil_bridge"),
                                 description="join the simulation's CAN bus to a target computer's and route "
                                             "MAVLink between its autopilot and ground stations")
    ap.add_argument("--sim", required=True, help="the simulation host's bus (auvbus:..., socketcan:vcan0, ...)")
    ap.add_argument("--target", required=True, help="the target's bus (socketcan:can0, slcan:/dev/ttyACM0@500000, "
                                                    "auvbus:..., any python-can interface)")
    ap.add_argument("--mavlink-vehicle", default=None, help="MAVLink endpoint of the target autopilot, e.g. "
                                                            "udpin:0.0.0.0:14551 or /dev/ttyUSB0,57600")
    ap.add_argument("--mavlink", action="append", default=[], help="a ground-station endpoint (repeat for more), "
                                                                   "e.g. udpout:127.0.0.1:14550")
    ap.add_argument("--duration", type=float, default=None, help="stop after this many seconds")
    ap.add_argument("--stats-json", default=None, help="write the counters and latencies here at exit")
    ap.add_argument("--report-s", type=float, default=0.0, help="print the counters every this many seconds")
    return ap


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    if args.mavlink and not args.mavlink_vehicle:
        print("hil_bridge: --mavlink needs --mavlink-vehicle (where the target's autopilot is)", file=sys.stderr)
        return 2
    from configs.wire import Contract, open_bus
    from hil_bridge.bridge import CanBridge, MavlinkRouter

    try:
        contract = Contract()
        sim = open_bus(args.sim)
    except (ConfigError, BusSpecError) as exc:
        print(f"configuration error: --sim: {exc}", file=sys.stderr)
        return 2
    except Exception as exc:       # noqa: BLE001 - python-can raises many kinds
        print(f"hil_bridge: cannot open the simulation bus {args.sim!r}: {exc}", file=sys.stderr)
        return 2
    try:
        target = open_bus(args.target)
    except BusSpecError as exc:
        sim.shutdown()
        print(f"configuration error: --target: {exc}", file=sys.stderr)
        return 2
    except Exception as exc:       # noqa: BLE001
        sim.shutdown()
        print(f"hil_bridge: cannot open the target bus {args.target!r}: {exc}", file=sys.stderr)
        return 2
    bridge = CanBridge(sim, target, contract)
    router = None
    stop = {"flag": False}

    def _stop(*_: object) -> None:
        stop["flag"] = True

    signal.signal(signal.SIGTERM, _stop)
    signal.signal(signal.SIGINT, _stop)
    status = 0
    try:
        if args.mavlink_vehicle:
            try:
                router = MavlinkRouter(args.mavlink_vehicle, args.mavlink)
            except (OSError, ValueError) as exc:
                print(f"configuration error: --mavlink: {exc}", file=sys.stderr)
                return 2
            router.start()
        bridge.start()
        print("bridge: running", flush=True)
        t0 = time.monotonic()
        last = t0
        while not stop["flag"]:
            time.sleep(0.05)
            now = time.monotonic()
            if args.duration is not None and now - t0 >= args.duration:
                break
            if bridge.fatal:
                print("hil_bridge: " + "; ".join(bridge.fatal), file=sys.stderr)
                status = 1
                break
            if args.report_s and now - last >= args.report_s:
                last = now
                st = bridge.stats()
                print(f"sim->target {st['sim_to_target']['frames']} frames, target->sim "
                      f"{st['target_to_sim']['frames']} frames", flush=True)
    finally:
        bridge.stop()
        if router is not None:
            router.stop()
        for b in (sim, target):
            try:
                b.shutdown()
            except Exception:      # noqa: BLE001 - closing is best effort
                pass
        stats = {"can": bridge.stats(), "mavlink": router.stats() if router is not None else None}
        if args.stats_json:
            with open(args.stats_json, "w", encoding="utf-8") as fh:
                json.dump(stats, fh, indent=1)
        for k, d in stats["can"].items():
            lat = d["latency_us"]
            print(f"{k}: {d['frames']} frames, {d['filtered']} filtered, {d['rejected']} rejected, "
                  f"{d['dropped']} dropped, {d['errors']} errors; latency median {lat['median']} us, "
                  f"p99 {lat['p99']} us, max {lat['max']} us", flush=True)
        if router is not None:
            m = stats["mavlink"]
            print(f"mavlink: {m['to_stations']} to the stations, {m['to_vehicle']} to the vehicle, {m['bad']} bad",
                  flush=True)
    return status
