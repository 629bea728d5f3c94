"""python-can interface ``auvbus``: the software bus' binary protocol (registered as an entry point).

``can.Bus(interface="auvbus", host="127.0.0.1", port=29537, channel="vcan0")``. Frames are fixed
16-byte records over TCP with Nagle off; one ``recv`` drains every frame waiting, so a lockstep
batch of sensor frames costs one wake-up.
"""

from __future__ import annotations

import collections
import os
import select
import socket
import struct
import time

import can

from configs.wire.ports import unpack_records
from sil.bus.broker import FLAG_ERR, FLAG_EXT, FLAG_RTR, HELLO, REC_LEN, RECORD

# A wait for frames sleeps in the kernel's recv itself, the socket blocking with a receive timeout
# (SO_RCVTIMEO), instead of select and then a read: one system call a wait, not two (in lockstep a
# wait a step on each node). The timeout is set only when it changes, so a wait of ``timeout`` sleeps
# in steps of the largest rung below it and goes on until its end (a timeout that differs call by
# call, as the plant's, costs no setsockopt a call); under the last rung, select as before. Every
# other read and write of the socket says MSG_DONTWAIT, so that none of them ever blocks.
DONTWAIT = getattr(socket, "MSG_DONTWAIT", 0)
WAIT_RUNGS = (0.5, 0.05, 0.005)
TIMEVAL = struct.Struct("@ll")


class AuvBus(can.BusABC):
    """Client of :class:`sil.bus.broker.Broker`'s binary listener."""

    SPINS = True             # recv_raw takes spin_s (configs.wire.CanPort.spin_s)
    # the records as they go on the wire, for a port that packs them itself (configs.wire.CanPort:
    # no can.Message a frame): RECORD.pack_into(buf, offset, id, 0, dlc, data), then send_records
    RECORD = RECORD

    def __init__(self, channel: str = "vcan0", host: str = "127.0.0.1", port: int = 29537, path: str | None = None,
                 connect_timeout: float = 10.0, can_filters: object = None, **kwargs: object) -> None:
        unix = path is not None
        if unix:
            host = path
        self.channel_info = f"auvbus {channel}@{host}" + ("" if unix else f":{port}")
        fam = socket.AF_UNIX if unix else (socket.AF_INET6 if ":" in host else socket.AF_INET)
        deadline = time.monotonic() + connect_timeout
        while True:
            sock = socket.socket(fam, socket.SOCK_STREAM)
            try:
                sock.connect(host if unix else (host, port))
                break
            except OSError as exc:
                sock.close()
                if time.monotonic() >= deadline:
                    raise can.CanInitializationError(f"auvbus: cannot reach {host}:{port}: {exc}") from exc
                time.sleep(0.05)
        if not unix:
            sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        name = str(channel).encode("ascii")
        sock.sendall(HELLO + b"\x01" + bytes([len(name)]) + name)
        reply = b""
        sock.settimeout(connect_timeout)
        while len(reply) < 5:
            chunk = sock.recv(5 - len(reply))
            if not chunk:
                raise can.CanInitializationError("auvbus: broker closed during handshake")
            reply += chunk
        if reply != HELLO + b"\x01":
            raise can.CanInitializationError(f"auvbus: bad handshake reply {reply!r}")
        sock.setblocking(False)
        self._sock = sock
        self._init_buffers()
        super().__init__(channel=channel, can_filters=can_filters, **kwargs)

    def _init_buffers(self) -> None:
        """The receive side's state: the partial record, the parsed frames, the read buffer."""
        self._buf = bytearray()
        self._queue: collections.deque = collections.deque()
        self._raw: collections.deque = collections.deque()
        self._rbuf = bytearray(65536)
        self._rview = memoryview(self._rbuf)
        self._closed = False
        self._poller: select.poll | None = None       # for looks without a wait, on _poll_sock
        self._poll_sock: socket.socket | None = None
        self._armed_sock: socket.socket | None = None   # blocking, its receive timeout _armed s
        self._armed = -1.0

    def fileno(self) -> int:
        return self._sock.fileno()

    def _sendall(self, data: bytes | bytearray) -> None:
        view = memoryview(data)
        sock = self._sock
        while view:
            try:
                n = sock.send(view, DONTWAIT)
                view = view[n:]
            except BlockingIOError:
                select.select([], [sock], [], 1.0)

    def send(self, msg: can.Message, timeout: float | None = None) -> None:
        flags = (FLAG_EXT if msg.is_extended_id else 0) | (FLAG_RTR if msg.is_remote_frame else 0) \
            | (FLAG_ERR if msg.is_error_frame else 0)
        dlc = min(len(msg.data), 8)
        try:
            self._sendall(RECORD.pack(msg.arbitration_id, flags, dlc, bytes(msg.data[:dlc])))
        except OSError as exc:
            raise can.CanOperationError(f"auvbus: send failed: {exc}") from exc

    def send_records(self, records: bytes | bytearray | memoryview) -> None:
        """Send whole records packed with :data:`RECORD` (standard data frames: flags 0), in order,
        with one system call."""
        try:
            self._sendall(records)
        except OSError as exc:
            raise can.CanOperationError(f"auvbus: send failed: {exc}") from exc

    @property
    def raw_queue(self) -> collections.deque:
        """The frames received and not yet read, ``(id, data)`` as ``recv_raw`` returns them (a port
        takes them from here without a call while there are any)."""
        return self._raw

    def send_many(self, msgs: list[can.Message]) -> None:
        """Send several frames with one system call (a lockstep batch); order is kept."""
        out = bytearray()
        for msg in msgs:
            flags = (FLAG_EXT if msg.is_extended_id else 0) | (FLAG_RTR if msg.is_remote_frame else 0) \
                | (FLAG_ERR if msg.is_error_frame else 0)
            dlc = min(len(msg.data), 8)
            out += RECORD.pack(msg.arbitration_id, flags, dlc, bytes(msg.data[:dlc]))
        try:
            self._sendall(out)
        except OSError as exc:
            raise can.CanOperationError(f"auvbus: send failed: {exc}") from exc

    def _drain(self, timeout: float | None) -> None:
        r, _, _ = select.select([self._sock], [], [], timeout)
        if not r:
            return
        try:
            data = self._sock.recv(262144, DONTWAIT)
        except BlockingIOError:
            return
        except OSError as exc:
            raise can.CanOperationError(f"auvbus: receive failed: {exc}") from exc
        if not data:
            raise can.CanOperationError("auvbus: the broker closed the connection")
        buf = self._buf
        buf += data
        whole = (len(buf) // REC_LEN) * REC_LEN
        if whole:
            now = time.time()
            q = self._queue
            for fid, flags, dlc, payload in RECORD.iter_unpack(bytes(buf[:whole])):
                q.append(can.Message(timestamp=now, arbitration_id=fid, is_extended_id=bool(flags & FLAG_EXT),
                                     is_remote_frame=bool(flags & FLAG_RTR), is_error_frame=bool(flags & FLAG_ERR),
                                     dlc=dlc, data=payload[:dlc], channel=self.channel_info, is_rx=True,
                                     check=False))
            del buf[:whole]

    def recv_raw(self, timeout: float | None, spin_s: float = 0.0) -> tuple[int, bytes] | None:
        """Fast path for this project's ports: ``(id, data)`` of a standard data frame, or
        ``(-1, data)`` for anything else, without building a ``can.Message``. Do not mix with
        ``recv`` on the same bus.

        ``spin_s``: before sleeping in ``select``, poll for up to this long, yielding the CPU
        between polls (lockstep: the answer usually comes within a step's compute, and a sleeping
        process on a virtual machine takes ~100 us to wake; the yield hands the CPU to whatever
        else is runnable, so on a loaded machine it costs no throughput). Never in real time."""
        q = self._raw
        if not q:
            sock = self._sock
            n = -1
            try:
                if timeout is not None and timeout <= 0.0:
                    # a look without a wait: poll(0) says "nothing" without the exception a failed
                    # read raises (in lockstep the look right after sending nearly always finds nothing)
                    if self._poll_sock is not sock:
                        self._poller = select.poll()
                        self._poller.register(sock, select.POLLIN)
                        self._poll_sock = sock
                    if not self._poller.poll(0):
                        return None
                    try:
                        n = sock.recv_into(self._rbuf, 0, DONTWAIT)
                    except BlockingIOError:
                        return None
                elif spin_s > 0.0:
                    clock, recv_into, buf, yld = time.perf_counter, sock.recv_into, self._rbuf, os.sched_yield
                    end = clock() + (spin_s if timeout is None else min(spin_s, timeout))
                    while True:                       # data is often there already, or soon
                        try:
                            n = recv_into(buf, 0, DONTWAIT)
                            break
                        except BlockingIOError:
                            if clock() >= end:
                                break
                            yld()
                # a wait without the poll (spin_s 0: every core busy) sleeps at once: a non-blocking
                # read first would fail nearly always in lockstep, the other node still computing
                # its answer
                if n < 0:
                    n = self._wait_recv(sock, timeout)
                    if n < 0:
                        return None
            except OSError as exc:
                raise can.CanOperationError(f"auvbus: receive failed: {exc}") from exc
            if not n:
                raise can.CanOperationError("auvbus: the broker closed the connection")
            buf = self._buf
            if not buf and n % REC_LEN == 0:
                unpack_records(RECORD, self._rview[:n], q)
            else:
                buf += self._rview[:n]
                whole = (len(buf) // REC_LEN) * REC_LEN
                if whole:
                    unpack_records(RECORD, bytes(buf[:whole]), q)
                    del buf[:whole]
            if not q:
                return None
        return q.popleft()

    def _wait_recv(self, sock: socket.socket, timeout: float | None) -> int:
        """Read what arrives within ``timeout`` (None: however long it takes) into the read buffer:
        its length, 0 at the end of the stream, -1 if nothing came in time (module comment above)."""
        rung = 0.0 if timeout is None else -1.0       # 0: SO_RCVTIMEO's "for ever"
        if timeout is not None:
            for r in WAIT_RUNGS:
                if r <= timeout:
                    rung = r
                    break
        if rung < 0.0 or not DONTWAIT:
            return self._select_recv(sock, timeout)
        if self._armed_sock is not sock or self._armed != rung:
            if self._armed_sock is not sock:
                sock.setblocking(True)
            sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVTIMEO, TIMEVAL.pack(int(rung), round(rung % 1.0 * 1e6)))
            self._armed_sock, self._armed = sock, rung
        t0 = time.monotonic()
        while True:
            try:
                return sock.recv_into(self._rbuf)
            except BlockingIOError:           # a rung's time passed with nothing
                if timeout is None:
                    continue
            left = timeout - (time.monotonic() - t0)
            if left < rung:                   # the rest under a rung: select, the timeout as it is
                return self._select_recv(sock, left) if left > 0.0 else -1

    def _select_recv(self, sock: socket.socket, timeout: float | None) -> int:
        """A wait in ``select``, then a read that does not wait: its length, or -1."""
        r, _, _ = select.select([sock], [], [], timeout)
        if not r:
            return -1
        try:
            return sock.recv_into(self._rbuf, 0, DONTWAIT)
        except BlockingIOError:
            return -1

    def _recv_internal(self, timeout: float | None) -> tuple[can.Message | None, bool]:
        if not self._queue:
            self._drain(timeout)
            # take everything that has already arrived in one go
            while not self._queue:
                return None, False
        return self._queue.popleft(), False

    def pending(self) -> int:
        """Frames already received and not yet read (without blocking)."""
        if not self._queue:
            self._drain(0.0)
        return len(self._queue)

    def shutdown(self) -> None:
        if self._closed:
            return
        self._closed = True
        super().shutdown()
        try:
            self._sock.close()
        except OSError:
            pass


PAIR_CHANNEL = "pair"


class PairRefused(can.CanOperationError):
    """The listening node has its other node already: this one is a third."""

ACCEPT_EVERY_S = 0.05     # a pair's listener, with the other node there, is looked at this often
REPLY_WAIT_S = 0.5        # a joining node waits this long at open for the listener's answer


class AuvPair(AuvBus):
    """A bus of exactly two nodes over one Unix socket, with no broker between them
    (``auvpair:/PATH``): the lockstep pair of the SIL (plant and autopilot), one hop less per
    exchange than the software bus.

    Whichever node comes first listens on ``PATH`` (binding is atomic, so two nodes starting together
    agree who listens) and the other connects; the records and the handshake are the broker's
    (``auvbus``), so everything else is the same code. It is a bus, not a queue: a frame sent while
    the other node is not there is lost (counted in ``unheard``), as on a CAN bus nobody else is on;
    when the other node goes, the one left hears silence and takes the next node that joins. A third
    node is refused with a clear error: more nodes (a HIL bridge, a sniffer, a rogue in a test) need
    the software bus.
    """

    def __init__(self, channel: str = PAIR_CHANNEL, path: str = "", connect_timeout: float = 10.0,
                 can_filters: object = None, **kwargs: object) -> None:
        if not path:
            raise can.CanInitializationError("auvpair: a socket path is needed (auvpair:/PATH)")
        self.path = path
        self.channel_info = f"auvpair {path}"
        self._sock: socket.socket | None = None       # type: ignore[assignment]  # the other node, once there
        self._listener: socket.socket | None = None
        self._retry_at = 0.0
        self._accept_at = 0.0
        self._reply = b""                 # the listener's answer to our hello, as it comes
        self._pending = False             # ... not all of it yet
        self._tx_dead = False             # the other node closed; its last frames are still to be read
        self.unheard = 0                  # frames sent with nobody on the other end
        self.joins = 0                    # nodes that joined this one (listening) or that it joined
        self._init_buffers()
        self._join(connect_timeout)
        can.BusABC.__init__(self, channel=channel, can_filters=can_filters, **kwargs)

    # ------------------------------------------------------------------ joining
    def _join(self, timeout: float) -> None:
        """Connect to the node listening on the path, or listen there if none is.

        Two nodes joining at once take turns under a lock (``PATH.lock``, flock: released if its
        holder dies): binding and listening are two calls, and a node that found the other's socket
        bound but not yet listening took it for a dead node's, replaced it and listened on its own;
        each then waited alone for the other (CI: "no AP_SYNC for step 0", twice in 130 runs)."""
        import fcntl

        try:
            lock = os.open(self.path + ".lock", os.O_CREAT | os.O_RDWR, 0o600)
        except OSError as exc:
            raise can.CanInitializationError(f"auvpair: cannot reach {self.path}: {exc}") from exc
        try:
            deadline = time.monotonic() + timeout
            while True:
                try:
                    fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
                    break
                except BlockingIOError:
                    if time.monotonic() >= deadline:      # the other node stopped while joining
                        raise can.CanInitializationError(
                            f"auvpair: {self.path}: the other node began joining and did not finish "
                            f"within {timeout:.1f} s") from None
                    time.sleep(0.005)
            try:
                self._connect(timeout)
                return
            except (FileNotFoundError, ConnectionRefusedError):
                pass              # nobody there, or the socket file of a node that died: replaced
            ls = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
            try:
                try:
                    os.unlink(self.path)
                except FileNotFoundError:
                    pass
                ls.bind(self.path)
                ls.listen(4)
                ls.setblocking(False)
            except OSError as exc:
                ls.close()
                raise can.CanInitializationError(f"auvpair: cannot listen on {self.path}: {exc}") from exc
            self._listener = ls
        except OSError as exc:
            raise can.CanInitializationError(f"auvpair: cannot reach {self.path}: {exc}") from exc
        finally:
            os.close(lock)              # and with it the lock

    def _connect(self, timeout: float) -> None:
        sock = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
        try:
            sock.connect(self.path)
        except OSError:
            sock.close()
            raise
        self._handshake(sock, timeout)

    def _handshake(self, sock: socket.socket, timeout: float) -> None:
        """Say hello to the listening node and wait up to REPLY_WAIT_S for its answer. A listener
        that has not looked at the bus yet (busy starting, or this very thread) answers later: the
        answer is then read before the first frame (``_reply_pending``), and a refusal is an error
        of the first receive."""
        sock.settimeout(timeout)
        try:
            sock.sendall(HELLO + b"\x01" + bytes([len(PAIR_CHANNEL)]) + PAIR_CHANNEL.encode())
        except OSError as exc:
            sock.close()
            raise can.CanInitializationError(f"auvpair {self.path}: handshake failed: {exc}") from exc
        sock.setblocking(False)
        self._sock = sock
        self._reply = b""
        self._pending = True
        try:
            self._reply_pending(min(REPLY_WAIT_S, timeout))
        except can.CanError as exc:
            self._lost_peer()
            raise can.CanInitializationError(str(exc)) from None

    def _reply_pending(self, timeout: float | None) -> bool:
        """Read the listener's answer to our hello, waiting up to ``timeout``: True while it has
        not come; raises CanOperationError on a refusal (a third node) or a bad answer."""
        sock = self._sock
        assert sock is not None
        deadline = None if timeout is None else time.monotonic() + timeout
        while len(self._reply) < 5:
            try:
                chunk = sock.recv(5 - len(self._reply), DONTWAIT)
            except BlockingIOError:
                left = None if deadline is None else deadline - time.monotonic()
                if left is not None and left <= 0.0:
                    return True
                select.select([sock], [], [], left)
                continue
            except OSError as exc:
                raise can.CanOperationError(f"auvpair {self.path}: handshake failed: {exc}") from exc
            if not chunk:
                raise can.CanOperationError(f"auvpair {self.path}: the other node closed during the handshake")
            self._reply += chunk
        reply, self._pending = self._reply, False
        if reply == HELLO + b"\x00":
            raise PairRefused(f"auvpair {self.path}: two nodes are already on this bus; a third "
                                        f"needs the software bus (auvbus:..., python -m sil bus)")
        if reply != HELLO + b"\x01":
            raise can.CanOperationError(f"auvpair {self.path}: bad handshake reply {reply!r}")
        self.joins += 1
        return False

    def _accept(self) -> None:
        """Take a node waiting on the listener: the first as the other end, any more refused."""
        ls = self._listener
        assert ls is not None
        while True:
            try:
                sock, _ = ls.accept()
            except (BlockingIOError, InterruptedError):
                return
            except OSError:
                return                   # out of descriptors: the next call tries again
            try:
                sock.settimeout(2.0)
                hello = b""
                while len(hello) < 6:
                    chunk = sock.recv(6 - len(hello))
                    if not chunk:
                        break
                    hello += chunk
                if len(hello) < 6 or hello[:5] != HELLO + b"\x01":
                    sock.close()
                    continue
                name = b""
                while len(name) < hello[5]:
                    chunk = sock.recv(hello[5] - len(name))
                    if not chunk:
                        break
                    name += chunk
                if self._sock is not None:
                    sock.sendall(HELLO + b"\x00")
                    sock.close()
                    continue
                sock.sendall(HELLO + b"\x01")
                sock.setblocking(False)
            except OSError:
                sock.close()
                continue
            self._sock = sock
            self._buf.clear()
            self.joins += 1

    def _peer(self) -> socket.socket | None:
        """The other node's socket, taking one that is waiting to join; None while alone. With
        the other node there, the listener is looked at every ACCEPT_EVERY_S (a third node is
        told no), not on every frame: an accept that finds nobody costs a system call."""
        if self._listener is not None:
            if self._sock is None:
                self._accept()
            else:
                now = time.monotonic()
                if now >= self._accept_at:
                    self._accept_at = now + ACCEPT_EVERY_S
                    self._accept()
        elif self._sock is None and time.monotonic() >= self._retry_at:
            # the node we joined went: join whoever is there now, or wait for the next one
            self._retry_at = time.monotonic() + 0.2
            try:
                self._join(2.0)
            except can.CanInitializationError:
                pass
        return self._sock

    def _lost_peer(self) -> None:
        if self._sock is not None:
            try:
                self._sock.close()
            except OSError:
                pass
        self._sock = None
        self._armed_sock = self._poll_sock = None
        self._buf.clear()
        self._reply, self._pending = b"", False
        self._tx_dead = False

    # ------------------------------------------------------------------ frames
    def fileno(self) -> int:
        sock = self._peer()
        if sock is not None:
            return sock.fileno()
        return self._listener.fileno() if self._listener is not None else -1

    def _sendall(self, data: bytes | bytearray) -> None:
        sock = self._peer()
        if sock is None or self._tx_dead:
            self.unheard += len(data) // REC_LEN
            return
        try:
            super()._sendall(data)
        except (BrokenPipeError, ConnectionResetError):
            # the other node has closed: what it sent before it went (a plant's last "stopped"
            # heartbeat) is still to be read, so the socket stays until its end of file
            self.unheard += len(data) // REC_LEN
            self._tx_dead = True

    def _wait_peer(self, timeout: float | None) -> bool:
        """Alone: wait up to ``timeout`` for a node to join (listening) or to join one. True if
        there is one now."""
        deadline = None if timeout is None else time.monotonic() + timeout
        while self._peer() is None:
            left = None if deadline is None else deadline - time.monotonic()
            if left is not None and left <= 0.0:
                return False
            if self._listener is not None:
                select.select([self._listener], [], [], left)
            else:
                time.sleep(min(0.05, left) if left is not None else 0.05)
        return True

    def recv_raw(self, timeout: float | None, spin_s: float = 0.0) -> tuple[int, bytes] | None:
        if self._raw:
            return self._raw.popleft()
        if self._peer() is None and not self._wait_peer(timeout):
            return None
        try:
            if self._pending and self._reply_pending(timeout):
                return None
            return super().recv_raw(timeout, spin_s)
        except PairRefused:
            self._lost_peer()
            raise
        except can.CanOperationError:
            self._lost_peer()             # the other node left: silence, until the next joins
            return None

    def _drain(self, timeout: float | None) -> None:
        if self._peer() is None and not self._wait_peer(timeout):
            return
        try:
            if self._pending and self._reply_pending(timeout):
                return
            super()._drain(timeout)
        except PairRefused:
            self._lost_peer()
            raise
        except can.CanOperationError:
            self._lost_peer()

    def shutdown(self) -> None:
        if self._closed:
            return
        self._closed = True
        can.BusABC.shutdown(self)
        for sock in (self._sock, self._listener):
            if sock is not None:
                try:
                    sock.close()
                except OSError:
                    pass
        if self._listener is not None:
            try:
                os.unlink(self.path)
            except OSError:
                pass
