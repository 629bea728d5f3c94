"""The in-process lockstep link: two ports joined by bounded rings (re-exported by configs.wire.ports).

Its own module so that the native build (configs/native.py) compiles it: a closed loop in one
process hands every frame through here twice.
"""

from __future__ import annotations

from collections import deque


class LinkEnd:
    """One end of a LocalLink (a BusPort)."""

    def __init__(self, inbox: deque[tuple[int, bytes]], outbox: deque[tuple[int, bytes]],
                 capacity: int) -> None:
        self._in = inbox
        self._out = outbox
        self._cap = capacity
        self._pending: list[tuple[int, bytes]] = []
        self.sent = self.received = self.errors = self.dropped = 0
        self.lost: str | None = None     # as CanPort's: an in-process link is never lost

    def send(self, frame_id: int, data: bytes | bytearray) -> None:
        self._pending.append((frame_id, bytes(data)))

    def flush(self) -> None:
        room = self._cap - len(self._out)
        n = len(self._pending)
        if n > room:
            self.dropped += n - room
            del self._pending[room:]
        self._out.extend(self._pending)
        self.sent += len(self._pending)
        self._pending.clear()

    def recv(self, timeout: float | None) -> tuple[int, bytes] | None:
        if self._in:
            self.received += 1
            return self._in.popleft()
        return None

    def close(self) -> None:
        self._in.clear()


class LocalLink:
    """Two ends of an in-process lockstep link: frames are handed over in bounded rings.

    No python-can in between, so a whole closed loop runs in one process at the speed of the
    plant and the autopilot themselves. Same frames and codec as on a real bus.
    """

    def __init__(self, capacity: int = 4096) -> None:
        a_to_b: deque[tuple[int, bytes]] = deque()
        b_to_a: deque[tuple[int, bytes]] = deque()
        self.a = LinkEnd(b_to_a, a_to_b, capacity)
        self.b = LinkEnd(a_to_b, b_to_a, capacity)
