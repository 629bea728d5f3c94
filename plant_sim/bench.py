"""``python -m plant_sim bench``: the cost of one full plant step and its memory over an hour.

The step timed is the whole plant at the default step size: vehicle dynamics with six planes,
thruster, both VBS (one pumping, one free-flowing, so their flow paths run), sensors and power.
"""

from __future__ import annotations

import gc
import math
import statistics
import sys
import time

from plant_sim.plant import Plant, load_plant_config


def busy_plant() -> Plant:
    ov = {"plant": {"initial": {"position_ned": [0.0, 0.0, 200.0], "body_velocity": [2.0, 0.0, 0.0],
                                "thrust": 200.0}},
          "environment": {"seabed": {"components": [{"type": "flat", "depth": 2000.0}]}}}   # open water
    plant = Plant(load_plant_config(overrides=ov))
    c = plant.commands
    c.thrust = 200.0
    return plant


def drive(plant: Plant, k: int) -> None:
    """Commands that keep every part of the model working: planes sweep, VBS cycles."""
    c = plant.commands
    a = math.radians(10.0) * math.sin(k * 0.002)
    for i in range(len(c.planes)):
        c.planes[i] = a if i % 2 == 0 else -a
    phase = (k // 3000) % 2
    c.vbs[0].pump_dir, c.vbs[0].pump_level = (1, 1.0) if phase == 0 else (-1, 1.0)
    c.vbs[1].ff_open = 1.0
    c.vbs[1].charge = phase == 1


def run(steps: int = 20000, hour_s: float = 3600.0) -> dict:
    plant = busy_plant()
    for k in range(500):
        drive(plant, k)
        plant.step()
    gc.collect()
    times = []
    perf = time.perf_counter_ns
    t_all = perf()
    for k in range(steps):
        drive(plant, k)
        t0 = perf()
        plant.step()
        times.append(perf() - t0)
    wall = (perf() - t_all) * 1e-9
    times.sort()
    median = statistics.median(times) / 1000.0
    p99 = times[int(0.99 * (len(times) - 1))] / 1000.0
    step_total = sum(times) * 1e-9
    sim_s = steps * plant.dt
    mem = memory_growth(hour_s)
    return {"plant_step_us": {"median": round(median, 2), "p99": round(p99, 2)},
            "dt_us": plant.dt_us,
            "ms_per_sim_s": round(step_total / sim_s * 1e3, 3),
            "ms_per_sim_s_with_driver": round(wall / sim_s * 1e3, 3),
            "memory_growth_kb": max(mem["rss_kb"], 0),
            "memory_growth_blocks": mem["blocks"],
            "memory_run_sim_s": hour_s}


def _rss_kb() -> int:
    """Resident set size of this process (kB), from /proc where it exists."""
    try:
        with open("/proc/self/status", encoding="ascii") as fh:
            for line in fh:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1])
    except OSError:
        pass
    import resource

    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss


def memory_growth(sim_s: float) -> dict:
    """Growth of resident memory and of live Python blocks from minute one to ``sim_s``."""
    plant = busy_plant()
    n = int(round(sim_s / plant.dt))
    warm = min(n, int(60.0 / plant.dt))
    for k in range(warm):
        drive(plant, k)
        plant.step()
    gc.collect()
    rss0, blocks0 = _rss_kb(), sys.getallocatedblocks()
    for k in range(warm, n):
        drive(plant, k)
        plant.step()
    gc.collect()
    return {"rss_kb": _rss_kb() - rss0, "blocks": sys.getallocatedblocks() - blocks0}
