"""Control blocks free of I/O: PID, rate limiter, biquad filters and their designs."""

from configs.native import enable as _native

_native(__name__, __path__)      # the compiled modules, if built and current (configs/native.py)

# the package path must be set before its modules are imported
from autopilot.control.filters import Biquad, bessel2_lowpass
from autopilot.control.pid import Pid
from autopilot.control.ratelimit import RateLimiter

__all__ = ["Biquad", "Pid", "RateLimiter", "bessel2_lowpass"]
