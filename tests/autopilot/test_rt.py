"""Real-time options: applied where permitted, a clear message where not, the run goes on."""

import os

import pytest

from autopilot import rt


def test_parse_cpus():
    assert rt.parse_cpus("1") == {1} and rt.parse_cpus("0,2-3") == {0, 2, 3}
    for bad in ("", "3-1", "x", "-1"):
        with pytest.raises(ValueError):
            rt.parse_cpus(bad)


def test_refusals_are_explained(monkeypatch, capsys):
    def no_perm(*a):
        raise PermissionError(1, "Operation not permitted")

    monkeypatch.setattr(os, "sched_setscheduler", no_perm)
    out = rt.apply(fifo_priority=50, cpus={10_000})
    assert out["sched_fifo"].startswith("refused: Operation not permitted; needs CAP_SYS_NICE")
    assert out["cpu_affinity"].startswith("refused:") and "CPUs here" in out["cpu_affinity"]
    err = capsys.readouterr().err
    assert "real-time option sched_fifo refused" in err and "running without it" in err
    assert rt.apply(fifo_priority=500)["sched_fifo"].startswith("refused: priority 500 outside [1, 99]")


def test_gc_freeze():
    import gc

    try:
        assert rt.apply(freeze_gc=True)["gc"].startswith("ok: frozen")
        assert gc.get_freeze_count() > 0
    finally:
        gc.unfreeze()
