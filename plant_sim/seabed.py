"""Seabed depth as a sum of profiles along one direction, and the altimeter's range to it.

Components (Section 6.3 and beyond): flat, incline (a ramp between two along-track distances),
sinusoid, piecewise-linear points, and a depth profile read from CSV. The seabed is uniform
across the profile direction ``azimuth_deg``.
"""

from __future__ import annotations

import bisect
import csv
import math
from pathlib import Path


class SeabedError(ValueError):
    """A seabed CSV file is malformed."""


def read_profile_csv(path: str | Path) -> list[tuple[float, float]]:
    """(distance, depth) rows of a seabed profile CSV with header ``distance_m,depth_m``."""
    p = Path(path)
    with p.open(newline="", encoding="utf-8") as fh:
        lines = [ln for ln in fh if ln.strip() and not ln.lstrip().startswith("#")]
    reader = csv.reader(lines)
    header = next(reader, None)
    if header is None or [h.strip() for h in header] != ["distance_m", "depth_m"]:
        raise SeabedError(f"{p}: header must be 'distance_m,depth_m'; got {header!r}")
    rows: list[tuple[float, float]] = []
    for n, row in enumerate(reader, start=2):
        try:
            s, d = (float(v) for v in row)
        except ValueError:
            raise SeabedError(f"{p}: data row {n}: expected two numbers; got {row!r}") from None
        if not (math.isfinite(s) and math.isfinite(d)):
            raise SeabedError(f"{p}: data row {n}: values must be finite; got {row!r}")
        if rows and s <= rows[-1][0]:
            raise SeabedError(f"{p}: data row {n}: distance_m must increase; {s} follows {rows[-1][0]}")
        rows.append((s, d))
    if len(rows) < 2:
        raise SeabedError(f"{p}: needs at least two points")
    return rows


class _Piecewise:
    __slots__ = ("s", "d")

    def __init__(self, points: list[tuple[float, float]] | list[list[float]]) -> None:
        self.s = [float(p[0]) for p in points]
        self.d = [float(p[1]) for p in points]

    def __call__(self, s: float) -> float:
        xs = self.s
        if s <= xs[0]:
            return self.d[0]
        if s >= xs[-1]:
            return self.d[-1]
        i = bisect.bisect_right(xs, s) - 1
        t = (s - xs[i]) / (xs[i + 1] - xs[i])
        return self.d[i] + t * (self.d[i + 1] - self.d[i])

    def slope(self, s: float) -> float:
        """d(depth)/ds: the segment's, 0 beyond the ends."""
        xs = self.s
        if s <= xs[0] or s >= xs[-1]:
            return 0.0
        i = bisect.bisect_right(xs, s) - 1
        return (self.d[i + 1] - self.d[i]) / (xs[i + 1] - xs[i])


class Seabed:
    """Depth of the seabed (m, positive down) at a horizontal NED position."""

    __slots__ = ("_ca", "_sa", "_flat", "_ramps", "_sines", "_tables", "max_slope")

    def __init__(self, cfg: dict) -> None:
        az = math.radians(cfg["azimuth_deg"])
        self._ca, self._sa = math.cos(az), math.sin(az)
        self._flat = 0.0
        self._ramps: list[tuple[float, float, float]] = []
        self._sines: list[tuple[float, float, float]] = []
        self._tables: list[_Piecewise] = []
        for c in cfg["components"]:
            t = c["type"]
            if t == "flat":
                self._flat += c["depth"]
            elif t == "incline":
                if c["end"] <= c["start"]:
                    raise ValueError(f"seabed incline: end {c['end']} must be after start {c['start']}")
                self._ramps.append((math.tan(math.radians(c["slope_deg"])), c["start"], c["end"]))
            elif t == "sinusoid":
                self._sines.append((c["amplitude"], 2.0 * math.pi / c["wavelength"],
                                    math.radians(c["phase_deg"])))
            elif t == "piecewise":
                self._tables.append(_Piecewise(c["points"]))
            elif t == "csv":
                self._tables.append(_Piecewise(read_profile_csv(c["file"])))
            else:  # the schema admits no other type
                raise ValueError(f"unknown seabed component {t!r}")
        # a bound on |d depth / ds| everywhere: the step of the ray cast that cannot cross the seabed
        g = sum((abs(r[0]) for r in self._ramps), 0.0) + sum((abs(a * k) for a, k, _ in self._sines), 0.0)
        for tab in self._tables:
            g += max((abs((tab.d[i + 1] - tab.d[i]) / (tab.s[i + 1] - tab.s[i])) for i in range(len(tab.s) - 1)),
                     default=0.0)
        self.max_slope = g

    def along(self, x: float, y: float) -> float:
        """Along-track distance s of a horizontal position."""
        return x * self._ca + y * self._sa

    def depth_along(self, s: float) -> float:
        d = self._flat
        for slope, s0, s1 in self._ramps:
            if s > s0:
                d -= slope * ((s if s < s1 else s1) - s0)
        for amp, k, ph in self._sines:
            d += amp * math.sin(k * s + ph)
        for tab in self._tables:
            d += tab(s)
        return d

    def slope_along(self, s: float) -> float:
        """d(depth)/ds at along-track distance s (positive: deeper ahead)."""
        g = 0.0
        for slope, s0, s1 in self._ramps:
            if s0 < s < s1:
                g -= slope
        for amp, k, ph in self._sines:
            g += amp * k * math.cos(k * s + ph)
        for tab in self._tables:
            g += tab.slope(s)
        return g

    def direction(self) -> tuple[float, float]:
        """Unit vector (north, east) along which the profile varies."""
        return self._ca, self._sa

    def depth(self, x: float, y: float) -> float:
        return self.depth_along(x * self._ca + y * self._sa)

    def ray(self, x: float, y: float, z: float, dx: float, dy: float, dz: float, max_range: float,
            min_step: float = 0.25, max_iter: int = 160) -> float:
        """Range from (x, y, z) along the unit vector (dx, dy, dz) to the seabed, or -1 if it is not
        met within ``max_range`` (or the start is already in it).

        Any ray, forward-looking ones too: the height above the seabed along the ray, h(r), falls
        at most at ``L = max_slope |ds| + dz`` per metre of ray, so a step of h / L cannot pass through
        it (sphere tracing, not below ``min_step``); the crossing is then bisected to 1 mm."""
        ca, sa = self._ca, self._sa
        s0 = x * ca + y * sa
        ds = dx * ca + dy * sa
        h = self.depth_along(s0) - z
        if h <= 0.0:
            return -1.0
        lip = self.max_slope * (ds if ds > 0.0 else -ds) + (dz if dz > 0.0 else 0.0)
        if lip <= 1e-9:
            return -1.0                 # level over a flat seabed, or pointing up: never meets it
        r = 0.0
        for _ in range(max_iter):
            step = h / lip
            if step < min_step:
                step = min_step
            r_new = r + step
            if r_new > max_range:
                r_new = max_range
            h_new = self.depth_along(s0 + r_new * ds) - (z + r_new * dz)
            if h_new <= 0.0:
                lo, hi = r, r_new
                while hi - lo > 1e-3:
                    mid = 0.5 * (lo + hi)
                    if self.depth_along(s0 + mid * ds) - (z + mid * dz) > 0.0:
                        lo = mid
                    else:
                        hi = mid
                return 0.5 * (lo + hi)
            if r_new >= max_range:
                return -1.0
            r, h = r_new, h_new
        return -1.0

    def range_along(self, x: float, y: float, z: float, dx: float, dy: float, dz: float,
                    max_range: float) -> float:
        """Range from (x, y, z) along the unit vector (dx, dy, dz) to the seabed, or -1 if none.

        Fixed-point iteration on the ray; it converges in a few steps for slopes well below
        the beam's angle from the horizontal and gives up (returns -1) otherwise.
        """
        if dz <= 0.05:
            return -1.0
        r = (self.depth(x, y) - z) / dz
        if r < 0.0:
            return -1.0
        for _ in range(8):
            r_new = (self.depth(x + r * dx, y + r * dy) - z) / dz
            if abs(r_new - r) < 1e-4:
                r = r_new
                break
            r = r_new
        else:
            return -1.0
        if r < 0.0 or r > max_range:
            return -1.0
        return r
