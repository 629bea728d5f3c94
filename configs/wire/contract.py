"""The wire contract (``configs/can/auv.dbc``) compiled for allocation-free encode and decode.

cantools reads and checks the DBC (once: its description, ``auv.dbc.json`` beside it, is what a
node starts from while the DBC is unchanged); each frame is then compiled to one precompiled
``struct.Struct`` over its byte-aligned little-endian signals, with the scale, offset and raw
range of every signal. In the loop, ``encode_into`` writes a preallocated ``bytearray`` and
``decode_into`` fills a preallocated list: no dicts, no new containers per frame.

Both the autopilot and the plant import this module (they never import each other).
"""

from __future__ import annotations

import hashlib
import json
import math
import struct
from pathlib import Path

from configs import CONFIG_DIR
from configs.native import active as native_active
from configs.wire.e2e import MAX_DELTA, RESYNC_FRAMES, crc8

# from the configs package (never compiled), not this module: a native build of it lies elsewhere
DBC_PATH = CONFIG_DIR / "can" / "auv.dbc"

_CODES = {(8, False): "B", (8, True): "b", (16, False): "H", (16, True): "h", (32, False): "I", (32, True): "i"}


class ContractError(ValueError):
    """The DBC file breaks a rule of the compiled codec."""


class FrameCodec:
    """One frame of the contract: name, id, length and its signals in wire order."""

    __slots__ = ("name", "frame_id", "length", "names", "index", "scales", "offsets", "raw_min", "raw_max",
                 "units", "_struct", "_raw", "sender", "comment", "_fast_encode", "_fast_decode", "_native", "e2e",
                 "e2e_counter", "tx_counter", "rx_last", "rx_cand", "rx_cand_n", "e2e_stats", "choices",
                 "harness_only")

    def __init__(self, frame: dict) -> None:     # one frame of a description (describe())
        self.name = frame["name"]
        self.frame_id = frame["frame_id"]
        self.length = frame["length"]
        self.sender = frame["sender"]
        self.comment = frame["comment"]
        if frame["extended"]:
            raise ContractError(f"{self.name}: extended ids are not used on this bus")
        sigs = sorted(frame["signals"], key=lambda s: s["start"])
        fmt = "<"
        pos = 0
        names, scales, offsets, lo, hi, units = [], [], [], [], [], []
        for s in sigs:
            start, length, signed = s["start"], s["length"], s["signed"]
            if not s["little_endian"] or start % 8 or (length, signed) not in _CODES:
                raise ContractError(f"{self.name}.{s['name']}: signals must be byte-aligned little-endian 8/16/32 bit")
            if s["multiplexed"]:
                raise ContractError(f"{self.name}.{s['name']}: multiplexed signals are not supported")
            if start < pos:
                raise ContractError(f"{self.name}.{s['name']}: overlaps the previous signal")
            fmt += "x" * ((start - pos) // 8) + _CODES[(length, signed)]
            pos = start + length
            names.append(s["name"])
            scales.append(float(s["scale"]))
            offsets.append(float(s["offset"]))
            if signed:
                lo.append(-(1 << (length - 1)))
                hi.append((1 << (length - 1)) - 1)
            else:
                lo.append(0)
                hi.append((1 << length) - 1)
            units.append(s["unit"])
        if pos > 8 * self.length:
            raise ContractError(f"{self.name}: signals run past its length {self.length}")
        fmt += "x" * (self.length - pos // 8)
        self._struct = struct.Struct(fmt)
        self.names = tuple(names)
        self.index = {n: i for i, n in enumerate(names)}
        self.scales = tuple(scales)
        self.offsets = tuple(offsets)
        self.raw_min = tuple(lo)
        self.raw_max = tuple(hi)
        self.units = tuple(units)
        self._raw = [0] * len(names)
        # a frame of the simulation's truth, for the harness only (BA_ "HarnessOnly"): no node of a
        # vehicle may take it (the autopilot's allow-list refuses it)
        self.harness_only = bool(frame["harness_only"])
        # the DBC's value tables (VAL_): signal -> {name: raw value}
        self.choices = {s["name"]: dict(s["choices"]) for s in sigs if s["choices"]}
        self._fast_encode, self._fast_decode = self._compile()
        # compiled (configs/native.py), a loop over the signals is faster than calling the generated
        # Python functions; the same operations in the same order (bit for bit: tests/sil/test_native.py)
        self._native = native_active()
        # end-to-end protection (configs/wire/e2e.py): the last signal e2e_crc, after e2e_counter or alone
        self.e2e = bool(names) and names[-1] == "e2e_crc"
        self.e2e_counter = self.e2e and len(names) > 1 and names[-2] == "e2e_counter"
        for i, n in enumerate(names):
            if n in ("e2e_crc", "e2e_counter"):
                want = self.length - (1 if n == "e2e_crc" else 2)
                sig = sigs[i]
                if not self.e2e or sig["length"] != 8 or sig["signed"] or sig["start"] != 8 * want or \
                        (n == "e2e_counter" and not self.e2e_counter):
                    raise ContractError(f"{self.name}.{n}: E2E signals are the frame's last bytes, unsigned 8 bit: "
                                        f"e2e_counter (optional) then e2e_crc")
        self.tx_counter = 0
        self.rx_last = -1
        self.rx_cand = -1        # a sequence out of step with the taken one: taken up if it goes on
        self.rx_cand_n = 0       # ... for RESYNC_FRAMES frames in a row
        # crc: CRC failed; repeated: the counter did not move (a frame sent twice); sequence: the
        # counter jumped beyond MAX_DELTA (two senders, or a sender restarted); lost: frames skipped
        self.e2e_stats = {"crc": 0, "repeated": 0, "sequence": 0, "lost": 0} if self.e2e else None

    def _compile(self) -> tuple:
        """Straight-line encode/decode functions with this frame's constants inlined.

        Only numbers (``repr`` of floats) go into the generated source; names stay out.
        """
        n = len(self.names)
        enc_terms = ", ".join(f"_r((v[{i}] - {self.offsets[i]!r}) / {self.scales[i]!r})" for i in range(n))
        dec_terms = ", ".join(f"u[{i}] * {self.scales[i]!r} + {self.offsets[i]!r}" for i in range(n))
        src = (f"def enc(v, buf, _p=pack_into, _r=round):\n    _p(buf, 0, {enc_terms})\n"
               f"def dec(data, out, _u=unpack_from):\n    u = _u(data)\n    out[:] = ({dec_terms},)\n")
        ns: dict = {"pack_into": self._struct.pack_into, "unpack_from": self._struct.unpack_from}
        exec(compile(src, f"<codec {self.name}>", "exec"), ns)  # noqa: S102 - numeric constants only
        return ns["enc"], ns["dec"]

    def encode_into(self, values: list[float], buf: bytearray) -> bool:
        """Write ``values`` (physical units, wire order) into ``buf``; clamps to the wire range.

        Returns False if a value was non-finite (sent as 0) so the caller can count it.
        """
        try:
            if self._native:
                self._encode_loop(values, buf)
            else:
                self._fast_encode(values, buf)
            ok = True
        except (ValueError, OverflowError, struct.error):
            ok = self._encode_checked(values, buf)
        if self.e2e:
            n = self.length - 1
            if self.e2e_counter:
                buf[n - 1] = self.tx_counter
                self.tx_counter = (self.tx_counter + 1) & 0xFF
            buf[n] = crc8(self.frame_id, buf, n)
        return ok

    def _encode_loop(self, values: list[float], buf: bytearray) -> None:
        """What the generated ``enc`` does, as a loop (the native build's)."""
        raw = self._raw
        sc, off = self.scales, self.offsets
        for i in range(len(raw)):
            raw[i] = round((values[i] - off[i]) / sc[i])
        self._struct.pack_into(buf, 0, *raw)

    def _decode_loop(self, data: bytes | bytearray | memoryview, out: list[float]) -> None:
        """What the generated ``dec`` does, as a loop (the native build's)."""
        u = self._struct.unpack_from(data)
        sc, off = self.scales, self.offsets
        for i in range(len(u)):
            out[i] = u[i] * sc[i] + off[i]

    def _encode_checked(self, values: list[float], buf: bytearray) -> bool:
        raw = self._raw
        ok = True
        lo, hi, sc, off = self.raw_min, self.raw_max, self.scales, self.offsets
        for i in range(len(raw)):
            v = values[i]
            if v != v or v in (math.inf, -math.inf):
                raw[i] = 0
                ok = False
                continue
            r = round((v - off[i]) / sc[i])
            raw[i] = lo[i] if r < lo[i] else (hi[i] if r > hi[i] else r)
        self._struct.pack_into(buf, 0, *raw)
        return ok

    def decode_into(self, data: bytes | bytearray | memoryview, out: list[float]) -> bool:
        """Fill ``out`` (wire order) from ``data``; False (and ``out`` untouched) on a wrong length."""
        if len(data) != self.length:
            return False
        if self.e2e and not self._e2e_check(data):
            return False
        if self._native:
            self._decode_loop(data, out)
        else:
            self._fast_decode(data, out)
        return True

    def decode_logged(self, data: int, length: int, out: list[float]) -> bool:
        """Fill ``out`` from a frame as a flight log holds it (its bytes as a little-endian integer):
        no E2E check, no receive state changed (a reader of a log, not a receiver). False on a
        wrong length."""
        if length != self.length:
            return False
        self._fast_decode(int(data).to_bytes(8, "little")[:length], out)
        return True

    def _e2e_check(self, data: bytes | bytearray | memoryview) -> bool:
        """The CRC, then the counter: True if the frame is to be taken (counted otherwise)."""
        n = self.length - 1
        st = self.e2e_stats
        assert st is not None                # only a protected frame (self.e2e) is checked
        if data[n] != crc8(self.frame_id, data, n):
            st["crc"] += 1
            return False
        if not self.e2e_counter:
            return True
        c = data[n - 1]
        last = self.rx_last
        if last < 0:
            self.rx_last = c
            return True
        d = (c - last) & 0xFF
        if d == 0:
            st["repeated"] += 1
            return False
        if d > MAX_DELTA:
            # out of step with the sequence taken: another sender, or this one restarted. Dropped;
            # a sequence is taken up only after RESYNC_FRAMES of it in a row with no frame of the
            # taken sequence between (a restarted sender), so a second sender interleaved with the
            # first is ignored and the taken one keeps its place
            cand = self.rx_cand
            st["sequence"] += 1
            if cand >= 0 and 0 < ((c - cand) & 0xFF) <= MAX_DELTA:
                self.rx_cand_n += 1
                if self.rx_cand_n >= RESYNC_FRAMES:
                    self.rx_last = c
                    self.rx_cand = -1
                    return True
            else:
                self.rx_cand_n = 1
            self.rx_cand = c
            return False
        if d > 1:
            st["lost"] += d - 1
        self.rx_last = c
        self.rx_cand = -1                    # "in a row" means no frame of the taken one between
        return True

    def e2e_errors(self) -> int:
        """CRC, repeat and sequence errors so far (frames dropped by the E2E check)."""
        st = self.e2e_stats
        return st["crc"] + st["repeated"] + st["sequence"] if st is not None else 0

    def new_buffer(self) -> bytearray:
        return bytearray(self.length)

    def new_values(self) -> list[float]:
        return [0.0] * len(self.names)


def e2e_errors(codecs: tuple[FrameCodec, ...]) -> int:
    """Frames of the protected ``codecs`` dropped by their E2E check so far (CRC, repeat, sequence)."""
    n = 0
    for cod in codecs:
        n += cod.e2e_errors()
    return n


def describe(path: str | Path = DBC_PATH) -> dict:
    """What the contract takes from a DBC, read and checked by cantools: each frame (name, id,
    length, sender, comment, HarnessOnly) and its signals (start, length, byte order, sign, scale,
    offset, unit, value table), in the file's order, with the SHA-256 of the file's bytes.

    ``scripts/describe_dbc.py`` writes it beside the DBC (``auv.dbc.json``): a node then starts
    from it without importing cantools (a tenth of a second of each process' start-up), for as long
    as the DBC's bytes are the ones described; tests/wire/test_contract.py checks the committed
    description is this function's."""
    path = Path(path)
    try:
        raw = path.read_bytes()
        import cantools  # only to read a DBC that has no description of its bytes

        db = cantools.database.load_file(str(path), strict=True)
    except Exception as exc:  # cantools raises several types for a bad file
        raise ContractError(f"{path}: {exc}") from exc
    if not isinstance(db, cantools.database.can.Database):
        raise ContractError(f"{path}: not a CAN database (a DBC)")
    frames = []
    for m in db.messages:
        mattrs = m.dbc.attributes if m.dbc is not None else {}
        frames.append({
            "name": m.name, "frame_id": m.frame_id, "length": m.length,
            "sender": m.senders[0] if m.senders else "", "comment": m.comment or "",
            "extended": bool(m.is_extended_frame),
            # BA_ "HarnessOnly" set on the message (0, its BA_DEF_DEF_, otherwise)
            "harness_only": bool(mattrs["HarnessOnly"].value) if "HarnessOnly" in mattrs else False,
            "signals": [{"name": s.name, "start": s.start, "length": s.length,
                         "little_endian": s.byte_order == "little_endian", "signed": bool(s.is_signed),
                         "multiplexed": bool(s.is_multiplexer or s.multiplexer_ids),
                         "scale": float(s.scale), "offset": float(s.offset), "unit": s.unit or "",
                         "choices": {str(n): int(v) for v, n in (s.choices or {}).items()}}
                        for s in m.signals]})
    return {"dbc_sha256": hashlib.sha256(raw).hexdigest(), "frames": frames}


def description_path(path: str | Path) -> Path:
    """Where the description of the DBC ``path`` lies: beside it, ``NAME.dbc.json``."""
    p = Path(path)
    return p.with_name(p.name + ".json")


def _described(path: Path) -> dict | None:
    """The description beside ``path`` if it is of the DBC's bytes as they are now; else None."""
    try:
        raw = path.read_bytes()
        with open(description_path(path), encoding="utf-8") as fh:
            desc = json.load(fh)
    except (OSError, ValueError):
        return None
    if not isinstance(desc, dict) or desc.get("dbc_sha256") != hashlib.sha256(raw).hexdigest():
        return None
    return desc


class Contract:
    """Every frame of the DBC, by name and by id."""

    def __init__(self, path: str | Path = DBC_PATH) -> None:
        self.path = Path(path)
        desc = _described(self.path)
        # "description": from NAME.dbc.json (the DBC unchanged since it was written); "cantools": read anew
        self.source = "description" if desc is not None else "cantools"
        if desc is None:
            desc = describe(self.path)
        self.frames = {f["name"]: FrameCodec(f) for f in desc["frames"]}
        self.by_id = {c.frame_id: c for c in self.frames.values()}
        if len(self.by_id) != len(self.frames):
            raise ContractError(f"{self.path}: two frames share an id")

    def __getitem__(self, name: str) -> FrameCodec:
        return self.frames[name]

    def choices(self, frame: str, signal: str) -> dict[str, int]:
        """The named values of an enumerated signal, from its value table in the DBC (``VAL_``)."""
        table = self.frames[frame].choices.get(signal)
        if not table:
            raise ContractError(f"{self.path}: {frame}.{signal} has no value table (VAL_) naming its values")
        return dict(table)

    def bits(self, frame: str, signal: str) -> dict[str, int]:
        """The named bits of a bit-field signal, from its value table in the DBC (``VAL_``): the one
        place their names are written. Every value must be a single bit."""
        table = self.choices(frame, signal)
        for name, v in table.items():
            if v <= 0 or v & (v - 1):
                raise ContractError(f"{self.path}: {frame}.{signal} value {name}={v} is not a single bit")
        return table

    def harness_only(self) -> frozenset[int]:
        """Frame ids of the simulation's truth (BA_ "HarnessOnly"): for the harness and its records."""
        return frozenset(c.frame_id for c in self.frames.values() if c.harness_only)

    def ids_sent_by(self, node: str) -> frozenset[int]:
        """Frame ids whose sender is ``node`` (allow-lists and bridge filters)."""
        return frozenset(c.frame_id for c in self.frames.values() if c.sender == node)
