"""CPU time of one scenario flown as ``sil regress`` flies it, for several checkouts, alternated.

Both nodes over a pair of their own, their poll off (``--spin-us 0``), the record as ``.npz``, the
autopilot's flight log: user + system seconds of the two processes (``RUSAGE_CHILDREN``). The
checkouts' runs alternate round by round, so that a machine whose speed drifts within the hour (a
virtual one) weighs on each alike; compare medians or minima, never one run against another.

    python scripts/cpu_ab.py SCENARIO ROUNDS CHECKOUT [CHECKOUT ...]
    python scripts/cpu_ab.py s6.3.1_vbs 4 /tmp/before /work/main

Each checkout needs its own ``.venv`` (``make native`` in it, to compare the native builds).
``AP_EXTRA`` adds arguments to the autopilot's command line (e.g. ``--gc-freeze``).
"""

from __future__ import annotations

import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def fly(tree: Path, scenario: str, tmp: str) -> tuple[float, float, float]:
    """(user s, system s, wall s) of one run of ``scenario`` with ``tree``'s code."""
    py = str(tree / ".venv" / "bin" / "python")
    sc = str(tree / "configs" / "scenarios" / f"{scenario}.yaml")
    bus = f"auvpair:{tmp}/pair"
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.monotonic()
    ap = subprocess.Popen([py, "-m", "sil.apnode", "--bus", bus, "--end-with-plant", "--scenario", sc,
                           "--status-json", f"{tmp}/status.json", "--log", f"{tmp}/ap.bin", "--gcs", "none",
                           "--spin-us", "0", *os.environ.get("AP_EXTRA", "").split()],
                          cwd=tree, stdout=subprocess.DEVNULL)
    plant = subprocess.Popen([py, "-m", "plant_sim", "node", "--bus", bus, "--scenario", sc, "--record",
                              f"{tmp}/record.npz", "--spin-us", "0"], cwd=tree, stdout=subprocess.DEVNULL)
    rc_plant, rc_ap = plant.wait(), ap.wait()
    if rc_plant or rc_ap:
        raise SystemExit(f"cpu_ab: {tree}: the plant exited with {rc_plant}, the autopilot with {rc_ap}")
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r1.ru_utime - r0.ru_utime, r1.ru_stime - r0.ru_stime, time.monotonic() - t0


def main(argv: list[str]) -> int:
    if len(argv) < 3 or not argv[1].isdigit():
        print("usage: python scripts/cpu_ab.py SCENARIO ROUNDS CHECKOUT [CHECKOUT ...]", file=sys.stderr)
        return 2
    scenario, rounds, trees = argv[0], int(argv[1]), [Path(t).resolve() for t in argv[2:]]
    for t in trees:
        if not (t / "configs" / "scenarios" / f"{scenario}.yaml").is_file() or not (t / ".venv").is_dir():
            print(f"cpu_ab: {t}: no configs/scenarios/{scenario}.yaml or no .venv there", file=sys.stderr)
            return 2
    cpu: dict[Path, list[float]] = {t: [] for t in trees}
    for _ in range(rounds):
        for t in trees:
            with tempfile.TemporaryDirectory() as tmp:
                u, s, w = fly(t, scenario, tmp)
            cpu[t].append(u + s)
            print(f"{t}: user {u:.2f} s, sys {s:.2f} s, cpu {u + s:.2f} s, wall {w:.1f} s", flush=True)
    for t in trees:
        v = sorted(cpu[t])
        print(f"{t}: cpu min {v[0]:.2f} s, median {v[len(v) // 2]:.2f} s over {len(v)} runs")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
