"""Control blocks free of I/O: PID, rate limiter, biquad filters and their designs."""

from autopilot.control.filters import Biquad, bessel2_lowpass
from autopilot.control.pid import Pid
from autopilot.control.ratelimit import RateLimiter

__all__ = ["Biquad", "Pid", "RateLimiter", "bessel2_lowpass"]
