"""Chapter 3's verdicts in a SIL report, on the thesis' own words (sil/report.chapter3_rows)."""

import json
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[2]
pytestmark = pytest.mark.slow      # two SIL runs of 120 s simulated


def _rows(tmp_path: Path, rate_deg_s: float | None) -> dict:
    sc = yaml.safe_load((ROOT / "configs" / "scenarios" / "fig3.15_heading.yaml").read_text())
    if rate_deg_s is not None:
        sc["plant"]["vehicle"] = {"planes": {"rate_limit_deg_s": rate_deg_s}}
    sc["checks"] = []
    path = tmp_path / f"fig3.15_heading_{rate_deg_s}.yaml"
    path.write_text(yaml.safe_dump(sc))
    out = tmp_path / f"out_{rate_deg_s}"
    r = subprocess.run([sys.executable, "-m", "sil", "run", str(path), "--out", str(out)], capture_output=True,
                       text=True, timeout=600, cwd=ROOT)
    assert r.returncode == 0, r.stderr
    thesis = json.loads((out / "summary.json").read_text())["thesis"]
    return {row["metric"]: row for row in thesis if row["id"] == "fig3.15"}


def test_fig_3_15_overshoot_is_the_planes_rate_limit(tmp_path):
    """The thesis: the heading reaches 10 deg within 20 s and D removes the overshoot. With its 1 deg/s
    planes ours peaks at 13.3 deg and settles in ~40 s (not reproduced); with the same vehicle's
    planes at 1 rad/s it holds (docs/model.md: 'Overshoot of depth and heading')."""
    slow = _rows(tmp_path, None)
    assert slow["reach_s"]["holds"] is True
    assert all(r["quote"].startswith("3.3, Fig 3.15: \"the derivative term removes") for r in slow.values()), slow
    assert slow["peak_deg"]["holds"] is False and 12.5 < slow["peak_deg"]["ours"] < 14.0
    assert slow["settle_s"]["holds"] is False and slow["settle_s"]["ours"] > 30.0
    fast = _rows(tmp_path, 57.3)
    assert all(fast[k]["holds"] is True for k in ("reach_s", "peak_deg", "settle_s")), fast
    assert fast["peak_deg"]["ours"] < 10.1 and fast["settle_s"]["ours"] < 10.0
