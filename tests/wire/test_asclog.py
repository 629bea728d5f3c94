"""The fast ASC writer writes what python-can's ASCWriter writes, line for line, and python-can reads it."""

import random

import can

from configs.wire.asclog import AscFrameWriter


def test_the_fast_writer_writes_python_cans_lines(tmp_path):
    rng = random.Random(7)
    frames = [(0.0, 0x7FF, b"", True)] + [
        (round(0.02 * i + rng.random() * 1e-3, 9), rng.randrange(0x800),
         bytes(rng.randrange(256) for _ in range(rng.randrange(9))), rng.random() < 0.5) for i in range(1, 3000)]
    frames.append((1e6 + 0.5, 0x001, bytes(8), False))          # far into a long run
    ours, theirs = tmp_path / "ours.asc", tmp_path / "theirs.asc"
    w = AscFrameWriter(str(ours), "vcan0")
    ref = can.ASCWriter(str(theirs))
    for t, fid, data, rx in frames:
        w.frame(t, fid, data, rx)
        ref.on_message_received(can.Message(timestamp=t, arbitration_id=fid, is_extended_id=False, data=data,
                                            is_rx=rx, channel="vcan0"))
    w.stop()
    ref.stop()
    a, b = ours.read_text().splitlines(), theirs.read_text().splitlines()
    assert len(a) == len(b) == len(frames) + 6
    # line 1 is the file's creation date (the wall clock); everything after it is the same
    assert a[0].startswith("date ") and b[0].startswith("date ")
    assert a[1:] == b[1:]
    back = list(can.LogReader(str(ours)))
    assert [(m.arbitration_id, bytes(m.data), m.is_rx) for m in back] == [(f, d, r) for _, f, d, r in frames]


def test_a_logging_port_writes_python_cans_asc_lines(tmp_path):
    """The port writes its .asc lines itself after the first (compiled in the native build): the
    same lines as python-can's ASCWriter given the same frames, sent and received, in a log whose
    first frame is late in the run (its times are relative to that frame)."""
    from configs.wire import LocalLink, LoggingPort

    link = LocalLink()
    t = {"now": 0.0}
    ours, theirs = tmp_path / "ours.asc", tmp_path / "theirs.asc"
    port = LoggingPort(link.a, str(ours), lambda: t["now"])
    ref = can.ASCWriter(str(theirs))
    rng = random.Random(3)
    for k in range(500):
        t["now"] = 12.5 + 0.02 * k
        fid, data = rng.randrange(0x800), bytes(rng.randrange(256) for _ in range(rng.randrange(9)))
        port.send(fid, data)
        port.flush()
        ref.on_message_received(can.Message(timestamp=t["now"], arbitration_id=fid, is_extended_id=False,
                                            data=data, is_rx=False, channel="vcan0"))
        back = bytes(rng.randrange(256) for _ in range(8))
        link.b.send(0x123, back)
        link.b.flush()
        assert port.recv(0.0) == (0x123, back)
        ref.on_message_received(can.Message(timestamp=t["now"], arbitration_id=0x123, is_extended_id=False,
                                            data=back, is_rx=True, channel="vcan0"))
    port.close()
    ref.stop()
    a, b = ours.read_text().splitlines(), theirs.read_text().splitlines()
    assert len(a) == len(b) == 1000 + 6
    assert a[1:] == b[1:]           # line 1: the file's creation date (the wall clock)
