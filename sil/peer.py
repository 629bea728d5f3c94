"""``python -m sil bench --peer DIR``: ours timed beside Fossen's PythonVehicleSimulator (PVS), the
Python vehicle simulation users would otherwise reach for, in the same run under the same load.

PVS is not a dependency and nothing of it is shipped: DIR is a checkout of its ``src`` folder (the
one holding ``python_vehicle_simulator``; README "Speed beside a peer"). Its REMUS 100 at a 20 ms
step with its own depth and heading autopilot (``depthHeadingAutopilot``, the sliding-mode depth
loop and PID heading of its ``main.py`` case 9), timed as its ``mainLoop.simulate`` runs it but
without the ``np.vstack`` of every step into its table (that grows with the run and would time the
table, not the vehicle). Figures, alternated ours/peer ``rounds`` times so that a change in the
machine's load falls on both, each the median of the rounds:

* plant: one dynamics step (ours: ``Plant.step``, which samples the sensors too; PVS:
  ``remus100.dynamics`` + ``attitudeEuler``), and its cost per simulated second;
* closed loop in one process: ours the plant, the contract codec and the autopilot's task table
  (``InProcessLoop``), PVS its vehicle and its autopilot: real-time factor;
* ratios: our plant's cost per simulated second over PVS's, our loop's real-time factor over PVS's,
  and our two-process lockstep's over PVS's in-process loop.
"""

from __future__ import annotations

import math
import statistics
import sys
import time
from pathlib import Path
from typing import Any

DT = 0.02


def _pvs(path: str) -> tuple[Any, Any]:
    src = Path(path)
    if (src / "src" / "python_vehicle_simulator").is_dir():
        src = src / "src"
    if not (src / "python_vehicle_simulator").is_dir():
        raise FileNotFoundError(f"{path}: no python_vehicle_simulator package in it (a PVS checkout's src folder)")
    if str(src) not in sys.path:
        sys.path.insert(0, str(src))
    from python_vehicle_simulator.lib.gnc import attitudeEuler
    from python_vehicle_simulator.vehicles.remus100 import remus100

    return remus100, attitudeEuler


def pvs_plant_us(path: str, n: int = 3000) -> float:
    """PVS's REMUS 100: one dynamics step plus its attitude integration, at fixed controls (us)."""
    import numpy as np

    remus100, attitude_euler = _pvs(path)
    v = remus100("depthHeadingAutopilot", 30.0, 50.0, 1525.0, 0.5, -30.0)
    eta = np.zeros(6)
    nu, u_actual = v.nu, v.u_actual
    u_control = v.depthHeadingAutopilot(eta, nu, DT)
    for _ in range(200):                                   # warm-up
        nu, u_actual = v.dynamics(eta, nu, u_actual, u_control, DT)
        eta = attitude_euler(eta, nu, DT)
    t0 = time.perf_counter()
    for _ in range(n):
        nu, u_actual = v.dynamics(eta, nu, u_actual, u_control, DT)
        eta = attitude_euler(eta, nu, DT)
    return (time.perf_counter() - t0) / n * 1e6


def pvs_loop_rt(path: str, sim_s: float = 120.0) -> float:
    """PVS's REMUS 100 with its depth and heading autopilot, as mainLoop.simulate steps it: x real time."""
    import numpy as np

    remus100, attitude_euler = _pvs(path)
    v = remus100("depthHeadingAutopilot", 30.0, 50.0, 1525.0, 0.5, -30.0)
    eta = np.zeros(6)
    nu, u_actual = v.nu, v.u_actual
    steps = int(round(sim_s / DT))
    t0 = time.perf_counter()
    for _ in range(steps):
        u_control = v.depthHeadingAutopilot(eta, nu, DT)
        nu, u_actual = v.dynamics(eta, nu, u_actual, u_control, DT)
        eta = attitude_euler(eta, nu, DT)
    return sim_s / (time.perf_counter() - t0)


def our_plant_us(n: int = 3000) -> float:
    """Our plant: one step at 20 ms with every part working (planes sweeping, one VBS pumping, one
    free-flowing: plant_sim bench's plant); a step samples the sensors itself."""
    from plant_sim.bench import busy_plant, drive

    p = busy_plant()
    for k in range(200):
        drive(p, k)
        p.step()
    t0 = time.perf_counter()
    for k in range(n):
        drive(p, k)
        p.step()
    return (time.perf_counter() - t0) / n * 1e6


def run(path: str, rounds: int = 3, sim_s: float = 120.0, with_bus: bool = True) -> dict:
    from sil.bench import rt_bus, rt_inprocess

    ours_p, peer_p, ours_l, peer_l, ours_b, ours_k = [], [], [], [], [], []
    for _ in range(rounds):
        ours_p.append(our_plant_us())
        peer_p.append(pvs_plant_us(path))
        ours_l.append(rt_inprocess(sim_s))
        peer_l.append(pvs_loop_rt(path, sim_s))
        if with_bus:
            ours_b.append(rt_bus(sim_s))              # a pair of their own (sil run's default)
            ours_k.append(rt_bus(sim_s, "broker"))    # through the software bus' broker
    med = statistics.median
    out = {"peer": "PythonVehicleSimulator remus100, depthHeadingAutopilot, dt 20 ms", "rounds": rounds,
           "sim_s": sim_s,
           "plant_step_us": {"ours": round(med(ours_p), 1), "peer": round(med(peer_p), 1),
                             "ours_runs": [round(x, 1) for x in ours_p], "peer_runs": [round(x, 1) for x in peer_p]},
           "loop_rt_factor": {"ours_inprocess": round(med(ours_l), 1), "peer": round(med(peer_l), 1),
                              "ours_runs": [round(x, 1) for x in ours_l], "peer_runs": [round(x, 1) for x in peer_l]}}
    # the targets, as ratios measured here
    out["ratios"] = {"plant_cost_per_sim_s": round(med(ours_p) / med(peer_p), 3),            # target <= 0.35
                     "loop_inprocess_rt": round(med(ours_l) / med(peer_l), 3)}               # target >= 1.5
    if with_bus:
        out["loop_rt_factor"]["ours_two_process"] = round(med(ours_b), 1)
        out["loop_rt_factor"]["ours_two_process_runs"] = [round(x, 1) for x in ours_b]
        out["loop_rt_factor"]["ours_two_process_broker"] = round(med(ours_k), 1)
        out["loop_rt_factor"]["ours_two_process_broker_runs"] = [round(x, 1) for x in ours_k]
        out["ratios"]["loop_two_process_rt"] = round(med(ours_b) / med(peer_l), 3)            # target >= 0.5
    out["targets"] = {"plant_cost_per_sim_s": "<= 0.35", "loop_inprocess_rt": ">= 1.5", "loop_two_process_rt": ">= 0.5"}
    out["met"] = {"plant_cost_per_sim_s": out["ratios"]["plant_cost_per_sim_s"] <= 0.35,
                  "loop_inprocess_rt": out["ratios"]["loop_inprocess_rt"] >= 1.5}
    if with_bus:
        out["met"]["loop_two_process_rt"] = out["ratios"]["loop_two_process_rt"] >= 0.5
    assert math.isfinite(out["ratios"]["plant_cost_per_sim_s"])
    return out
