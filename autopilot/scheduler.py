"""A static task table in the ArduPilot manner (AP_Scheduler).

Each task: name, rate (Hz), budget (us), priority (lower runs first), and a callable taking the
integer time in microseconds. Per tick, due tasks run in priority order; a task whose budget no
longer fits the time left in the tick is skipped this tick (counted) and stays due. Per task:
runs, min/avg/max execution time, overruns (execution over budget), slips (started two or more
periods late), skips. Load is an exponential average of busy time over the tick period.
Counters are preallocated integers; an overrun is counted and reported, never raised.

Skipping belongs to real time only. In lockstep (``skip_late=False``) the tick's time is
simulated and does not run out: every due task runs, whatever the machine did meanwhile, and the
ticks whose tasks no longer fitted the period on ``timer`` are counted in ``late_ticks`` instead of
being cut short. Otherwise a preempted autopilot would fly differently on a loaded machine, and
lockstep results would not be the same everywhere.

``timer`` is the clock the tasks are timed on: the wall clock (``perf_counter_ns``). In real time
the budgets are measured on it, where a preempted task does miss its deadline. In lockstep the
autopilot also gives ``cpu_timer``, the thread's CPU time (``thread_time_ns``), so that overruns there
are its own work, not the machine's: the tick is bracketed by two readings of it and each task timed
on the wall clock between (the thread's CPU clock is a system call, ~1 us here against 0.06 us for
the wall clock's: one reading a task was 7.5 % of the lockstep autopilot's CPU time). A tick the
thread kept the CPU through has each task's wall time as its CPU time. On one it lost the CPU in
(its wall span longer than its CPU time), the time lost is taken from the task with the longest
wall time, the one it fell in (a preemption lasts milliseconds, a task tens of microseconds), and
what is left of it from the next longest: exact when the loss was inside one task, the times add up
to the tick's CPU time and none is more than that, so preemption alone never makes an overrun of a
task whose budget the tick's whole work fits in (every budget in configs/autopilot.yaml is several
times a tick's work). The tick's overruns and its late flag are judged at its end, on those times.
"""

from __future__ import annotations

import time
from array import array
from collections.abc import Callable


class Task:
    __slots__ = ("name", "rate_hz", "period_us", "budget_us", "priority", "fn", "last_us", "runs",
                 "t_min_ns", "t_max_ns", "t_sum_ns", "overruns", "slips", "skips", "_hist", "_hist_i", "_orig_fn")

    def __init__(self, name: str, rate_hz: float, budget_us: int, priority: int, fn: Callable[[int], None]) -> None:
        if rate_hz <= 0 or budget_us <= 0:
            raise ValueError(f"task {name}: rate and budget must be positive")
        self.name = name
        self.rate_hz = rate_hz
        self.period_us = int(round(1e6 / rate_hz))
        self.budget_us = int(budget_us)
        self.priority = int(priority)
        self.fn = fn
        self.last_us: int | None = None
        self.runs = 0
        self.t_min_ns = 0
        self.t_max_ns = 0
        self.t_sum_ns = 0
        self.overruns = 0
        self.slips = 0
        self.skips = 0
        self._hist = array("q", bytes(8 * 1024))   # ring of recent execution times (ns), no objects held
        self._hist_i = 0

    def stats(self) -> dict:
        n = min(self.runs, len(self._hist))
        recent = sorted(self._hist[:n].tolist()) if n else [0]
        return {"name": self.name, "rate_hz": self.rate_hz, "budget_us": self.budget_us, "runs": self.runs,
                "min_us": self.t_min_ns / 1000.0, "avg_us": (self.t_sum_ns / self.runs / 1000.0) if self.runs else 0.0,
                "max_us": self.t_max_ns / 1000.0, "median_us": recent[(len(recent) - 1) // 2] / 1000.0,
                "p99_us": recent[int(0.99 * (len(recent) - 1))] / 1000.0,
                "overruns": self.overruns, "slips": self.slips, "skips": self.skips}


class Scheduler:
    """Runs the table once per tick. ``tick_us`` is the base period the load is measured against."""

    def __init__(self, tasks: list[Task] | tuple[Task, ...], tick_us: int,
                 timer: Callable[[], int] = time.perf_counter_ns, skip_late: bool = True,
                 cpu_timer: Callable[[], int] | None = None) -> None:
        if cpu_timer is not None and skip_late:
            raise ValueError("cpu_timer is for lockstep (skip_late=False): in real time the wall clock is the deadline")
        self.skip_late = bool(skip_late)
        self.cpu_timer = cpu_timer
        self.late_ticks = 0
        self.tasks = tuple(sorted(tasks, key=lambda t: t.priority))
        names = [t.name for t in self.tasks]
        if len(set(names)) != len(names):
            raise ValueError("task names must be unique")
        self.tick_us = int(tick_us)
        self.timer = timer
        self.ticks = 0
        self.load = 0.0
        self.last_tick_ns = 0
        self.max_tick_ns = 0
        self.tick_overruns = 0
        if len(self.tasks) > 16:
            raise ValueError("at most 16 tasks (the flight log's TICK record has a bit for each)")
        self._tick_dt = array("q", bytes(8 * 16))     # this tick's wall time of each task (cpu_timer)
        # this tick's tasks that overran and that were skipped, a bit each by table order (the
        # flight log's TICK record, from which a replay reproduces the timing: autopilot/replay.py)
        self.tick_ovr = 0
        self.tick_skip = 0
        # a replay (autopilot/replay.py): now_us -> the logged tick's (busy ns, overran, skipped), which
        # then decide the skips, the overruns and the load instead of the timer's readings
        self.replay: Callable[[int], tuple[int, int, int]] | None = None

    def run(self, now_us: int) -> int:
        """Run the tasks due at ``now_us``; returns the number run."""
        if self.cpu_timer is not None:
            return self._run_cpu(now_us)
        timer = self.timer
        replay = self.replay
        if replay is not None:
            busy_log, ovr_log, skip_log = replay(now_us)
        t_start = timer()
        limit_ns = self.tick_us * 1000
        ran = 0
        t_prev = t_start
        skip_late = self.skip_late
        late = False
        ovr = skip = 0
        i = -1
        for task in self.tasks:
            i += 1
            if not self._is_due(task, now_us):
                continue
            budget_ns = task.budget_us * 1000
            if replay is not None:
                if skip_log >> i & 1:
                    task.skips += 1
                    skip |= 1 << i
                    continue
            elif ran and (t_prev - t_start) + budget_ns > limit_ns:
                if skip_late:
                    task.skips += 1
                    skip |= 1 << i
                    continue
                late = True
            self._due(task, now_us)
            task.fn(now_us)
            t_end = timer()
            dt = t_end - t_prev
            t_prev = t_end
            if self._timed(task, dt, budget_ns, (dt > budget_ns) if replay is None else (ovr_log >> i & 1) != 0):
                ovr |= 1 << i
            ran += 1
        # the tick's busy time ends with its last task (the tasks not due after it cost nothing to
        # pass over): one reading of the timer less a tick
        self._ticked(t_prev - t_start if replay is None else busy_log, ovr, skip, late)
        return ran

    def _run_cpu(self, now_us: int) -> int:
        """``run`` in lockstep with ``cpu_timer`` (module docstring): nothing skipped, the tasks timed
        on the wall clock between two readings of the thread's CPU clock, judged at the tick's end."""
        timer = self.timer
        replay = self.replay
        if replay is not None:
            busy_log, ovr_log, skip_log = replay(now_us)
        tick_dt = self._tick_dt
        cpu_timer = self.cpu_timer
        assert cpu_timer is not None
        c_start = cpu_timer()
        t_start = timer()
        t_prev = t_start
        ran_mask = skip = 0
        ran = 0
        i = -1
        for task in self.tasks:
            i += 1
            if not self._is_due(task, now_us):
                continue
            if replay is not None and skip_log >> i & 1:
                task.skips += 1
                skip |= 1 << i
                continue
            self._due(task, now_us)
            task.fn(now_us)
            t_end = timer()
            tick_dt[i] = t_end - t_prev
            t_prev = t_end
            ran_mask |= 1 << i
            ran += 1
        wall = t_prev - t_start
        cpu = cpu_timer() - c_start
        lost = wall - cpu if 0 < cpu < wall else 0      # the thread lost the CPU in this tick
        busy = wall - lost
        n = len(self.tasks)
        while lost > 0:                         # from the longest, then the next (module docstring)
            j = -1
            big = 0
            for i in range(n):
                if ran_mask >> i & 1 and tick_dt[i] > big:
                    big = tick_dt[i]
                    j = i
            if j < 0:
                break
            take = big if big < lost else lost
            tick_dt[j] = big - take
            lost -= take
        limit_ns = self.tick_us * 1000
        late = False
        ovr = 0
        spent = 0
        done = 0
        i = -1
        for task in self.tasks:
            i += 1
            if not ran_mask >> i & 1:
                continue
            dt = tick_dt[i]
            budget_ns = task.budget_us * 1000
            if done and spent + budget_ns > limit_ns:     # as run() judges it, on the tick's own times
                late = True
            spent += dt
            done += 1
            if self._timed(task, dt, budget_ns, (dt > budget_ns) if replay is None else (ovr_log >> i & 1) != 0):
                ovr |= 1 << i
        self._ticked(busy if replay is None else busy_log, ovr, skip, late)
        return ran

    @staticmethod
    def _is_due(task: Task, now_us: int) -> bool:
        last = task.last_us
        return last is None or now_us - last >= task.period_us

    @staticmethod
    def _due(task: Task, now_us: int) -> None:
        last = task.last_us
        if last is not None and now_us - last >= 2 * task.period_us:
            task.slips += 1
            task.last_us = now_us
        else:
            task.last_us = now_us if last is None else last + task.period_us

    @staticmethod
    def _timed(task: Task, dt: int, budget_ns: int, overran: bool) -> bool:
        """A run of ``task`` that took ``dt`` ns into its figures; ``overran`` as given."""
        task.runs += 1
        task.t_sum_ns += dt
        if task.runs == 1 or dt < task.t_min_ns:
            task.t_min_ns = dt
        if dt > task.t_max_ns:
            task.t_max_ns = dt
        if overran:
            task.overruns += 1
        task._hist[task._hist_i] = dt
        task._hist_i = (task._hist_i + 1) & 1023
        return overran

    def _ticked(self, busy: int, ovr: int, skip: int, late: bool) -> None:
        limit_ns = self.tick_us * 1000
        self.tick_ovr = ovr
        self.tick_skip = skip
        self.last_tick_ns = busy
        if busy > self.max_tick_ns:
            self.max_tick_ns = busy
        if busy > limit_ns:
            self.tick_overruns += 1
        if late:
            self.late_ticks += 1
        self.load += 0.05 * (busy / limit_ns - self.load)
        self.ticks += 1

    def stats(self) -> list[dict]:
        return [t.stats() for t in self.tasks]

    def task(self, name: str) -> Task:
        for t in self.tasks:
            if t.name == name:
                return t
        raise KeyError(name)
