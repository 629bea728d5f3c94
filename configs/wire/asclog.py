"""A Vector ASC log writer for the contract's frames, line for line what python-can's ``ASCWriter``
writes, without a ``can.Message`` a frame: python-can's path (a Message, ``channel2int``'s regular
expression, two ``str.format``) cost a third of the plant's CPU time in a lockstep run with its CAN
log on (13.9 of 43 s, profiled on s6.3.1_vbs, 749 000 frames). Its header, its first line and its
end are python-can's own (this is its subclass); tests/wire/test_asclog.py compares the two."""

from __future__ import annotations

import can
from can.util import channel2int


class AscFrameWriter(can.ASCWriter):
    """``ASCWriter`` with ``frame(t, id, data, rx)`` for standard-id data frames of 0-8 bytes."""

    def __init__(self, file: str, channel: str = "vcan0") -> None:
        super().__init__(file)
        n = channel2int(channel)
        self._channel_name = channel
        self.ch: int = self.channel if n is None else n + 1
        self.write = self.file.write

    def frame(self, t: float, frame_id: int, data: bytes | bytearray, rx: bool) -> None:
        if not self.header_written:         # python-can's own path writes the block's start
            self.on_message_received(can.Message(timestamp=t, arbitration_id=frame_id, is_extended_id=False,
                                                 data=bytes(data), is_rx=rx, channel=self._channel_name))
            return
        if t >= self.started:
            t -= self.started
        self.write(f"{t: 9.6f} {self.ch}  {frame_id:<15X} {'Rx  ' if rx else 'Tx  '} d {len(data):x} "
                    f"{data.hex(' ').upper()}\n")
