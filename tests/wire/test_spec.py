import pytest

from configs.wire import BusSpecError, parse


@pytest.mark.parametrize("spec,kw", [
    ("socketcan:vcan0", {"interface": "socketcan", "channel": "vcan0"}),
    ("virtual:sim", {"interface": "virtual", "channel": "sim"}),
    ("socketcand:127.0.0.1:29536", {"interface": "socketcand", "host": "127.0.0.1", "port": 29536,
                                    "channel": "vcan0", "tcp_tune": True}),
    ("auvbus:127.0.0.1:29537/can1", {"interface": "auvbus", "host": "127.0.0.1", "port": 29537, "channel": "can1"}),
    ("auvbus:/tmp/x.sock", {"interface": "auvbus", "path": "/tmp/x.sock", "channel": "vcan0"}),
    ("auvbus:[::1]:29537", {"interface": "auvbus", "host": "::1", "port": 29537, "channel": "vcan0"}),
    ("slcan:/dev/ttyACM0@500000", {"interface": "slcan", "channel": "/dev/ttyACM0", "bitrate": 500000}),
])
def test_parse(spec, kw):
    assert parse(spec) == kw


@pytest.mark.parametrize("spec,msg", [("vcan0", "expected INTERFACE"), ("socketcand:host", "HOST:PORT"),
                                      ("socketcand:h:x", "not a number"), ("auvbus:h:70000", "out of range"),
                                      ("slcan:/dev/x@fast", "bitrate"), (":x", "empty")])
def test_bad_specs(spec, msg):
    with pytest.raises(BusSpecError, match=msg):
        parse(spec)


def test_two_frames_of_one_id_in_a_batch_both_arrive():
    """The forward sonar sends one NAV_FORWARD per beam in one batch: each must arrive with its own
    contents (the port reuses one message object per id, which had sent the last beam three times)."""
    import can

    from configs.wire import CanPort

    a = can.Bus(interface="virtual", channel="same-id-batch", receive_own_messages=False)
    b = can.Bus(interface="virtual", channel="same-id-batch", receive_own_messages=False)
    try:
        tx, rx = CanPort(a, [0x108]), CanPort(b)
        bufs = [bytearray([i, 1, 2, 3, 4]) for i in range(3)]
        for buf in bufs:
            tx.send(0x108, buf)
        tx.flush()
        got = [rx.recv(1.0) for _ in range(3)]
        assert [(fid, bytes(d)) for fid, d in got] == [(0x108, bytes(buf)) for buf in bufs]
    finally:
        a.shutdown()
        b.shutdown()
