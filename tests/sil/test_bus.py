"""Bus conformance: the same checks against every bus this machine has.

The software bus (auvbus over TCP and a Unix socket, and socketcand through python-can's own
client) and python-can's virtual bus always run; ``socketcan:vcan0`` runs where vcan0 exists
and skips with the reason otherwise (VCAN_REQUIRED=1 makes that a failure).
"""

import os
import socket

import can
import pytest

from configs.bus import open_bus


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
            if os.environ.get("VCAN_REQUIRED") == "1":
                pytest.fail(f"VCAN_REQUIRED=1 but {why}")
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
    from configs.bus import parse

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
