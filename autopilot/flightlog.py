"""The autopilot's flight log: what it received, decided and sent, in ArduPilot's DataFlash format.

Messages (units and multipliers in the log's FMTU records; ``mavlogdump.py --types NAME LOG.bin``):

====  =====================================================================================
VER   at start: the software version, the config's hash (SHA-256 of the merged config), Flags: 1 lockstep,
      2 the run ends with the plant's (``--end-with-plant``)
PARM  at start, every parameter; again at every change
CANR  every frame received from the bus (id, length, the data as a little-endian integer)
CANT  every frame sent to the bus
CTUN  at the attitude task's rate: depth, altitude, pitch, heading and speed, set point and measured
ACT   at the attitude task's rate: the six plane commands and the thrust
VBS   at the VBS task's rate: each tank's mass, set point, water, air and charge pressure, modes
NAV   at the nav task's rate: the estimate, its sigma_h, the current, the filter's mode
MODE  each mode change (ModeNum the autopilot's, Rsn a hash-free index into the reasons' text in MSG)
MSG   notes, failsafes and mode reasons, as text
PM    once a second per task: runs, average and largest time (us), overruns
LOGS  once a second: the log's own records and dropped records (the ring full: never waiting)
CFG   at start: the whole merged config as JSON, in pieces (a replay rebuilds the autopilot from it)
CMD   every command given from outside the tasks (command line, harness, ground link), as JSON
TICK  each tick: its busy time (ns) and the tasks that overran or were skipped (bits by table order)
====  =====================================================================================

The control tasks write nothing: sending a frame counts it (one array store), each flush writes
CANT for the frames it put out from their buffers, and after the tick (``Autopilot.after_tick``)
the records of the tasks that ran are packed with ``struct.pack_into`` into a preallocated ring; a thread writes
the ring to the file (``autopilot/dflog.py``). So the tasks' times and the tick's frames are the
same with the log as without it; the log's own work comes after them.

CANR, CMD, TICK and CFG are everything that reaches the autopilot from outside: ``python -m
autopilot replay LOG.bin`` (``autopilot/replay.py``) feeds them to a new autopilot and checks that
what it sends is CANT's to the bit.
"""

from __future__ import annotations

import json
import os
from array import array
from pathlib import Path
from typing import TYPE_CHECKING

from autopilot.dflog import CAN_FMT, LogWriter, Message
from autopilot.modes import BY_NAME

if TYPE_CHECKING:
    from autopilot.busio import BusIO
    from autopilot.core import Autopilot

DEG = 180.0 / 3.141592653589793
TEXT = 64            # a Z field's bytes: CFG and CMD texts longer than this go in pieces


def next_log_path(directory: str | os.PathLike, keep: int = 0) -> Path:
    """``DIR/NNNNNNNN.BIN``, one more than the highest there, and LASTLOG.TXT updated (ArduPilot's
    naming, which ground stations' log lists expect); with ``keep`` > 0 the oldest are removed so
    that ``keep`` remain with the new one."""
    d = Path(directory)
    d.mkdir(parents=True, exist_ok=True)
    nums = sorted(int(p.stem) for p in d.glob("*.BIN") if p.stem.isdigit())
    n = (nums[-1] if nums else 0) + 1
    if keep > 0:
        for old in nums[:max(0, len(nums) - (keep - 1))]:
            try:
                (d / f"{old:08d}.BIN").unlink()
            except OSError:
                pass
    tmp = d / "LASTLOG.TXT.tmp"
    tmp.write_text(f"{n}\n")
    os.replace(tmp, d / "LASTLOG.TXT")
    return d / f"{n:08d}.BIN"


class FlightLog:
    """The records of one autopilot run, written through a :class:`LogWriter`."""

    def __init__(self, path: str | os.PathLike, ring_bytes: int = 1 << 20, directory: str | os.PathLike | None = None,
                 max_file_bytes: int = 0, max_files: int = 0, thread: bool = True) -> None:
        """``directory``: the log rotates there (a new NNNNNNNN.BIN at each arming and beyond
        ``max_file_bytes``, keeping ``max_files``); without it, one file."""
        self.directory = Path(directory) if directory is not None else None
        self.max_file_bytes = max_file_bytes
        self.max_files = max_files
        w = self.w = LogWriter(path, ring_bytes, thread=thread)
        self.ver = w.define("VER", "QZZB", "TimeUS,Version,ConfigHash,Flags", "s---", "F---")
        self.parm = w.define("PARM", "QNf", "TimeUS,Name,Value", "s--", "F--")
        self.canr = w.define("CANR", CAN_FMT, "TimeUS,Id,Len,Data", "s---", "F---")
        self.cant = w.define("CANT", CAN_FMT, "TimeUS,Id,Len,Data", "s---", "F---")
        self.ctun = w.define("CTUN", "Qffffffffff", "TimeUS,DSet,D,ASet,Alt,PSet,P,HSet,H,SSet,S",
                             "smmmmddddnn", "F0000000000")
        self.act = w.define("ACT", "Qfffffff", "TimeUS,F0,F1,F2,F3,F4,F5,Thr", "sddddddN", "F0000000")
        self.vbs = w.define("VBS", "QffffffffffBBBB",
                            "TimeUS,MF,MA,SF,SA,WF,WA,PaF,PaA,PcF,PcA,WmF,WmA,AmF,AmA",
                            "sKKKKllPPPP----", "F00000000000000")
        self.nav = w.define("NAV", "QfffffB", "TimeUS,N,E,Sig,CN,CE,Mode", "smmmnn-", "F000000")
        self.mode = w.define("MODE", "QMBB", "TimeUS,Mode,ModeNum,Rsn", "s---", "F---")
        self.msg = w.define("MSG", "QZ", "TimeUS,Message", "s-", "F-")
        self.pm = w.define("PM", "QNIffI", "TimeUS,Task,Runs,Avg,Max,Ovr", "s-----", "F-----")
        self.logs = w.define("LOGS", "QQQ", "TimeUS,Records,Dropped", "s--", "F--")
        self.cfgm = w.define("CFG", "QHHZ", "TimeUS,Seq,Of,Text", "s---", "F---")
        self.cmd = w.define("CMD", "QBHHZ", "TimeUS,Phase,Seq,Of,Text", "s----", "F----")
        self.tickm = w.define("TICK", "QIHH", "TimeUS,Busy,Ovr,Skip", "s---", "F---")
        w.seal_header()
        self._io: BusIO | None = None          # whose sent frames CANT records (``sent``)
        self._tx_seen = array("q")
        self._tasks: tuple = ()            # (task, its writer) for the tasks whose state is logged
        self._runs_seen = array("q")
        self._start: tuple[str, str, list[tuple[str, float]]] | None = None
        self._notes_seen = 0
        self._modes_seen = 0
        self._reasons: dict[str, int] = {}
        self.t_us = 0                         # the tick's time (the autopilot sets it): CANT's stamp

    # ------------------------------------------------------------------ at start and on changes
    @property
    def path(self) -> Path:
        """The file being written."""
        return self.w.path

    def rotate(self, ap: Autopilot, reason: str) -> bool:
        """A new file from here on (``--log-dir`` only), starting as a log does: VER, the parameters
        as they are now. The thread makes the switch: nothing here waits on the disk."""
        if self.directory is None or self._start is None:
            return False
        d, keep = self.directory, self.max_files
        if not self.w.rotate(lambda: next_log_path(d, keep)):
            return False
        version, digest, _ = self._start
        from autopilot.gcs.params import ParamTable

        self.start(ap, version, digest, list(ParamTable().values(ap.cfg).items()))
        self.w.write(self.msg, ap.now_us, f"new log: {reason}".encode()[:64])
        return True

    def start(self, ap: Autopilot, version: str, config_hash: str, params: list[tuple[str, float]]) -> None:
        self._start = (version, config_hash, [])
        w = self.w
        w.write(self.ver, ap.now_us, version.encode()[:64], config_hash.encode()[:64],
                (1 if ap.lockstep else 0) | (2 if ap.end_with_plant else 0))
        self._pieces(self.cfgm, ap.now_us, None, json.dumps(ap.cfg, separators=(",", ":")))
        for name, value in params:
            self.param(ap.now_us, name, value)
        writers = {"attitude": self.attitude, "vbs": self.vbs_state, "nav": self.navigation,
                   "heartbeat": self._heartbeat}
        self._tasks = tuple((t, writers[t.name]) for t in ap.scheduler.tasks if t.name in writers)
        self._runs_seen = array("q", [t.runs for t, _ in self._tasks])
        self._notes_seen = ap.notes_total
        self._modes_seen = ap.mode_changes

    def param(self, t_us: int, name: str, value: float) -> None:
        self.w.write(self.parm, t_us, name.encode()[:16], float(value))

    def _pieces(self, m: Message, t_us: int, phase: int | None, text: str) -> None:
        """A text in 64-byte pieces (CFG, CMD), each numbered, so that a reader joins them."""
        raw = text.encode()
        n = max(1, -(-len(raw) // TEXT))
        w = self.w
        for k in range(n):
            piece = raw[k * TEXT:(k + 1) * TEXT]
            if phase is None:
                w.write(m, t_us, k, n, piece)
            else:
                w.write(m, t_us, phase, k, n, piece)

    def command(self, t_us: int, phase: int, name: str, args: tuple) -> None:
        """A command given from outside the tasks, with its arguments (JSON: floats to the bit)."""
        self._pieces(self.cmd, t_us, phase, json.dumps([name, *args], separators=(",", ":")))

    # ------------------------------------------------------------------ the bus
    def rx(self, t_us: int, frame_id: int, data: bytes | bytearray) -> None:
        self.w.write_can(self.canr, t_us, frame_id, data)

    def watch(self, io: BusIO) -> None:
        """CANT from ``io``'s flushes on (``Autopilot.attach_log``)."""
        self._io = io
        self._tx_seen = array("q", io.tx_count)

    def sent(self) -> None:
        """After a flush: CANT for each frame put out since the last (``BusIO.sent_since``)."""
        if self._io is not None:
            self._io.sent_since(self._tx_seen, self._cant)

    def _cant(self, frame_id: int, data: bytearray) -> None:
        self.w.write_can(self.cant, self.t_us, frame_id, data)

    def after_tick(self, ap: Autopilot) -> None:
        """After the tick's frames went out: the records of the tasks that ran, TICK."""
        t_us = self.t_us
        seen = self._runs_seen
        k = 0
        for task, writer in self._tasks:
            if task.runs != seen[k]:
                seen[k] = task.runs
                writer(ap, t_us)
            k += 1
        sch = ap.scheduler
        self.w.write(self.tickm, t_us, sch.last_tick_ns & 0xFFFFFFFF, sch.tick_ovr, sch.tick_skip)

    def _heartbeat(self, ap: Autopilot, t_us: int) -> None:
        self.events(ap, t_us)
        self.performance(ap, t_us)

    # ------------------------------------------------------------------ the tasks
    def attitude(self, ap: Autopilot, t_us: int) -> None:
        s, t, a = ap.sensors, ap.targets, ap.act
        w = self.w
        w.write(self.ctun, t_us, t.depth, s.depth, ap.altitude_mode.altitude, s.altitude, t.pitch * DEG,
                s.pitch * DEG, t.heading * DEG, s.yaw * DEG, t.speed, s.u)
        f = a.fin
        w.write(self.act, t_us, f[0] * DEG, f[1] * DEG, f[2] * DEG, f[3] * DEG, f[4] * DEG, f[5] * DEG, a.thrust)

    def vbs_state(self, ap: Autopilot, t_us: int) -> None:
        s = ap.sensors
        tk = ap.vbs.tanks
        if len(tk) < 2:
            return
        f, b = tk[0], tk[1]
        self.w.write(self.vbs, t_us, f.mass, b.mass, f.mass_set, b.mass_set, s.tank_water[0] * 1e3,
                     s.tank_water[1] * 1e3, s.tank_p_air[0], s.tank_p_air[1], s.tank_p_charge[0],
                     s.tank_p_charge[1], f.water, b.water, f.air.state, b.air.state)

    def navigation(self, ap: Autopilot, t_us: int) -> None:
        n = ap.nav
        x = n.x
        self.w.write(self.nav, t_us, x[0], x[1], n.sigma_h, x[2], x[3], n.mode)

    def events(self, ap: Autopilot, t_us: int) -> None:
        """New notes and mode changes since the last call (the heartbeat task's rate is enough:
        the rings keep 256)."""
        w = self.w
        new = ap.notes_total - self._notes_seen
        if new > 0:
            notes = ap.notes
            for k in range(min(new, len(notes)), 0, -1):
                t, text = notes[-k]
                w.write(self.msg, t, text.encode()[:64])
            self._notes_seen = ap.notes_total
        new = ap.mode_changes - self._modes_seen
        if new > 0:
            ml = ap.mode_log
            for k in range(min(new, len(ml)), 0, -1):
                t, _old, name, reason = ml[-k]
                rsn = self._reasons.setdefault(reason, len(self._reasons) & 0xFF)
                num = BY_NAME[name]
                w.write(self.mode, t, num, num, rsn)
                w.write(self.msg, t, f"mode {name}: {reason}".encode()[:64])
            self._modes_seen = ap.mode_changes

    def performance(self, ap: Autopilot, t_us: int) -> None:
        w = self.w
        for task in ap.scheduler.tasks:
            runs = task.runs
            avg = task.t_sum_ns / runs * 1e-3 if runs else 0.0
            w.write(self.pm, t_us, task.name.encode()[:16], runs & 0xFFFFFFFF, avg, task.t_max_ns * 1e-3,
                    task.overruns & 0xFFFFFFFF)
        w.write(self.logs, t_us, w.records, w.dropped)
        if self.max_file_bytes and w.file_bytes[0] > self.max_file_bytes:
            self.rotate(ap, f"beyond {self.max_file_bytes >> 20} MiB")

    def close(self) -> None:
        self.sent()
        self.w.close()

    @property
    def records(self) -> int:
        return self.w.records

    @property
    def dropped(self) -> int:
        return self.w.dropped
