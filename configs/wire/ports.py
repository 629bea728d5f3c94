"""The frame ports a node talks through: a python-can bus and a log (the in-process lockstep link: link.py).

Every port has the same five members (``BusPort``): ``send`` queues a frame of the current batch,
``flush`` puts the batch on the wire, ``recv`` returns ``(id, data)`` or None, ``close``, and
``lost``: None, or the first error of a bus that failed.
"""

from __future__ import annotations

import time
from collections.abc import Callable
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


# how long a lockstep node's receive polls before it sleeps: a step's compute on the other side is
# 0.1-0.3 ms, and waking from select costs ~0.1 ms each way on these virtual CPUs (two-process
# lockstep 41x -> 65x real time here, and no loss with a second run beside it: sil bench)
LOCKSTEP_SPIN_S = 0.001


class CanPort:
    """Frame I/O over a python-can bus, with preallocated outgoing messages.

    ``send`` queues a frame of the current batch; ``flush`` puts the batch on the bus in order
    (one system call where the bus supports ``send_many``). ``recv`` returns ``(id, data)``.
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


class LoggingPort:
    """Wraps a port and writes every frame sent and received to a python-can log file
    (``.asc``, ``.blf`` or candump ``.log``, chosen by the extension), stamped with ``clock()``
    seconds (simulation time in lockstep, so the log is the same on every machine)."""

    def __init__(self, port: BusPort, path: str, clock: Callable[[], float], channel: str = "vcan0") -> None:
        import can

        self.port = port
        self.path = path
        self._can = can
        if str(path).lower().endswith(".asc"):
            from configs.wire.asclog import AscFrameWriter

            self._writer: Any = AscFrameWriter(path, channel)
            self._frame: Callable[[float, int, bytes | bytearray, bool], None] | None = self._writer.frame
        else:
            self._writer = can.Logger(path)
            self._frame = None
        self._clock = clock
        self._channel = channel
        self._batch: list = []
        # a log that cannot be written (a full disk) never takes the node down: the first error is
        # kept, the frames not logged are counted, and the node flies on
        self.error: str | None = None
        self.unlogged = 0

    @property
    def lost(self) -> str | None:
        """The wrapped port's: the bus lost, whatever the log."""
        return self.port.lost

    def _log(self, frame_id: int, data: bytes | bytearray, rx: bool) -> None:
        if frame_id < 0:
            return
        if self.error is not None:
            self.unlogged += 1
            return
        try:
            if self._frame is not None:
                self._frame(self._clock(), frame_id, data, rx)
            else:
                self._writer.on_message_received(self._can.Message(
                    timestamp=self._clock(), arbitration_id=frame_id, is_extended_id=False, data=bytes(data),
                    is_rx=rx, channel=self._channel))
        except OSError as exc:
            self.error = f"{self.path}: {exc.strerror or exc}"
            self.unlogged += 1

    def send(self, frame_id: int, data: bytes | bytearray) -> None:
        self._batch.append((frame_id, bytes(data)))
        self.port.send(frame_id, data)

    def flush(self) -> None:
        for fid, data in self._batch:
            self._log(fid, data, False)
        self._batch.clear()
        self.port.flush()

    def recv(self, timeout: float | None) -> tuple[int, bytes | bytearray] | None:
        got = self.port.recv(timeout)
        if got is not None:
            self._log(got[0], got[1], True)
        return got

    def close(self) -> None:
        try:
            self._writer.stop()
        except OSError as exc:
            if self.error is None:
                self.error = f"{self.path}: {exc.strerror or exc}"
        finally:
            self.port.close()


if TYPE_CHECKING:
    from configs.wire.link import LinkEnd

    def _every_port_is_a_bus_port(a: CanPort, b: LinkEnd, c: LoggingPort) -> tuple[BusPort, ...]:
        """Never called: mypy (make test) checks here that each port satisfies BusPort."""
        return a, b, c
