"""Lockstep results do not depend on the machine: an autopilot paused at random (as a loaded CI
machine preempts it), and a plant stalled once for longer than the autopilot's plant timeout, fly
exactly as undisturbed ones.

The pauses are real (SIGSTOP/SIGCONT of the autopilot process, 25-60 ms each, many per second, timed
to land while it computes), so ticks overrun their 20 ms on the wall clock. In lockstep the
scheduler runs every due task anyway (in real time it skips the ones that no longer fit) and
measures budgets on the thread's CPU time, which a pause does not advance: no late tick, no overrun
from the pauses, and every metric that is not a wall-clock figure equal to the last bit.
"""

import json
import os
import random
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest
import yaml

import configs
from sil.regress import NOT_BASELINED
from tests.procs import children, state


def _scenario(tmp_path: Path) -> Path:
    # the VBS-only pitch manoeuvre (Fig 5.24): every VBS decision shows in the metrics
    sc = yaml.safe_load(configs.path("scenarios/fig5.24_vbs_pitch.yaml").read_text())
    sc["duration_s"] = 150.0
    sc["name"] = "pitch150"
    sc["checks"] = []
    p = tmp_path / "pitch150.yaml"
    p.write_text(yaml.safe_dump(sc), encoding="utf-8")
    return p


def _child(parent: int, cmd: str) -> int | None:
    return next((pid for pid, args in children(parent).items() if cmd in " ".join(args)), None)


def _sim_s(progress: Path) -> float:
    try:
        return float(progress.read_text().split()[0])
    except (OSError, ValueError, IndexError):
        return 0.0


def _run(scenario: Path, out: Path, pause: bool) -> dict:
    proc = subprocess.Popen([sys.executable, "-m", "sil", "run", str(scenario), "--out", str(out)],
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    stop = threading.Event()
    pauses = []                  # 1 when the pause caught the autopilot running, 0 when waiting
    stalled = []

    def pauser() -> None:
        rnd = random.Random(7)
        while not stop.is_set():
            pid = _child(proc.pid, "sil.apnode")     # the autopilot as sil run starts it
            if pid is None:
                time.sleep(0.02)
                continue
            if not stalled and _sim_s(out / ".pitch150.progress") >= 30.0:
                # once: the plant silent for 0.6 s (plant timeout 0.4 s): latched, reported, cleared
                plant = _child(proc.pid, "plant_sim node")
                if plant is not None:
                    os.kill(plant, signal.SIGSTOP)
                    time.sleep(0.6)
                    os.kill(plant, signal.SIGCONT)
                    stalled.append(plant)
            # stop it while it computes, not while it waits for the plant: a pause there changes
            # nothing, and a lockstep autopilot waits most of the time (here 97 % of pauses at random
            # times landed in a wait; a CI run had no pause inside a tick at all)
            deadline = time.monotonic() + 0.2
            while (st := state(pid)) != "R" and time.monotonic() < deadline:
                pass
            try:
                os.kill(pid, signal.SIGSTOP)
                time.sleep(rnd.uniform(0.025, 0.06))
            except ProcessLookupError:
                return
            finally:
                try:
                    os.kill(pid, signal.SIGCONT)
                except ProcessLookupError:
                    pass
            pauses.append(int(st == "R"))
            time.sleep(rnd.uniform(0.0, 0.05))

    th = threading.Thread(target=pauser, daemon=True)
    if pause:
        th.start()
    try:
        text, _ = proc.communicate(timeout=600)
    finally:
        stop.set()
        if pause:
            th.join(5.0)
    assert proc.returncode == 0, text
    metrics = json.loads((out / "pitch150.metrics.json").read_text())
    return {"metrics": metrics, "pauses": len(pauses), "computing": sum(pauses), "stalled": stalled}


@pytest.mark.slow
def test_a_preempted_autopilot_flies_the_same_in_lockstep(tmp_path):
    sc = _scenario(tmp_path)
    calm = _run(sc, tmp_path / "calm", pause=False)
    rough = _run(sc, tmp_path / "rough", pause=True)

    def flight(m: dict) -> dict:
        return {k: v for k, v in m.items() if k not in NOT_BASELINED and not k.startswith("task_")}

    a, b = flight(calm["metrics"]), flight(rough["metrics"])
    assert a["vbs_mass_change_fore_kg"] != 0.0          # the VBS did move water
    assert a == b, {k: (a[k], b.get(k)) for k in a if a[k] != b.get(k)}
    # the pauses did stop it while it computed (on the wall clock, 13-24 ticks in such a run went over
    # 20 ms: measured when the budgets were timed on the wall clock in lockstep too)
    assert rough["pauses"] >= 20 and rough["computing"] >= 10, (rough["pauses"], rough["computing"])
    # and did not count as its work: no tick over 20 ms of CPU time, nothing skipped
    assert rough["metrics"]["late_ticks"] == 0 and rough["metrics"]["skips"] == 0, rough["metrics"]
    assert rough["metrics"]["plant_stalls"] >= 1 and rough["metrics"]["failsafes"] == 0, rough["stalled"]
