"""The DataFlash log writer (autopilot/dflog.py): pymavlink's DFReader reads what it writes, with
units; a full ring drops and counts, never blocks; a file cut mid-record reads back to its last
whole record."""

import os

import pytest
from pymavlink import DFReader

from autopilot.dflog import LogWriter


def _read(path):
    r = DFReader.DFReader_binary(str(path))
    out = []
    while True:
        m = r.recv_msg()
        if m is None:
            return r, out
        out.append(m)


def test_dfreader_reads_the_records_with_their_units(tmp_path):
    p = tmp_path / "a.bin"
    log = LogWriter(p)
    dpth = log.define("DPTH", "Qff", "TimeUS,DSet,Depth", "smm", "F00")
    note = log.define("MSG", "QZ", "TimeUS,Message", "s-", "F-")
    for k in range(100):
        assert log.write(dpth, k * 20_000, 20.0, 20.0 + 0.01 * k)
    log.write(note, 2_000_000, b"surfaced")
    log.close()
    r, msgs = _read(p)
    d = [m for m in msgs if m.get_type() == "DPTH"]
    assert len(d) == 100 and d[-1].TimeUS == 99 * 20_000
    assert d[-1].Depth == pytest.approx(20.99, abs=1e-5)
    assert [m.Message for m in msgs if m.get_type() == "MSG"] == ["surfaced"]
    fmt = r.formats[r.name_to_id["DPTH"]]
    assert fmt.units[1] == "m"                       # FMTU and UNIT: the field's unit
    assert log.records == 100 + 1 + len([m for m in msgs if m.get_type() in ("FMT", "UNIT", "MULT", "FMTU")])


def test_a_full_ring_drops_and_counts_and_never_blocks(tmp_path):
    p = tmp_path / "b.bin"
    log = LogWriter(p, ring_bytes=4096, drain_s=3600.0)     # a thread that never drains in time
    m = log.define("BIG", "QZ", "TimeUS,Text", "s-", "F-")
    ok = sum(log.write(m, k, b"x" * 60) for k in range(200))
    assert 0 < ok < 200 and log.dropped == 200 - ok
    log.close()
    _, msgs = _read(p)
    assert len([x for x in msgs if x.get_type() == "BIG"]) == ok     # what was kept is whole


def test_a_log_cut_mid_record_reads_to_its_last_whole_record(tmp_path):
    p = tmp_path / "c.bin"
    log = LogWriter(p)
    m = log.define("DPTH", "Qff", "TimeUS,DSet,Depth", "smm", "F00")
    for k in range(50):
        log.write(m, k, 1.0, 2.0)
    log.close()
    size = os.path.getsize(p)
    with open(p, "r+b") as f:                        # power lost in the middle of the last record
        f.truncate(size - 5)
    _, msgs = _read(p)
    assert [x.TimeUS for x in msgs if x.get_type() == "DPTH"] == list(range(49))


def test_the_autopilots_flight_log_holds_what_it_received_decided_and_sent(tmp_path):
    from autopilot.core import Autopilot, load_config
    from autopilot.flightlog import FlightLog
    from autopilot.gcs.params import ParamTable
    from sil.bench import _NullPort

    cfg = load_config()
    ap = Autopilot(cfg, _NullPort(), lockstep=True)
    s = ap.sensors
    s.mark_valid()
    s.depth, s.u, s.t_depth, s.t_rx = 20.0, 1.5, 0, 0
    log = FlightLog(tmp_path / "f.bin")
    ap.attach_log(log)
    log.start(ap, "test", "0" * 64, list(ParamTable().values(cfg).items()))
    ap.hold_depth(25.0, 0.0, 1.5)
    ap.io.handle(0x101, bytes(8), 0)                  # a frame received (NAV_DEPTH)
    now = 0
    for _ in range(300):                              # 3 s at 100 Hz
        now += 10_000
        ap.tick(now)
        ap.after_tick()
    log.close()
    _, msgs = _read(tmp_path / "f.bin")
    by = {}
    for m in msgs:
        by.setdefault(m.get_type(), []).append(m)
    assert len(by["PARM"]) == len(ParamTable())
    assert by["VER"][0].Version == "test"
    assert by["CANR"][0].Id == 0x101
    ctun = by["CTUN"]
    rate = next(t["rate_hz"] for t in cfg["tasks"] if t["name"] == "attitude")
    assert abs(len(ctun) - 3 * rate) <= 1
    assert ctun[-1].DSet == pytest.approx(ap.targets.depth, abs=1e-5) and ctun[-1].D == pytest.approx(20.0)
    assert by["ACT"] and by["NAV"] and by["PM"] and by["CANT"]
    assert any("mode depth" in m.Message for m in by["MSG"]) and by["MODE"][0].ModeNum == 1
    assert log.dropped == 0


def test_a_new_log_at_each_arming_and_beyond_its_size_each_readable_alone(tmp_path):
    from autopilot.core import Autopilot, load_config
    from autopilot.flightlog import FlightLog, next_log_path
    from autopilot.gcs.params import ParamTable
    from sil.bench import _NullPort

    cfg = load_config()
    ap = Autopilot(cfg, _NullPort(), lockstep=True)
    ap.sensors.mark_valid()
    d = tmp_path / "logs"
    log = FlightLog(next_log_path(d), directory=d, max_file_bytes=100_000, max_files=3)
    ap.attach_log(log)
    log.start(ap, "test", "0" * 64, list(ParamTable().values(cfg).items()))
    now = 0

    def run(n):
        nonlocal now
        for _ in range(n):
            now += 10_000
            ap.tick(now)
            ap.after_tick()

    run(50)
    ap.arm(False, "test")
    run(50)
    ap.arm(True, "test")                      # a new log
    run(50)
    _wait_rotated(log, 1)
    for _ in range(20):                       # 20 s, a second at a time, each drained to its file as
        run(100)                              # it would be in real time: beyond 100 kB, a new file
        _wait_drained(log)
    log.close()
    files = sorted(p.name for p in d.glob("*.BIN"))
    assert log.w.rotations >= 3 and len(files) == 3           # the oldest removed: 3 kept
    assert (d / "LASTLOG.TXT").read_text().strip() == str(int(files[-1][:8]))
    for f in files:                            # each file starts with the formats, then VER and PARM
        _, msgs = _read(d / f)
        names = [m.get_type() for m in msgs]
        assert names.count("VER") == 1 and names.count("PARM") == len(ParamTable()), f
        assert "CTUN" in names or f == files[-1]


def _wait_drained(log):
    import time
    t0 = time.monotonic()
    w = log.w
    while w._ix[1] < w._ix[0] or w._rot_at >= 0:
        w._wake.set()
        assert time.monotonic() - t0 < 30.0, "the writer thread did not drain"
        time.sleep(0.005)


def _wait_rotated(log, n):
    import time
    t0 = time.monotonic()
    while log.w.rotations < n:                 # the writer thread makes the switch
        assert time.monotonic() - t0 < 30.0, "the writer thread did not rotate"
        time.sleep(0.01)


@pytest.mark.parametrize("ring", [1 << 20, 4096 + 24 * 3 + 7])
def test_a_can_record_from_the_frames_bytes_is_the_record_of_its_integer(tmp_path, ring):
    """write_can packs the data bytes as they are; the file holds what write() makes of the same
    frame with its data as a little-endian integer (8 bytes, and fewer zero-filled), also where
    a record crosses the ring's end (the small ring)."""
    from autopilot.dflog import CAN_FMT

    frames = [(0x101, bytes(range(1, 9))), (0x80, b"\xff" * 8), (0x7FF, b"\x01\x02\x03"), (0x10, b"")]
    paths = []
    for how in ("bytes", "int"):
        p = tmp_path / f"{how}.bin"
        log = LogWriter(p, ring_bytes=ring, thread=False)
        m = log.define("CANR", CAN_FMT, "TimeUS,Id,Len,Data", "s---", "F---")
        for k in range(400):
            fid, data = frames[k % len(frames)]
            t = 20_000 * k + (1 << 40)
            if how == "bytes":
                assert log.write_can(m, t, fid, bytearray(data) if k % 2 else data)
            else:
                assert log.write(m, t, fid, len(data), int.from_bytes(data, "little"))
            log.drain()
        log.close()
        paths.append(p)
    assert paths[0].read_bytes() == paths[1].read_bytes()
    _, msgs = _read(paths[0])
    got = [(x.Id, x.Len, x.Data) for x in msgs if x.get_type() == "CANR"][:4]
    assert got == [(fid, len(d), int.from_bytes(d, "little")) for fid, d in frames]
    # another message's layout is refused, not written as a CAN record of the wrong length
    log = LogWriter(tmp_path / "other.bin", thread=False)
    other = log.define("DPTH", "Qff", "TimeUS,DSet,Depth", "smm", "F00")
    with pytest.raises(ValueError, match="write_can takes a QIBQ message, not Qff"):
        log.write_can(other, 0, 0x101, b"\x01")
    log.close()
