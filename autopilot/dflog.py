"""The onboard flight log, in ArduPilot's DataFlash format (``.bin``).

Each record is ``A3 95 <type>`` and its fields packed little-endian by the format of its FMT
record; FMT (type 128) describes every message, FMTU gives each field's unit and multiplier by the
ids of the UNIT and MULT records, as ArduPilot's AP_Logger writes them. pymavlink's ``DFReader``,
``mavlogdump.py`` and MAVExplorer read the file with no code of ours.

Embedded rules: ``write`` packs a record into a preallocated ring (``struct.Struct.pack_into`` in
place, or on a per-message scratch buffer copied in two pieces where the ring wraps); it never
blocks and allocates nothing that outlives the call. A writer thread drains the ring to the file
(``os.write`` releases the GIL). When the ring is full the record is dropped and counted
(``dropped``): control is never delayed by the disk. A log cut off by a kill or a power loss reads
back up to its last complete record: records are whole in the ring, and the file only ever
receives whole records.
"""

from __future__ import annotations

import os
import struct
import threading
from array import array
from collections.abc import Callable, Sequence
from pathlib import Path

HEAD1, HEAD2 = 0xA3, 0x95
FMT_TYPE = 128
# DataFlash field types -> struct codes (pymavlink DFReader.FORMAT_TO_STRUCT)
STRUCT = {"b": "b", "B": "B", "h": "h", "H": "H", "i": "i", "I": "I", "f": "f", "d": "d", "n": "4s",
          "N": "16s", "Z": "64s", "c": "h", "C": "H", "e": "i", "E": "I", "L": "i", "M": "B", "q": "q",
          "Q": "Q"}
# ArduPilot's unit ids (AP_Logger/LogStructure.h) for the units this log uses
UNITS = {"-": "", "s": "s", "m": "m", "n": "m/s", "d": "deg", "k": "deg/s", "r": "rad", "E": "rad/s",
         "N": "N", "P": "Pa", "%": "%", "l": "l", "w": "W", "J": "J", "v": "m^3/s", "K": "kg", "#": "instance"}
MULTS = {"-": 0.0, "?": 1.0, "0": 1.0, "F": 1e-6, "C": 1e-2, "B": 1e-2, "A": 1e-1}
# a CAN frame's record (CANR, CANT): time, id, length, the data bytes as one little-endian Q
CAN_FMT = "QIBQ"
# what LogWriter.write_can packs: a CAN_FMT record with the data's bytes as they are, the same bytes
# as their integer in Q would be
_CAN_RECORD = struct.Struct("<BBBQIB8s")


class Message:
    """One message type: its id, name, DataFlash format, columns, units and multipliers."""

    __slots__ = ("type", "name", "fmt", "columns", "units", "mults", "struct", "pack_into", "length", "scratch")

    def __init__(self, mtype: int, name: str, fmt: str, columns: str, units: str, mults: str) -> None:
        if len(name) > 4 or len(fmt) > 16 or len(columns) > 64:
            raise ValueError(f"log message {name}: name <= 4, format <= 16, columns <= 64 characters")
        n = len(columns.split(","))
        if not (len(fmt) == n == len(units) == len(mults)):
            raise ValueError(f"log message {name}: {len(fmt)} format characters, {n} columns, "
                             f"{len(units)} units, {len(mults)} multipliers: they must agree")
        self.type, self.name, self.fmt, self.columns = mtype, name, fmt, columns
        self.units, self.mults = units, mults
        self.struct = struct.Struct("<BBB" + "".join(STRUCT[c] for c in fmt))
        self.pack_into = self.struct.pack_into        # looked up once, not at each record
        self.length = self.struct.size
        self.scratch = bytearray(self.length)


class LogWriter:
    """A DataFlash log written by a thread from a ring the control loop fills."""

    def __init__(self, path: str | os.PathLike, ring_bytes: int = 1 << 20, drain_s: float = 0.05,
                 thread: bool = True) -> None:
        """``thread`` False: no writer thread; whoever owns the log calls ``drain`` (a measurement
        that must see one thread only: sil.bench's allocation count)."""
        self.path = Path(path)
        self.fd = os.open(self.path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
        self._ring = bytearray(ring_bytes)
        self._mv = memoryview(self._ring)
        self._size = ring_bytes
        # head (written by the loop) and tail (by the thread), bytes since the start; in an array so
        # that advancing them makes no int objects
        self._ix = array("q", [0, 0])
        self.counts = array("q", [0, 0, 0])        # records, dropped, bytes written to the file
        self.messages: dict[str, Message] = {}
        self._next_type = 1                        # 0 is no type to DFReader (its "none yet")
        self._drain_s = drain_s
        self._wake = threading.Event()
        self._stop = False
        self.write_error: OSError | None = None
        self._header = b""                        # the format records, written again at each new file
        self._rot_at = -1                         # ring position where the next file begins (-1: none)
        self._rot_path: Callable[[], Path] | None = None
        self.file_bytes = array("q", [0])          # bytes in the present file
        self.rotations = 0
        self._fmt = Message(FMT_TYPE, "FMT", "BBnNZ", "Type,Length,Name,Format,Columns", "-----", "-----")
        self._fmtu: Message | None = None          # FMTU, once defined (the first three have theirs below)
        self._thread = threading.Thread(target=self._drain, name="dflog", daemon=True)
        f = self._fmt                                # FMT's own FMT first, as AP_Logger writes it
        self._put(f, (FMT_TYPE, f.length, b"FMT", f.fmt.encode(), f.columns.encode()))
        self._unit = self.define("UNIT", "QbZ", "TimeUS,Id,Label", "s--", "F--")
        self._mult = self.define("MULT", "Qbd", "TimeUS,Id,Mult", "s--", "F--")
        self._fmtu = self.define("FMTU", "QBNN", "TimeUS,FmtType,UnitIds,MultIds", "s---", "F---")
        for k, label in UNITS.items():
            self.write(self._unit, 0, ord(k), label.encode())
        for k, mult in MULTS.items():
            self.write(self._mult, 0, ord(k), mult)
        for m in (self._unit, self._mult, self._fmtu):
            self._write_fmtu(m)
        if thread:
            self._thread.start()

    def drain(self) -> None:
        """Write what is in the ring now, in the caller's thread (a log without its writer thread)."""
        self._flush_ring()

    # ------------------------------------------------------------------ set-up (not in the loop)
    def define(self, name: str, fmt: str, columns: str, units: str, mults: str) -> Message:
        """A new message type, its FMT and FMTU written at once (before the records that use it)."""
        if name in self.messages:
            raise ValueError(f"log message {name} defined twice")
        while self._next_type in (FMT_TYPE,) or self._next_type in {m.type for m in self.messages.values()}:
            self._next_type += 1
        if self._next_type > 255:
            raise ValueError("more than 255 log message types")
        m = Message(self._next_type, name, fmt, columns, units, mults)
        self.messages[name] = m
        self._put(self._fmt, (m.type, m.length, name.encode(), fmt.encode(), columns.encode()))
        if self._fmtu is not None:
            self._write_fmtu(m)
        return m

    def seal_header(self) -> None:
        """The records written so far (FMT, UNIT, MULT, FMTU of every message) are the header each
        new file of a rotation starts with. Call once every message is defined."""
        self._header = bytes(self._ring[:self._ix[0]])

    def rotate(self, next_path: Callable[[], Path]) -> bool:
        """From the next record on, a new file: the thread finishes this one up to here, opens
        ``next_path()``, writes the header, goes on. False if a rotation is still under way."""
        if self._rot_at >= 0 or not self._header:
            return False
        self._rot_path = next_path
        self._rot_at = self._ix[0]
        self._wake.set()
        return True

    def _write_fmtu(self, m: Message) -> None:
        assert self._fmtu is not None
        self.write(self._fmtu, 0, m.type, m.units.encode(), m.mults.encode())

    # ------------------------------------------------------------------ the loop's side
    def write(self, m: Message, *values: object) -> bool:
        """One record of ``m``; False (and counted) if the ring had no room for it."""
        return self._put(m, values)

    def write_can(self, m: Message, t_us: int, frame_id: int, data: bytes | bytearray | memoryview) -> bool:
        """A record of a CAN frame (``CAN_FMT``: CANR, CANT) with its data as they came: the bytes
        ``write`` would put (the Data field's ``Q`` is the frame's 8 bytes little-endian, fewer bytes
        zero-filled), without making the integer. Most of a tick's records (a lockstep step's ~17
        frames)."""
        ix = self._ix
        n = m.length
        if n != _CAN_RECORD.size:
            raise ValueError(f"log message {m.name}: write_can takes a {CAN_FMT} message, not {m.fmt}")
        size = self._size
        h = ix[0] % size
        if ix[0] - ix[1] + n > size or size - h < n:     # full (counted), or across the end
            return self._put(m, (t_us, frame_id, len(data), int.from_bytes(bytes(data[:8]), "little")))
        try:
            _CAN_RECORD.pack_into(self._ring, h, HEAD1, HEAD2, m.type, t_us, frame_id, len(data), data)
        except struct.error as exc:
            raise ValueError(f"log message {m.name}: {exc} (values {(t_us, frame_id, bytes(data))!r})") from None
        ix[0] += n
        self.counts[0] += 1
        return True

    def _put(self, m: Message, values: Sequence[object]) -> bool:
        ix = self._ix
        n = m.length
        if ix[0] - ix[1] + n > self._size:
            self.counts[1] += 1
            return False
        h = ix[0] % self._size
        first = self._size - h
        try:
            if first >= n:                  # room up to the ring's end: packed in place
                m.pack_into(self._ring, h, HEAD1, HEAD2, m.type, *values)
            else:                           # across its end: packed aside, copied in two pieces
                m.pack_into(m.scratch, 0, HEAD1, HEAD2, m.type, *values)
                mv = self._mv
                mv[h:] = m.scratch[:first]
                mv[:n - first] = m.scratch[first:]
        except struct.error as exc:
            raise ValueError(f"log message {m.name}: {exc} (values {values!r})") from None
        ix[0] += n
        self.counts[0] += 1
        return True

    # ------------------------------------------------------------------ the thread
    def _drain(self) -> None:
        while True:
            self._wake.wait(self._drain_s)
            self._wake.clear()
            self._flush_ring()
            if self._stop:
                self._flush_ring()
                return

    def _flush_ring(self) -> None:
        ix, size, mv = self._ix, self._size, self._mv
        while self.write_error is None:
            head, tail = ix[0], ix[1]
            rot = self._rot_at
            stop = rot if 0 <= rot < head else head
            while tail < stop and self.write_error is None:
                t = tail % size
                end = min(size, t + (stop - tail))
                try:
                    done = os.write(self.fd, mv[t:end])
                except OSError as exc:           # a full or failed disk: stop writing, keep counting
                    self.write_error = exc
                    return
                tail += done
                ix[1] = tail
                self.counts[2] += done
                self.file_bytes[0] += done
            if rot < 0 or tail < rot:
                return
            self._next_file()

    def _next_file(self) -> None:
        """In the thread: close this file, open the next, write the header."""
        try:
            os.fsync(self.fd)
            os.close(self.fd)
            assert self._rot_path is not None
            self.path = self._rot_path()
            self.fd = os.open(self.path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
            os.write(self.fd, self._header)
            self.file_bytes[0] = len(self._header)
            self.rotations += 1
        except OSError as exc:
            self.write_error = exc
        self._rot_path = None
        self._rot_at = -1

    def close(self) -> None:
        """Drain what is in the ring, then close the file (at exit, after the last tick); again: nothing."""
        if self.fd < 0:
            return
        if self._thread.is_alive():
            self._stop = True
            self._wake.set()
            self._thread.join()
        else:
            self._flush_ring()
        try:
            os.fsync(self.fd)
        except OSError:
            pass
        os.close(self.fd)
        self.fd = -1

    @property
    def records(self) -> int:
        return self.counts[0]

    @property
    def dropped(self) -> int:
        return self.counts[1]


def read(path: str | os.PathLike, names: Sequence[str] | None = None) -> list[tuple[str, tuple]]:
    """The records of a DataFlash log, in order, as (name, values) with ``n``/``N``/``Z`` fields
    as bytes without their padding; only ``names`` if given. A record cut short at the end (a kill,
    a power loss) ends the log; bytes that are not a record are skipped to the next header, as
    DFReader does."""
    data = Path(path).read_bytes()
    fmts: dict[int, tuple[str, struct.Struct, tuple[int, ...]]] = {}
    fmt0 = struct.Struct("<BB4s16s64s")
    want = set(names) if names is not None else None
    out: list[tuple[str, tuple]] = []
    i, n = 0, len(data)
    while i + 3 <= n:
        if data[i] != HEAD1 or data[i + 1] != HEAD2:
            i += 1
            continue
        mtype = data[i + 2]
        if mtype == FMT_TYPE:
            if i + 3 + fmt0.size > n:
                break
            t, length, name, fmt, cols = fmt0.unpack_from(data, i + 3)
            fmt_s = fmt.rstrip(b"\0").decode()
            st = struct.Struct("<" + "".join(STRUCT[c] for c in fmt_s))
            text = tuple(k for k, c in enumerate(fmt_s) if c in "nNZ")
            fmts[t] = (name.rstrip(b"\0").decode(), st, text)
            i += 3 + fmt0.size
            continue
        entry = fmts.get(mtype)
        if entry is None:
            i += 1
            continue
        name, st, text = entry
        if i + 3 + st.size > n:
            break
        if want is None or name in want:
            vals = st.unpack_from(data, i + 3)
            if text:
                v = list(vals)
                for k in text:
                    v[k] = v[k].rstrip(b"\0")
                vals = tuple(v)
            out.append((name, vals))
        i += 3 + st.size
    return out

