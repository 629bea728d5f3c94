"""PID with derivative on measurement, conditional-integration anti-windup, output limits,
bumpless reset and the P/I/D components exposed for logging (after simple-pid, with integer
time handled by the caller: ``dt`` in seconds is passed in, computed from integer microseconds)."""

from __future__ import annotations

import math


class Pid:
    __slots__ = ("kp", "ki", "kd", "out_min", "out_max", "i_min", "i_max", "p", "i", "d", "out",
                 "_last_meas", "_have_last", "rejected", "saturated")

    def __init__(self, kp: float, ki: float, kd: float, out_min: float, out_max: float,
                 i_limit: float | None = None) -> None:
        self.p = self.i = self.d = self.out = 0.0
        self.set_gains(kp, ki, kd, out_min, out_max, i_limit)
        self._last_meas = 0.0
        self._have_last = False
        self.rejected = 0
        self.saturated = False

    def set_gains(self, kp: float, ki: float, kd: float, out_min: float, out_max: float,
                  i_limit: float | None = None) -> None:
        """New gains and limits, keeping the state (a parameter change between ticks)."""
        if out_min >= out_max:
            raise ValueError("out_min must be below out_max")
        self.kp, self.ki, self.kd = float(kp), float(ki), float(kd)
        self.out_min, self.out_max = float(out_min), float(out_max)
        lim = float(i_limit) if i_limit is not None else max(abs(out_min), abs(out_max))
        self.i_min, self.i_max = -lim, lim
        self.i = min(max(self.i, self.i_min), self.i_max)

    def reset(self, output: float = 0.0, measurement: float | None = None) -> None:
        """Bumpless: the next step continues from ``output`` (integrator preloaded)."""
        self.i = min(max(float(output), self.i_min), self.i_max)
        self.p = self.d = 0.0
        self.out = min(max(float(output), self.out_min), self.out_max)
        if measurement is not None and math.isfinite(measurement):
            self._last_meas = measurement
            self._have_last = True
        else:
            self._have_last = False

    def step(self, error: float, measurement: float, dt: float, meas_rate: float | None = None,
             hold_integrator: bool = False) -> float:
        """One update. ``error`` = set point - measurement (wrapped by the caller for angles).

        The derivative acts on the measurement: ``-kd * meas_rate`` if given (a gyro, a
        vertical speed), else the difference quotient of ``measurement``. ``hold_integrator``
        freezes the integrator for this step (the actuator downstream is rate-limited).
        """
        if not (math.isfinite(error) and math.isfinite(measurement) and dt > 0.0) or (
                meas_rate is not None and not math.isfinite(meas_rate)):
            self.rejected += 1
            return self.out
        if meas_rate is None:
            rate = (measurement - self._last_meas) / dt if self._have_last else 0.0
        else:
            rate = meas_rate
        self._last_meas = measurement
        self._have_last = True
        p = self.kp * error
        d = -self.kd * rate
        i = self.i
        u = p + i + d
        # integrate only if that does not drive a saturated output further out
        di = self.ki * error * dt
        if not (hold_integrator or (u >= self.out_max and di > 0.0) or (u <= self.out_min and di < 0.0)):
            i = min(max(i + di, self.i_min), self.i_max)
        u = p + i + d
        sat = u > self.out_max or u < self.out_min
        if u > self.out_max:
            u = self.out_max
        elif u < self.out_min:
            u = self.out_min
        self.p, self.i, self.d, self.out, self.saturated = p, i, d, u, sat
        return u
