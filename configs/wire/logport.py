"""The port that logs every frame it carries (the CAN log of a node: ``.asc``, ``.blf``, candump
``.log``). Its own module so that the native build compiles it (configs/native.py): in a lockstep run
with its log on, it handles 750 000 frames of a 900 s scenario."""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from configs.wire.ports import BusPort

if TYPE_CHECKING:
    from configs.wire.asclog import AscFrameWriter


class LoggingPort:
    """Wraps a port and writes every frame sent and received to a python-can log file
    (``.asc``, ``.blf`` or candump ``.log``, chosen by the extension), stamped with ``clock()``
    seconds (simulation time in lockstep, so the log is the same on every machine)."""

    def __init__(self, port: BusPort, path: str, clock: Callable[[], float], channel: str = "vcan0") -> None:
        import can

        self.port = port
        self.path = path
        self._message: Any = can.Message      # (a module in an attribute: not in a compiled class)
        self._asc: AscFrameWriter | None = None
        if str(path).lower().endswith(".asc"):
            from configs.wire.asclog import AscFrameWriter

            self._asc = AscFrameWriter(path, channel)
            self._writer: Any = self._asc
        else:
            self._writer = can.Logger(path)
        # the .asc lines once python-can has written the log's start (its first frame): written
        # here, as AscFrameWriter.frame writes them (tests/wire/test_asclog.py), without a Python call
        self._asc_ch = 0
        self._asc_started = 0.0
        self._asc_write: Callable[[str], object] | None = None
        # a line is the time's text (the same for a step's frames), the id's, direction's and
        # length's (the same for each frame of that id) and the data's: the first two made once
        self._t_last = -1.0
        self._t_text = ""
        self._heads: dict[int, str] = {}      # (id << 5 | rx << 4 | length) -> 'ID  Rx   d 8 '
        self._lines: list[str] = []           # written at the port's flush (a step's) and at close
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
            asc = self._asc
            if asc is not None:
                t = self._clock()
                write = self._asc_write
                if write is None:
                    asc.frame(t, frame_id, data, rx)    # the first: python-can's own path, its header
                    if asc.header_written:
                        self._asc_ch, self._asc_started, self._asc_write = asc.ch, float(asc.started), asc.write
                    return
                if t != self._t_last:
                    self._t_last = t
                    if t >= self._asc_started:
                        t -= self._asc_started
                    self._t_text = f"{t: 9.6f} {self._asc_ch}  "
                n = len(data)
                key = frame_id << 5 | (16 if rx else 0) | n
                head = self._heads.get(key)
                if head is None:
                    head = f"{frame_id:<15X} {'Rx  ' if rx else 'Tx  '} d {n:x} "
                    self._heads[key] = head
                self._lines.append(self._t_text + head + data.hex(" ").upper() + "\n")
            else:
                self._writer.on_message_received(self._message(
                    timestamp=self._clock(), arbitration_id=frame_id, is_extended_id=False, data=bytes(data),
                    is_rx=rx, channel=self._channel))
        except OSError as exc:
            self.error = f"{self.path}: {exc.strerror or exc}"
            self.unlogged += 1

    def send(self, frame_id: int, data: bytes | bytearray) -> None:
        self._batch.append((frame_id, bytes(data)))
        self.port.send(frame_id, data)

    def _write_lines(self) -> None:
        lines, write = self._lines, self._asc_write
        if lines and write is not None:
            try:
                if self.error is None:
                    write("".join(lines))
                else:
                    self.unlogged += len(lines)
            except OSError as exc:
                self.error = f"{self.path}: {exc.strerror or exc}"
                self.unlogged += len(lines)
            lines.clear()

    def flush(self) -> None:
        for fid, data in self._batch:
            self._log(fid, data, False)
        self._batch.clear()
        self._write_lines()
        self.port.flush()

    def recv(self, timeout: float | None) -> tuple[int, bytes | bytearray] | None:
        got = self.port.recv(timeout)
        if got is not None:
            self._log(got[0], got[1], True)
        return got

    def close(self) -> None:
        self._write_lines()
        try:
            self._writer.stop()
        except OSError as exc:
            if self.error is None:
                self.error = f"{self.path}: {exc.strerror or exc}"
        finally:
            self.port.close()
