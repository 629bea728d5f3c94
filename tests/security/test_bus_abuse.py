"""The software bus against clients that misbehave: every malformed line is refused (tests/sil/
test_bus.py), and clients that never read are bounded per client and in total."""

import pytest

from sil.bus.broker import BEHIND, RECORD, Broker
from tests.sil.test_bus import join_unix


@pytest.fixture
def broker(tmp_path):
    br = Broker(scd_port=-1, bin_port=-1, unix_path=str(tmp_path / "bus.sock"), max_pending=256 * 1024,
                max_total_pending=1024 * 1024)
    socks = []

    def join(rcvbuf=None):
        return join_unix(br, tmp_path / "bus.sock", socks, rcvbuf)

    yield br, join
    for s in socks:
        s.close()
    br.close()


def test_idle_clients_are_capped_in_total_and_readers_lose_nothing(broker):
    """300 clients that never read grew the broker to 1.2 GB (4 MB each, no total cap). Here 40
    idle clients with a 256 KiB cap each would hold 10 MiB; the total cap holds them to about
    1 MiB (plus 16 KiB a client before it counts as behind), and a client that reads still gets
    every frame."""
    br, join = broker
    sender = join()
    reader = join()
    reader.setblocking(False)
    idle = [join(rcvbuf=4096) for _ in range(40)]
    assert idle
    frames, got = 20000, 0
    rec = RECORD.pack(0x101, 0, 8, bytes(8))
    buf = bytearray()
    sent = 0
    while sent < frames or got < frames * RECORD.size:
        if sent < frames:
            sender.sendall(rec * 100)
            sent += 100
        br.poll_once(0.01)
        try:
            while True:
                chunk = reader.recv(1 << 16)
                if not chunk:
                    break
                buf += chunk
        except BlockingIOError:
            pass
        got = len(buf)
        # never beyond the caps: the total, and what each client may have before it counts as behind
        assert br.pending <= br.max_total + 42 * BEHIND
    assert got == frames * RECORD.size                           # the reader lost nothing
    assert br.dropped > 0
    print(f"\n{br.dropped} batches dropped for 40 idle clients; {br.pending} bytes queued in all")
