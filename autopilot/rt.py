"""Real-time options for a target computer: SCHED_FIFO priority, CPU affinity, a frozen garbage
collector, and a CPU wake-up latency held through /dev/cpu_dma_latency (as cyclictest does). Each is
tried and reported; where the system does not permit it (no CAP_SYS_NICE, a
container, not Linux) the run goes on and the message says what was refused and how to allow it."""

from __future__ import annotations

import gc
import os
import struct
import sys

DMA_LATENCY = "/dev/cpu_dma_latency"
_held: list[int] = []     # the open /dev/cpu_dma_latency: the kernel keeps the request while it is open


def parse_cpus(text: str) -> set[int]:
    """``"1"``, ``"0,2"`` or ``"2-3"`` to a set of CPU numbers (ValueError if malformed)."""
    cpus: set[int] = set()
    for part in text.split(","):
        part = part.strip()
        if "-" in part:
            a, b = part.split("-", 1)
            lo, hi = int(a), int(b)
            if lo > hi:
                raise ValueError(f"CPU range {part!r} runs backwards")
            cpus.update(range(lo, hi + 1))
        elif part:
            cpus.add(int(part))
    if not cpus or min(cpus) < 0:
        raise ValueError(f"no CPUs in {text!r}")
    return cpus


def hold_wakeup_latency(us: int, path: str = DMA_LATENCY) -> str:
    """Ask the kernel's PM QoS for CPU wake-up latency at most ``us`` (0: idle CPUs poll rather than
    sleep, the lowest tick lateness at the price of a busy idle CPU); held until the process ends."""
    if us < 0:
        return f"refused: {us} us is negative"
    try:
        fd = os.open(path, os.O_WRONLY)        # not O_CREAT: a missing device is not made a file
    except FileNotFoundError:
        return f"refused: no {path} (a kernel without PM QoS, or not Linux)"
    except PermissionError:
        return f"refused: {path} is not writable (needs root, or a udev rule giving the service's group write access)"
    except OSError as exc:
        return f"refused: {exc}"
    try:
        os.write(fd, struct.pack("i", us))
    except OSError as exc:
        os.close(fd)
        return f"refused: {exc}"
    _held.append(fd)                       # kept open for the process' life: closing drops the request
    return f"ok: {us} us, held"


def apply(fifo_priority: int | None = None, cpus: set[int] | None = None, freeze_gc: bool = False,
          wakeup_latency_us: int | None = None) -> dict:
    """Apply what was asked; returns {option: 'ok ...' | 'refused: why'} and prints each refusal."""
    out: dict[str, str] = {}
    if wakeup_latency_us is not None:
        out["wakeup_latency"] = hold_wakeup_latency(wakeup_latency_us)
    if cpus is not None:
        try:
            os.sched_setaffinity(0, cpus)
            out["cpu_affinity"] = f"ok: {sorted(os.sched_getaffinity(0))}"
        except (AttributeError, OSError, ValueError) as exc:
            out["cpu_affinity"] = f"refused: {exc} (CPUs here: {sorted(os.sched_getaffinity(0))})" \
                if hasattr(os, "sched_getaffinity") else f"refused: {exc}"
    if fifo_priority is not None:
        try:
            lo, hi = os.sched_get_priority_min(os.SCHED_FIFO), os.sched_get_priority_max(os.SCHED_FIFO)
            if not lo <= fifo_priority <= hi:
                raise ValueError(f"priority {fifo_priority} outside [{lo}, {hi}]")
            os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(fifo_priority))
            out["sched_fifo"] = f"ok: priority {fifo_priority}"
        except PermissionError as exc:
            out["sched_fifo"] = (f"refused: {exc.strerror}; needs CAP_SYS_NICE or an rtprio limit "
                                 "(systemd: AmbientCapabilities=CAP_SYS_NICE, or LimitRTPRIO=)")
        except (AttributeError, OSError, ValueError) as exc:
            out["sched_fifo"] = f"refused: {exc}"
    if freeze_gc:
        # everything built at start-up (configs, controllers, codecs) moves to the permanent
        # generation: later collections do not walk it, and the loop itself allocates nothing
        gc.collect()
        gc.freeze()
        out["gc"] = f"ok: frozen ({gc.get_freeze_count()} objects)"
    for k, v in out.items():
        if v.startswith("refused"):
            print(f"autopilot: real-time option {k} {v}; running without it", file=sys.stderr)
    return out
