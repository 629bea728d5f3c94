from autopilot.scheduler import Scheduler, Task


class FakeTimer:
    """Integer nanoseconds advanced by the tasks themselves: no wall clock in the test."""

    def __init__(self):
        self.t = 0

    def __call__(self):
        return self.t


def make(costs_us, rates, budgets, tick_us=20_000, skip_late=True):
    timer = FakeTimer()
    calls = {n: [] for n in costs_us}

    def fn(name):
        def run(now):
            calls[name].append(now)
            timer.t += costs_us[name] * 1000
        return run

    tasks = [Task(n, rates[n], budgets[n], i, fn(n)) for i, n in enumerate(costs_us)]
    return Scheduler(tasks, tick_us, timer=timer, skip_late=skip_late), calls, timer


def test_rates_and_order():
    s, calls, _ = make({"fast": 10, "slow": 10}, {"fast": 50, "slow": 10}, {"fast": 100, "slow": 100})
    for k in range(50):
        s.run(k * 20_000)
    assert len(calls["fast"]) == 50 and len(calls["slow"]) == 10
    assert calls["slow"] == [k * 100_000 for k in range(10)]


def test_overrun_counted_not_raised():
    s, calls, _ = make({"a": 500}, {"a": 50}, {"a": 300})
    for k in range(10):
        s.run(k * 20_000)
    st = s.task("a").stats()
    assert st["overruns"] == 10 and st["runs"] == 10 and st["max_us"] == 500.0 and st["min_us"] == 500.0


def test_task_skipped_when_budget_does_not_fit():
    # a takes 15 ms of a 20 ms tick; b's 10 ms budget no longer fits: skipped, still due next tick
    s, calls, timer = make({"a": 15_000, "b": 1_000}, {"a": 50, "b": 50}, {"a": 16_000, "b": 10_000})
    s.run(0)
    assert calls["b"] == [] and s.task("b").skips == 1
    assert s.tick_overruns == 0


def test_lockstep_never_skips_and_counts_the_late_tick():
    # the same 15 ms task in lockstep: the machine's time is not the vehicle's, so b still runs (a
    # preempted autopilot must fly the same as an idle one); the tick is counted as late
    s, calls, timer = make({"a": 15_000, "b": 1_000}, {"a": 50, "b": 50}, {"a": 16_000, "b": 10_000},
                           skip_late=False)
    s.run(0)
    s.run(20_000)
    assert calls["b"] == [0, 20_000] and s.task("b").skips == 0
    assert s.late_ticks == 2 and s.tick_overruns == 0


def test_autopilot_skips_in_real_time_only():
    from autopilot.core import Autopilot, load_config
    from sil.bench import _NullPort

    assert Autopilot(load_config(), _NullPort(), lockstep=True).scheduler.skip_late is False
    assert Autopilot(load_config(), _NullPort(), lockstep=False).scheduler.skip_late is True


def test_slip_counted_when_late_by_two_periods():
    s, calls, _ = make({"a": 1}, {"a": 10}, {"a": 100})
    s.run(0)
    s.run(100_000)
    s.run(350_000)            # 2.5 periods late
    assert s.task("a").slips == 1
    s.run(450_000)
    assert s.task("a").runs == 4 and s.task("a").slips == 1


def test_load_measured_against_tick():
    s, _, _ = make({"a": 10_000}, {"a": 50}, {"a": 20_000})
    for k in range(200):
        s.run(k * 20_000)
    assert abs(s.load - 0.5) < 1e-3        # 10 ms of every 20 ms


def make_lockstep(costs_us, rates, budgets, lost_us=None, tick_us=20_000):
    """A lockstep scheduler with ``cpu_timer``: each task's own work advances both clocks, the time
    the thread loses the CPU inside a task (``lost_us``: name -> us) only the wall clock."""
    wall, cpu = FakeTimer(), FakeTimer()
    lost_us = lost_us or {}
    calls = {n: [] for n in costs_us}

    def fn(name):
        def run(now):
            calls[name].append(now)
            wall.t += (costs_us[name] + lost_us.get(name, 0)) * 1000
            cpu.t += costs_us[name] * 1000
        return run

    tasks = [Task(n, rates[n], budgets[n], i, fn(n)) for i, n in enumerate(costs_us)]
    return Scheduler(tasks, tick_us, timer=wall, skip_late=False, cpu_timer=cpu), calls


def test_lockstep_times_tasks_on_the_wall_clock_between_two_cpu_readings():
    # the thread keeps the CPU: each task's time is its wall time, overruns as run() counts them
    s, calls = make_lockstep({"a": 500, "b": 40}, {"a": 50, "b": 50}, {"a": 300, "b": 100})
    for k in range(10):
        s.run(k * 20_000)
    a, b = s.task("a").stats(), s.task("b").stats()
    assert (a["overruns"], a["max_us"], a["min_us"]) == (10, 500.0, 500.0)
    assert (b["overruns"], b["max_us"], b["runs"]) == (0, 40.0, 10)
    assert s.tick_ovr == 0b01 and s.last_tick_ns == 540_000 and s.late_ticks == 0


def test_lockstep_preemption_makes_no_overrun():
    # b loses the CPU for 10 ms inside its run: its wall time 10.04 ms against a 100 us budget. The
    # time lost comes off the longest wall time, b's: each task's own time exactly, no overrun, the
    # tick not late and its busy time its CPU time
    s, calls = make_lockstep({"a": 50, "b": 40}, {"a": 50, "b": 50}, {"a": 300, "b": 100}, lost_us={"b": 10_000})
    s.run(0)
    a, b = s.task("a"), s.task("b")
    assert a.overruns == b.overruns == 0 and s.tick_ovr == 0
    assert (a.t_sum_ns, b.t_sum_ns) == (50_000, 40_000)
    assert s.last_tick_ns == 90_000 and s.late_ticks == 0 and s.tick_overruns == 0


def test_lockstep_loss_across_tasks_comes_off_the_longest_first():
    # lost inside two tasks (30 us in a, 100 us in b): all 130 us come off the longest wall time,
    # b's 140 us. Not exact then (a 80 for its own 50, b 10 for 40), but the times add up to the
    # tick's CPU time and none is below zero or above it
    s, calls = make_lockstep({"a": 50, "b": 40, "c": 10}, {"a": 50, "b": 50, "c": 50},
                             {"a": 300, "b": 100, "c": 100}, lost_us={"a": 30, "b": 100})
    s.run(0)
    a, b, c = (s.task(n).t_sum_ns for n in "abc")
    assert (a, b, c) == (80_000, 10_000, 10_000)
    assert a + b + c == 100_000 == s.last_tick_ns
    # more lost than the longest wall time: the rest from the next longest, down to zero
    s, calls = make_lockstep({"a": 50, "b": 40}, {"a": 50, "b": 50}, {"a": 300, "b": 100},
                             lost_us={"a": 100, "b": 120})
    s.run(0)
    a, b = (s.task(n).t_sum_ns for n in "ab")
    assert (a, b) == (90_000, 0) and s.last_tick_ns == 90_000


def test_lockstep_overrun_of_its_own_work_is_counted_though_preempted():
    # a's own 900 us over its 300 us budget and 5 ms lost inside it: a still overran, b did not
    s, calls = make_lockstep({"a": 900, "b": 40}, {"a": 50, "b": 50}, {"a": 300, "b": 100}, lost_us={"a": 5_000})
    s.run(0)
    assert s.task("a").overruns == 1 and s.task("b").overruns == 0 and s.tick_ovr == 0b01


def test_lockstep_late_tick_judged_on_its_own_times():
    # 15 ms of own work then a 10 ms budget: late, as test_lockstep_never_skips_and_counts_the_late_tick;
    # 1 ms of work and 30 ms lost to the machine: not late (the machine's time is not the vehicle's)
    s, calls = make_lockstep({"a": 15_000, "b": 1_000}, {"a": 50, "b": 50}, {"a": 16_000, "b": 10_000})
    s.run(0)
    assert calls["b"] == [0] and s.late_ticks == 1
    s, calls = make_lockstep({"a": 1_000, "b": 1_000}, {"a": 50, "b": 50}, {"a": 16_000, "b": 10_000},
                             lost_us={"a": 30_000})
    s.run(0)
    assert calls["b"] == [0] and s.late_ticks == 0 and s.tick_overruns == 0 and s.task("a").overruns == 0


def test_cpu_timer_is_for_lockstep_only():
    import pytest

    with pytest.raises(ValueError, match="lockstep"):
        Scheduler([Task("a", 50, 100, 0, lambda now: None)], 20_000, skip_late=True, cpu_timer=FakeTimer())
