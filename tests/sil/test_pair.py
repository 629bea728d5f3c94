"""The two-node bus with no broker (``auvpair:/PATH``, sil/bus/client.AuvPair): what sil run and
sil regress fly plant and autopilot on when no --bus is given."""

import os
import socket
import threading

import can
import pytest

from configs.wire import BusSpecError, open_bus, parse
from sil.bus.client import PairRefused

pytestmark = pytest.mark.slow        # REPLY_WAIT_S a joining node, ~1 s a test


def _msg(i: int) -> can.Message:
    return can.Message(arbitration_id=0x100 + (i % 0x400), data=i.to_bytes(4, "little"), is_extended_id=False)


def _open_two(spec: str) -> tuple:
    """Both ends, the second joining while the first listens (as two processes starting)."""
    first = open_bus(spec)
    second = open_bus(spec)       # waits REPLY_WAIT_S for an answer that this thread gives below
    # the listener takes the node that joined on its first look at the bus; the joiner reads the
    # answer before its first frame
    assert first.recv(0.2) is None and first.joins == 1
    assert second.recv(0.2) is None and second.joins == 1
    return first, second


def test_spec_names_an_absolute_socket_path(tmp_path):
    assert parse(f"auvpair:{tmp_path}/x.pair") == {"interface": "auvpair", "path": f"{tmp_path}/x.pair"}
    with pytest.raises(BusSpecError, match="absolute socket path"):
        parse("auvpair:x.pair")


def test_order_both_ways_no_echo_no_loss(tmp_path):
    a, b = _open_two(f"auvpair:{tmp_path}/p")
    try:
        for i in range(50):
            a.send(_msg(i))
        for i in range(50):
            m = b.recv(2.0)
            assert m is not None and (m.arbitration_id, bytes(m.data)) == (0x100 + i, i.to_bytes(4, "little"))
        assert a.recv(0.1) is None                    # never back to the sender
        n = 10_000                                    # a burst in batches, read on the raw path
        for k in range(0, n, 500):
            b.send_many([_msg(i) for i in range(k, k + 500)])
        got = [a.recv_raw(2.0) for _ in range(n)]
        assert [int.from_bytes(d, "little") for _, d in got] == list(range(n))
        assert a.recv_raw(0.1) is None and a.unheard == 0 and b.unheard == 0
    finally:
        a.shutdown()
        b.shutdown()
    assert not os.path.exists(f"{tmp_path}/p")        # the listener removes its socket file


def test_a_third_node_is_refused_with_the_reason(tmp_path):
    spec = f"auvpair:{tmp_path}/p"
    a, b = _open_two(spec)
    try:
        # a third node's hello is answered by the listener when it next looks at the bus: a
        # process that is running answers within REPLY_WAIT_S and open fails; this one thread
        # answers later, and the third's first receive fails
        third = open_bus(spec)
        a.recv(0.1)
        with pytest.raises(PairRefused, match="two nodes are already on this bus; a third needs the software bus"):
            third.recv_raw(2.0)
        third.shutdown()
        box: dict = {}
        t = threading.Thread(target=lambda: [a.recv_raw(0.05) for _ in range(40)])
        t.start()
        with pytest.raises(BusSpecError, match="two nodes are already on this bus; a third needs the software bus"):
            box["bus"] = open_bus(spec)
        t.join()
        a.send(_msg(1))                               # the pair is undisturbed
        assert b.recv(2.0).arbitration_id == 0x101
    finally:
        a.shutdown()
        b.shutdown()


@pytest.mark.parametrize("leaves", ["listener", "joiner"])
def test_a_node_that_leaves_is_silence_and_the_next_one_joins(tmp_path, leaves):
    spec = f"auvpair:{tmp_path}/p"
    a, b = _open_two(spec)
    gone, stays = (a, b) if leaves == "listener" else (b, a)
    gone.shutdown()
    try:
        assert stays.recv(0.3) is None                # silence, not an error
        stays.send(_msg(7))                           # nobody hears it: counted
        assert stays.unheard == 1
        new = open_bus(spec)
        try:
            # the one left listens again (if it was) or has taken the path (if it joined)
            for _ in range(40):
                stays.recv_raw(0.05)
                if stays.joins == 2:
                    break
            assert stays.joins == 2
            new.send(_msg(3))
            assert stays.recv_raw(2.0) == (0x103, (3).to_bytes(4, "little"))
            stays.send(_msg(4))
            assert new.recv_raw(2.0) == (0x104, (4).to_bytes(4, "little"))
        finally:
            new.shutdown()
    finally:
        stays.shutdown()


def test_a_dead_nodes_socket_file_is_taken_over(tmp_path):
    path = str(tmp_path / "p")
    dead = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    dead.bind(path)                                   # bound and never listening: a node that died
    dead.close()
    assert os.path.exists(path)
    a, b = _open_two(f"auvpair:{path}")
    try:
        a.send(_msg(5))
        assert b.recv_raw(2.0) == (0x105, (5).to_bytes(4, "little"))
    finally:
        a.shutdown()
        b.shutdown()


def test_spinning_receive_gets_the_frame_and_times_out_alone(tmp_path):
    """recv_raw's lockstep poll (spin_s): a frame sent while it polls is taken; with nothing sent
    it returns None after the timeout, the spin included."""
    a, b = _open_two(f"auvpair:{tmp_path}/p")
    try:
        t = threading.Timer(0.0005, lambda: a.send(_msg(9)))
        t.start()
        assert b.recv_raw(2.0, spin_s=0.01) == (0x109, (9).to_bytes(4, "little"))
        t.join()
        assert b.recv_raw(0.02, spin_s=0.01) is None
        assert b.recv_raw(0.0, spin_s=0.01) is None
    finally:
        a.shutdown()
        b.shutdown()


def test_a_wait_sleeps_in_recv_for_all_of_its_timeout_and_takes_what_comes(tmp_path):
    """A wait without the poll sleeps in the kernel's recv under a receive timeout (SO_RCVTIMEO,
    set only when the rung changes: sil/bus/client.py): it lasts the whole timeout asked for, not
    a rung of it, and a frame sent meanwhile ends it."""
    import time

    a, b = _open_two(f"auvpair:{tmp_path}/p")
    try:
        t0 = time.monotonic()
        assert b.recv_raw(0.12) is None                   # rungs of 0.05 s, then select for the rest
        assert time.monotonic() - t0 >= 0.12
        assert b._armed == 0.05 and b._armed_sock is b._sock
        assert b.recv_raw(0.09) is None and b._armed == 0.05    # another timeout, the same rung: no setsockopt
        assert b.recv_raw(0.003) is None and b._armed == 0.05   # under the last rung: select
        t = threading.Timer(0.01, lambda: a.send(_msg(7)))
        t.start()
        assert b.recv_raw(None) == (0x107, (7).to_bytes(4, "little"))     # for ever: rung 0
        t.join()
        assert b._armed == 0.0
        for i in range(20):                       # a blocking socket: sends and looks never block
            a.send(_msg(i))
            assert b.recv_raw(2.0) == (0x100 + i, i.to_bytes(4, "little"))
            assert b.recv_raw(0.0) is None
    finally:
        a.shutdown()
        b.shutdown()


@pytest.mark.parametrize("spec", ["pair", "broker"])
def test_ports_pack_their_own_records_and_read_the_queue_as_the_message_path_does(tmp_path, spec):
    """configs.wire.CanPort on the project's bus packs each frame's wire record itself and takes
    what has arrived from the bus' queue: the frames (every length 0-8, an id twice in one batch,
    as the forward sonar's beams) arrive as python-can's Message path sends them, in order, counted."""
    from configs.wire import CanPort
    from sil.procs import ProcessGroup

    with ProcessGroup(tmp_path / "logs") as g:
        if spec == "pair":
            a, b = _open_two(f"auvpair:{tmp_path}/p")
        else:
            _, ports = g.start_bus()
            a, b = open_bus(f"auvbus:{ports['unix']}"), open_bus(f"auvbus:{ports['unix']}")
        try:
            tx, rx = CanPort(a, [0x100, 0x200]), CanPort(b)
            assert tx._pack_record is not None and rx._raw_queue is not None
            sent = []
            for k in range(200):
                batch = [(0x100 + (k % 7), bytes(range(k % 9))), (0x200, bytearray([k % 256] * 8)),
                         (0x200, bytes([255 - k % 256] * 3))]
                for fid, data in batch:
                    tx.send(fid, data)
                    sent.append((fid, bytes(data)))
                tx.flush()
            got = []
            while len(got) < len(sent):
                m = rx.recv(5.0)
                assert m is not None, f"{len(got)} of {len(sent)} frames came"
                got.append((m[0], bytes(m[1])))
            assert got == sent
            assert rx.recv(0.1) is None
            assert tx.sent == rx.received == len(sent) == 600
            b.send(can.Message(arbitration_id=0x123, data=b"\x01\x02", is_extended_id=False))   # the Message path
            assert tx.recv(5.0) == (0x123, b"\x01\x02")
        finally:
            a.shutdown()
            b.shutdown()


def test_a_node_joining_while_the_other_binds_waits_for_it_instead_of_replacing_it(tmp_path):
    """Binding and listening are two calls: a node that met the other's socket bound but not yet
    listening took it for a dead node's, replaced it and listened alone (CI: "no AP_SYNC for step 0").
    Here the test is the other node, holding the join lock between its bind and its listen."""
    import fcntl

    path = f"{tmp_path}/p"
    lock = os.open(path + ".lock", os.O_CREAT | os.O_RDWR, 0o600)
    fcntl.flock(lock, fcntl.LOCK_EX)
    other = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    other.bind(path)                                   # bound, not listening yet
    joined: list = []
    t = threading.Thread(target=lambda: joined.append(open_bus(f"auvpair:{path}")))
    t.start()
    try:
        t.join(0.3)
        assert t.is_alive() and not joined            # waiting for the lock, the socket left alone
        other.listen(4)
        fcntl.flock(lock, fcntl.LOCK_UN)
        other.settimeout(10.0)
        conn, _ = other.accept()                       # the joiner connected to this socket
        conn.settimeout(10.0)
        hello = conn.recv(64)
        assert hello[:5] == b"AUVB\x01"                 # its hello
        conn.sendall(hello[:5])                        # the listener's "yes" is its hello's first bytes back
        t.join(10.0)
        assert joined and joined[0]._listener is None  # a joiner, not a second listener
        joined[0].shutdown()
        conn.close()
    finally:
        os.close(lock)
        other.close()
