"""Discrete filters as biquads, designed once at start-up without scipy.

``bessel2_lowpass`` is the 2nd-order analog Bessel low-pass in the phase-normalised form (the
phase reaches -90 deg at ``wc``, as scipy.signal.bessel(norm='phase') and MATLAB give):
``H(s) = 1 / (s^2/wc^2 + sqrt(3) s/wc + 1)``, discretised by the bilinear transform with
pre-warping at ``wc``. The tests compare it with scipy.
"""

from __future__ import annotations

import math


class Biquad:
    """Direct form II transposed: y = (b0 + b1 z^-1 + b2 z^-2) / (1 + a1 z^-1 + a2 z^-2) x."""

    __slots__ = ("b0", "b1", "b2", "a1", "a2", "z1", "z2", "y")

    def __init__(self, b0: float, b1: float, b2: float, a1: float, a2: float) -> None:
        self.b0, self.b1, self.b2, self.a1, self.a2 = float(b0), float(b1), float(b2), float(a1), float(a2)
        self.z1 = self.z2 = self.y = 0.0

    def reset(self, value: float = 0.0) -> None:
        """Start at steady state with input and output ``value``."""
        g = (self.b0 + self.b1 + self.b2) / (1.0 + self.a1 + self.a2)
        x = value / g if g else 0.0
        self.y = value
        self.z2 = self.b2 * x - self.a2 * value
        self.z1 = self.b1 * x - self.a1 * value + self.z2

    def step(self, x: float) -> float:
        if not math.isfinite(x):
            return self.y
        y = self.b0 * x + self.z1
        self.z1 = self.b1 * x - self.a1 * y + self.z2
        self.z2 = self.b2 * x - self.a2 * y
        self.y = y
        return y


def bessel2_lowpass(wc_rad_s: float, dt_s: float, into: Biquad | None = None) -> Biquad:
    """2nd-order Bessel low-pass at ``wc_rad_s`` for sample time ``dt_s``.

    With ``into``, that filter gets the new coefficients and keeps its output: a parameter
    change moves the cut-off without a jump (the state is re-primed at the current output)."""
    if wc_rad_s <= 0 or dt_s <= 0 or wc_rad_s * dt_s >= math.pi:
        raise ValueError("need 0 < wc < pi / dt")
    # analog: 1 / (s^2/w0^2 + 2 z s/w0 + 1), w0 = wc, 2z = sqrt(3)
    two_z = math.sqrt(3.0)
    k = wc_rad_s / math.tan(wc_rad_s * dt_s / 2.0)   # bilinear s = k (1 - z^-1)/(1 + z^-1), pre-warped
    w = wc_rad_s
    a0 = k * k / (w * w) + two_z * k / w + 1.0
    a1 = 2.0 - 2.0 * k * k / (w * w)
    a2 = k * k / (w * w) - two_z * k / w + 1.0
    if into is None:
        return Biquad(1.0 / a0, 2.0 / a0, 1.0 / a0, a1 / a0, a2 / a0)
    y = into.y
    into.b0, into.b1, into.b2, into.a1, into.a2 = 1.0 / a0, 2.0 / a0, 1.0 / a0, a1 / a0, a2 / a0
    into.reset(y)
    return into
