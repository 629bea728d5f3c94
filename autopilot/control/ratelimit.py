"""Slew-rate limiter."""

import math


class RateLimiter:
    __slots__ = ("rate", "value")

    def __init__(self, rate_per_s: float, initial: float = 0.0) -> None:
        if rate_per_s <= 0:
            raise ValueError("rate must be positive")
        self.rate = float(rate_per_s)
        self.value = float(initial)

    def reset(self, value: float) -> None:
        self.value = float(value)

    def step(self, target: float, dt: float) -> float:
        if not math.isfinite(target) or dt <= 0.0:
            return self.value
        d = target - self.value
        lim = self.rate * dt
        if d > lim:
            d = lim
        elif d < -lim:
            d = -lim
        self.value += d
        return self.value
