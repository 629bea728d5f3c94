"""``python -m autopilot {run,check-config}``."""

from __future__ import annotations

import argparse
import json
import math
import os
import signal
import sys
import time
from typing import TYPE_CHECKING, Protocol

from configs import ConfigError, command_name
from configs.wire import BusSpecError
from configs.wire.spec import add_spin_argument, catch_stop_signals, check_lockstep_arguments

if TYPE_CHECKING:
    from autopilot.core import Autopilot
    from autopilot.flightlog import FlightLog
    from autopilot.gcs.params import ParamTable
    from autopilot.interfaces import Commands

MODES = ("idle", "depth", "altitude", "manual", "mission", "surface")


def configs_merge(a: dict, b: dict) -> dict:
    from configs import deep_merge

    return deep_merge(a, b)


def _mission_items(path: str) -> list:
    """Mission file: YAML ``items: [{north, east, depth | altitude, speed?}]`` or ``lawnmower: {...}``."""
    from autopilot.guidance import ALTITUDE, DEPTH, MissionItem, lawnmower
    from configs.schema import read_yaml

    data = read_yaml(path)
    if not isinstance(data, dict) or not ({"items", "lawnmower"} & set(data)):
        raise ConfigError(path, "", "a mission file needs 'items' or 'lawnmower'")
    if "lawnmower" in data:
        lm = data["lawnmower"]
        try:
            kind = ALTITUDE if "altitude" in lm else DEPTH
            return lawnmower(lm["north"], lm["east"], lm["heading_deg"], lm["leg_length"], lm["spacing"], lm["legs"],
                             kind, lm.get("altitude", lm.get("depth", 10.0)), lm.get("speed", 0.0))
        except (KeyError, TypeError, ValueError) as exc:
            raise ConfigError(path, "lawnmower", f"needs north, east, heading_deg, leg_length, spacing, legs "
                                                 f"and depth or altitude: {exc}") from None
    items = []
    for i, it in enumerate(data["items"]):
        try:
            kind = ALTITUDE if "altitude" in it else DEPTH
            items.append(MissionItem(it["north"], it["east"], kind, it["altitude"] if kind == ALTITUDE else it["depth"],
                                     it.get("speed", 0.0)))
        except (KeyError, TypeError, ValueError) as exc:
            raise ConfigError(path, f"items[{i}]", f"needs north, east and depth or altitude: {exc}") from None
    return items


def apply_command(ap: Commands, args: argparse.Namespace) -> None:
    """Set the initial mode and set points from the command line."""
    d = math.radians
    heading = d(args.heading_deg) if args.heading_deg is not None else 0.0
    if args.mode == "depth":
        ap.hold_depth(args.depth, heading, args.speed, reason="command line")
    elif args.mode == "altitude":
        ap.hold_altitude(args.altitude, heading, args.speed, reason="command line")
    elif args.mode == "manual":
        ap.manual(args.speed if args.speed is not None else 0.0, d(args.pitch_deg), heading, reason="command line")
    elif args.mode == "mission":
        if not args.mission:
            raise ConfigError("command line", "--mission", "mode mission needs --mission FILE")
        ap.start_mission(_mission_items(args.mission), reason="command line")
    elif args.mode == "surface":
        from autopilot.modes import SURFACE

        ap.set_mode(SURFACE, "command line")


class RunDriver(Protocol):
    """What a caller of ``cmd_run`` may add to a run: the SIL harness' scenario driver
    (sil.driver.ScenarioDriver). The autopilot itself takes its mode from the command line."""

    overrides: dict          # config overrides, merged before the command line's --vbs
    path: str                # where they come from, for errors

    def start(self, ap: Autopilot, lockstep: bool) -> None:
        """Called once the plant's state is known, instead of the command line's mode."""


def _usage() -> dict[str, int]:
    """The process' page faults and context switches so far (what a real-time run wants to see: an
    involuntary switch or a major fault inside the loop is a stall the task timings show only as time)."""
    try:
        import resource
    except ImportError:          # not on this system
        return {}
    u = resource.getrusage(resource.RUSAGE_SELF)
    return {"minor_faults": u.ru_minflt, "major_faults": u.ru_majflt, "voluntary_switches": u.ru_nvcsw,
            "involuntary_switches": u.ru_nivcsw}


def cmd_run(args: argparse.Namespace, driver: RunDriver | None = None) -> int:
    """``autopilot run``; ``driver`` (a harness') sets the mode instead of the command line."""
    from autopilot.core import Autopilot, load_config
    from configs.wire import CanPort, Contract, open_bus
    from configs.wire.ports import LOCKSTEP_SPIN_S

    check_lockstep_arguments(args)
    over = dict(driver.overrides) if driver is not None else {}
    if args.vbs:
        over = configs_merge(over, {"vbs": {"strategy": args.vbs}})
    cfg = load_config(args.config, over or None, driver.path if driver is not None else "--vbs")
    table = None
    if args.params:
        from autopilot.gcs.params import ParamTable

        table = ParamTable()
        if os.path.exists(args.params):
            cfg = table.load_file(args.params, cfg)
    endpoint = args.gcs if args.gcs is not None else cfg["mavlink"]["endpoint"]
    key_file = args.signing_key if args.signing_key is not None else cfg["mavlink"]["signing_key_file"]
    key = None
    if endpoint != "none" and key_file:
        from autopilot.gcs.link import read_signing_key

        key = read_signing_key(key_file)
    state = args.signing_state if args.signing_state is not None else cfg["mavlink"]["signing_state_file"]
    if not state and args.params:
        state = os.path.join(os.path.dirname(os.path.abspath(args.params)), "signing-state.json")
    if key is not None:
        from autopilot.gcs.signing import check_state_file

        if state:
            check_state_file(state)          # before the bus: a bad file is a configuration error
        else:
            print("autopilot: signing without --signing-state (or --params): a captured signed packet can be "
                  "replayed after a restart", file=sys.stderr)
    contract = Contract()
    bus = open_bus(args.bus)
    port = CanPort(bus, list(contract.by_id))
    if not args.realtime:
        port.spin_s = LOCKSTEP_SPIN_S if args.spin_us is None else args.spin_us * 1e-6
    ap = Autopilot(cfg, port, contract, lockstep=not args.realtime)
    ap.end_with_plant = args.end_with_plant
    if endpoint != "none":
        from autopilot.gcs.link import GroundLink

        ap.link = GroundLink(ap, endpoint, table, args.params, key, signing_state=state or None)
    flog = _open_log(args, ap, cfg, table)
    stop: dict[str, object] = {"flag": False, "signal": None}

    def _stop(signum: int, _frame: object) -> None:
        stop["flag"] = True
        stop["signal"] = signal.Signals(signum).name

    catch_stop_signals(_stop)
    # what ended the run, for the status file: "plant stopped" (the harness' end of a run), "steps"
    # or "duration" (what was asked), "stopped by SIGTERM", "plant quiet", "bus lost", "no plant"
    ended = "error"
    rt_outcome = None
    if args.sched_fifo is not None or args.cpus is not None or args.gc_freeze or args.wakeup_latency is not None:
        from autopilot import rt

        try:
            cpus = rt.parse_cpus(args.cpus) if args.cpus is not None else None
        except ValueError as exc:
            raise ConfigError("command line", "--cpus", str(exc)) from None
        if args.wakeup_latency is not None and not 0 <= args.wakeup_latency <= 10_000_000:
            raise ConfigError("command line", "--wakeup-latency",
                              f"{args.wakeup_latency} us: allowed 0 (poll) to 10000000 us")
        rt_outcome = rt.apply(args.sched_fifo, cpus, args.gc_freeze, args.wakeup_latency)
    status = 0
    usage0 = _usage()
    try:
        if not args.realtime:
            # first exchange: learn the state, then apply the command-line mode
            # a second at a time, so that a stop during the plant's start-up is heard
            t_end = time.monotonic() + args.start_timeout
            while not ap.lockstep_once(min(1.0, max(0.0, t_end - time.monotonic()))):
                if stop["flag"]:
                    ended = f"stopped by {stop['signal']}"
                    return 0
                if time.monotonic() >= t_end:
                    print(f"autopilot: no PLANT_TIME on {args.bus} within {args.start_timeout:.1f} s",
                          file=sys.stderr)
                    ended = "no plant"
                    return 3
            if driver is not None:
                driver.start(ap, lockstep=True)
            else:
                apply_command(ap, args)
            n = 1
            ended = "steps"
            while not stop["flag"] and (args.steps is None or n < args.steps):
                if not ap.lockstep_once(args.timeout):
                    if ap.sensors.plant_state == 3 and ap.end_with_plant:
                        ended = "plant stopped"
                        break          # the plant said it stopped, and the harness agreed that ends the run
                    if port.lost:
                        print(f"autopilot: the bus was lost ({port.lost}) at t = {ap.now_us} us; plant failsafe",
                              file=sys.stderr)
                        ended = "bus lost"
                    else:
                        print(f"autopilot: plant quiet for {args.timeout:.1f} s at t = {ap.now_us} us",
                              file=sys.stderr)
                        ended = "plant quiet"
                    status = 3
                    break
                n += 1
            if stop["flag"]:
                ended = f"stopped by {stop['signal']}"
        else:
            # as in lockstep, the mode is set once the vehicle's state is known: a set point taken
            # from sensors that have not spoken yet (depth 0) would be flown for real
            if not ap.wait_for_plant(args.start_timeout, stop=lambda: bool(stop["flag"])):
                if stop["flag"]:
                    ended = f"stopped by {stop['signal']}"
                    return 0
                print(f"autopilot: no plant data on {args.bus} within {args.start_timeout:.1f} s", file=sys.stderr)
                ended = "no plant"
                return 3
            if driver is not None:
                driver.start(ap, lockstep=False)
            else:
                apply_command(ap, args)
            ap.run_realtime(args.duration, stop=lambda: bool(stop["flag"]))
            ended = (f"stopped by {stop['signal']}" if stop["flag"] else
                     "plant stopped" if ap.sensors.plant_state == 3 and ap.end_with_plant else "duration")
    finally:
        if flog is not None:
            flog.close()                     # drained: the log holds every record the ring took
        if args.status_json:
            st = ap.status()
            st["ended"] = ended
            st["ended_t_s"] = ap.now_us * 1e-6 if not args.realtime else None     # the plant's time (lockstep)
            if flog is not None:
                st["log"] = {"path": str(flog.path), "records": flog.records, "dropped": flog.dropped,
                             "write_error": str(flog.w.write_error) if flog.w.write_error else None}
            st["lateness"] = ap.lateness_stats()
            st["realtime_options"] = rt_outcome
            st["rusage"] = {k: v - usage0.get(k, 0) for k, v in _usage().items()}
            try:
                with open(args.status_json, "w", encoding="utf-8") as fh:
                    json.dump(st, fh, indent=1, default=str)
            except OSError as exc:               # a full disk: said, never a crash (the link still closes)
                print(f"autopilot: status not written: {args.status_json}: {exc.strerror or exc}", file=sys.stderr)
        if ap.link is not None:
            ap.link.shutdown("end of the run" if status == 0 else f"exit status {status}")
        port.close()
    return status


def _open_log(args: argparse.Namespace, ap: Autopilot, cfg: dict, table: ParamTable | None) -> FlightLog | None:
    """The flight log of ``--log FILE`` or ``--log-dir DIR`` (a new NNNNNNNN.BIN there), started:
    the version, the config's hash, every parameter."""
    if not (args.log or args.log_dir):
        return None
    import hashlib
    from importlib import metadata

    from autopilot.flightlog import FlightLog, next_log_path
    from autopilot.gcs.params import ParamTable

    lc = cfg["log"]
    try:
        path = args.log or next_log_path(args.log_dir, lc["max_files"])
        flog = FlightLog(path, lc["ring_kb"] * 1024, directory=None if args.log else args.log_dir,
                         max_file_bytes=lc["max_file_mb"] << 20, max_files=lc["max_files"])
    except OSError as exc:
        raise ConfigError("command line", "--log" if args.log else "--log-dir",
                          f"cannot write the flight log: {exc.strerror or exc}") from None
    try:
        version = metadata.version("auv-vbs-autopilot")
    except metadata.PackageNotFoundError:
        version = "unknown"
    digest = hashlib.sha256(json.dumps(cfg, sort_keys=True, default=str).encode()).hexdigest()
    ap.attach_log(flog)
    flog.start(ap, f"auv-vbs-autopilot {version}", digest, list((table or ParamTable()).values(cfg).items()))
    return flog


def cmd_params(args: argparse.Namespace) -> int:
    from autopilot.core import load_config
    from autopilot.gcs.params import ParamTable

    cfg = load_config(args.config)
    table = ParamTable()
    if args.markdown:
        print(table.markdown(cfg), end="")
    else:
        for name, v in table.values(cfg).items():
            print(f"{name:16s} {v}")
    return 0


def cmd_check_config(args: argparse.Namespace) -> int:
    from autopilot.core import Autopilot, load_config
    from configs.wire import LocalLink

    cfg = load_config(args.config)
    Autopilot(cfg, LocalLink().a)          # builds the task table: rates, budgets, controllers
    print(f"{args.config or 'configs/autopilot.yaml'}: ok ({len(cfg['tasks'])} tasks at {cfg['tick_hz']:g} Hz)")
    return 0


def add_run_arguments(r: argparse.ArgumentParser) -> None:
    """The arguments of ``autopilot run`` (sil.apnode takes the same, and a scenario)."""
    r.add_argument("--bus", required=True, help="bus spec: socketcan:vcan0, socketcand:HOST:PORT, auvbus:HOST:PORT, "
                                                "virtual:NAME, slcan:DEV@BITRATE")
    r.add_argument("--config", default=None, help="autopilot config (default configs/autopilot.yaml)")
    r.add_argument("--realtime", action="store_true", help="tick on the wall clock instead of in lockstep")
    r.add_argument("--mode", choices=MODES, default="idle",
                   help="the mode flown from the start: idle (the default: no thrust, the planes holding "
                        "level pitch, until a ground station commands), depth or altitude hold their set "
                        "point, manual a speed and pitch, mission flies --mission FILE, surface comes up")
    r.add_argument("--depth", type=float, default=10.0, help="depth set point (m), mode depth")
    r.add_argument("--altitude", type=float, default=10.0, help="altitude set point (m), mode altitude")
    r.add_argument("--heading-deg", type=float, default=None,
                   help="heading set point (deg from north, clockwise), modes depth, altitude and manual "
                        "(default 0: north)")
    r.add_argument("--pitch-deg", type=float, default=0.0, help="pitch set point, mode manual")
    r.add_argument("--speed", type=float, default=None, help="speed set point (m/s)")
    r.add_argument("--mission", default=None, help="mission YAML, mode mission")
    r.add_argument("--vbs", default=None, help="VBS strategy (off, mass, depth, pitch, depth_pitch, naive, coupled, "
                                               "guard); default from the config")
    r.add_argument("--steps", type=int, default=None, help="stop after this many lockstep exchanges")
    r.add_argument("--duration", type=float, default=None, help="real time: stop after this many seconds")
    r.add_argument("--timeout", type=float, default=5.0, help="lockstep: give up after this long without the plant")
    add_spin_argument(r)
    r.add_argument("--start-timeout", type=float, default=60.0,
                   help="seconds to wait for the plant's first frames (its start-up; the plant failsafe "
                        "is not armed before them)")
    r.add_argument("--end-with-plant", action="store_true",
                   help="SIL harness only: end the run (exit 0) when the plant says it stopped; without it, "
                        "as on a vehicle, that is a lost plant (the plant failsafe)")
    r.add_argument("--status-json", default=None, help="write task timings and the mode log here at exit")
    r.add_argument("--log", default=None, help="write the flight log (DataFlash .bin) to this file")
    r.add_argument("--log-dir", default=None, help="write the flight log to a new NNNNNNNN.BIN in this folder "
                                                   "(ArduPilot's naming, LASTLOG.TXT beside it)")
    r.add_argument("--gcs", default=None, help="MAVLink endpoint (udpout:127.0.0.1:14550, udpin:HOST:PORT, "
                                               "tcp:HOST:PORT, /dev/ttyS0,57600) or none; default from the config")
    r.add_argument("--params", default=None, help="parameter file: loaded at start if it exists, rewritten "
                                                  "atomically on every parameter set")
    r.add_argument("--signing-key", default=None, help="MAVLink 2 signing key file (mode 0600); default from the "
                                                       "config, '' for none")
    r.add_argument("--signing-state", default=None, help="file keeping the MAVLink signing timestamps across "
                                                         "restarts; default from the config, else beside --params")
    r.add_argument("--sched-fifo", type=int, default=None, metavar="PRIO",
                   help="run under SCHED_FIFO at this priority (1-99; needs CAP_SYS_NICE)")
    r.add_argument("--cpus", default=None, help="pin to these CPUs, e.g. 1 or 2-3")
    r.add_argument("--gc-freeze", action="store_true", help="freeze the garbage collector after start-up")
    r.add_argument("--wakeup-latency", type=int, default=None, metavar="US",
                   help="hold the CPUs' wake-up latency at most US microseconds (/dev/cpu_dma_latency; 0: idle "
                        "CPUs poll instead of sleeping)")


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog=command_name("python -m autopilot"), description="AUV autopilot")
    sub = ap.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run", help="run the autopilot on a bus")
    add_run_arguments(r)
    r.set_defaults(func=cmd_run)
    pm = sub.add_parser("params", help="list the MAVLink parameters")
    pm.add_argument("--markdown", action="store_true", help="the documented table (docs/parameters.md)")
    pm.add_argument("--config", default=None, help="autopilot config (default configs/autopilot.yaml)")
    pm.set_defaults(func=cmd_params)
    rp = sub.add_parser("replay", help="replay a flight log into the autopilot and compare its outputs to the bit")
    from autopilot import replay

    replay.add_arguments(rp)
    rp.set_defaults(func=replay.cmd_replay)
    c = sub.add_parser("check-config", help="validate the autopilot config and build the task table")
    c.add_argument("--config", default=None, help="autopilot config (default configs/autopilot.yaml)")
    c.set_defaults(func=cmd_check_config)
    return ap


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except (ConfigError, BusSpecError) as exc:
        print(f"configuration error: {exc}", file=sys.stderr)
        return 2
