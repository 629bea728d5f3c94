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
