"""Bus conformance: the same checks against every bus this machine has.

The software bus (auvbus over TCP and a Unix socket, and socketcand through python-can's own
client) and python-can's virtual bus always run; ``socketcan:vcan0`` runs where vcan0 exists
and skips with the reason otherwise (VCAN_REQUIRED=1 makes that a failure).
"""

import os
import socket

import can
import pytest

from configs.wire import open_bus


def _vcan_available() -> str | None:
    try:
        s = socket.socket(socket.AF_CAN, socket.SOCK_RAW, socket.CAN_RAW)
    except (AttributeError, OSError) as exc:
        return f"no kernel CAN here ({exc.__class__.__name__}: {exc})"
    try:
        s.bind(("vcan0",))
    except OSError as exc:
        return f"vcan0 is not up ({exc}); scripts/vcan-up.sh creates it"
    finally:
        s.close()
    return None


def _specs(bus):
    out = [("auvbus-tcp", bus["auvbus"]), ("socketcand", bus["socketcand"]), ("virtual", "virtual:conformance")]
    if "unix" in bus:
        out.append(("auvbus-unix", bus["unix"]))
    return out


@pytest.fixture(params=["auvbus-tcp", "auvbus-unix", "socketcand", "virtual", "vcan"])
def spec(request, software_bus):
    if request.param == "vcan":
        why = _vcan_available()
        if why:
            # VCAN_REQUIRED=1: inside the user-mode Linux guest (scripts/uml-run.sh sets AUV_UML_GUEST)
            # vcan0 must be there; on a host without it, tests/sil/test_vcan_uml.py runs these in a guest
            if os.environ.get("VCAN_REQUIRED") == "1" and os.environ.get("AUV_UML_GUEST") == "1":
                pytest.fail(f"VCAN_REQUIRED=1 in the guest but {why}")
            if os.environ.get("VCAN_REQUIRED") == "1":
                pytest.skip(f"{why}: tests/sil/test_vcan_uml.py runs these in a user-mode Linux guest")
            pytest.skip(why)
        return "socketcan:vcan0"
    specs = dict(_specs(software_bus))
    if request.param not in specs:
        pytest.skip("this software bus has no Unix socket")
    return specs[request.param]


def _recv(bus, timeout=2.0):
    m = bus.recv(timeout)
    assert m is not None, "frame lost"
    return m


def test_delivery_order_and_no_echo(spec):
    a, b, c = open_bus(spec), open_bus(spec), open_bus(spec)
    try:
        sent = [can.Message(arbitration_id=0x100 + i, data=bytes([i, 255 - i, 7]), is_extended_id=False)
                for i in range(50)]
        for m in sent:
            a.send(m)
        for rx in (b, c):
            for m in sent:
                got = _recv(rx)
                assert (got.arbitration_id, bytes(got.data), got.dlc, got.is_extended_id) == \
                       (m.arbitration_id, bytes(m.data), 3, False)
        assert a.recv(0.2) is None          # never back to the sender
    finally:
        for x in (a, b, c):
            x.shutdown()


def test_burst_keeps_order_and_loses_nothing(spec):
    a, b = open_bus(spec), open_bus(spec)
    try:
        n = 3000 if spec.startswith("socketcand") else 10_000
        for i in range(n):
            a.send(can.Message(arbitration_id=0x200, data=i.to_bytes(4, "little"), is_extended_id=False))
            if i % 500 == 499:      # let a slow reader keep up (socketcand's client parses text)
                for _ in range(500):
                    assert int.from_bytes(_recv(b).data, "little") == i - 499 + _
        assert b.recv(0.2) is None
    finally:
        a.shutdown()
        b.shutdown()


def test_software_bus_interoperates(software_bus):
    """A frame from the binary protocol reaches a socketcand client and back."""
    fast, text = open_bus(software_bus["auvbus"]), open_bus(software_bus["socketcand"])
    try:
        fast.send(can.Message(arbitration_id=0x123, data=b"\x01\x02", is_extended_id=False))
        m = _recv(text)
        assert m.arbitration_id == 0x123 and bytes(m.data) == b"\x01\x02"
        text.send(can.Message(arbitration_id=0x7FF, data=bytes(8), is_extended_id=False))
        m = _recv(fast)
        assert m.arbitration_id == 0x7FF and bytes(m.data) == bytes(8)
        fast.send(can.Message(arbitration_id=0x1ABCDE, data=b"x", is_extended_id=True))
        m = _recv(text)
        assert m.is_extended_id and m.arbitration_id == 0x1ABCDE
    finally:
        fast.shutdown()
        text.shutdown()


def test_broker_survives_garbage(software_bus):
    from configs.wire import parse

    kw = parse(software_bus["socketcand"])
    s = socket.create_connection((kw["host"], kw["port"]), timeout=2)
    s.recv(16)
    s.sendall(b"< open vcan0 >< rawmode >< send zz 9 1 >" + b"\xff" * 600 + b"<<< >")
    s.close()
    a, b = open_bus(software_bus["auvbus"]), open_bus(software_bus["auvbus"])
    try:
        a.send(can.Message(arbitration_id=0x321, data=b"ok", is_extended_id=False))
        assert bytes(_recv(b).data) == b"ok"
    finally:
        a.shutdown()
        b.shutdown()


def join_unix(br, path, socks: list, rcvbuf: int | None = None) -> socket.socket:
    """A binary-protocol client of the in-process broker ``br`` on channel vcan0, joined once the
    broker has taken it (driven pass by pass); kept in ``socks`` for closing."""
    from sil.bus.broker import HELLO

    s = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    if rcvbuf:
        s.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, rcvbuf)
    s.connect(str(path))
    s.sendall(HELLO + b"\x01" + bytes([len(b"vcan0")]) + b"vcan0")
    socks.append(s)
    n = len(socks)
    while len([c for c in br.channels.get("vcan0", ()) if c.state == "open"]) < n:
        br.poll_once(0.5)
    ack = len(HELLO) + 1
    assert len(s.recv(ack)) == ack
    return s


def test_last_frames_of_a_client_that_left_are_forwarded(tmp_path):
    """A plant sends its 'stopped' heartbeat and closes at once, with frames for it still coming
    (the autopilot's last AP_SYNC). If the broker tries to send to it first, the send fails; the
    frames it sent before it went must still reach the others (the autopilot waited 5 s for the
    heartbeat that the broker had dropped with the closed socket). Driven pass by pass, in the
    order that lost it."""
    from sil.bus.broker import RECORD, Broker

    br = Broker(scd_port=-1, bin_port=-1, unix_path=str(tmp_path / "bus.sock"))
    socks = []
    try:
        def join() -> socket.socket:
            return join_unix(br, tmp_path / "bus.sock", socks)

        plant, ap = join(), join()
        c_plant, c_ap = br.channels["vcan0"]
        # the plant: its last heartbeat, then gone, with a frame for it still unread
        ap.sendall(RECORD.pack(0x081, 0, 8, bytes(8)))
        br.on_readable(c_ap)                 # forwarded to the plant, which never reads it
        plant.sendall(RECORD.pack(0x700, 0, 4, b"\x03\x00\x00\x2d" + bytes(4)))
        plant.close()                        # closed with a frame unread: the broker's sends fail
        ap.sendall(RECORD.pack(0x081, 0, 8, b"\x01" + bytes(7)))
        br.on_readable(c_ap)                 # a send to the gone plant fails first ...
        assert c_plant.state == "closing" and c_plant in br.channels["vcan0"]
        br.on_readable(c_plant)              # ... and its heartbeat is still read and forwarded
        ap.settimeout(2.0)
        fid, _, dlc, data = RECORD.unpack(ap.recv(RECORD.size))
        assert (fid, dlc, data[0]) == (0x700, 4, 3)
        br.on_readable(c_plant)              # then its end of file: closed
        assert c_plant not in br.channels["vcan0"]
    finally:
        for s in socks:
            s.close()
        br.close()


@pytest.mark.parametrize("line", [b"< send -90 1 00 >", b"< send 100000000 1 00 >", b"< send 800 1 00 >",
                                  b"< send 123 1 100 >", b"< send +12 1 00 >", b"< send 123 9 00 >"])
def test_a_malformed_send_is_refused_and_counted(tmp_path, line):
    """A negative id, one of 2^32 or more, an 11-bit id over 0x7FF, a byte over 0xFF: refused and
    counted (a struct.error in the broker took the bus, and both nodes, down), the next frame
    goes through."""
    from sil.bus.broker import Broker

    br = Broker(scd_port=0, bin_port=-1)
    s = socket.create_connection(("127.0.0.1", br.ports["scd"]), timeout=2)
    try:
        s.sendall(b"< open vcan0 >< rawmode >" + line + b"< send 123 1 2A >")
        for _ in range(200):         # passes of the loop, each at most 0.05 s
            if sum(c.frames_in for c in br.channels.get("vcan0", ())):
                break
            br.poll_once(0.05)
        assert br.bad_input == 1
        assert sum(c.frames_in for c in br.channels["vcan0"]) == 1
    finally:
        s.close()
        br.close()


def test_out_of_descriptors_on_accept_is_survived(tmp_path, monkeypatch):
    """EMFILE on accept (a flood of connections): refused and counted, the listener rests 0.2 s
    instead of spinning, and accepts again after."""
    import errno

    from sil.bus import broker as B

    br = B.Broker(scd_port=-1, bin_port=-1, unix_path=str(tmp_path / "bus.sock"))
    ls = br.listeners[0]
    real_accept = socket.socket.accept
    calls = []

    def accept(self):
        if self is ls and not calls:
            calls.append(1)
            raise OSError(errno.EMFILE, "Too many open files")
        return real_accept(self)

    monkeypatch.setattr(socket.socket, "accept", accept)
    s = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    try:
        s.connect(str(tmp_path / "bus.sock"))
        for _ in range(100):
            if br.accept_errors:
                break
            br.poll_once(0.05)
        assert br.accept_errors == 1 and br._paused       # resting, not spinning on the listener
        s.sendall(B.HELLO + b"\x01" + bytes([5]) + b"vcan0")
        for _ in range(100):
            if br.channels.get("vcan0"):
                break
            br.poll_once(0.05)                            # accepted once the rest is over
        assert br.accept_errors == 1 and not br._paused
    finally:
        s.close()
        br.close()
