"""Replay a flight log into the autopilot: ``python -m autopilot replay LOG.bin [--param NAME=VALUE]``.

ArduPilot's Replay feeds a log's sensor data to its EKF and compares the outputs; this feeds a
log's inputs to a whole new autopilot and compares every frame it sends. The inputs are what the
flight log holds of everything that reached the autopilot from outside (``autopilot/flightlog.py``):

- CFG: the merged config it ran with (``--param`` changes it before the start);
- CANR: every frame received, with the time it was taken;
- CMD: every command given from outside the tasks (command line, harness, ground link, parameter
  sets), with where it came relative to the tick (between ticks, before the tasks, in the link's task);
- TICK: each tick's measured busy time and the tasks that overran or were skipped. The timing is
  measured, not computed, so the replay takes it from the log: the scheduler's load (sent in
  AP_SYNC and AP_HEARTBEAT) and the overrun failsafe then see what the vehicle saw.

A lockstep log is replayed through ``Autopilot.lockstep_once`` itself (its frames from a port that
reads the log), a real-time log through the loop's steps (frames, tick, flush). The frames the new
autopilot sends are compared with the log's CANT, in order, to the bit. With ``--param`` the flight
is replayed with the changed gains and the report says where and by how much the outputs diverge,
signal by signal.

What is not replayed: the wall clock's part of a lockstep run (a plant that went silent for a
while: the waits are not in the log) and the ground station's heartbeat timing (the station-lost
failsafe); a log that began with a rotation (at arming, beyond its size) starts mid-flight, with
the controllers' state unknown to it: replay the run's first file.
"""

from __future__ import annotations

import argparse
import functools
import json
import math
import sys
from array import array
from pathlib import Path
from typing import TYPE_CHECKING, cast

from autopilot.core import BETWEEN, LINK, PENDING, unplain
from autopilot.dflog import read

if TYPE_CHECKING:
    from autopilot.core import Autopilot
    from autopilot.gcs.params import ParamTable

CANR, CMD, TICK = 0, 1, 2


class ReplayError(Exception):
    """The log cannot be replayed (no config in it, or the replay left the log's sequence)."""


class Inputs:
    """A log's inputs in their order (CANR, CMD, TICK), its config and its CANT frames."""

    def __init__(self, path: str | Path) -> None:
        recs = read(path, ("VER", "CFG", "CANR", "CANT", "CMD", "TICK"))
        self.lockstep = True
        self.end_with_plant = False
        self.version = ""
        cfg_pieces: list[bytes] = []
        self.stream: list[tuple | None] = []
        self.sent: list[tuple[int, int, int, int]] = []      # CANT: (t_us, id, len, data)
        cmd_pieces: list[bytes] = []
        for name, v in recs:
            if name == "CANR":
                self.stream.append((CANR, v[0], v[1], int(v[3]).to_bytes(8, "little")[:v[2]]))
            elif name == "CANT":
                self.sent.append((v[0], v[1], v[2], v[3]))
            elif name == "TICK":
                self.stream.append((TICK, v[0], v[1], v[2], v[3]))
            elif name == "CMD":
                t, phase, seq, of, text = v
                if seq == 0:
                    cmd_pieces = []
                cmd_pieces.append(text)
                if seq == of - 1:
                    self.stream.append((CMD, t, phase, json.loads(b"".join(cmd_pieces))))
            elif name == "CFG":
                if v[1] == 0:
                    if cfg_pieces:
                        break                           # a second start (a rotation in one file): the first run only
                    cfg_pieces = []
                cfg_pieces.append(v[3])
            elif name == "VER" and not self.version:
                self.version = v[1].decode(errors="replace")
                self.lockstep = bool(v[3] & 1)
                self.end_with_plant = bool(v[3] & 2)
        if not cfg_pieces:
            raise ReplayError(f"{path}: no CFG records: not a flight log of this autopilot, or one written "
                              "before logs carried their config")
        self.cfg = json.loads(b"".join(cfg_pieces))
        self.head = 0
        self.ticks = sum(1 for x in self.stream if x is not None and x[0] == TICK)

    # ------------------------------------------------------------------ the cursor
    def _skip(self) -> tuple | None:
        st = self.stream
        while self.head < len(st) and st[self.head] is None:
            self.head += 1
        return st[self.head] if self.head < len(st) else None

    def next_frame(self) -> tuple[int, bytes, int] | None:
        x = self._skip()
        if x is None or x[0] != CANR:
            return None
        self.head += 1
        return x[2], x[3], x[1]

    def commands(self, ap: Autopilot, phase: int) -> None:
        """Give the commands at the cursor that came at ``phase``."""
        while True:
            x = self._skip()
            if x is None or x[0] != CMD or x[2] != phase:
                return
            self.head += 1
            give(ap, x[3])

    def take_tick(self, now_us: int) -> tuple[int, int, int]:
        """The next tick's timing: the first TICK ahead, past the link's commands of that tick."""
        st = self.stream
        j = self.head
        while j < len(st):
            x = st[j]
            if x is not None:
                if x[0] == TICK:
                    if x[1] != now_us:
                        raise ReplayError(f"the replay ticked at {now_us} us where the log ticked at {x[1]} us")
                    st[j] = None
                    return x[2], x[3], x[4]
                if x[0] == CANR or (x[0] == CMD and x[2] != LINK):
                    break
            j += 1
        raise ReplayError(f"the replay ticked at {now_us} us, the log has no tick there")

    def next_tick_time(self) -> int | None:
        for x in self.stream[self.head:]:
            if x is not None and x[0] == TICK:
                return x[1]
        return None

    @property
    def left(self) -> int:
        return sum(1 for x in self.stream[self.head:] if x is not None)


@functools.cache
def _params() -> ParamTable:
    """The parameter table (read from configs/params.yaml once, not at every logged set)."""
    from autopilot.gcs.params import ParamTable

    return ParamTable()


def give(ap: Autopilot, cmd: list) -> None:
    """One journaled command, again."""
    name = cmd[0]
    args = cast(list, unplain(cmd[1]))
    kwargs = cast(dict, unplain(cmd[2]))
    if name == "param":
        from autopilot.gcs.param_service import apply_param

        table = _params()
        prm = table.lookup(args[0])
        if prm is None:
            raise ReplayError(f"the log sets parameter {args[0]}, which this autopilot does not have")
        apply_param(ap, table, prm, args[1])
        return
    getattr(ap, name)(*args, **kwargs)


class ReplayLink:
    """Stands for the ground link: gives the link's journaled commands where the link gave them."""

    gcs_last_ns = 0                 # no station's heartbeat timing in the log: the station-lost failsafe rests
    guard = None
    endpoint = "replay"

    def __init__(self, ap: Autopilot, inputs: Inputs) -> None:
        self.ap, self.inputs = ap, inputs
        self.stats: dict = {}

    def wall_ns(self) -> int:
        return 0

    def apply_pending(self) -> None:
        self.inputs.commands(self.ap, PENDING)

    def run(self, now_us: int) -> None:
        self.inputs.commands(self.ap, LINK)

    def after_tick(self, force: bool = False) -> None:
        pass

    def configure(self, cfg: dict) -> None:
        pass

    def shutdown(self, reason: str) -> None:
        pass


class ReplayPort:
    """A bus port whose received frames are the log's CANR; what is sent is taken at each flush
    (``BusIO.sent_since``), as the flight log takes it."""

    lost = None

    def __init__(self, ap_holder: list, inputs: Inputs) -> None:
        self._ap = ap_holder
        self.inputs = inputs

    def recv(self, timeout: float | None = None) -> tuple[int, bytes] | None:
        if self._ap:
            self.inputs.commands(self._ap[0], BETWEEN)
        got = self.inputs.next_frame()
        return None if got is None else (got[0], got[1])

    def send(self, frame_id: int, data: bytes | bytearray) -> None:
        pass

    def flush(self) -> None:
        pass

    def close(self) -> None:
        pass


def replay(path: str | Path, params: dict[str, float] | None = None) -> dict:
    """Replay ``path``; the outputs compared with the log's. ``params``: NAME -> value changed first."""
    from autopilot.core import Autopilot
    from configs import ConfigError

    inputs = Inputs(path)
    cfg = inputs.cfg
    table = _params()
    for name, value in (params or {}).items():
        prm = table.lookup(name)
        if prm is None:
            raise ConfigError("command line", "--param", f"no parameter {name}{table.suggest(name)}")
        why = table.check(prm, value)
        if why is not None:
            raise ConfigError("command line", "--param", why)
        cfg = table.with_value(cfg, prm, value)
    holder: list = []
    port = ReplayPort(holder, inputs)
    ap = Autopilot(cfg, port, lockstep=inputs.lockstep)
    ap.end_with_plant = inputs.end_with_plant
    holder.append(ap)
    ap.scheduler.replay = inputs.take_tick        # the logged timing, not the timer's
    ap.link = ReplayLink(ap, inputs)           # type: ignore[assignment]
    # what it sends, as the flight log takes it: after each flush, in the transmit table's order
    sent: list[tuple[int, int, bytes]] = []
    seen = array("q", ap.io.tx_count)
    ap.io.on_flush = lambda: ap.io.sent_since(seen, lambda fid, buf: sent.append((ap.now_us, fid, bytes(buf))))
    ticks = 0
    if inputs.lockstep:
        ap.before_tick = lambda now_us: inputs.commands(ap, BETWEEN)
        while ap.lockstep_once(timeout_s=0.0):
            ticks += 1
        inputs.commands(ap, BETWEEN)
    else:
        io = ap.io
        derived = False
        while True:
            x = inputs._skip()
            if x is None:
                break
            if x[0] == CANR:
                f = inputs.next_frame()
                assert f is not None
                io.handle(f[0], f[1], f[2])
            elif x[0] == CMD and x[2] == BETWEEN:
                if not derived:                 # as wait_for_plant leaves the sensors before the first command
                    ap.sensors.derive()
                    derived = True
                inputs.commands(ap, BETWEEN)
            else:
                t = inputs.next_tick_time()
                if t is None:
                    break
                ap.tick(t)
                io.flush()
                ap.after_tick()
                ticks += 1
    r = compare(inputs, sent, ticks, ap)
    r["params"] = dict(params or {})
    return r


def compare(inputs: Inputs, sent: list[tuple[int, int, bytes]], ticks: int, ap: Autopilot) -> dict:
    """The replay's frames against the log's CANT: the first that differs, and per signal how
    many frames differ, from when, and by how much at most."""
    from configs.wire import Contract

    logged = inputs.sent
    n = min(len(logged), len(sent))
    first = None
    diffs: dict[str, dict] = {}
    c = Contract()
    va: dict[int, list[float]] = {}
    vb: dict[int, list[float]] = {}
    for k in range(n):
        t, fid, ln, data = logged[k]
        t2, fid2, raw = sent[k]
        mine = int.from_bytes(raw, "little")
        if fid == fid2 and ln == len(raw) and data == mine:
            continue
        if first is None:
            first = {"index": k, "t_s": t / 1e6, "frame": _name(c, fid), "replay_frame": _name(c, fid2)}
        if fid != fid2:
            diffs.setdefault("(frame order)", {"frames": 0, "first_s": t / 1e6, "max_diff": math.nan,
                                               "unit": ""})["frames"] += 1
            continue
        cod = c.by_id.get(fid)
        if cod is None:
            continue
        a = va.setdefault(fid, cod.new_values())
        b = vb.setdefault(fid, cod.new_values())
        if not (cod.decode_logged(data, ln, a) and cod.decode_logged(mine, len(raw), b)):
            continue
        for i, sig in enumerate(cod.names):
            if a[i] != b[i] and sig not in ("e2e_crc", "e2e_counter"):
                d = diffs.setdefault(f"{cod.name}.{sig}", {"frames": 0, "first_s": t / 1e6, "max_diff": 0.0,
                                                           "unit": cod.units[i] or ""})
                d["frames"] += 1
                d["max_diff"] = max(d["max_diff"], abs(a[i] - b[i]))
    return {"version": inputs.version, "lockstep": inputs.lockstep, "ticks": ticks, "log_ticks": inputs.ticks,
            "frames_logged": len(logged), "frames_replayed": len(sent), "identical": first is None and
            len(logged) == len(sent), "first_difference": first, "signals": diffs, "inputs_left": inputs.left,
            "mode": ap.mode.name, "time_s": ap.now_us / 1e6, "params": {}}


def _name(c: object, fid: int) -> str:
    cod = c.by_id.get(fid)  # type: ignore[attr-defined]
    return cod.name if cod is not None else f"0x{fid:03X}"


def format_report(path: str, r: dict, params: dict[str, float]) -> str:
    lines = [f"replay {path}: {r['version'] or 'unknown version'}, {'lockstep' if r['lockstep'] else 'real time'}",
             f"  ticks replayed {r['ticks']} of {r['log_ticks']} logged, to t = {r['time_s']:.2f} s (mode {r['mode']})",
             f"  frames sent: {r['frames_replayed']} by the replay, {r['frames_logged']} in the log"]
    if r["params"]:
        lines.append("  with " + ", ".join(f"{k} = {v:g}" for k, v in params.items()))
    if r["identical"]:
        lines.append(f"  outputs identical to the log's, bit for bit ({r['frames_logged']} frames)")
    else:
        f = r["first_difference"]
        if f is not None:
            lines.append(f"  outputs diverge from t = {f['t_s']:.2f} s (frame {f['index']}: {f['frame']})")
        else:
            lines.append("  outputs agree as far as both go, but their numbers of frames differ")
        if r["signals"]:
            lines.append(f"  {'signal':34s} {'frames':>8s} {'from (s)':>9s} {'largest difference':>19s}")
            for sig, d in sorted(r["signals"].items(), key=lambda kv: kv[1]["first_s"]):
                lines.append(f"  {sig:34s} {d['frames']:8d} {d['first_s']:9.2f} {d['max_diff']:19.6g} {d['unit']}")
        if r["params"]:
            lines.append("  (open loop: the sensors are the log's, so these are the commands the changed autopilot "
                         "would have given on the flight that was flown, not the flight it would have flown)")
    if r["inputs_left"]:
        lines.append(f"  {r['inputs_left']} logged inputs were not reached (the replay left the log's sequence)")
    return "\n".join(lines)


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("log", help="a flight log (.bin) written by autopilot run --log / --log-dir")
    p.add_argument("--param", action="append", default=[], metavar="NAME=VALUE",
                   help="replay with this parameter changed (repeatable)")
    p.add_argument("--json", default=None, help="write the comparison here as JSON")


def cmd_replay(args: argparse.Namespace) -> int:
    from configs import ConfigError

    params: dict[str, float] = {}
    for item in args.param:
        name, eq, value = item.partition("=")
        try:
            if not eq:
                raise ValueError
            params[name.strip().upper()] = float(value)
        except ValueError:
            raise ConfigError("command line", "--param", f"{item!r}: give NAME=VALUE, VALUE a number") from None
    if not Path(args.log).is_file():
        raise ConfigError("command line", "log", f"{args.log}: no such file")
    try:
        r = replay(args.log, params)
    except ReplayError as exc:
        print(f"replay: {exc}", file=sys.stderr)
        return 1
    print(format_report(args.log, r, params))
    if args.json:
        Path(args.json).write_text(json.dumps(r, indent=1))
    return 0 if r["identical"] or params else 1
