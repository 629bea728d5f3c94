"""``python -m sil bench``: autopilot tick cost, bus round trip, closed-loop speed, allocations.

* tick: one autopilot tick with every task of the table due (time advanced by a second per
  tick), frames encoded to a port that drops them;
* bus round trip: a frame to an echo process over the software bus and back (auvbus on a
  Unix socket, the harness' default), 2000 times;
* every run has the VBS task working (the coupled controller of Section 6.2, regen air);
* closed loop: 600 s of altitude keeping over the 2 m / 75 m sinusoid at 1.5 m/s, in one process
  (in-memory link) and between two processes: on a pair of their own (``auvpair:``, no broker,
  what ``sil run`` uses) and through the software bus' broker;
* allocations: after warm-up, 10 000 ticks with every task due; blocks still allocated that
  tracemalloc attributes to files in ``autopilot/``.
"""

from __future__ import annotations

import gc
import itertools
import os
import statistics
import sys
import time
import tracemalloc
from pathlib import Path
from typing import Any

from autopilot.failsafe import CONTROL_TASKS

AUTOPILOT_DIR = str(Path(__file__).resolve().parents[1] / "autopilot")

SINUSOID = {"azimuth_deg": 0.0, "components": [{"type": "flat", "depth": 100.0},
                                                 {"type": "sinusoid", "amplitude": 2.0, "wavelength": 75.0,
                                                  "phase_deg": 0.0}]}
LOOP_OVERRIDES = {"plant": {"initial": {"position_ned": [0.0, 0.0, 90.0], "body_velocity": [1.5, 0.0, 0.0],
                                        "thrust": 70.0}},
                  "environment": {"seabed": SINUSOID}}
LOOP_AP_ARGS = ["--mode", "altitude", "--altitude", "10", "--heading-deg", "0", "--speed", "1.5", "--vbs", "coupled"]


class _NullPort:
    lost = None

    def send(self, frame_id: int, data: bytes | bytearray) -> None:
        pass

    def flush(self) -> None:
        pass

    def recv(self, timeout: float | None) -> None:
        return None

    def close(self) -> None:
        pass


_sinks: list = []


_logs: list = []             # flight logs of the bench's autopilots, closed at exit


def _ticking_autopilot(link: bool = False, log: bool | str = False) -> Any:
    from autopilot.core import Autopilot, load_config

    # the VBS task in the table and working (the thesis' coupled controller, regen air)
    ap = Autopilot(load_config(overrides={"vbs": {"strategy": "coupled"}}), _NullPort(), lockstep=True)
    s = ap.sensors
    s.depth, s.altitude_range, s.u, s.t_depth = 90.0, 10.0, 1.5, 0
    s.u_water, s.dvl_lock, s.t_dvl = 1.4, 1, 0     # bottom lock and water track: the filter's longest path
    s.mark_valid()
    ap.hold_altitude(10.0, 0.0, 1.5)
    if link:
        # the ground link streaming to a loopback socket that nobody reads (the kernel drops what
        # does not fit): the cost of encoding and sending, every stream due on every tick
        import socket

        from autopilot.gcs.link import GroundLink

        sink = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        sink.bind(("127.0.0.1", 0))
        _sinks.append(sink)
        # the link's wall clock is the ticks' (1 s apart here): its bandwidth limit refills in
        # step, so the send cap is reached every tick as on a link with room to spare
        ap.link = GroundLink(ap, f"udpout:127.0.0.1:{sink.getsockname()[1]}", wall_ns=lambda: ap.now_us * 1000)
    if log:
        # the flight log to a temporary file, its writer thread draining it as on a vehicle
        import atexit
        import tempfile

        from autopilot.flightlog import FlightLog
        from autopilot.gcs.params import ParamTable

        fd, path = tempfile.mkstemp(suffix=".bin", prefix="bench-")
        os.close(fd)
        flog = FlightLog(path, thread=log != "no_thread")
        ap.attach_log(flog)
        flog.start(ap, "bench", "0" * 64, list(ParamTable().values(ap.cfg).items()))
        _logs.append((flog, path))
        if len(_logs) == 1:
            atexit.register(_close_logs)
    return ap


def _close_logs() -> None:
    while _logs:
        flog, path = _logs.pop()
        flog.close()
        try:
            os.unlink(path)
        except OSError:
            pass


def tick_times(n: int = 5000, link: bool = False, stats: dict | None = None, log: bool = False,
               after: dict | None = None) -> dict:
    """The tick's time (its tasks), every task due; ``after``: filled with the time of the work after
    the tick (``Autopilot.after_tick``: the flight log's records, the link's parameter file)."""
    ap = _ticking_autopilot(link, log)
    now = 0
    for _ in range(200):
        now += 1_000_000
        ap.tick(now)
        ap.after_tick()
    perf = time.perf_counter_ns
    times = []
    after_t = []
    for _ in range(n):
        now += 1_000_000           # every task is due: the slowest rate is 1 Hz
        t0 = perf()
        ap.tick(now)
        t1 = perf()
        ap.after_tick()
        after_t.append(perf() - t1)
        times.append(t1 - t0)
    times.sort()
    after_t.sort()
    if stats is not None:
        stats.update({t["name"]: t for t in ap.scheduler.stats()})
    if after is not None:
        after.update(median=round(statistics.median(after_t) / 1000.0, 2),
                     p99=round(after_t[int(0.99 * (n - 1))] / 1000.0, 2))
    return {"median": round(statistics.median(times) / 1000.0, 2), "p99": round(times[int(0.99 * (n - 1))] / 1000.0, 2)}


def alloc_windows(n: int = 10_000, link: bool = False, windows: int = 2,
                  log: bool = False) -> list[tuple[int, list[str]]]:
    """Blocks left by files in autopilot/ over each of ``windows`` successive windows of ``n`` ticks
    (every task due, and the work after each tick), and where they were made (file:line, for a
    report). Traced from before the warm-up, so values replaced during a window were traced when
    made. With ``log`` the flight log is written and drained to its file from this thread every
    50 ticks (its writer thread's locals, alive at a snapshot, are not the tick's)"""
    tracemalloc.start(1)
    ap = _ticking_autopilot(link, "no_thread" if log else False)
    drain = ap.flight_log.w.drain if ap.flight_log is not None else None
    # the tasks are timed on a clock that advances 1 us a reading, not on the wall clock: what is
    # counted here is allocation, and on a loaded machine real overruns pushed the overrun counters
    # past CPython's cached small ints (256), each crossing counted as a block (CI saw 1; 2-4 with
    # three CPU hogs). Timing is measured by tick_times, on the real clock.
    ap.scheduler.timer = itertools.count(0, 1000).__next__
    if ap.scheduler.cpu_timer is not None:
        # lockstep: a CPU clock slower than the wall clock, so that every tick takes the path of one
        # the thread lost the CPU in (its times scaled), the one with more arithmetic
        ap.scheduler.cpu_timer = itertools.count(0, 700).__next__
    now = 0
    for k in range(500):
        now += 1_000_000
        ap.tick(now)
        ap.after_tick()
        if drain is not None and k % 50 == 0:
            drain()
    flt = [tracemalloc.Filter(True, AUTOPILOT_DIR + "/*")]
    out = []
    gc.collect()
    before = tracemalloc.take_snapshot().filter_traces(flt)
    for _ in range(windows):
        for k in range(n):
            now += 1_000_000
            ap.tick(now)
            ap.after_tick()
            if drain is not None and k % 50 == 0:
                drain()
        gc.collect()
        after = tracemalloc.take_snapshot().filter_traces(flt)
        diff = after.compare_to(before, "lineno")
        out.append((sum(d.count_diff for d in diff),
                    [f"{d.traceback[0].filename}:{d.traceback[0].lineno} {d.count_diff:+d}" for d in diff
                     if d.count_diff]))
        before = after
    tracemalloc.stop()
    return out


def alloc_blocks(n: int = 10_000, link: bool = False) -> int:
    """Blocks left by autopilot/ after ``n`` ticks (the first window of ``alloc_windows``)."""
    return alloc_windows(n, link, windows=1)[0][0]


ECHO = r"""
import sys
from configs.wire import open_bus
bus = open_bus(sys.argv[1])
def raw(timeout):    # the software bus' raw receive; any other python-can bus's Message
    m = bus.recv(timeout)
    return None if m is None else (m.arbitration_id, bytes(m.data))
raw = getattr(bus, "recv_raw", raw)
print("ready", flush=True)
while True:
    got = raw(5.0)
    if got is None:
        break
    fid, data = got
    if fid == 0x7FF:
        break
    import can
    bus.send(can.Message(arbitration_id=fid + 1, data=data, is_extended_id=False))
bus.shutdown()
"""


def bus_rtt(n: int = 2000, spec: str | None = None) -> dict:
    """Frame round trips (send, the echo process answers, receive) over ``spec``, default a private
    software bus: median and p99 in microseconds."""
    import can

    from configs.wire import open_bus
    from sil.procs import ProcessGroup

    with ProcessGroup() as g:
        if spec is None:
            _, ports = g.start_bus()
            spec = f"auvbus:{ports['unix']}"
        echo = g.start("echo", [sys.executable, "-c", ECHO, spec])
        deadline = time.monotonic() + 10
        while "ready" not in echo.out_path.read_text():
            if time.monotonic() > deadline or echo.poll() is not None:
                raise RuntimeError(f"echo process did not start:\n{echo.tail()}")
            time.sleep(0.01)
        bus = open_bus(spec)
        recv = getattr(bus, "recv_raw", bus.recv)       # the software bus' raw receive, else python-can's
        msg = can.Message(arbitration_id=0x100, data=bytes(8), is_extended_id=False)
        times = []
        perf = time.perf_counter_ns
        for _ in range(n + 100):
            t0 = perf()
            bus.send(msg)
            got = recv(2.0)
            if got is None:
                raise RuntimeError("echo lost a frame")
            times.append(perf() - t0)
        bus.send(can.Message(arbitration_id=0x7FF, data=b"", is_extended_id=False))
        bus.shutdown()
        echo.wait(5)
    times = sorted(times[100:])
    return {"median": round(statistics.median(times) / 1000.0, 1), "p99": round(times[int(0.99 * (n - 1))] / 1000.0, 1)}


def rt_inprocess(sim_s: float) -> float:
    import math

    from sil.lockstep import InProcessLoop

    loop = InProcessLoop(plant_overrides=LOOP_OVERRIDES, ap_overrides={"vbs": {"strategy": "coupled"}})
    loop.at(loop.plant.dt, lambda lp: lp.ap.hold_altitude(10.0, math.radians(0.0), 1.5))
    t0 = time.perf_counter()
    loop.run(sim_s, record=False)
    return sim_s / (time.perf_counter() - t0)


def rt_bus(sim_s: float, spec: str | None = None) -> float:
    """Two processes in lockstep: over ``spec``, by default a pair of their own (no broker);
    ``"broker"``: through a fresh software bus."""
    from sil.procs import run_two_process

    summary = run_two_process(sim_s, bus=spec, plant_overrides=LOOP_OVERRIDES, autopilot_args=LOOP_AP_ARGS)
    return float(summary["rt_factor"])


# the tasks reported beside the link: those that fly the vehicle and the failsafe task
REPORTED_TASKS = ("failsafe", *CONTROL_TASKS)


def link_figures(n: int = 5000) -> dict:
    """The tick with the ground link on (every stream due every tick, the send cap reached), the
    telemetry task's own cost, and the control tasks' cost beside it: the link runs last, after
    the outputs, so it cannot delay them."""
    st: dict = {}
    tick = tick_times(n, link=True, stats=st)
    tel = st["telemetry"]
    return {"tick_us": tick, "telemetry_us": {"avg": round(tel["avg_us"], 1), "p99": round(tel["p99_us"], 1),
                                              "max": round(tel["max_us"], 1)},
            "control_us": {k: round(st[k]["p99_us"], 1) for k in REPORTED_TASKS},
            "alloc_blocks_per_10k_ticks": alloc_blocks(link=True)}


def run_bus(spec: str, sim_s: float = 600.0) -> dict:
    """The figures that depend on the bus, over ``spec`` (e.g. socketcan:vcan0): the frame round trip
    and the two-process lockstep loop. The autopilot's own tick costs do not depend on it."""
    return {"bus": spec, "bus_rtt_us": bus_rtt(spec=spec), "rt_factor_bus": round(rt_bus(sim_s, spec), 1),
            "sim_s": sim_s}


def run(sim_s: float = 600.0) -> dict:
    st: dict = {}
    tick = tick_times(stats=st)
    tasks = {k: {"avg": round(v["avg_us"], 1), "p99": round(v["p99_us"], 1)} for k, v in st.items()}
    st_log: dict = {}
    after: dict = {}
    tick_log = tick_times(stats=st_log, log=True, after=after)
    tasks_log = {k: {"avg": round(v["avg_us"], 1), "p99": round(v["p99_us"], 1)} for k, v in st_log.items()}
    with_log = {"tick_us": tick_log, "tasks_us": tasks_log, "after_tick_us": after,
                "alloc_blocks_per_10k_ticks": alloc_windows(10 * 1024, log=True, windows=2)[1][0]}
    return {"tick_us": tick, "tasks_us": tasks, "with_flight_log": with_log, "bus_rtt_us": bus_rtt(),
            "rt_factor_inprocess": round(rt_inprocess(sim_s), 1), "rt_factor_bus": round(rt_bus(sim_s), 1),
            "rt_factor_broker": round(rt_bus(sim_s, "broker"), 1),
            "alloc_blocks_per_10k_ticks": alloc_blocks(), "sim_s": sim_s, "with_ground_link": link_figures()}


