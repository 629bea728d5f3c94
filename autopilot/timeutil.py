"""Integer time helpers. Internal time is an unbounded int of microseconds; 32-bit wire
fields wrap, and every comparison of them goes through these wrap-safe helpers."""

U32 = 1 << 32
HALF = 1 << 31


def u32(t: int) -> int:
    """The 32-bit wire value of an integer time."""
    return t & 0xFFFFFFFF


def u32_diff(a: int, b: int) -> int:
    """Signed difference a - b of two wrapping 32-bit values, in -2^31 .. 2^31 - 1."""
    d = (a - b) & 0xFFFFFFFF
    return d - U32 if d >= HALF else d


def u16_diff(a: int, b: int) -> int:
    """Signed difference a - b of two wrapping 16-bit values (the lockstep step), in -2^15 .. 2^15 - 1."""
    d = (a - b) & 0xFFFF
    return d - 0x10000 if d >= 0x8000 else d


def u32_after(a: int, b: int) -> bool:
    """True if wrapping value a is strictly later than b (within half the range)."""
    return u32_diff(a, b) > 0


class Unwrapper:
    """Turns a wrapping 32-bit time stream into an unbounded monotonic integer time.

    A value earlier than the last one (within half the range) is refused and counted in
    ``backward``: it leaves the time and the reference it is measured from where they were. Taking
    it as the new reference would count the way back up again as new time (100, 80, 120 used to
    give 140, a forged or stale frame moving the clock ahead of the sender's)."""

    __slots__ = ("_last", "_total", "_started", "backward")

    def __init__(self) -> None:
        self._last = 0
        self._total = 0
        self._started = False
        self.backward = 0

    def update(self, wire: int) -> int:
        wire &= 0xFFFFFFFF
        if not self._started:
            self._started = True
            self._last = wire
            self._total = wire
            return wire
        d = u32_diff(wire, self._last)
        if d < 0:
            self.backward += 1
            return self._total
        self._last = wire
        self._total += d
        return self._total

    @property
    def value(self) -> int:
        return self._total
