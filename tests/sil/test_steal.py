"""Timing checks on a host that steals CPU time, or whose CPU-time clock is coarse: reported, not
judged (sil/metrics.STEAL_JUDGE_PCT, CLOCK_JUDGE_US)."""

from sil.metrics import CLOCK_JUDGE_US, STEAL_JUDGE_PCT, cpu_clock_step_us, cpu_times, evaluate, steal_pct

CHECKS = [{"metric": "overruns", "kind": "max", "limit": 50},
          {"metric": "task_vbs_p99_us", "kind": "max", "limit": 400.0},
          {"metric": "energy_total_kj", "kind": "max", "limit": 10.0}]


def test_timing_checks_are_judged_on_a_quiet_host():
    rows = evaluate(CHECKS, {"overruns": 174, "task_vbs_p99_us": 900.0, "energy_total_kj": 5.0,
                             "host_steal_pct": STEAL_JUDGE_PCT / 2})
    assert [r["passed"] for r in rows] == [False, False, True] and all(r["judged"] for r in rows)


def test_timing_checks_are_not_judged_under_steal_and_the_others_are():
    rows = evaluate(CHECKS, {"overruns": 174, "task_vbs_p99_us": 900.0, "energy_total_kj": 50.0,
                             "host_steal_pct": 35.0})
    assert [r["judged"] for r in rows] == [False, False, True]
    assert rows[0]["passed"] and rows[1]["passed"] and "not judged: the host stole 35 %" in rows[0]["name"]
    assert rows[2]["passed"] is False                   # a check on anything else still fails
    assert rows[0]["value"] == 174                      # the figure is kept


def test_steal_share_from_two_readings():
    assert steal_pct((100, 1000), (150, 2000)) == 5.0
    assert steal_pct(None, (1, 2)) is None and steal_pct((5, 10), (5, 10)) is None
    now = cpu_times()
    assert now is None or (0 <= now[0] <= now[1])


def test_timing_checks_are_not_judged_on_a_coarse_cpu_clock_and_the_others_are():
    # a user-mode Linux guest's thread clock: 10 ms steps (scripts/uml-run.sh; issue 35: overruns 62 > 50)
    rows = evaluate(CHECKS, {"overruns": 62, "task_vbs_p99_us": 10000.0, "energy_total_kj": 50.0,
                             "host_cpu_clock_step_us": 10000.0})
    assert [r["judged"] for r in rows] == [False, False, True]
    assert rows[0]["passed"] and "clock advances in 10000 us steps" in rows[0]["name"]
    assert rows[2]["passed"] is False
    fine = evaluate(CHECKS, {"overruns": 62, "task_vbs_p99_us": 900.0, "energy_total_kj": 5.0,
                             "host_cpu_clock_step_us": CLOCK_JUDGE_US / 10})
    assert [r["passed"] for r in fine] == [False, False, True] and all(r["judged"] for r in fine)


def test_the_cpu_clock_step_is_measured():
    step = cpu_clock_step_us()
    assert step is None or step > 0
