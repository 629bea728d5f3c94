"""Injected clocks. In lockstep the autopilot's time is the time stamped on the plant's frames;
in real time it is ``time.monotonic_ns() // 1000``. Both are integer microseconds."""

import time

from autopilot.timeutil import Unwrapper


class LockstepClock:
    """Time set from PLANT_TIME frames (wrap-safe), never from the wall."""

    __slots__ = ("_unwrap", "now_us")

    def __init__(self) -> None:
        self._unwrap = Unwrapper()
        self.now_us = 0

    def set_wire(self, time_us_u32: int) -> int:
        self.now_us = self._unwrap.update(int(time_us_u32))
        return self.now_us

    def __call__(self) -> int:
        return self.now_us

    @property
    def backward(self) -> int:
        """PLANT_TIMEs refused for going back in time."""
        return self._unwrap.backward


class MonotonicClock:
    """Wall-clock monotonic time from the start of the process."""

    __slots__ = ("_t0",)

    def __init__(self) -> None:
        self._t0 = time.monotonic_ns() // 1000

    def __call__(self) -> int:
        return time.monotonic_ns() // 1000 - self._t0
