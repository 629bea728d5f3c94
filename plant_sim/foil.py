"""Hydroplane section coefficients: a symmetric section's cl and cd over the full circle.

The table is a CSV of ``alpha_deg, cl, cd`` from 0 to 180 deg (comment lines start with #).
It is resampled once onto a uniform grid over -180..180 deg so that a lookup in the step is
an index and one linear interpolation.
"""

from __future__ import annotations

import csv
import math
from pathlib import Path


class SectionError(ValueError):
    """The section table file is malformed."""


def read_section_csv(path: str | Path) -> list[tuple[float, float, float]]:
    """Rows (alpha_deg, cl, cd) of a section table, checked for shape and order."""
    rows: list[tuple[float, float, float]] = []
    p = Path(path)
    with p.open(newline="", encoding="utf-8") as fh:
        lines = [ln for ln in fh if ln.strip() and not ln.lstrip().startswith("#")]
    reader = csv.reader(lines)
    header = next(reader, None)
    if header is None or [h.strip() for h in header] != ["alpha_deg", "cl", "cd"]:
        raise SectionError(f"{p}: header must be 'alpha_deg,cl,cd'; got {header!r}")
    for n, row in enumerate(reader, start=2):
        try:
            a, cl, cd = (float(v) for v in row)
        except ValueError:
            raise SectionError(f"{p}: data row {n}: expected three numbers; got {row!r}") from None
        if not all(math.isfinite(v) for v in (a, cl, cd)) or cd < 0.0:
            raise SectionError(f"{p}: data row {n}: values must be finite and cd >= 0; got {row!r}")
        if rows and a <= rows[-1][0]:
            raise SectionError(f"{p}: data row {n}: alpha_deg must increase; {a} follows {rows[-1][0]}")
        rows.append((a, cl, cd))
    if not rows or rows[0][0] != 0.0 or rows[-1][0] != 180.0:
        raise SectionError(f"{p}: alpha_deg must run from 0 to 180 (symmetric section)")
    return rows


class SectionTable:
    """cl(alpha), cd(alpha) of a symmetric section for alpha in radians, any value."""

    __slots__ = ("cl", "cd", "inv_step", "n")

    def __init__(self, rows: list[tuple[float, float, float]], step_deg: float = 0.25) -> None:
        n = int(round(360.0 / step_deg))
        a_src = [r[0] for r in rows]
        self.cl: list[float] = []
        self.cd: list[float] = []
        for k in range(n + 2):
            a = -180.0 + k * step_deg
            if a > 180.0:  # one guard point past +180 wraps onto -180
                a -= 360.0
            cl, cd = _interp(abs(a), a_src, rows)
            self.cl.append(cl if a >= 0.0 else -cl)
            self.cd.append(cd)
        self.inv_step = 1.0 / math.radians(step_deg)
        self.n = n

    @classmethod
    def from_csv(cls, path: str | Path) -> SectionTable:
        return cls(read_section_csv(path))

    def coefficients(self, alpha: float) -> tuple[float, float]:
        """(cl, cd) at angle of attack ``alpha`` (rad), wrapped into -pi..pi."""
        if alpha > math.pi or alpha < -math.pi:
            alpha = math.remainder(alpha, 2.0 * math.pi)
        f = (alpha + math.pi) * self.inv_step
        i = int(f)
        if i >= self.n:
            i = self.n - 1
        fr = f - i
        cl, cd = self.cl, self.cd
        return cl[i] + fr * (cl[i + 1] - cl[i]), cd[i] + fr * (cd[i + 1] - cd[i])


def _interp(a: float, a_src: list[float], rows: list[tuple[float, float, float]]) -> tuple[float, float]:
    import bisect

    j = bisect.bisect_right(a_src, a) - 1
    if j >= len(rows) - 1:
        return rows[-1][1], rows[-1][2]
    a0, cl0, cd0 = rows[j]
    a1, cl1, cd1 = rows[j + 1]
    t = (a - a0) / (a1 - a0)
    return cl0 + t * (cl1 - cl0), cd0 + t * (cd1 - cd0)
