"""The envelope map of a sweep: two grid keys as axes (slope x speed), one panel per value of a
third (the VBS strategy), and per cell the minimum seabed clearance and the altitude RMS error.

A cell where the hull touched the seabed is marked with an X, one where a failsafe fired with a
dot, one whose run failed its checks with a frame. ``python -m sil sweep ... --map X,Y[,PANEL]``.
"""

from __future__ import annotations

import math
from pathlib import Path

import configs

METRICS = (("seabed_clearance_min_m", "minimum seabed clearance (m)", "RdYlGn"),
           ("altitude_rms_m", "altitude RMS error (m)", "viridis_r"))


def resolve(keys: list[str], name: str) -> str:
    """The grid key ``name`` names: itself, or the one key it ends (``slope_deg``)."""
    if name in keys:
        return name
    hits = [k for k in keys if k.endswith("." + name)]
    if len(hits) != 1:
        raise configs.ConfigError("--map", name, f"names {'none' if not hits else 'several'} of the grid keys "
                                  f"{', '.join(keys)}")
    return hits[0]


def draw(rows: list[dict], x: str, y: str, panel: str | None, path: Path, title: str) -> Path:
    """Write the map of ``rows`` ({"params": {...}, "metrics": {...}, "passed": bool}) to ``path``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    xs = sorted({r["params"][x] for r in rows})
    ys = sorted({r["params"][y] for r in rows})
    panels = sorted({r["params"][panel] for r in rows}, key=str) if panel else [None]
    fig, axes = plt.subplots(len(METRICS), len(panels), figsize=(3.6 * len(panels) + 1.0, 3.2 * len(METRICS)),
                             squeeze=False)
    for mi, (metric, label, cmap) in enumerate(METRICS):
        vals = [r["metrics"].get(metric) for r in rows]
        finite = [v for v in vals if isinstance(v, (int, float)) and math.isfinite(v)]
        lo, hi = (min(finite), max(finite)) if finite else (0.0, 1.0)
        if metric == "seabed_clearance_min_m":
            lo = min(lo, 0.0)
        for pi, pv in enumerate(panels):
            ax = axes[mi][pi]
            grid = np.full((len(ys), len(xs)), np.nan)
            for r in rows:
                if panel and r["params"][panel] != pv:
                    continue
                i, j = ys.index(r["params"][y]), xs.index(r["params"][x])
                v = r["metrics"].get(metric)
                grid[i, j] = v if isinstance(v, (int, float)) else np.nan
                m = r["metrics"]
                cx, cy = j, i
                txt = f"{grid[i, j]:.1f}" if math.isfinite(grid[i, j]) else "-"
                ax.text(cx, cy, txt, ha="center", va="center", fontsize=7)
                if (m.get("seabed_contact_s") or 0.0) > 0.0:
                    ax.plot(cx, cy, marker="x", color="k", markersize=14, mew=2)
                elif m.get("failsafe_first") not in (None, "none"):
                    ax.plot(cx, cy + 0.3, marker="o", color="k", markersize=4)
                if not r.get("passed", True):
                    ax.add_patch(plt.Rectangle((cx - 0.5, cy - 0.5), 1, 1, fill=False, ec="k", lw=1.5))
            im = ax.imshow(grid, origin="lower", cmap=cmap, vmin=lo, vmax=hi if hi > lo else lo + 1.0,
                           aspect="auto")
            ax.set_xticks(range(len(xs)), [f"{v:g}" if isinstance(v, float) else str(v) for v in xs], fontsize=7)
            ax.set_yticks(range(len(ys)), [f"{v:g}" if isinstance(v, float) else str(v) for v in ys], fontsize=7)
            ax.set_xlabel(x.split(".")[-1], fontsize=8)
            if pi == 0:
                ax.set_ylabel(f"{y.split('.')[-1]}\n{label}", fontsize=8)
            if mi == 0:
                ax.set_title(f"{panel.split('.')[-1]} = {pv}" if panel else title, fontsize=9)
            fig.colorbar(im, ax=ax, shrink=0.8)
    fig.suptitle(f"{title}  (X: touched the seabed; dot: a failsafe; frame: checks failed)", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
