"""The frame ports a node talks through: a python-can bus and a log (the in-process lockstep link: link.py).

Every port has the same five members (``BusPort``): ``send`` queues a frame of the current batch,
``flush`` puts the batch on the wire, ``recv`` returns ``(id, data)`` or None, ``close``, and
``lost``: None, or the first error of a bus that failed.
"""

from __future__ import annotations

import time
from collections import deque
from typing import TYPE_CHECKING, Any, Protocol


class BusPort(Protocol):
    """What the autopilot, the plant node and the SIL harness need of a bus."""

    @property
    def lost(self) -> str | None:
        """None, or the first error of a bus that failed."""

    def send(self, frame_id: int, data: bytes | bytearray) -> None: ...

    def flush(self) -> None: ...

    def recv(self, timeout: float | None) -> tuple[int, bytes | bytearray] | None: ...

    def close(self) -> None: ...


def unpack_records(record: Any, data: bytes | bytearray | memoryview, into: deque[tuple[int, bytes]]) -> None:
    """``(id, data)`` of each ``record`` (a ``struct.Struct``: id, flags, dlc, 8 data bytes) in
    ``data`` appended to ``into``; ``(-1, data)`` for a frame with flags (not a standard data
    frame). The software bus' receive (sil/bus/client.py) calls it: compiled with the ports."""
    for fid, flags, dlc, payload in record.iter_unpack(data):
        into.append((fid if not flags else -1, payload[:dlc]))


# how long a lockstep node's receive polls before it sleeps: a step's compute on the other side is
# 0.1-0.3 ms, and waking from select costs ~0.1 ms each way on these virtual CPUs (two-process
# lockstep 41x -> 65x real time here, and no loss with a second run beside it: sil bench)
LOCKSTEP_SPIN_S = 0.001


class CanPort:
    """Frame I/O over a python-can bus, with preallocated outgoing messages.

    ``send`` queues a frame of the current batch; ``flush`` puts the batch on the bus in order
    (one system call where the bus supports ``send_many``). ``recv`` returns ``(id, data)``.

    On the project's software bus (``send_records``, ``raw_queue``: sil/bus/client.py) no
    ``can.Message`` is made: ``send`` packs the frame's wire record at once and ``recv`` takes what
    has arrived from the bus' queue without a call (a lockstep step is ~17 frames each way).
    """

    def __init__(self, bus: Any, frame_ids: list[int] | tuple[int, ...] = ()) -> None:     # a can.BusABC
        import can

        self.bus = bus
        self._msgs = {fid: can.Message(arbitration_id=fid, is_extended_id=False, data=bytearray(8), check=False)
                      for fid in frame_ids}
        self._batch: list = []
        self._in_batch: set[int] = set()
        self._send_many = getattr(bus, "send_many", None)
        self._recv_raw = getattr(bus, "recv_raw", None)
        self._send_records = getattr(bus, "send_records", None)
        record = getattr(bus, "RECORD", None) if self._send_records is not None else None
        self._pack_record = record.pack_into if record is not None else None
        self._rec_len = int(record.size) if record is not None else 0
        self._records = bytearray(self._rec_len * 32)     # the batch's records, grown if ever needed
        self._rec_off = 0
        self._raw_queue: deque[tuple[int, bytes]] | None = \
            getattr(bus, "raw_queue", None) if self._recv_raw is not None else None
        self._spins = bool(getattr(bus, "SPINS", False))
        # lockstep only: a receive that would sleep polls this long first (the software bus'
        # recv_raw, sil/bus/client.py); a node in real time leaves it at 0
        self.spin_s = 0.0
        self.sent = 0
        self.received = 0
        self.errors = 0
        # the bus itself failed (the software bus' broker gone, an interface down): the first error's
        # text; the port then drops what it is given and receives nothing, pausing a little each
        # call, so that the node's own checks (plant lost, no AP_SYNC) take over with a clear message
        self.lost: str | None = None

    def send(self, frame_id: int, data: bytes | bytearray) -> None:
        """Queue a frame. The message object of an id is reused from batch to batch, and it refers
        to ``data``, which must not change before ``flush``. A second frame of the same id in one
        batch (the forward sonar's beams) gets a message of its own holding a copy."""
        pack = self._pack_record
        if pack is not None:
            off = self._rec_off
            if off + self._rec_len > len(self._records):
                grown = bytearray(2 * len(self._records))
                grown[:off] = self._records[:off]
                self._records = grown
            n = len(data)
            pack(self._records, off, frame_id, 0, n if n < 8 else 8, data)
            self._rec_off = off + self._rec_len
            return
        if frame_id in self._in_batch:
            import can

            self._batch.append(can.Message(arbitration_id=frame_id, is_extended_id=False, data=bytes(data),
                                           check=False))
            return
        m = self._msgs.get(frame_id)
        if m is None:
            import can

            m = self._msgs[frame_id] = can.Message(arbitration_id=frame_id, is_extended_id=False,
                                                   data=bytearray(8), check=False)
        m.data = data      # type: ignore[assignment]  # python-can takes bytes as well
        m.dlc = len(data)
        self._in_batch.add(frame_id)
        self._batch.append(m)

    def flush(self) -> None:
        off = self._rec_off
        if off:
            self._rec_off = 0
            try:
                if self.lost is None:
                    send = self._send_records
                    assert send is not None
                    send(memoryview(self._records)[:off])
                    self.sent += off // self._rec_len
            except Exception as exc:  # noqa: BLE001 - python-can raises CanOperationError and OS errors
                self._fail(exc)
            return
        batch = self._batch
        if not batch:
            return
        self._in_batch.clear()
        try:
            if self.lost is None:
                if self._send_many is not None:
                    self._send_many(batch)
                else:
                    for m in batch:
                        self.bus.send(m)
                self.sent += len(batch)
        except Exception as exc:  # noqa: BLE001 - python-can raises CanOperationError and OS errors
            self._fail(exc)
        finally:
            batch.clear()

    def _fail(self, exc: BaseException) -> None:
        self.errors += 1
        if self.lost is None:
            self.lost = f"{type(exc).__name__}: {exc}"

    def recv(self, timeout: float | None) -> tuple[int, bytes | bytearray] | None:
        if self.lost is not None:
            if timeout:
                time.sleep(min(timeout, 0.05))
            return None
        q = self._raw_queue
        if q:                                 # arrived already: no call, no system call
            self.received += 1
            return q.popleft()
        try:
            if self._recv_raw is not None:
                got = self._recv_raw(timeout, self.spin_s) if self._spins and self.spin_s else self._recv_raw(timeout)
                if got is not None:
                    self.received += 1
                return got
            m = self.bus.recv(timeout)
        except Exception as exc:  # noqa: BLE001 - python-can raises CanOperationError and OS errors
            self._fail(exc)
            return None
        if m is None:
            return None
        self.received += 1
        if m.is_error_frame or m.is_remote_frame or m.is_extended_id:
            return (-1, m.data)
        return (m.arbitration_id, m.data)

    def close(self) -> None:
        try:
            self.bus.shutdown()
        except Exception:  # noqa: BLE001, S110 - a bus already gone has nothing left to shut
            pass


if TYPE_CHECKING:
    from configs.wire.link import LinkEnd
    from configs.wire.logport import LoggingPort

    def _every_port_is_a_bus_port(a: CanPort, b: LinkEnd, c: LoggingPort) -> tuple[BusPort, ...]:
        """Never called: mypy (make test) checks here that each port satisfies BusPort."""
        return a, b, c
