"""python-can interface ``auvbus``: the software bus' binary protocol (registered as an entry point).

``can.Bus(interface="auvbus", host="127.0.0.1", port=29537, channel="vcan0")``. Frames are fixed
16-byte records over TCP with Nagle off; one ``recv`` drains every frame waiting, so a lockstep
batch of sensor frames costs one wake-up.
"""

from __future__ import annotations

import collections
import select
import socket
import time

import can

from sil.bus.broker import FLAG_ERR, FLAG_EXT, FLAG_RTR, HELLO, REC_LEN, RECORD


class AuvBus(can.BusABC):
    """Client of :class:`sil.bus.broker.Broker`'s binary listener."""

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
        self._buf = bytearray()
        self._queue: collections.deque = collections.deque()
        self._raw: collections.deque = collections.deque()
        self._rbuf = bytearray(65536)
        self._rview = memoryview(self._rbuf)
        self._closed = False
        super().__init__(channel=channel, can_filters=can_filters, **kwargs)

    def fileno(self) -> int:
        return self._sock.fileno()

    def _sendall(self, data: bytes | bytearray) -> None:
        view = memoryview(data)
        sock = self._sock
        while view:
            try:
                n = sock.send(view)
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
            data = self._sock.recv(262144)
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

    def recv_raw(self, timeout: float | None) -> tuple[int, bytes] | None:
        """Fast path for this project's ports: ``(id, data)`` of a standard data frame, or
        ``(-1, data)`` for anything else, without building a ``can.Message``. Do not mix with
        ``recv`` on the same bus."""
        q = self._raw
        if not q:
            sock = self._sock
            try:
                n = sock.recv_into(self._rbuf)           # non-blocking: data is often there already
            except BlockingIOError:
                if timeout is not None and timeout <= 0.0:
                    return None
                r, _, _ = select.select([sock], [], [], timeout)
                if not r:
                    return None
                try:
                    n = sock.recv_into(self._rbuf)
                except BlockingIOError:
                    return None
                except OSError as exc:
                    raise can.CanOperationError(f"auvbus: receive failed: {exc}") from exc
            except OSError as exc:
                raise can.CanOperationError(f"auvbus: receive failed: {exc}") from exc
            if not n:
                raise can.CanOperationError("auvbus: the broker closed the connection")
            buf = self._buf
            if not buf and n % REC_LEN == 0:
                for fid, flags, dlc, payload in RECORD.iter_unpack(self._rview[:n]):
                    q.append((fid if not flags else -1, payload[:dlc]))
            else:
                buf += self._rview[:n]
                whole = (len(buf) // REC_LEN) * REC_LEN
                if whole:
                    for fid, flags, dlc, payload in RECORD.iter_unpack(bytes(buf[:whole])):
                        q.append((fid if not flags else -1, payload[:dlc]))
                    del buf[:whole]
            if not q:
                return None
        return q.popleft()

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
